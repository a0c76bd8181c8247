#version 410
// a.glsl includes b.glsl, which includes a.glsl again.
#include "a.glsl"

out vec4 frag_color;

void main()
{
	frag_color = vec4(1.0);
}
