"""GLSL 4.10's built-in names, as data: functions, ``gl_`` variables and constants, types, keywords.

Taken from the lists of the OpenGL Shading Language 4.10 specification: chapter 8 (built-in
functions, by section), 7.1 to 7.5 (built-in variables, constants and uniform state) and 4.1 (basic
types); 3.6 for the keywords. The deprecated names ``#version 410`` still accepts (``texture2D``,
``gl_FragColor``) are listed with the others; the names of the compatibility profile only (the
fixed-function state, ``gl_Vertex``, ``ftransform``) apart, because old tutorial shaders still use
them and a misspelling of one deserves the right suggestion too.

What reads them: the did-you-mean of an undeclared name (:mod:`shaderlab.shaders._hints`), and the
scanner of a program's own names (:mod:`shaderlab.shaders._names`), which needs to know a type when
it sees one. A name appears once per table; a test says so.
"""

from __future__ import annotations

__all__ = ["COMPATIBILITY_FUNCTIONS", "COMPATIBILITY_VARIABLES", "FUNCTIONS", "KEYWORDS", "TYPES", "VARIABLES"]


def _words(*groups: str) -> tuple[str, ...]:
    return tuple(word for group in groups for word in group.split())


#: Built-in functions of the compatibility profile only.
COMPATIBILITY_FUNCTIONS = _words(
    # 8.5 geometric
    "ftransform",
)

#: Built-in functions, by section of chapter 8, then those of the compatibility profile.
FUNCTIONS = _words(
    # 8.1 angle and trigonometry
    "radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh",
    # 8.2 exponential
    "pow exp log exp2 log2 sqrt inversesqrt",
    # 8.3 common
    "abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step smoothstep isnan isinf "
    "floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma frexp ldexp",
    # 8.4 floating-point pack and unpack
    "packUnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16 unpackUnorm4x8 unpackSnorm4x8 packDouble2x32 "
    "unpackDouble2x32",
    # 8.5 geometric
    "length distance dot cross normalize faceforward reflect refract",
    # 8.6 matrix
    "matrixCompMult outerProduct transpose determinant inverse",
    # 8.7 vector relational
    "lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual any all not",
    # 8.8 integer
    "uaddCarry usubBorrow umulExtended imulExtended bitfieldExtract bitfieldInsert bitfieldReverse bitCount "
    "findLSB findMSB",
    # 8.9 texture lookup
    "textureSize textureQueryLod texture textureProj textureLod textureOffset texelFetch texelFetchOffset "
    "textureProjOffset textureLodOffset textureProjLod textureProjLodOffset textureGrad textureGradOffset "
    "textureProjGrad textureProjGradOffset textureGather textureGatherOffset textureGatherOffsets",
    # 8.9 texture lookup, deprecated (removed only in 4.20's core profile)
    "texture1D texture1DProj texture1DLod texture1DProjLod texture2D texture2DProj texture2DLod "
    "texture2DProjLod texture3D texture3DProj texture3DLod texture3DProjLod textureCube textureCubeLod "
    "shadow1D shadow2D shadow1DProj shadow2DProj shadow1DLod shadow2DLod shadow1DProjLod shadow2DProjLod",
    # 8.10 fragment processing
    "dFdx dFdy fwidth interpolateAtCentroid interpolateAtSample interpolateAtOffset",
    # 8.11 noise
    "noise1 noise2 noise3 noise4",
    # 8.12 geometry shader
    "EmitStreamVertex EndStreamPrimitive EmitVertex EndPrimitive",
    # 8.13 shader invocation control
    "barrier",
) + COMPATIBILITY_FUNCTIONS

#: Built-in variables, constants and uniform state of the compatibility profile only.
COMPATIBILITY_VARIABLES = _words(
    # 7.2 vertex and fragment variables (gl_FragColor and gl_FragData: deprecated, not removed)
    "gl_Color gl_SecondaryColor gl_Normal gl_Vertex gl_MultiTexCoord0 gl_MultiTexCoord1 gl_MultiTexCoord2 "
    "gl_MultiTexCoord3 gl_MultiTexCoord4 gl_MultiTexCoord5 gl_MultiTexCoord6 gl_MultiTexCoord7 gl_FogCoord "
    "gl_ClipVertex gl_FrontColor gl_BackColor gl_FrontSecondaryColor gl_BackSecondaryColor gl_TexCoord "
    "gl_FogFragCoord",
    # 7.3 constants
    "gl_MaxTextureUnits gl_MaxTextureCoords gl_MaxClipPlanes gl_MaxLights",
    # 7.4 uniform state
    "gl_ModelViewMatrix gl_ProjectionMatrix gl_ModelViewProjectionMatrix gl_TextureMatrix gl_NormalMatrix "
    "gl_ModelViewMatrixInverse gl_ProjectionMatrixInverse gl_ModelViewProjectionMatrixInverse "
    "gl_TextureMatrixInverse gl_ModelViewMatrixTranspose gl_ProjectionMatrixTranspose "
    "gl_ModelViewProjectionMatrixTranspose gl_TextureMatrixTranspose gl_ModelViewMatrixInverseTranspose "
    "gl_ProjectionMatrixInverseTranspose gl_ModelViewProjectionMatrixInverseTranspose "
    "gl_TextureMatrixInverseTranspose gl_NormalScale gl_ClipPlane gl_Point gl_FrontMaterial gl_BackMaterial "
    "gl_LightSource gl_LightModel gl_FrontLightModelProduct gl_BackLightModelProduct gl_FrontLightProduct "
    "gl_BackLightProduct gl_TextureEnvColor gl_EyePlaneS gl_EyePlaneT gl_EyePlaneR gl_EyePlaneQ "
    "gl_ObjectPlaneS gl_ObjectPlaneT gl_ObjectPlaneR gl_ObjectPlaneQ gl_Fog",
)

