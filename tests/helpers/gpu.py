"""Whether this machine can make the headless OpenGL context GPU tests render with, and why not.

Probed once per test session, on the first test marked ``gpu``. Where no context can be made the
GPU tests skip with the reason (what failed, what to install); with SHADERLAB_REQUIRE_GPU=1 (CI
sets it) they fail instead, so a broken driver install cannot turn CI green by skipping.
"""

from __future__ import annotations

import os
from typing import Any

import pytest

__all__ = ["REQUIRE_ENV", "require_gpu", "session_context", "release_session_context"]

REQUIRE_ENV = "SHADERLAB_REQUIRE_GPU"

_state: dict[str, Any] = {}


def _probe() -> tuple[Any, str | None]:
    if "result" not in _state:
        try:
            from shaderlab.gl import create_headless_context

            context = create_headless_context()
        except Exception as exc:  # ContextError, or an import failure of moderngl itself
            _state["result"] = (None, f"no headless OpenGL 4.1 context can be made here: {exc}")
        else:
            _state["result"] = (context, None)
    result: tuple[Any, str | None] = _state["result"]
    return result


def require_gpu() -> None:
    """Skip (or, under SHADERLAB_REQUIRE_GPU=1, fail) the calling test where no context can be made."""
    _, reason = _probe()
    if reason is None:
        return
    if os.environ.get(REQUIRE_ENV, "") not in ("", "0"):
        pytest.fail(f"{reason} ({REQUIRE_ENV} is set, so GPU tests may not skip)", pytrace=False)
    pytest.skip(reason)


def session_context() -> Any:
    """The one headless context of the session (a moderngl.Context)."""
    require_gpu()
    return _probe()[0]


def release_session_context() -> None:
    context, _ = _state.pop("result", (None, None))
    if context is not None:
        context.release()
