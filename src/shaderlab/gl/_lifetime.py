"""GPU objects as context managers, and the check that a context is current before GL work.

``with Renderer(ctx, scene) as r: ...`` releases what the object holds when the block ends, as
``release()`` does. OpenGL contexts are current per thread: a context made in one thread (or one
made current by ``with ctx:`` and left) is not current in another, and GL calls there do nothing
(moderngl then reports an empty "cannot create program"). :func:`require_current` asks the
context's own loader for ``glGetString``: with no current context it returns NULL, and shaderlab
raises a ContextError that says so and how to mend it.
"""

from __future__ import annotations

import ctypes
from types import TracebackType
from typing import Any, Self

from shaderlab.errors import ContextError

__all__ = ["Releasable", "is_current", "require_current"]

_GL_VERSION = 0x1F02
_GET_STRING = ctypes.CFUNCTYPE(ctypes.c_char_p, ctypes.c_uint)


class Releasable:
    """``with obj:`` releases ``obj`` at the end of the block (``release()``)."""

    def release(self) -> None:  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self.release()


def is_current(ctx: Any) -> bool | None:
    """Whether some OpenGL context is current in this thread, asked through ``ctx``'s loader;
    None when that cannot be asked (a context without a loader)."""
    from shaderlab.gl._infolog import context_loader

    loader = context_loader(ctx)
    if loader is None:
        return None
    address = loader(b"glGetString")
    if not address:
        return None
    return bool(_GET_STRING(address)(_GL_VERSION))


def require_current(ctx: Any, what: str) -> None:
    """Raise ContextError when no OpenGL context is current in this thread (so ``what`` would fail
    with an empty driver message)."""
    if type(getattr(ctx, "mglo", None)).__name__ == "InvalidObject":
        raise ContextError(f"{what}: the OpenGL context was released; make a new one "
                           "(shaderlab.gl.create_headless_context())")
    if is_current(ctx) is False:
        raise ContextError(
            f"{what}: no current OpenGL context in this thread. A context is current only in the thread that "
            "made it current: make it current here with `with ctx:` around the work, or use "
            "shaderlab.Session, which does that on every call"
        )
