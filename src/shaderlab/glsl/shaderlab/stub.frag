#version 410
// The fragment stage `shaderlab check` links a vertex shader with when it is checked on its own.
// It reads no inputs, so the vertex shader's outputs are not checked against it.

out vec4 frag_color;

void main()
{
	frag_color = vec4(1.0);
}
