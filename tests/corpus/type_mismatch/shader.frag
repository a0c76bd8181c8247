#version 410
// A vec3 where a float is wanted.
out vec4 frag_color;

void main()
{
	float brightness = vec3(0.5);
	frag_color = vec4(vec3(brightness), 1.0);
}
