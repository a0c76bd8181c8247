"""Creating OpenGL contexts: headless through EGL, with errors that say what to install."""

from __future__ import annotations

import logging

import moderngl

from shaderlab.errors import ContextError

__all__ = ["GL_TEXTURE_CUBE_MAP_SEAMLESS", "create_headless_context", "describe_context"]

log = logging.getLogger(__name__)

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F

_INSTALL_HINT = (
    "On Debian or Ubuntu, install Mesa's EGL and its software rasterizer: "
    "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri. "
    "Elsewhere, install your GPU driver's EGL library (libEGL) with OpenGL 4.1 support."
)


def create_headless_context(require: int = 410) -> moderngl.Context:
    """A standalone OpenGL context with no window and no X server (EGL), of at least ``require``
    (410 = OpenGL 4.1 core). Raises ContextError naming what to install when none can be made."""
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl", require=require)  # type: ignore[arg-type]
    except Exception as exc:  # glcontext raises plain Exception subclasses with the loader's reason
        raise ContextError(
            f"cannot create a headless OpenGL {require // 100}.{require % 100 // 10} context through EGL: "
            f"{str(exc).strip() or type(exc).__name__}. {_INSTALL_HINT}"
        ) from exc
    if ctx.version_code < require:
        version = ctx.version_code
        ctx.release()
        raise ContextError(
            f"the EGL driver offers OpenGL {version // 100}.{version % 100 // 10}, shaderlab needs "
            f"{require // 100}.{require % 100 // 10} or newer. {_INSTALL_HINT}"
        )
    ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
    log.debug("headless context: %s", describe_context(ctx))
    return ctx


def describe_context(ctx: moderngl.Context) -> str:
    """One line naming the renderer and version, e.g. ``llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6``."""
    info = ctx.info
    return f"{info.get('GL_RENDERER', '?')}, {info.get('GL_VERSION', '?')}"
