#version 410
// Phong reflection: ambient + kd * max(n.L, 0) + ks * max(reflect(-L, n).V, 0)^shininess,
// with kd and ks from diffuse_texture and specular_texture where the node binds them.

#include "shaderlab/lighting.glsl"

uniform vec3 light_position;
uniform vec3 camera_position;

uniform vec3 ambient_colour;
uniform vec3 diffuse_colour;
uniform vec3 specular_colour;
uniform vec3 emissive_colour;
uniform float shininess_value;

uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;
uniform int has_diffuse_texture;
uniform int has_specular_texture;

in VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec2 texcoord;
} fs_in;

out vec4 frag_color;

void main()
{
	vec3 n = normalize(fs_in.world_normal);
	vec3 L = normalize(light_position - fs_in.world_position);
	vec3 V = normalize(camera_position - fs_in.world_position);

	vec3 kd = has_diffuse_texture != 0 ? texture(diffuse_texture, fs_in.texcoord).rgb : diffuse_colour;
	vec3 ks = has_specular_texture != 0 ? texture(specular_texture, fs_in.texcoord).rgb : specular_colour;

	vec3 colour = phong(emissive_colour, ambient_colour, kd, ks, shininess_value, n, L, V);
	frag_color = vec4(colour, 1.0);
}
