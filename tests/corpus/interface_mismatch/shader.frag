#version 410
in vec3 shde;
out vec4 frag_color;

void main()
{
	frag_color = vec4(shde, 1.0);
}
