#version 410
// Phong with the normal from normals_texture: rgb in [0,1] -> [-1,1], through the TBN basis into
// model space, then into world space with the inverse transpose (it is a normal, not a direction).

#include "shaderlab/lighting.glsl"

uniform vec3 light_position;
uniform vec3 camera_position;
uniform mat4 normal_model_to_world;

uniform vec3 ambient_colour;
uniform vec3 diffuse_colour;
uniform vec3 specular_colour;
uniform vec3 emissive_colour;
uniform float shininess_value;

uniform sampler2D diffuse_texture;
uniform sampler2D specular_texture;
uniform sampler2D normals_texture;
uniform int has_diffuse_texture;
uniform int has_specular_texture;
uniform int has_normals_texture;
uniform int use_normal_mapping;

in VS_OUT {
	vec3 world_position;
	vec3 model_normal;
	vec3 model_tangent;
	vec3 model_binormal;
	vec2 texcoord;
} fs_in;

out vec4 frag_color;

void main()
{
	vec3 model_n = normalize(fs_in.model_normal);
	if (use_normal_mapping != 0 && has_normals_texture != 0) {
		mat3 tbn = tbn_basis(fs_in.model_tangent, fs_in.model_binormal, model_n);
		model_n = tbn * decode_normal(texture(normals_texture, fs_in.texcoord).rgb);
	}
	vec3 n = normalize((normal_model_to_world * vec4(model_n, 0.0)).xyz);
	vec3 L = normalize(light_position - fs_in.world_position);
	vec3 V = normalize(camera_position - fs_in.world_position);

	vec3 kd = has_diffuse_texture != 0 ? texture(diffuse_texture, fs_in.texcoord).rgb : diffuse_colour;
	vec3 ks = has_specular_texture != 0 ? texture(specular_texture, fs_in.texcoord).rgb : specular_colour;

	vec3 colour = phong(emissive_colour, ambient_colour, kd, ks, shininess_value, n, L, V);
	frag_color = vec4(colour, 1.0);
}
