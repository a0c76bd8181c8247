#version 410
// White Lambert term max(n.L, 0) per fragment, no ambient: checks normals against the light.

#include "shaderlab/lighting.glsl"

uniform vec3 light_position;

in VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec3 world_tangent;
	vec3 world_binormal;
	vec3 texcoord;
} fs_in;

out vec4 frag_color;

void main()
{
	vec3 n = normalize(fs_in.world_normal);
	vec3 L = normalize(light_position - fs_in.world_position);
	frag_color = vec4(vec3(lambert(n, L)), 1.0);
}
