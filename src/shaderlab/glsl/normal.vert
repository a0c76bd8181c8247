#version 410
// Every world-space vector the fragment stage may want to show (the one source of the debug
// views' vertex stage).
#include "shaderlab/world_vectors.glsl"
