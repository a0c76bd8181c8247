#version 410
// Reads nothing the vertex shader writes: its `shade' is computed for nothing (a warning).
out vec4 frag_color;

void main()
{
	frag_color = vec4(1.0);
}
