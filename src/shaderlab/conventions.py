"""The names shaderlab speaks, in one table: what the renderer sets and what shaders may use.

Pure data. Every uniform name the renderer fills is a row: a name, the GLSL types it may be
declared with, and a *semantic* (the model matrix, the camera position, the time...) that the
renderer computes once per frame or per node. A program resolves its active uniforms against the
table once, when it links; ``shaderlab check`` and ``render``'s warnings compare a shader's names
against it (``light_pos`` -> did you mean ``light_position``?), and docs/conventions.md prints it. Adding a
convention is adding rows here, never a branch in the renderer.

Vertex inputs are matched the same way: an input whose name says what it is (``aPos``,
``vertexNormal_modelspace``, ``a_texcoord``...) reads that mesh array whatever its location; one
whose name says nothing reads the course's array at its ``layout(location = N)``.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern

__all__ = [
    "ATTRIBUTE_LOCATIONS",
    "ATTRIBUTE_NAMES",
    "CONVENTION_FAMILIES",
    "DEFAULT_UNIFORMS",
    "FAMILY_DEPENDENT",
    "LIGHT_FIELDS",
    "LIGHT_LISTS",
    "MATERIAL_UNIFORMS",
    "SAMPLER_ALIASES",
    "SAMPLER_NAMES",
    "SEMANTICS",
    "UNIFORM_CONVENTIONS",
    "Semantic",
    "UniformConvention",
    "VERTEX_COLOUR_WORDS",
    "attribute_array",
    "attribute_is_colour",
    "attribute_looks_per_instance",
    "attribute_word",
    "conventions_table",
    "renderer_uniforms",
    "semantic_key",
    "sets",
    "uniform_convention",
    "varying_meaning",
]


class Semantic(NamedTuple):
    """What a value means. ``scope`` is ``"frame"`` (one value per frame: camera, light, clock,
    screen) or ``"node"`` (per draw: matrices of the node, its material); ``glsl`` the type the
    renderer computes it as (a ``mat4`` fits a ``mat3`` uniform as its upper-left block, a ``vec3``
    fits a ``vec4`` with w = 1 and a ``vec2`` as its first two components)."""

    name: str
    scope: str
    glsl: str
    meaning: str
    # A semantic named ``KIND[i].FIELD`` has one value per light of a list (``point_lights[i].position``):
    # a row's name picks the element by its own ``[N]`` (``pointLights[2].position``), or is the
    # list's first (``dirLight.direction``), or, declared as an array (``vec3 lightPositions[4]``), the
    # whole list.
    indexed: bool = False


# The scene's light lists: every light in order, or those of one type.
LIGHT_LISTS: dict[str, str] = {
    "lights": "the scene's lights in order",
    "point_lights": "the scene's point lights",
    "directional_lights": "the scene's directional lights",
    "spot_lights": "the scene's spot lights",
}
# A light list element's fields: GLSL type, what it holds.
LIGHT_FIELDS: dict[str, tuple[str, str]] = {
    "position": ("vec3", "position, world space"),
    "direction": ("vec3", "direction it shines, world space"),
    "view_position": ("vec3", "position, view space (three.js)"),
    "view_towards": ("vec3", "direction towards the light, view space (three.js)"),
    "colour": ("vec3", "colour"),
    "ambient": ("vec3", "ambient part"),
    "diffuse": ("vec3", "diffuse part"),
    "specular": ("vec3", "specular part"),
    "constant": ("float", "attenuation constant term"),
    "linear": ("float", "attenuation linear term"),
    "quadratic": ("float", "attenuation quadratic term"),
    "cut_off": ("float", "cosine of the spot cone's inner angle (cutoff)"),
    "outer_cut_off": ("float", "cosine of the spot cone's outer angle (outer_cutoff)"),
    "distance": ("float", "range, 0 for none (three.js)"),
    "decay": ("float", "fall-off exponent (three.js): 2, 1 or 0 as quadratic, linear or neither is set"),
}


def _light_semantics() -> list[Semantic]:
    return [Semantic(f"{kind}[i].{field}", "frame", glsl, f"{what}: {meaning}", indexed=True)
            for kind, what in LIGHT_LISTS.items() for field, (glsl, meaning) in LIGHT_FIELDS.items()]


SEMANTICS: dict[str, Semantic] = {s.name: s for s in (
    Semantic("model", "node", "mat4", "model to world"),
    Semantic("normal_world", "node", "mat4", "normals model to world: inverse transpose of the model matrix"),
    Semantic("model_view", "node", "mat4", "model to view: view x model"),
    Semantic("model_view_projection", "node", "mat4", "model to clip: projection x view x model"),
    Semantic("normal_view", "node", "mat4", "normals model to view: inverse transpose of view x model"),
    Semantic("view", "frame", "mat4", "world to view"),
    Semantic("projection", "frame", "mat4", "view to clip"),
    Semantic("view_projection", "frame", "mat4", "world to clip: projection x view"),
    Semantic("camera_position", "frame", "vec3", "camera position, world space"),
    Semantic("camera_direction", "frame", "vec3", "direction the camera looks, world space"),
    Semantic("light_position", "frame", "vec3", "light position, world space"),
    Semantic("light_direction", "frame", "vec3", "direction the light shines, world space ([light] direction)"),
    Semantic("light_colour", "frame", "vec3", "light colour ([light] colour)"),
    Semantic("light_ambient", "frame", "vec3", "light's ambient part ([light] ambient)"),
    Semantic("light_diffuse", "frame", "vec3", "light's diffuse part ([light] diffuse)"),
    Semantic("light_specular", "frame", "vec3", "light's specular part ([light] specular)"),
    Semantic("light_constant", "frame", "float", "attenuation constant term ([light] constant)"),
    Semantic("light_linear", "frame", "float", "attenuation linear term ([light] linear)"),
    Semantic("light_quadratic", "frame", "float", "attenuation quadratic term ([light] quadratic)"),
    Semantic("light_cut_off", "frame", "float", "cosine of the light's spot cone inner angle ([light] cutoff)"),
    Semantic("light_outer_cut_off", "frame", "float", "cosine of the light's spot cone outer angle ([light] outer_cutoff)"),
    Semantic("material_ambient", "node", "vec3", "node's material ambient colour"),
    Semantic("material_diffuse", "node", "vec3", "node's material diffuse colour"),
    Semantic("material_specular", "node", "vec3", "node's material specular colour"),
    Semantic("material_emissive", "node", "vec3", "node's material emissive colour"),
    Semantic("material_shininess", "node", "float", "node's material shininess"),
    Semantic("time", "frame", "float", "seconds on the clock"),
    Semantic("time_delta", "frame", "float", "seconds since the previous frame"),
    Semantic("frame", "frame", "int", "frame number"),
    Semantic("frame_rate", "frame", "float", "frames per second: 1 / seconds since the previous frame"),
    Semantic("date", "frame", "vec4", "year, month (0-11), day, seconds since midnight"),
    Semantic("resolution", "frame", "vec3", "framebuffer size in pixels (width, height, 1)"),
    Semantic("mouse", "frame", "vec4", "mouse in pixels: xy position, zw click position"),
    Semantic("mouse_unit", "frame", "vec2", "mouse position over the frame, 0..1 from its bottom left"),
    Semantic("surface_size", "frame", "vec2", "GLSL Sandbox's surface: (width / height, 1)"),
    Semantic("light_count", "frame", "int", "how many lights the scene has"),
    Semantic("point_light_count", "frame", "int", "how many point lights the scene has"),
    Semantic("directional_light_count", "frame", "int", "how many directional lights the scene has"),
    Semantic("spot_light_count", "frame", "int", "how many spot lights the scene has"),
    *_light_semantics(),
)}

_MATRIX = ("mat4", "mat3")
_VEC3 = ("vec3", "vec4")


class UniformConvention(NamedTuple):
    """One row: uniform ``name`` (``light.position`` for a struct member) declared as one of
    ``types`` gets ``semantic``; ``family`` says whose convention it is."""

    name: str
    semantic: str
    types: tuple[str, ...]
    family: str
    # For an indexed semantic: the light list element this name is (``pointLights[2]`` -> 2), None
    # for the row itself (``pointLights[i].position``) and for a name without an index.
    element: int | None = None


CONVENTION_FAMILIES: dict[str, str] = {
    "course": "the EDAF80 course framework (CG_Labs)",
    "learnopengl": "LearnOpenGL",
    "opengl-tutorial": "opengl-tutorial.org",
    "gerdelan": "Anton Gerdelan's Anton's OpenGL 4 Tutorials",
    "threejs": "three.js ShaderMaterial",
    "glslviewer": "glslViewer and The Book of Shaders",
    "shadertoy": "Shadertoy",
    "webgl": "WebGL tutorials (MDN)",
    "webglfundamentals": "WebGL Fundamentals",
    "glslsandbox": "GLSL Sandbox",
    "shadered": "SHADERed (its templates' names for its system variables)",
    "common": "common spellings",
}


def _rows(family: str, semantic: str, types: tuple[str, ...], *names: str) -> list[UniformConvention]:
    return [UniformConvention(name, semantic, types, family) for name in names]


# Material fields (shaderlab.scene.Material's, in order; a test ties the two) -> the course's
# uniform names for them (course names, then older names). Each has the semantic material_<field>.
MATERIAL_UNIFORMS: dict[str, tuple[str, str]] = {
    "ambient": ("ambient_colour", "ambient"),
    "diffuse": ("diffuse_colour", "diffuse"),
    "specular": ("specular_colour", "specular"),
    "emissive": ("emissive_colour", "emissive"),
    "shininess": ("shininess_value", "shininess"),
}

UNIFORM_CONVENTIONS: tuple[UniformConvention, ...] = (
    # The course framework.
    *_rows("course", "model", ("mat4",), "vertex_model_to_world"),
    *_rows("course", "normal_world", ("mat4",), "normal_model_to_world"),
    *_rows("course", "view_projection", ("mat4",), "vertex_world_to_clip"),
    *_rows("course", "camera_position", ("vec3",), "camera_position"),
    *_rows("course", "light_position", ("vec3",), "light_position"),
    *[row for field, names in MATERIAL_UNIFORMS.items()
      for row in _rows("course", f"material_{field}", (SEMANTICS[f"material_{field}"].glsl,), *names)],
    # LearnOpenGL.
    *_rows("learnopengl", "model", _MATRIX, "model"),
    *_rows("learnopengl", "view", _MATRIX, "view"),
    *_rows("learnopengl", "projection", ("mat4",), "projection"),
    *_rows("learnopengl", "camera_position", _VEC3, "viewPos"),
    *_rows("learnopengl", "light_position", _VEC3, "lightPos"),
    *_rows("learnopengl", "light_colour", _VEC3, "lightColor"),
    *_rows("learnopengl", "material_diffuse", _VEC3, "objectColor"),
    *_rows("learnopengl", "light_position", _VEC3, "light.position"),
    *_rows("learnopengl", "light_direction", _VEC3, "light.direction"),
    *_rows("learnopengl", "light_ambient", _VEC3, "light.ambient"),
    *_rows("learnopengl", "light_diffuse", _VEC3, "light.diffuse"),
    *_rows("learnopengl", "light_specular", _VEC3, "light.specular"),
    *_rows("learnopengl", "light_constant", ("float",), "light.constant"),
    *_rows("learnopengl", "light_linear", ("float",), "light.linear"),
    *_rows("learnopengl", "light_quadratic", ("float",), "light.quadratic"),
    # "Light casters": one spot light in the single-light struct, its cone as cosines.
    *_rows("learnopengl", "light_cut_off", ("float",), "light.cutOff"),
    *_rows("learnopengl", "light_outer_cut_off", ("float",), "light.outerCutOff"),
    *_rows("learnopengl", "material_ambient", _VEC3, "material.ambient"),
    *_rows("learnopengl", "material_diffuse", _VEC3, "material.diffuse"),
    *_rows("learnopengl", "material_specular", _VEC3, "material.specular"),
    *_rows("learnopengl", "material_emissive", _VEC3, "material.emission", "material.emissive"),
    *_rows("learnopengl", "material_shininess", ("float",), "material.shininess"),
    *_rows("learnopengl", "time", ("float",), "time"),
    # LearnOpenGL's "Multiple lights": the scene's lights by type ([[lights]]), cut-offs as cosines.
    # A spot light the scene lacks is dark at the camera, as LearnOpenGL's flashlight.
    *_rows("learnopengl", "directional_lights[i].direction", _VEC3, "dirLight.direction"),
    *[row for field in ("ambient", "diffuse", "specular") for row in (
        *_rows("learnopengl", f"directional_lights[i].{field}", _VEC3, f"dirLight.{field}"),
        *_rows("learnopengl", f"point_lights[i].{field}", _VEC3, f"pointLights[i].{field}"),
        *_rows("learnopengl", f"spot_lights[i].{field}", _VEC3, f"spotLight.{field}"))],
    *[row for field in ("constant", "linear", "quadratic") for row in (
        *_rows("learnopengl", f"point_lights[i].{field}", ("float",), f"pointLights[i].{field}"),
        *_rows("learnopengl", f"spot_lights[i].{field}", ("float",), f"spotLight.{field}"))],
    *_rows("learnopengl", "point_lights[i].position", _VEC3, "pointLights[i].position"),
    *_rows("learnopengl", "spot_lights[i].position", _VEC3, "spotLight.position"),
    *_rows("learnopengl", "spot_lights[i].direction", _VEC3, "spotLight.direction"),
    *_rows("learnopengl", "spot_lights[i].cut_off", ("float",), "spotLight.cutOff"),
    *_rows("learnopengl", "spot_lights[i].outer_cut_off", ("float",), "spotLight.outerCutOff"),
    # LearnOpenGL's PBR, deferred shading and bloom chapters: plain arrays over all the lights.
    *_rows("learnopengl", "lights[i].position", _VEC3, "lightPositions"),
    *_rows("learnopengl", "lights[i].colour", _VEC3, "lightColors"),
    # opengl-tutorial.org.
    *_rows("opengl-tutorial", "model", _MATRIX, "M"),
    *_rows("opengl-tutorial", "view", _MATRIX, "V"),
    *_rows("opengl-tutorial", "projection", ("mat4",), "P"),
    *_rows("opengl-tutorial", "model_view", _MATRIX, "MV", "MV3x3"),
    *_rows("opengl-tutorial", "model_view_projection", ("mat4",), "MVP"),
    *_rows("opengl-tutorial", "light_position", _VEC3, "LightPosition_worldspace"),
    *_rows("opengl-tutorial", "light_colour", _VEC3, "LightColor"),
    # Anton Gerdelan.
    *_rows("gerdelan", "model", _MATRIX, "model_mat", "model_matrix"),
    *_rows("gerdelan", "view", _MATRIX, "view_mat", "view_matrix"),
    *_rows("gerdelan", "projection", ("mat4",), "proj_mat", "projection_mat", "proj_matrix", "projection_matrix", "proj"),
    *_rows("gerdelan", "light_position", _VEC3, "light_position_world", "light_position_wor"),
    # three.js.
    *_rows("threejs", "model", _MATRIX, "modelMatrix"),
    *_rows("threejs", "view", _MATRIX, "viewMatrix"),
    *_rows("threejs", "projection", ("mat4",), "projectionMatrix"),
    *_rows("threejs", "model_view", _MATRIX, "modelViewMatrix"),
    *_rows("threejs", "normal_view", _MATRIX, "normalMatrix"),
    *_rows("threejs", "camera_position", _VEC3, "cameraPosition"),
    *_rows("threejs", "time", ("float",), "uTime"),
    # three.js's light uniforms (lights_pars_begin), which three.js sends in view space. A point
    # light's position shares LearnOpenGL's name (pointLights[i].position): FAMILY_DEPENDENT decides.
    *_rows("threejs", "point_lights[i].colour", _VEC3, "pointLights[i].color"),
    *_rows("threejs", "point_lights[i].distance", ("float",), "pointLights[i].distance"),
    *_rows("threejs", "point_lights[i].decay", ("float",), "pointLights[i].decay"),
    *_rows("threejs", "directional_lights[i].view_towards", _VEC3, "directionalLights[i].direction"),
    *_rows("threejs", "directional_lights[i].colour", _VEC3, "directionalLights[i].color"),
    *_rows("threejs", "spot_lights[i].view_position", _VEC3, "spotLights[i].position"),
    *_rows("threejs", "spot_lights[i].view_towards", _VEC3, "spotLights[i].direction"),
    *_rows("threejs", "spot_lights[i].colour", _VEC3, "spotLights[i].color"),
    *_rows("threejs", "spot_lights[i].distance", ("float",), "spotLights[i].distance"),
    *_rows("threejs", "spot_lights[i].decay", ("float",), "spotLights[i].decay"),
    *_rows("threejs", "spot_lights[i].outer_cut_off", ("float",), "spotLights[i].coneCos"),
    *_rows("threejs", "spot_lights[i].cut_off", ("float",), "spotLights[i].penumbraCos"),
    *_rows("threejs", "resolution", ("vec2", "vec3"), "uResolution"),
    # glslViewer and The Book of Shaders.
    *_rows("glslviewer", "model", _MATRIX, "u_modelMatrix"),
    *_rows("glslviewer", "view", _MATRIX, "u_viewMatrix"),
    *_rows("glslviewer", "projection", ("mat4",), "u_projectionMatrix"),
    *_rows("glslviewer", "model_view_projection", ("mat4",), "u_modelViewProjectionMatrix"),
    *_rows("glslviewer", "normal_world", _MATRIX, "u_normalMatrix"),
    *_rows("glslviewer", "camera_position", _VEC3, "u_camera"),
    *_rows("glslviewer", "light_position", _VEC3, "u_light"),
    *_rows("glslviewer", "light_colour", _VEC3, "u_lightColor"),
    *_rows("glslviewer", "time", ("float",), "u_time"),
    *_rows("glslviewer", "time_delta", ("float",), "u_delta"),
    *_rows("glslviewer", "frame", ("int", "float"), "u_frame"),
    *_rows("glslviewer", "date", ("vec4",), "u_date"),
    *_rows("glslviewer", "resolution", ("vec2", "vec3"), "u_resolution"),
    *_rows("glslviewer", "mouse", ("vec2", "vec4"), "u_mouse"),
    # Shadertoy.
    *_rows("shadertoy", "time", ("float",), "iTime", "iGlobalTime"),
    *_rows("shadertoy", "time_delta", ("float",), "iTimeDelta"),
    *_rows("shadertoy", "frame", ("int", "float"), "iFrame"),
    *_rows("shadertoy", "frame_rate", ("float",), "iFrameRate"),
    *_rows("shadertoy", "date", ("vec4",), "iDate"),
    *_rows("shadertoy", "resolution", ("vec3", "vec2"), "iResolution"),
    *_rows("shadertoy", "mouse", ("vec4", "vec2"), "iMouse"),
    # WebGL tutorials (MDN's, and the "learning WebGL" lessons).
    *_rows("webgl", "model", _MATRIX, "uModelMatrix", "uModel", "u_model", "u_Model"),
    *_rows("webgl", "view", _MATRIX, "uViewMatrix", "uView", "u_view", "u_View"),
    *_rows("webgl", "projection", ("mat4",), "uProjectionMatrix", "uPMatrix", "uProjection", "u_projection",
           "u_Projection"),
    *_rows("webgl", "model_view", _MATRIX, "uModelViewMatrix", "uMVMatrix", "u_modelView"),
    *_rows("webgl", "model_view_projection", ("mat4",), "uMVP", "u_MVP", "u_mvp", "mvp", "uModelViewProjectionMatrix"),
    *_rows("webgl", "normal_view", _MATRIX, "uNormalMatrix", "uNMatrix"),
    # WebGL Fundamentals' lighting lessons: "world" is the model matrix.
    *_rows("webglfundamentals", "model", _MATRIX, "u_world"),
    *_rows("webglfundamentals", "model_view_projection", ("mat4",), "u_worldViewProjection"),
    *_rows("webglfundamentals", "normal_world", _MATRIX, "u_worldInverseTranspose"),
    *_rows("webglfundamentals", "camera_position", _VEC3, "u_viewWorldPosition"),
    *_rows("webglfundamentals", "light_position", _VEC3, "u_lightWorldPosition"),
    # GLSL Sandbox (time and resolution are common spellings, below and above).
    *_rows("glslsandbox", "mouse_unit", ("vec2",), "mouse"),
    *_rows("glslsandbox", "surface_size", ("vec2",), "surfaceSize"),
    # SHADERed: a project binds system variables to uniforms; its templates call them these.
    *_rows("shadered", "view_projection", ("mat4",), "matVP"),
    *_rows("shadered", "model", ("mat4",), "matGeo"),
    *_rows("shadered", "view", ("mat4",), "matView"),
    *_rows("shadered", "projection", ("mat4",), "matProj"),
    # Spellings common across tutorials.
    *_rows("common", "camera_position", _VEC3, "cameraPos", "eye", "eyePos", "camPos"),
    *_rows("common", "light_colour", _VEC3, "light_colour", "light_color", "lightColour"),
    *_rows("common", "resolution", ("vec2", "vec3"), "resolution"),
    *_rows("common", "light_count", ("int", "uint", "float"), "numLights", "num_lights", "nLights", "lightCount",
           "light_count", "nr_lights", "NR_LIGHTS", "NUM_LIGHTS"),
    *_rows("common", "point_light_count", ("int", "uint", "float"), "numPointLights", "num_point_lights",
           "nPointLights", "pointLightCount", "nr_point_lights"),
    *_rows("common", "directional_light_count", ("int", "uint", "float"), "numDirLights", "num_dir_lights",
           "dirLightCount"),
    *_rows("common", "spot_light_count", ("int", "uint", "float"), "numSpotLights", "num_spot_lights",
           "spotLightCount"),
    *_rows("common", "lights[i].position", _VEC3, "lights[i].position"),
    *_rows("common", "lights[i].colour", _VEC3, "lights[i].color", "lights[i].colour"),
    *_rows("common", "lights[i].direction", _VEC3, "lights[i].direction"),
    # The course framework sets no time uniform: its assignments keep the seconds in a C++ variable
    # (assignment4.cpp's ``ellapsed_time_s``) and a shader gets them by whatever name the student's
    # set_uniforms lambda gives. These are common spellings of that variable, not the framework's.
    *_rows("common", "time", ("float",), "fGlobalTime", "elapsed_time", "elapsed_time_s"),
)

_BY_NAME: dict[str, UniformConvention] = {}
for _row in UNIFORM_CONVENTIONS:
    if _row.name in _BY_NAME:  # a name means one thing: a duplicate row is a mistake in this table
        raise RuntimeError(f"conventions: uniform '{_row.name}' is listed twice")
    if _row.semantic not in SEMANTICS:
        raise RuntimeError(f"conventions: uniform '{_row.name}' has unknown semantic '{_row.semantic}'")
    _BY_NAME[_row.name] = _row

# Set per draw unless the node's uniforms say otherwise. The material constants are the course
# framework's: its Node::render sets index_of_refraction_value and opacity_value from the mesh's
# bonobo::material_data, whose defaults are 1.0 (core/helpers.hpp). use_normal_mapping is
# shaderlab's choice: the framework's assignment3.cpp starts it false, shaderlab on, so the default
# scene shows the normal map it binds (docs/conventions.md says so).
DEFAULT_UNIFORMS: dict[str, int | float] = {
    "use_normal_mapping": 1,
    "index_of_refraction_value": 1.0,
    "opacity_value": 1.0,
    # three.js: true for an orthographic camera; shaderlab's camera is a perspective one.
    "isOrthographic": 0,
}
# Sampler names scenes commonly bind; each gets an int ``has_<name>``.
SAMPLER_NAMES = ("diffuse_texture", "specular_texture", "normals_texture", "opacity_texture", "cube_map", "my_cube_map")
# Samplers that take the node's texture of another name when the node binds nothing to them by
# their own name: LearnOpenGL's material struct and model-loading names.
SAMPLER_ALIASES: dict[str, str] = {
    "material.diffuse": "diffuse_texture",
    "material.specular": "specular_texture",
    "material.normal": "normals_texture",
    "material.emission": "emissive_texture",
    "texture_diffuse1": "diffuse_texture",
    "texture_specular1": "specular_texture",
    "texture_normal1": "normals_texture",
    "diffuseMap": "diffuse_texture",
    "specularMap": "specular_texture",
    "normalMap": "normals_texture",
    "DiffuseTextureSampler": "diffuse_texture",
    "SpecularTextureSampler": "specular_texture",
    "NormalTextureSampler": "normals_texture",
    "skybox": "cube_map",
}


# Names that mean one thing in one family and another elsewhere: name -> (family whose other names
# decide it, its semantic; the semantic otherwise). three.js's normalMatrix is the inverse transpose
# of modelViewMatrix (view space); LearnOpenGL's (and most tutorials') transpose(inverse(mat3(model))).
FAMILY_DEPENDENT: dict[str, tuple[str, str, str]] = {
    "normalMatrix": ("threejs", "normal_view", "normal_world"),
    # three.js sends a point light's position in view space, LearnOpenGL in world space.
    "pointLights[i].position": ("threejs", "point_lights[i].view_position", "point_lights[i].position"),
}


_INDEX = lazy_pattern(r"\[(\d+)\]")


def uniform_convention(name: str, names: Iterable[str] | None = None) -> UniformConvention | None:
    """The row for uniform ``name`` (``light.position`` for a struct member), or None. An element
    of a light list (``pointLights[2].position``) gets its row's copy with that ``element``.

    For a name of :data:`FAMILY_DEPENDENT`, ``names`` (the other uniforms the program declares)
    decide: any of that family's names gives its meaning, else the other one (family
    ``"learnopengl"``); without ``names`` the table's row."""
    row, index, pattern = _BY_NAME.get(name), None, name
    if row is None and "[" in name:
        found = _INDEX.search(name)
        if found is not None:
            pattern = f"{name[:found.start()]}[i]{name[found.end():]}"
            row, index = _BY_NAME.get(pattern), int(found.group(1))
            if row is not None and not SEMANTICS[row.semantic].indexed:
                row = None
    if row is None:
        return None
    if names is not None and pattern in FAMILY_DEPENDENT:
        family, theirs, otherwise = FAMILY_DEPENDENT[pattern]
        if any((other := uniform_convention(n)) is not None and other.family == family for n in names if n != name):
            return UniformConvention(name, theirs, row.types, family, index)
        return UniformConvention(name, otherwise, row.types, "learnopengl", index)
    return row if index is None else UniformConvention(name, row.semantic, row.types, row.family, index)


