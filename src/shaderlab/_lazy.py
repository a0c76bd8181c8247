"""Package attributes imported on first use (PEP 562), so light commands skip heavy imports."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_attributes"]


def lazy_attributes(package: str, table: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package``: ``table`` maps a public name to the submodule
    (``"_images"``) that defines it; the first lookup imports it and keeps the value in the
    package, so later lookups cost nothing.

    Bind it under ``if not TYPE_CHECKING:`` and import the same names under ``if TYPE_CHECKING:``:
    a ``__getattr__`` the type checker sees makes every name, misspelt or not, ``Any`` to it."""

    def __getattr__(name: str) -> Any:
        module = table.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)
        return value

    return __getattr__
