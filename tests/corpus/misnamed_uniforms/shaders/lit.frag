#version 410
#include "shaderlab/lighting.glsl"

uniform vec3 light_pos;
uniform vec3 camera_position;
uniform sampler2D diffuse_tex;
uniform float exposure = 1.0;

in VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec2 texcoord;
} fs_in;

out vec4 frag_color;

void main()
{
	vec3 n = normalize(fs_in.world_normal);
	vec3 L = normalize(light_pos - fs_in.world_position);
	vec3 kd = texture(diffuse_tex, fs_in.texcoord).rgb;
	frag_color = vec4(kd * lambert(n, L) * exposure, 1.0);
}
