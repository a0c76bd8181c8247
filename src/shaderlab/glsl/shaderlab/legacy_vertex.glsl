// shaderlab: GLSL 1.x and GLSL ES 1.00 words in a #version 410 core vertex shader (glslViewer).
#define attribute in
#define varying out
#define texture2D texture
#define texture2DLod textureLod
#define textureCube texture
#define textureCubeLod textureLod
