"""The interactive viewer (``shaderlab view``): the only package that knows windows, keys and ImGui.

Imported lazily by the command line, so ``shaderlab render`` needs neither a display nor the
``view`` extra (glfw, imgui-bundle, watchdog).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

__all__ = ["Viewer"]

if TYPE_CHECKING:
    from shaderlab.app._viewer import Viewer


def _lazy_attribute(name: str) -> object:
    # The pure helpers (camera, log, widgets) import without a window toolkit; only Viewer needs one.
    if name == "Viewer":
        from shaderlab.app._viewer import Viewer

        return Viewer
    raise AttributeError(f"module 'shaderlab.app' has no attribute {name!r}")


# Only at run time: a type checker sees the import above, so a misspelt name is an error there.
if not TYPE_CHECKING:
    __getattr__ = _lazy_attribute
