#version 410
// The vertex stage `shaderlab check` links a fragment shader with when it is checked on its own.
// It writes gl_Position only, so the fragment shader's inputs are not checked against it.

layout (location = 0) in vec3 vertex;

void main()
{
	gl_Position = vec4(vertex, 1.0);
}
