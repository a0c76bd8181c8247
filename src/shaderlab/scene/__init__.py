"""Scene description and scene files (pure; no GL).

``load_scene("default")`` or ``load_scene("my.toml")`` gives a :class:`Scene` of plain dataclasses
that the renderer turns into GPU objects.
"""

from __future__ import annotations

from shaderlab.scene._builtins import builtin_programs, builtin_scene_path, builtin_scenes, glsl_dir
from shaderlab.scene._loader import SHAPES, load_scene, parse_scene, resolve_scene_source
from shaderlab.scene._model import (
    Camera,
    CullMode,
    Light,
    Material,
    Node,
    ProgramSpec,
    RenderSettings,
    Scene,
    ShapeSpec,
    TextureSpec,
    UniformValue,
)
from shaderlab.scene._save import apply_edits, kept_edits, save_scene, scene_edits
from shaderlab.scene._text import parse_uniform_value
from shaderlab.scene._validate import apply_overrides, validate_scene

__all__ = [
    "SHAPES",
    "Camera",
    "CullMode",
    "Light",
    "Material",
    "Node",
    "ProgramSpec",
    "RenderSettings",
    "Scene",
    "ShapeSpec",
    "TextureSpec",
    "UniformValue",
    "apply_edits",
    "apply_overrides",
    "builtin_programs",
    "builtin_scene_path",
    "builtin_scenes",
    "glsl_dir",
    "kept_edits",
    "load_scene",
    "parse_scene",
    "parse_uniform_value",
    "resolve_scene_source",
    "save_scene",
    "scene_edits",
    "validate_scene",
]
