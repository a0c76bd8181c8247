#version 410
layout (location = 0) in vec3 vertex;
layout (location = 1) in vec3 normal;
out vec3 world_normal;

void main()
{
	world_normal = normal;
	gl_Position = vec4(vertex, 1.0);
}