def semantic_key(row: UniformConvention, *, whole_array: bool = False) -> str:
    """The key of the value ``row``'s uniform gets: its semantic, or for a light list element the
    semantic with the element's index (``point_lights[2].position``); ``whole_array`` (a uniform
    declared as an array, ``vec3 lightPositions[4]``) keeps ``[i]``: the whole list."""
    if not SEMANTICS[row.semantic].indexed or whole_array:
        return row.semantic
    return row.semantic.replace("[i]", f"[{row.element or 0}]", 1)


def sets(name: str) -> bool:
    """Whether the renderer sets uniform ``name`` (``has_<sampler>`` flags aside)."""
    return uniform_convention(name) is not None or name in DEFAULT_UNIFORMS


def renderer_uniforms() -> tuple[str, ...]:
    """Every uniform name the renderer itself may set (``has_<sampler>`` flags aside); light list
    rows are named with ``[i]`` (``pointLights[i].position``): see :func:`sets` for one name."""
    return (*_BY_NAME, *DEFAULT_UNIFORMS)


# -- vertex inputs --------------------------------------------------------------------------------

# Vertex attribute location -> the mesh array bound there (the course's locations).
ATTRIBUTE_LOCATIONS = ("positions", "normals", "texcoords", "tangents", "binormals")
# Words (an input's name with its prefixes and space suffixes taken off, lower case, joined) ->
# the mesh array's location.
ATTRIBUTE_NAMES: dict[str, int] = {
    **dict.fromkeys(("vertex", "vertices", "position", "positions", "pos", "vp", "p", "point", "points"), 0),
    **dict.fromkeys(("normal", "normals", "norm", "vn", "n"), 1),
    **dict.fromkeys(("texcoord", "texcoords", "texcoord0", "texcoords0", "texcoordinate", "texcoordinates",
                     "uv", "uvs", "uv0", "uv1", "vt", "st", "tex", "texturecoord", "texturecoords",
                     "texturecoordinate", "texturecoordinates", "multitexcoord0"), 2),
    **dict.fromkeys(("tangent", "tangents", "tan", "vtan"), 3),
    **dict.fromkeys(("binormal", "binormals", "bitangent", "bitangents", "bitan", "vbitan"), 4),
}
# Name parts that say where an input comes from or which space it is in, not what it is.
_PREFIXES = frozenset({"a", "in", "attr", "attribute", "i", "vertex", "vert", "v"})
_SUFFIXES = frozenset({"modelspace", "model", "ms", "os", "object", "objectspace", "local", "in", "attr", "attrib"})
_PARTS = lazy_pattern(r"[A-Z]+(?![a-z])\d*|[A-Z]?[a-z]+\d*|\d+")


