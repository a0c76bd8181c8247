#version 300 es
// The fragment stage `shaderlab check` links an OpenGL ES vertex shader with when it is checked on
// its own (stages of one program must share ES or desktop GLSL). It reads no inputs.

precision mediump float;
out vec4 frag_color;

void main()
{
	frag_color = vec4(1.0);
}
