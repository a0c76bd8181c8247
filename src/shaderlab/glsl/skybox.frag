#version 410

uniform samplerCube cube_map;

in vec3 direction;

out vec4 frag_color;

void main()
{
	frag_color = vec4(texture(cube_map, normalize(direction)).rgb, 1.0);
}
