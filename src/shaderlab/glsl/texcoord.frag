#version 410
// Texture coordinates: u in red, v in green.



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
	frag_color = vec4(fs_in.texcoord.xy, 0.0, 1.0);
}
