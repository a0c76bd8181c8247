"""The GL layer: the only package that imports moderngl. Every function takes the context."""

from __future__ import annotations

from shaderlab.gl._context import create_headless_context, describe_context
from shaderlab.gl._mesh import GpuMesh, upload
from shaderlab.gl._overlay import LineOverlay
from shaderlab.gl._present import PixelImage, Presenter
from shaderlab.gl._program import ATTRIBUTE_SLOTS, Program
from shaderlab.gl._texture import cube_map, texture_2d
from shaderlab.gl._uniforms import UniformInfo, glsl_type_name, pack_uniform

__all__ = [
    "ATTRIBUTE_SLOTS",
    "GpuMesh",
    "LineOverlay",
    "PixelImage",
    "Presenter",
    "Program",
    "UniformInfo",
    "create_headless_context",
    "cube_map",
    "describe_context",
    "glsl_type_name",
    "pack_uniform",
    "texture_2d",
    "upload",
]
