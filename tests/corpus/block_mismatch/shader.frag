#version 410
in VS_OUT {
	vec3 world_position;
	vec3 normal;
} fs_in;

out vec4 frag_color;

void main()
{
	frag_color = vec4(fs_in.normal + fs_in.world_position, 1.0);
}
