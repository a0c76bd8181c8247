"""The error classes shaderlab raises for user mistakes.

Every message is meant to be shown as is: it names the file, the key or line, the value and the fix.
The command line prints ``str(error)`` and exits non-zero; ``--debug`` adds the traceback.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from shaderlab.shaders import Diagnostic

__all__ = [
    "AssetError",
    "ContextError",
    "GeometryError",
    "SceneError",
    "ShaderError",
    "ShaderlabError",
    "UniformError",
]


class ShaderlabError(Exception):
    """Base of every error shaderlab raises on bad input; its text is the whole user message."""


class SceneError(ShaderlabError):
    """A scene file or scene description is invalid (bad TOML, unknown key, dangling name...)."""


class AssetError(ShaderlabError):
    """An image, texture or cube map cannot be found or decoded, or has the wrong shape."""


class GeometryError(ShaderlabError):
    """Shape parameters or mesh arrays are invalid (a non-positive radius, too few splits...)."""


class ContextError(ShaderlabError):
    """No usable OpenGL 4.1 context: EGL or Mesa is missing, or the driver is too old."""


class UniformError(ShaderlabError):
    """A uniform value does not fit the uniform's GLSL type (a vec3 given for a float...)."""


class ShaderError(ShaderlabError):
    """A shader failed to compile or link; ``diagnostics`` holds every parsed driver message."""

    def __init__(self, message: str, diagnostics: list[Diagnostic] | None = None) -> None:
        super().__init__(message)
        self.diagnostics: list[Diagnostic] = list(diagnostics or [])
