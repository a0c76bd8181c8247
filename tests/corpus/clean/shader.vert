#version 410
layout (location = 0) in vec3 vertex;
layout (location = 1) in vec3 normal;

uniform mat4 vertex_model_to_world;
uniform mat4 normal_model_to_world;
uniform mat4 vertex_world_to_clip;

out VS_OUT {
	vec3 world_position;
	vec3 world_normal;
} vs_out;

void main()
{
	vec4 world = vertex_model_to_world * vec4(vertex, 1.0);
	vs_out.world_position = world.xyz;
	vs_out.world_normal = (normal_model_to_world * vec4(normal, 0.0)).xyz;
	gl_Position = vertex_world_to_clip * world;
}
