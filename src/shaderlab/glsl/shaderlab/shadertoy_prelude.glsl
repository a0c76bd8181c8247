// shaderlab: what Shadertoy declares before a shader's code. The clock and the mouse are
// shaderlab's one clock (render --at, the viewer's Time panel); iChannel0..3 are the textures
// given with --texture iChannel0=FILE (black when none); a folder of six faces is a cube map, and
// shaderlab then defines SHADERLAB_CUBE_CHANNEL<N>.
uniform vec3 iResolution;           // viewport in pixels (width, height, 1)
uniform float iTime;                // seconds
uniform float iTimeDelta;           // seconds since the previous frame
uniform float iFrameRate;           // frames per second
uniform int iFrame;                 // frame number
// Seconds each channel has played: images play for as long as the clock has run.
#define iChannelTime float[4](iTime, iTime, iTime, iTime)
uniform vec3 iChannelResolution[4]; // each channel's size in pixels
uniform vec4 iMouse;                // xy: pointer while a button is down; zw: click (negative once released)
uniform vec4 iDate;                 // year, month (0-11), day, seconds since midnight
uniform float iSampleRate;          // sound sample rate (44100)
#ifdef SHADERLAB_CUBE_CHANNEL0
uniform samplerCube iChannel0;
#else
uniform sampler2D iChannel0;
#endif
#ifdef SHADERLAB_CUBE_CHANNEL1
uniform samplerCube iChannel1;
#else
uniform sampler2D iChannel1;
#endif
#ifdef SHADERLAB_CUBE_CHANNEL2
uniform samplerCube iChannel2;
#else
uniform sampler2D iChannel2;
#endif
#ifdef SHADERLAB_CUBE_CHANNEL3
uniform samplerCube iChannel3;
#else
uniform sampler2D iChannel3;
#endif
out vec4 shaderlab_fragColor;
