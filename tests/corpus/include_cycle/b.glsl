// Closes the cycle.

#include "a.glsl"
