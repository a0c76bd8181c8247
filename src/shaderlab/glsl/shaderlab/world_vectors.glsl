// The vertex stage of the debug views (diffuse, normal, tangent, binormal, texcoord) and of the
// fallback program: every world-space vector the fragment stage may want to show. One source,
// included by each of their .vert files.

layout (location = 0) in vec3 vertex;
layout (location = 1) in vec3 normal;
layout (location = 2) in vec3 texcoord;
layout (location = 3) in vec3 tangent;
layout (location = 4) in vec3 binormal;

#include "model_to_world.glsl"  // vertex_model_to_world, normal_model_to_world
uniform mat4 vertex_world_to_clip;

out VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec3 world_tangent;
	vec3 world_binormal;
	vec3 texcoord;
} vs_out;

void main()
{
	vec4 world = vertex_model_to_world * vec4(vertex, 1.0);
	vs_out.world_position = world.xyz;
	vs_out.world_normal = (normal_model_to_world * vec4(normal, 0.0)).xyz;
	// Tangent and binormal are surface directions: they follow the model matrix itself.
	vs_out.world_tangent = (vertex_model_to_world * vec4(tangent, 0.0)).xyz;
	vs_out.world_binormal = (vertex_model_to_world * vec4(binormal, 0.0)).xyz;
	vs_out.texcoord = texcoord;
	gl_Position = vertex_world_to_clip * world;
}
