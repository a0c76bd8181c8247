#version 410
// A misspelt built-in function: British normalise for GLSL's normalize.
uniform vec3 light_direction;
out vec4 frag_color;

void main()
{
	vec3 l = normalise(light_direction);
	frag_color = vec4(l * 0.5 + 0.5, 1.0);
}
