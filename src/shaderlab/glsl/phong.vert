#version 410
// Phong, per fragment: the vertex stage hands world-space position and normal on.

layout (location = 0) in vec3 vertex;
layout (location = 1) in vec3 normal;
layout (location = 2) in vec3 texcoord;

#include "shaderlab/model_to_world.glsl"  // vertex_model_to_world, normal_model_to_world
uniform mat4 vertex_world_to_clip;

out VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec2 texcoord;
} vs_out;

void main()
{
	vec4 world = vertex_model_to_world * vec4(vertex, 1.0);
	vs_out.world_position = world.xyz;
	vs_out.world_normal = (normal_model_to_world * vec4(normal, 0.0)).xyz;
	vs_out.texcoord = texcoord.xy;
	gl_Position = vertex_world_to_clip * world;
}
