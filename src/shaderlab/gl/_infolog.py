"""Info logs of a *successful* compile and link, straight from the GL API.

moderngl raises with the log when a compile fails, but drops it when the compile succeeds, and
that log is where drivers put their warnings (an unsupported ``#extension ... : warn``, a variable
used uninitialized). So the stages are compiled and linked once more here, through ctypes, on
the context that is current: glCreateShader, glShaderSource, glCompileShader, glGetShaderiv,
glGetShaderInfoLog, then glCreateProgram, glAttachShader, glLinkProgram, glGetProgramInfoLog, and
every object deleted again. No binding is changed (no glUseProgram), so moderngl's state is
untouched. Each text gets a comment with a fresh nonce at its end: Mesa's shader cache would
otherwise find the text moderngl just compiled, skip the compile and leave the log empty.

Entry points come from ``eglGetProcAddress`` when an EGL context is current (the headless
context), else ``glXGetProcAddressARB`` when a GLX one is (a window on X11). Only libraries the
process has already loaded are asked, so nothing new is pulled in next to the window system in
use. Whatever fails (no such library, no current context, a missing entry point) gives None:
the logs are then unknown, and the caller shows no warnings rather than crashing.
"""

from __future__ import annotations

import ctypes
import logging
import os
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["BuildLogs", "build_logs"]

log = logging.getLogger(__name__)

_SHADER_TYPES = {
    "vertex": 0x8B31, "fragment": 0x8B30, "geometry": 0x8DD9,
    "tess_control": 0x8E88, "tess_evaluation": 0x8E87, "compute": 0x91B9,
}
_COMPILE_STATUS = 0x8B81
_LINK_STATUS = 0x8B82
_INFO_LOG_LENGTH = 0x8B84

_u = ctypes.c_uint
_i = ctypes.c_int
_p = ctypes.c_void_p
_SIGNATURES: dict[str, tuple[Any, tuple[Any, ...]]] = {
    "glCreateShader": (_u, (_u,)),
    "glShaderSource": (None, (_u, _i, ctypes.POINTER(ctypes.c_char_p), ctypes.POINTER(_i))),
    "glCompileShader": (None, (_u,)),
    "glGetShaderiv": (None, (_u, _u, ctypes.POINTER(_i))),
    "glGetShaderInfoLog": (None, (_u, _i, ctypes.POINTER(_i), ctypes.c_char_p)),
    "glDeleteShader": (None, (_u,)),
    "glCreateProgram": (_u, ()),
    "glAttachShader": (None, (_u, _u)),
    "glLinkProgram": (None, (_u,)),
    "glGetProgramiv": (None, (_u, _u, ctypes.POINTER(_i))),
    "glGetProgramInfoLog": (None, (_u, _i, ctypes.POINTER(_i), ctypes.c_char_p)),
    "glDeleteProgram": (None, (_u,)),
}


@dataclass(frozen=True)
class BuildLogs:
    """The info log of every stage (by stage name) and of the link; ``ok`` whether all succeeded."""

    stages: dict[str, str]
    link: str
    ok: bool


def _already_loaded(names: Sequence[str]) -> ctypes.CDLL | None:
    noload = getattr(os, "RTLD_NOLOAD", None)
    if noload is None:
        return None
    for name in names:
        try:
            return ctypes.CDLL(name, mode=noload | os.RTLD_LAZY)
        except OSError:
            continue
    return None


def _egl_loader() -> Callable[[bytes], int | None] | None:
    egl = _already_loaded(("libEGL.so.1", "libEGL.so"))
    if egl is None:
        return None
    egl.eglGetCurrentContext.restype = _p
    egl.eglGetCurrentContext.argtypes = []
    if not egl.eglGetCurrentContext():
        return None
    get = egl.eglGetProcAddress
    get.restype = _p
    get.argtypes = [ctypes.c_char_p]
    return lambda name: get(name)


def _glx_loader() -> Callable[[bytes], int | None] | None:
    gl = _already_loaded(("libGL.so.1", "libGL.so"))
    if gl is None:
        return None
    gl.glXGetCurrentContext.restype = _p
    gl.glXGetCurrentContext.argtypes = []
    if not gl.glXGetCurrentContext():
        return None
    get = getattr(gl, "glXGetProcAddressARB", None) or gl.glXGetProcAddress
    get.restype = _p
    get.argtypes = [ctypes.c_char_p]
    return lambda name: get(name)


class _GL:
    """The few GL entry points needed, bound for the current context's platform."""

    def __init__(self, loader: Callable[[bytes], int | None]) -> None:
        for name, (restype, argtypes) in _SIGNATURES.items():
            address = loader(name.encode())
            if not address:
                raise LookupError(name)
            setattr(self, name, ctypes.CFUNCTYPE(restype, *argtypes)(address))

    def __getattr__(self, name: str) -> Any:  # for the type checker: attributes set above
        raise AttributeError(name)


def _current_gl() -> _GL | None:
    for make in (_egl_loader, _glx_loader):
        try:
            loader = make()
            if loader is not None:
                return _GL(loader)
        except (OSError, AttributeError, LookupError) as exc:
            log.debug("GL entry points through %s unavailable: %s", make.__name__, exc)
    return None


def _info_log(gl: _GL, get_iv: Any, get_log: Any, handle: int) -> str:
    length = _i(0)
    get_iv(handle, _INFO_LOG_LENGTH, ctypes.byref(length))
    if length.value <= 1:
        return ""
    buffer = ctypes.create_string_buffer(length.value)
    written = _i(0)
    get_log(handle, length.value, ctypes.byref(written), buffer)
    return buffer.raw[: written.value].decode("utf-8", "replace")


def build_logs(stages: Sequence[tuple[str, str]]) -> BuildLogs | None:
    """Compile ``(stage, text)`` pairs and link them on the current context; None if GL entry
    points cannot be had (then nothing is known about warnings)."""
    gl = _current_gl()
    if gl is None:
        return None
    nonce = f"\n// shaderlab info log {uuid.uuid4().hex}\n"
    shaders: list[int] = []
    logs: dict[str, str] = {}
    ok = True
    program = 0
    try:
        for stage, text in stages:
            shader = gl.glCreateShader(_SHADER_TYPES[stage])
            if not shader:
                return None
            shaders.append(shader)
            data = ctypes.c_char_p((text + nonce).encode("utf-8"))
            gl.glShaderSource(shader, 1, ctypes.byref(data), None)
            gl.glCompileShader(shader)
            status = _i(0)
            gl.glGetShaderiv(shader, _COMPILE_STATUS, ctypes.byref(status))
            ok = ok and bool(status.value)
            logs[stage] = _info_log(gl, gl.glGetShaderiv, gl.glGetShaderInfoLog, shader)
        link = ""
        if ok:
            program = gl.glCreateProgram()
            for shader in shaders:
                gl.glAttachShader(program, shader)
            gl.glLinkProgram(program)
            status = _i(0)
            gl.glGetProgramiv(program, _LINK_STATUS, ctypes.byref(status))
            ok = bool(status.value)
            link = _info_log(gl, gl.glGetProgramiv, gl.glGetProgramInfoLog, program)
        return BuildLogs(logs, link, ok)
    finally:
        if program:
            gl.glDeleteProgram(program)
        for shader in shaders:
            gl.glDeleteShader(shader)
