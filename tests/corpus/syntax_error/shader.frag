#version 410
// A missing semicolon: Mesa reports it where the next token starts.
out vec4 frag_color;

void main()
{
	vec3 colour = vec3(1.0, 0.5, 0.2)
	frag_color = vec4(colour, 1.0);
}