#: Built-in variables, constants and uniform state (``gl_`` names), by section of chapter 7, then
#: those of the compatibility profile.
VARIABLES = _words(
    # 7.1 vertex, tessellation and geometry inputs and outputs (gl_PerVertex and its arrays)
    "gl_VertexID gl_InstanceID gl_Position gl_PointSize gl_ClipDistance gl_in gl_out gl_PatchVerticesIn "
    "gl_PrimitiveID gl_PrimitiveIDIn gl_InvocationID gl_TessLevelOuter gl_TessLevelInner gl_TessCoord "
    "gl_Layer gl_ViewportIndex",
    # 7.1 fragment inputs and outputs; 7.2 the fragment outputs deprecated but kept in the core profile
    "gl_FragCoord gl_FrontFacing gl_PointCoord gl_SampleID gl_SamplePosition gl_SampleMaskIn gl_FragDepth "
    "gl_SampleMask gl_FragColor gl_FragData",
    # 7.3 built-in constants
    "gl_MaxVertexAttribs gl_MaxVertexUniformComponents gl_MaxVaryingFloats gl_MaxVaryingComponents "
    "gl_MaxVertexOutputComponents gl_MaxGeometryInputComponents gl_MaxGeometryOutputComponents "
    "gl_MaxFragmentInputComponents gl_MaxVertexTextureImageUnits gl_MaxCombinedTextureImageUnits "
    "gl_MaxTextureImageUnits gl_MaxFragmentUniformComponents gl_MaxDrawBuffers gl_MaxClipDistances "
    "gl_MaxGeometryTextureImageUnits gl_MaxGeometryOutputVertices gl_MaxGeometryTotalOutputComponents "
    "gl_MaxGeometryUniformComponents gl_MaxGeometryVaryingComponents gl_MaxTessControlInputComponents "
    "gl_MaxTessControlOutputComponents gl_MaxTessControlTextureImageUnits gl_MaxTessControlUniformComponents "
    "gl_MaxTessControlTotalOutputComponents gl_MaxTessEvaluationInputComponents "
    "gl_MaxTessEvaluationOutputComponents gl_MaxTessEvaluationTextureImageUnits "
    "gl_MaxTessEvaluationUniformComponents gl_MaxTessPatchComponents gl_MaxPatchVertices gl_MaxTessGenLevel "
    "gl_MaxViewports gl_MaxVertexUniformVectors gl_MaxFragmentUniformVectors gl_MaxVaryingVectors",
    # 7.4 built-in uniform state
    "gl_DepthRange gl_NumSamples",
) + COMPATIBILITY_VARIABLES

#: Basic types (4.1): each is also a constructor, so a misspelt ``vec3(...)`` call is matched too.
TYPES = _words(
    "void bool int uint float double",
    "vec2 vec3 vec4 dvec2 dvec3 dvec4 bvec2 bvec3 bvec4 ivec2 ivec3 ivec4 uvec2 uvec3 uvec4",
    "mat2 mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4",
    "dmat2 dmat3 dmat4 dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2 dmat4x3 dmat4x4",
    "sampler1D sampler2D sampler3D samplerCube sampler2DRect sampler1DArray sampler2DArray samplerCubeArray "
    "samplerBuffer sampler2DMS sampler2DMSArray",
    "sampler1DShadow sampler2DShadow sampler2DRectShadow sampler1DArrayShadow sampler2DArrayShadow "
    "samplerCubeShadow samplerCubeArrayShadow",
    "isampler1D isampler2D isampler3D isamplerCube isampler2DRect isampler1DArray isampler2DArray "
    "isamplerCubeArray isamplerBuffer isampler2DMS isampler2DMSArray",
    "usampler1D usampler2D usampler3D usamplerCube usampler2DRect usampler1DArray usampler2DArray "
    "usamplerCubeArray usamplerBuffer usampler2DMS usampler2DMSArray",
)

#: Keywords (3.6) that are not types: never a declared name, never a suggestion.
KEYWORDS = _words(
    "attribute const uniform varying layout centroid flat smooth noperspective patch sample",
    "break continue do for while switch case default if else subroutine in out inout true false",
    "invariant discard return struct lowp mediump highp precision",
)
