#version 410
// An error in a file included by an included file, and one after the include in this file.
#include "lib/outer.glsl"

in vec3 world_normal;
out vec4 frag_color;

void main()
{
	frag_color = vec4(shade(world_normal) * brightnes, 1.0);
}
