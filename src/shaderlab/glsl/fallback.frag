#version 410
// Flat, unlit diffuse_colour: shows the silhouette when nothing else works.

uniform vec3 diffuse_colour;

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
	frag_color = vec4(diffuse_colour, 1.0);
}
