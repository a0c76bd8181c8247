#version 410
// A missing semicolon before a declaration: the driver reports the next line's first token.
uniform vec3 light_direction;
out vec4 frag_color;

void main()
{
	float k = max(dot(light_direction, vec3(0.0, 0.0, 1.0)), 0.0)
	// the colour
	vec3 colour = vec3(k);
	frag_color = vec4(colour, 1.0);
}
