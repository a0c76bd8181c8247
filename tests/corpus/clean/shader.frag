#version 410
#include "shaderlab/lighting.glsl"

uniform vec3 light_position;
uniform vec3 camera_position;
uniform vec3 diffuse_colour;

in VS_OUT {
	vec3 world_position;
	vec3 world_normal;
} fs_in;

out vec4 frag_color;

void main()
{
	vec3 n = normalize(fs_in.world_normal);
	vec3 L = normalize(light_position - fs_in.world_position);
	frag_color = vec4(diffuse_colour * lambert(n, L), 1.0);
}
