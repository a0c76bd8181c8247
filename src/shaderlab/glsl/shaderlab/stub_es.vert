#version 300 es
// The vertex stage `shaderlab check` links an OpenGL ES fragment shader with when it is checked on
// its own (stages of one program must share ES or desktop GLSL). It writes gl_Position only.

layout (location = 0) in vec3 vertex;

void main()
{
	gl_Position = vec4(vertex, 1.0);
}