# Words naming a vertex colour input (``aColor``, ``vertexColor``, ``color``, ``a_color``,
# ``in_color``, ``inColor``, ``vColor``, ``aColour``, ``a_rgba``...): it reads the mesh's colours.
VERTEX_COLOUR_WORDS = frozenset({"color", "colour", "colors", "colours", "col", "color0", "colour0", "rgb", "rgba",
                                 "vertexcolor", "vertexcolour"})
# Name parts that say an input changes per instance (``aOffset``, ``aInstanceMatrix``, ``instance_pos``).
_INSTANCE_PARTS = frozenset({"instance", "instanced", "instances", "inst", "offset", "offsets"})


def _input_parts(name: str) -> list[str]:
    return [p.lower() for chunk in name.split("_") for p in _PARTS.findall(chunk)]


def attribute_word(name: str) -> str:
    """What an input called ``name`` is, as one lower-case word: its name without the prefixes
    that say where it comes from (``a``, ``in``, ``vertex``...) or the suffixes that name a space
    (``_modelspace``...): ``aPos`` -> ``pos``, ``vertexColor`` -> ``color``, ``in_color`` -> ``color``."""
    parts = _input_parts(name)
    while len(parts) > 1 and parts[0] in _PREFIXES:
        parts = parts[1:]
    while len(parts) > 1 and parts[-1] in _SUFFIXES:
        parts = parts[:-1]
    return "".join(parts)


