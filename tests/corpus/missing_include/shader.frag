#version 410
// An include that is in no folder.
#include "shaderlab/lightning.glsl"

out vec4 frag_color;

void main()
{
	frag_color = vec4(1.0);
}
