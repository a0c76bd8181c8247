"""shaderlab: write GLSL shaders against real 3D scenes, in a window or headless.

The pure layers (``geometry``, ``math``, ``scene``, ``shaders``, ``assets``) need no GPU; ``gl``
owns every GPU object and takes the context explicitly; ``render`` draws a scene into any
framebuffer. The names below are the common entry points::

    import shaderlab
    scene = shaderlab.load_scene("default")
    pixels = shaderlab.render_image(scene, size=(640, 360))
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from shaderlab.errors import (
    AssetError,
    ContextError,
    GeometryError,
    SceneError,
    ShaderError,
    ShaderlabError,
    UniformError,
)

__all__ = [
    "AssetError",
    "ContextError",
    "GeometryError",
    "SceneError",
    "ShaderError",
    "ShaderlabError",
    "UniformError",
    "__version__",
    "Session",
    "load_scene",
    "render_image",
    "render_to_png",
    "save_scene",
]

# What a type checker sees: the real names and types. At run time they come from _lazy_attribute
# below, and a type checker never sees that __getattr__ (it would type every misspelt name as Any).
if TYPE_CHECKING:
    from shaderlab.render import Session, render_image, render_to_png
    from shaderlab.scene import load_scene, save_scene

    __version__: str


def _installed_version() -> str:
    # One source of truth: the version in pyproject.toml, as installed. importlib.metadata costs
    # ~35 ms of imports (email, zipfile...), so it is asked only when __version__ is.
    from importlib import metadata

    try:
        return metadata.version("shaderlab")
    except metadata.PackageNotFoundError:  # a source tree on sys.path without an install
        return "0+unknown"


def _lazy_attribute(name: str) -> object:
    # Lazy, so `import shaderlab` costs nothing and pure code never pulls in moderngl.
    if name == "__version__":
        version = _installed_version()
        globals()["__version__"] = version
        return version
    if name in ("load_scene", "save_scene"):
        from shaderlab import scene

        return getattr(scene, name)
    if name in ("render_image", "render_to_png", "Session"):
        from shaderlab import render

        return getattr(render, name)
    raise AttributeError(f"module 'shaderlab' has no attribute {name!r}")


if not TYPE_CHECKING:
    __getattr__ = _lazy_attribute