def attribute_array(name: str) -> int | None:
    """The mesh array (its course location) an input called ``name`` reads, or None when the name
    says nothing: ``aPos`` -> 0, ``vertexNormal_modelspace`` -> 1, ``a_texcoord`` -> 2, ``vertexUV``
    -> 2, ``aBitangent`` -> 4, ``vertex`` (the course) -> 0, ``aColor`` -> None (a colour: see
    :func:`attribute_is_colour`)."""
    whole = name.lower().replace("_", "")
    if whole in ATTRIBUTE_NAMES:
        return ATTRIBUTE_NAMES[whole]
    return ATTRIBUTE_NAMES.get(attribute_word(name))


def attribute_is_colour(name: str) -> bool:
    """Whether an input called ``name`` is a vertex colour (case-insensitive: ``aColor``,
    ``vertexColor``, ``COLOR``, ``a_color``, ``in_color``, ``inColor``, ``vColor``, ``aColour``...)."""
    return name.lower().replace("_", "") in VERTEX_COLOUR_WORDS or attribute_word(name) in VERTEX_COLOUR_WORDS


def attribute_looks_per_instance(name: str) -> bool:
    """Whether an input's name says it changes per instance, not per vertex: ``aOffset``,
    ``aInstanceMatrix``, ``instance_color``, ``iOffset``."""
    return any(part in _INSTANCE_PARTS for part in _input_parts(name))


