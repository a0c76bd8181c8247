"""The course framework's names, in one place: what the renderer sets and what shaders may use.

Pure data. The renderer sets these; ``shaderlab check`` compares a shader's names against them
(``light_pos`` -> did you mean ``light_position``?); the mesh binds attributes by them.
"""

from __future__ import annotations

__all__ = [
    "ATTRIBUTE_LOCATIONS",
    "ATTRIBUTE_NAMES",
    "DEFAULT_UNIFORMS",
    "FRAME_UNIFORMS",
    "MATERIAL_UNIFORMS",
    "NODE_UNIFORMS",
    "SAMPLER_NAMES",
    "renderer_uniforms",
]

# Set once per program per frame.
FRAME_UNIFORMS = ("vertex_world_to_clip", "camera_position", "light_position")
# Set per draw from the node's world transform.
NODE_UNIFORMS = ("vertex_model_to_world", "normal_model_to_world")
# Material fields -> the uniform names shaders use for them (course names, then older names).
MATERIAL_UNIFORMS: dict[str, tuple[str, str]] = {
    "ambient": ("ambient_colour", "ambient"),
    "diffuse": ("diffuse_colour", "diffuse"),
    "specular": ("specular_colour", "specular"),
    "emissive": ("emissive_colour", "emissive"),
    "shininess": ("shininess_value", "shininess"),
}
# Set per draw unless the node's uniforms say otherwise.
DEFAULT_UNIFORMS: dict[str, int] = {"use_normal_mapping": 1}
# Sampler names scenes commonly bind; each gets an int ``has_<name>``.
SAMPLER_NAMES = ("diffuse_texture", "specular_texture", "normals_texture", "opacity_texture", "cube_map", "my_cube_map")

# Vertex attribute location -> the mesh array bound there, and the course's name for it.
ATTRIBUTE_LOCATIONS = ("positions", "normals", "texcoords", "tangents", "binormals")
# Names an attribute declared without ``layout(location = N)`` is matched by.
ATTRIBUTE_NAMES: dict[str, int] = {
    "vertex": 0, "position": 0, "positions": 0, "in_position": 0, "in_vertex": 0,
    "normal": 1, "normals": 1, "in_normal": 1,
    "texcoord": 2, "texcoords": 2, "tex_coord": 2, "uv": 2, "in_texcoord": 2,
    "tangent": 3, "tangents": 3, "in_tangent": 3,
    "binormal": 4, "binormals": 4, "bitangent": 4, "bitangents": 4, "in_binormal": 4,
}


def renderer_uniforms() -> tuple[str, ...]:
    """Every uniform name the renderer itself may set (``has_<sampler>`` flags aside)."""
    material = tuple(name for names in MATERIAL_UNIFORMS.values() for name in names)
    return (*FRAME_UNIFORMS, *NODE_UNIFORMS, *material, *DEFAULT_UNIFORMS)
