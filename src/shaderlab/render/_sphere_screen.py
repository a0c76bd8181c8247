"""Whether drawing a program on a built-in shape can tell more than the program alone: pure, no GL.

``check a.vert a.frag`` draws the pair on the single-file scene's sphere, as ``render`` would, for
what only a scene says (:func:`shaderlab.render._diagnose.input_diagnostics`, ``light_findings``,
the textures the sphere binds to its samplers). That costs numpy, a context of its own and the
default scene's textures: three times what checking the pair costs. Yet on a built-in shape those
findings come from three facts of the program alone, which the compile worker reports:

- its vertex inputs, fed by no named array, colours or instance array (a built-in shape has none);
- uniforms that are a light's attenuation constant (``light.constant``, ``pointLights[2].constant``);
- its samplers, to which the sphere binds the default scene's textures by name (and its sky to a
  ``samplerCube``): a finding only where a texture of the wrong kind would be bound.

A program with no input finding, no such uniform and no sampler given a texture of another kind
draws on the sphere with nothing to add, so the scene is skipped; any other is drawn as before.
``tests/test_check_pair_scene.py`` holds the two ways to each other over a corpus of pairs, and
:data:`SPHERE_TEXTURES` to the default scene.
"""

from __future__ import annotations

from collections.abc import Mapping

from shaderlab._lazy import lazy_pattern
from shaderlab.conventions import semantic_key, uniform_convention
from shaderlab.gl._feeds import VertexInput, resolve_feeds

__all__ = ["LIGHT_CONSTANT_KEY", "LIGHT_LIST_CONSTANT", "SPHERE_TEXTURES", "is_light_constant", "sphere_adds_nothing"]

#: The textures the single-file scene's sphere binds, by sampler name, and their kind: the default
#: scene's ``demo`` node's (a test holds this to that scene). A ``samplerCube`` of another name gets
#: the sky, a cube map; any other sampler is left unbound (it reads black, with no finding).
SPHERE_TEXTURES = {"diffuse_texture": "2d", "specular_texture": "2d", "normals_texture": "2d"}
_KIND_OF_SAMPLER = {"sampler2D": "2d", "sampler2DShadow": "2d", "samplerCube": "cube", "samplerCubeShadow": "cube"}

#: The semantic key of the scene light's attenuation constant, and the one of a light list's member.
LIGHT_CONSTANT_KEY = "light_constant"
LIGHT_LIST_CONSTANT = lazy_pattern(r"^(\w+)\[(\d+)\]\.constant$")


def is_light_constant(key: str) -> bool:
    """Whether a uniform of semantic ``key`` is an attenuation constant a shader divides by."""
    return key == LIGHT_CONSTANT_KEY or LIGHT_LIST_CONSTANT.match(key) is not None


def sphere_adds_nothing(inputs: Mapping[str, VertexInput], uniform_types: Mapping[str, str]) -> bool:
    """True when the program (its active ``inputs`` and its active uniforms' GLSL types) drawn on a
    built-in shape can give no finding the program's own check does not (see the module docstring)."""
    for name, glsl in uniform_types.items():
        if "sampler" not in glsl:
            continue
        if glsl not in _KIND_OF_SAMPLER:  # arrays, integer samplers...: the scene says what it binds
            return False
        bound = SPHERE_TEXTURES.get(name, "cube" if glsl == "samplerCube" else None)
        if bound is not None and bound != _KIND_OF_SAMPLER[glsl]:
            return False
    _, findings = resolve_feeds(inputs.values(), mesh_arrays={}, has_colours=False, instance_arrays={}, inline=False)
    if findings:
        return False
    for name in uniform_types:
        row = uniform_convention(name)
        if row is not None and is_light_constant(semantic_key(row)):
            return False
    return True