def conventions_table() -> str:
    """The uniform tables as Markdown, one row per semantic: what docs/conventions.md prints. The
    light lists' semantics are a second table, a row per list and field."""
    lines = ["| meaning | GLSL type | names |", "|---|---|---|"]
    lists = ["| light list | element's field | GLSL type | names |", "|---|---|---|---|"]
    for semantic in SEMANTICS.values():
        rows = [r for r in UNIFORM_CONVENTIONS if r.semantic == semantic.name and r.name not in FAMILY_DEPENDENT]
        shown = [f"`{r.name}`" for r in rows]
        for name, (family, theirs, otherwise) in FAMILY_DEPENDENT.items():
            row = _BY_NAME[name]
            if semantic.name in (theirs, otherwise):
                rows.append(row)
                with_or = "with" if semantic.name == theirs else "without"
                shown.append(f"`{name}` ({with_or} {CONVENTION_FAMILIES[family]}'s other names)")
        if not rows:
            continue
        types = " or ".join(sorted({t for r in rows for t in r.types}, key=lambda t: (t != semantic.glsl, t)))
        names = ", ".join(shown)
        if semantic.indexed:
            kind, field = semantic.name.split("[i].")
            lists.append(f"| {LIGHT_LISTS[kind]} | {LIGHT_FIELDS[field][1]} | {types} | {names} |")
        else:
            lines.append(f"| {semantic.meaning} | {types} | {names} |")
    return "\n".join(lines) + "\n\n" + "\n".join(lists)


