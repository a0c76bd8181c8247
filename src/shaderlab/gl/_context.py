"""Creating OpenGL contexts: headless, chosen per platform in one place, with errors that say
what to install there.

Linux uses EGL (no X server needed; Mesa's llvmpipe where there is no GPU). macOS and Windows use
moderngl's platform standalone context (CGL, WGL). ``SHADERLAB_GL_BACKEND`` overrides the choice:
``egl``, or ``native`` for the platform's own (GLX on Linux, which needs a display).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from typing import Any

import moderngl

from shaderlab import _log
from shaderlab._child import platform_name as _platform_name  # one owner of "which system is this"
from shaderlab.errors import ContextError

__all__ = ["BACKEND_ENV", "GL_TEXTURE_CUBE_MAP_SEAMLESS", "create_headless_context", "describe_context",
           "headless_backend", "install_hint"]

log = _log.get(__name__)

GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F
BACKEND_ENV = "SHADERLAB_GL_BACKEND"
_BACKENDS = ("egl", "native")


def headless_backend(platform: str | None = None, environ: Mapping[str, str] | None = None) -> str:
    """``"egl"`` or ``"native"`` (moderngl's standalone context of the platform): EGL on Linux and
    other Unixes, native on macOS and Windows, unless SHADERLAB_GL_BACKEND says otherwise."""
    env = os.environ if environ is None else environ
    chosen = env.get(BACKEND_ENV, "").strip().lower()
    if chosen:
        if chosen not in _BACKENDS:
            raise ContextError(f"{BACKEND_ENV}={env[BACKEND_ENV]!r} is not a headless backend; "
                               f"use one of: {', '.join(_BACKENDS)} (or unset it for the platform's default)")
        return chosen
    return "egl" if _platform_name(platform or sys.platform) == "linux" else "native"


def install_hint(backend: str, platform: str | None = None) -> str:
    """What to install (or check) for a headless context of ``backend`` on ``platform``."""
    name = _platform_name(platform or sys.platform)
    if name == "macos":
        return ("macOS has OpenGL 4.1 built in (CGL); a context that cannot be made usually means no "
                "graphics session (a login over ssh without a GUI); run from a logged-in desktop session.")
    if name == "windows":
        return ("Install your GPU vendor's driver with OpenGL 4.1 or newer (Windows' own Basic Display "
                "Adapter offers only OpenGL 1.1); in a virtual machine without a GPU, Mesa's llvmpipe "
                "build for Windows (its opengl32.dll beside python.exe) provides OpenGL 4.5.")
    if backend == "native":
        return ("The native Linux context is GLX and needs a display (DISPLAY set; Xvfb works): "
                f"apt-get install -y libgl1-mesa-dri libglx-mesa0, or unset {BACKEND_ENV} to use EGL.")
    return ("On Debian or Ubuntu, install Mesa's EGL and its software rasterizer: "
            "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri (Fedora: dnf install mesa-libEGL "
            "mesa-dri-drivers). Elsewhere, install your GPU driver's EGL library (libEGL) with OpenGL 4.1.")


def create_headless_context(require: int = 410, backend: str | None = None) -> moderngl.Context:
    """A standalone OpenGL context with no window, of at least ``require`` (410 = OpenGL 4.1 core),
    through :func:`headless_backend` unless ``backend`` is given. Raises ContextError naming what
    to install on this platform when none can be made."""
    chosen = headless_backend() if backend is None else backend
    if chosen not in _BACKENDS:
        raise ContextError(f"backend {chosen!r}: use one of {', '.join(_BACKENDS)}")
    label = "EGL" if chosen == "egl" else {"linux": "GLX", "macos": "CGL", "windows": "WGL"}[_platform_name(sys.platform)]
    wanted = f"{require // 100}.{require % 100 // 10}"
    try:
        if chosen == "egl":
            # moderngl's stubs type **settings as one dict: the names are glcontext's keywords.
            settings: dict[str, Any] = {"backend": "egl", **_egl_libraries()}
            ctx = moderngl.create_context(standalone=True, require=require, **settings)
        else:
            ctx = moderngl.create_context(standalone=True, require=require)
    except Exception as exc:  # glcontext raises plain Exception subclasses with the loader's reason
        raise ContextError(
            f"cannot create a headless OpenGL {wanted} context through {label}: "
            f"{str(exc).strip() or type(exc).__name__}. {install_hint(chosen)}"
        ) from exc
    if ctx.version_code < require:
        version = ctx.version_code
        ctx.release()
        raise ContextError(
            f"the {label} driver offers OpenGL {version // 100}.{version % 100 // 10}, shaderlab needs "
            f"{wanted} or newer. {install_hint(chosen)}"
        )
    ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
    if log.isEnabledFor(_log.DEBUG):  # describing it reads the driver's strings
        log.debug("headless context (%s): %s", label, describe_context(ctx))
    return ctx


# The sonames glcontext's EGL backend would look up with ctypes.util.find_library, which on Linux
# runs `ldconfig -p` once for each (two processes, about 10 ms of CPU per context). For GL, glvnd's
# libOpenGL first: GL without GLX, so a headless context loads neither libGLX nor libX11 (about 2 ms
# of a compile worker's start); libGL (GLX's) where there is no libOpenGL.
_EGL_SONAMES = (("libEGL.so.1", "libOpenGL.so.0"), ("libEGL.so.1", "libGL.so.1"))


def _egl_libraries() -> dict[str, str]:
    """The EGL and GL libraries by soname, the first pair of :data:`_EGL_SONAMES` that both load
    as they are (Linux, the usual case), which spares glcontext its search; else nothing, and it
    searches as before. Its own ``GLCONTEXT_LINUX_LIBEGL`` / ``GLCONTEXT_LINUX_LIBGL`` still win
    over these."""
    if not sys.platform.startswith("linux"):
        return {}
    import ctypes

    for egl, gl in _EGL_SONAMES:
        try:
            for name in (egl, gl):
                ctypes.CDLL(name)  # loaded now as glcontext would load it next
        except OSError:
            continue
        return {"libegl": egl, "libgl": gl}
    return {}


def describe_context(ctx: moderngl.Context) -> str:
    """One line naming the renderer and version, e.g. ``llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6``."""
    info = ctx.info
    return f"{info.get('GL_RENDERER', '?')}, {info.get('GL_VERSION', '?')}"
