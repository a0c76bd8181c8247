#version 410
// Skybox: a large sphere around the camera; its model-space position is the direction from its
// centre, which the fragment stage looks up in the cube map.

layout (location = 0) in vec3 vertex;

#include "shaderlab/model_to_world.glsl"  // vertex_model_to_world, normal_model_to_world
uniform mat4 vertex_world_to_clip;

out vec3 direction;

void main()
{
	direction = vertex;
	gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0);
}