# -- what a vertex output holds, by its name --------------------------------------------------------

# Mesh array location -> what a vertex output of that name holds (a lone fragment shader's inputs
# are fed by a vertex shader written for it).
_VARYING_KINDS = ("position", "normal", "texcoord", "tangent", "binormal")
VARYING_COLOURS = frozenset({"color", "colour", "col", "color0", "vertexcolor", "vertexcolour"})
# Name parts that say where a value goes or which space it is in.
_VARYING_PREFIXES = frozenset({"v", "vs", "fs", "frag", "fragment", "out", "in", "o", "f", "pass", "var",
                               "interp", "vertex", "vert", "a", "i"})
_SPACES = {"world": "world", "worldspace": "world", "ws": "world", "w": "world", "wor": "world",
           "view": "view", "viewspace": "view", "eye": "view", "eyespace": "view", "camera": "view",
           "cameraspace": "view", "cam": "view", "es": "view", "cs": "view",
           "model": "model", "modelspace": "model", "object": "model", "objectspace": "model", "local": "model",
           "os": "model", "ms": "model"}


def varying_meaning(name: str) -> tuple[str, str] | None:
    """What a vertex output called ``name`` holds and in which space: (``position``, ``normal``,
    ``texcoord``, ``tangent``, ``binormal`` or ``colour``; ``world``, ``view`` or ``model``), or
    None when the name says nothing. ``v_normal`` -> (normal, world), ``FragPos`` -> (position,
    world), ``vUv`` -> (texcoord, world), ``position_eye`` -> (position, view), ``v_color`` -> colour."""
    parts = [p.lower() for chunk in name.split("_") for p in _PARTS.findall(chunk)]
    space = "world"
    while len(parts) > 1 and (parts[0] in _VARYING_PREFIXES or parts[0] in _SPACES):
        space = _SPACES.get(parts.pop(0), space)
    while len(parts) > 1 and parts[-1] in _SPACES:
        space = _SPACES[parts.pop()]
    word = "".join(parts)
    if word in VARYING_COLOURS:
        return ("colour", space)
    location = ATTRIBUTE_NAMES.get(word)
    return None if location is None else (_VARYING_KINDS[location], space)
