// The node's model-to-world matrices. Uniforms, set per node; or, when the renderer draws a run of
// nodes that share everything but their transforms as one instanced call (it defines
// SHADERLAB_INSTANCED), inputs read per instance. The shader's code is the same either way.
#ifdef SHADERLAB_INSTANCED
layout (location = 5) in mat4 shaderlab_instance_model_to_world;
layout (location = 9) in mat4 shaderlab_instance_normal_model_to_world;
#define vertex_model_to_world shaderlab_instance_model_to_world
#define normal_model_to_world shaderlab_instance_normal_model_to_world
#else
uniform mat4 vertex_model_to_world;
uniform mat4 normal_model_to_world;
#endif
