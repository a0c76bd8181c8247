"""Info logs of a *successful* compile and link, straight from the GL API.

moderngl raises with the log when a compile fails, but drops it when the compile succeeds, and
that log is where drivers put their warnings (an unsupported ``#extension ... : warn``, a variable
used uninitialized). So the stages are compiled and linked once more here, through ctypes, on
the context that is current: glCreateShader, glShaderSource, glCompileShader, glGetShaderiv,
glGetShaderInfoLog, then glCreateProgram, glAttachShader, glLinkProgram, glGetProgramInfoLog, and
every object deleted again. No binding is changed (no glUseProgram), so moderngl's state is
untouched. Each text gets a comment with a fresh nonce at its end: Mesa's shader cache would
otherwise find the text moderngl just compiled, skip the compile and leave the log empty.

Entry points come from the context's own loader, the one moderngl made it with (glcontext:
eglGetProcAddress for EGL, glXGetProcAddress for a GLX window, wglGetProcAddress on Windows, dlsym
on macOS), so the same code runs on every platform and window system with nothing hand-bound to
one of them. Whatever fails (a context without a loader, a missing entry point) gives None: the
logs are then unknown, and the caller shows no warnings rather than crashing.
"""

from __future__ import annotations

import ctypes
import os
from collections.abc import Callable, Sequence
from typing import Any

from shaderlab import _log
from shaderlab.gl._build_logs import BuildLogs

__all__ = ["BuildLogs", "build_logs", "context_loader"]  # BuildLogs: gl/_build_logs.py

log = _log.get(__name__)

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


def context_loader(ctx: Any) -> Callable[[bytes], int | None] | None:
    """``name -> address`` of GL functions for ``ctx`` (a moderngl.Context), through the loader
    moderngl made the context with; None when it has none."""
    # glcontext's backends (standalone contexts) and moderngl's DefaultLoader (a window's context,
    # detected) both have load_opengl_function; older glcontext backends only load.
    backend = getattr(getattr(ctx, "mglo", None), "_context", None)
    load = getattr(backend, "load_opengl_function", None) or getattr(backend, "load", None)
    if load is None:
        return None

    def find(name: bytes) -> int | None:
        address = load(name.decode())
        return int(address) if address else None

    return find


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


def _gl_for(ctx: Any) -> _GL | None:
    loader = context_loader(ctx)
    if loader is None:
        return None
    try:
        return _GL(loader)
    except (OSError, AttributeError, LookupError, TypeError) as exc:
        log.debug("GL entry points through the context's loader unavailable: %s", exc)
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


def build_logs(ctx: Any, stages: Sequence[tuple[str, str]]) -> BuildLogs | None:
    """Compile ``(stage, text)`` pairs and link them on ``ctx`` (a moderngl.Context, current);
    None if GL entry points cannot be had (then nothing is known about warnings)."""
    gl = _gl_for(ctx)
    if gl is None:
        return None
    nonce = f"\n// shaderlab info log {os.urandom(16).hex()}\n"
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
