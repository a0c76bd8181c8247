#version 410
// Compiles only with -D STEPS=N for N > 1: the #else branch has an error on purpose.
out vec4 frag_color;

void main()
{
#if defined(STEPS) && STEPS > 1
	float level = float(STEPS);
#else
	float level = undefined_without_steps;
#endif
	frag_color = vec4(vec3(1.0 / level), 1.0);
}
