#version 410
// The vertex shader writes `shade'; the fragment shader reads `shde'. Mesa links it.
layout (location = 0) in vec3 vertex;
out vec3 shade;

void main()
{
	shade = vertex * 0.5 + 0.5;
	gl_Position = vec4(vertex, 1.0);
}
