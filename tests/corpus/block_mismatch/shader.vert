#version 410
// The blocks differ in one member: Mesa refuses to link, without saying which.
layout (location = 0) in vec3 vertex;
layout (location = 1) in vec3 normal;

out VS_OUT {
	vec3 world_position;
	vec3 world_normal;
} vs_out;

void main()
{
	vs_out.world_position = vertex;
	vs_out.world_normal = normal;
	gl_Position = vec4(vertex, 1.0);
}
