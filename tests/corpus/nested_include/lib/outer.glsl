// Included by shader.frag; includes inner.glsl from its own folder.
#include "inner.glsl"

vec3 shade(vec3 n)
{
	return half_lambert(n) * vec3(1.0);
}
