"""shaderlab: write GLSL shaders against real 3D scenes, in a window or headless.

The pure layers (``geometry``, ``math``, ``scene``, ``shaders``, ``assets``) need no GPU; ``gl``
owns every GPU object and takes the context explicitly; ``render`` draws a scene into any
framebuffer. The names below are the common entry points::

    import shaderlab
    scene = shaderlab.load_scene("default")
    pixels = shaderlab.render_image(scene, size=(640, 360))
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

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

if TYPE_CHECKING:
    from shaderlab.render import Session, render_image, render_to_png
    from shaderlab.scene import load_scene, save_scene


def _installed_version() -> str:
    # One source of truth: the version in pyproject.toml, as installed. importlib.metadata costs
    # ~35 ms of imports (email, zipfile...), so it is asked only when __version__ is.
    from importlib import metadata

    try:
        return metadata.version("shaderlab")
    except metadata.PackageNotFoundError:  # a source tree on sys.path without an install
        return "0+unknown"


def __getattr__(name: str) -> Any:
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
