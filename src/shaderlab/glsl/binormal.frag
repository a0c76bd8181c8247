#version 410
// World-space binormal (along dp/dv) mapped from [-1,1] to [0,1].



in VS_OUT {
	vec3 world_position;
	vec3 world_normal;
	vec3 world_tangent;
	vec3 world_binormal;
	vec3 texcoord;
} fs_in;

out vec4 frag_color;

void main()
{
	frag_color = vec4(normalize(fs_in.world_binormal) * 0.5 + 0.5, 1.0);
}
