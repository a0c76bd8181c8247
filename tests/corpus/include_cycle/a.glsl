// Part of a cycle.
#include "b.glsl"
