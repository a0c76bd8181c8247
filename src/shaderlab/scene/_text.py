"""Scene-file text helpers: finding a key's line, showing a value as TOML writes it, did-you-mean."""

from __future__ import annotations

import datetime
import difflib
import math
import re
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from shaderlab.errors import SceneError
from shaderlab.scene._model import UniformValue

__all__ = ["_Locator", "_did_you_mean", "_show", "_toml_key", "_uniform_value", "_vec", "parse_uniform_value"]


def parse_uniform_value(text: str) -> UniformValue:
    """A uniform value written as on the command line: ``0.5``, ``true``, ``[1, 0, 0]``."""
    try:
        data = tomllib.loads(f"v = {text}")
        if list(data) != ["v"]:  # a new-line in the text went on to set other keys: not one value
            raise tomllib.TOMLDecodeError("more than one value")
        value = data["v"]
    except tomllib.TOMLDecodeError:
        raise SceneError(
            f"cannot read uniform value {text!r}; write a number (0.5), a bool (true) "
            "or a list of numbers ([1.0, 0.0, 0.0])"
        ) from None
    result = _uniform_value(value)
    if result is None:
        raise SceneError(f"uniform value {text!r} is not a number, a bool or a list of up to 16 numbers")
    return result


def _uniform_value(value: Any) -> UniformValue | None:
    if isinstance(value, bool | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list) and 1 <= len(value) <= 16 and all(
        isinstance(v, int | float) and not isinstance(v, bool) and (isinstance(v, int) or math.isfinite(v)) for v in value
    ):
        if all(isinstance(v, int) for v in value):
            return tuple(int(v) for v in value)
        return tuple(float(v) for v in value)
    return None


@dataclass
class _Locator:
    """Finds the line of a key in the scene text, for pointing the reader at it."""

    lines: list[str]

    def table(self, header: str, nth: int = 0) -> int | None:
        pattern = re.compile(r"^\s*\[+\s*" + re.escape(header) + r"\s*\]+\s*(#.*)?$")
        hits = [i + 1 for i, line in enumerate(self.lines) if pattern.match(line)]
        return hits[nth] if nth < len(hits) else None

    def section(self, name: str) -> int | None:
        """The line of a top-level key: its ``[name]`` header, a ``[name.sub]`` header or ``name =``."""
        header = re.compile(r"^\s*\[+\s*" + re.escape(name) + r"\s*[.\]]")
        assign = re.compile(r"^\s*" + re.escape(name) + r"\s*[.=]")
        for i, line in enumerate(self.lines):
            if header.match(line) or assign.match(line):
                return i + 1
        return None

    def name(self, name: str, start: int | None = None, nth: int = 0) -> int | None:
        """The line of the ``nth`` ``name = "NAME"`` at or after line ``start``."""
        pattern = re.compile(r"(^|[{,\s])name\s*=\s*[\"']" + re.escape(name) + r"[\"']")
        hits = [i + 1 for i in range((start or 1) - 1, len(self.lines)) if pattern.search(self.lines[i])]
        return hits[nth] if nth < len(hits) else None

    def key(self, key: str, start: int | None = None) -> int | None:
        pattern = re.compile(r"(^|[{,\s])" + re.escape(key) + r"\s*=")
        begin = (start or 1) - 1
        for i in range(begin, len(self.lines)):
            if pattern.search(self.lines[i].split("#", 1)[0]):
                return i + 1
            if i > begin and start is not None and self.lines[i].lstrip().startswith("["):
                break
        return start


def _did_you_mean(word: str, options: Sequence[str]) -> str:

    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _vec(values: Sequence[float]) -> str:
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"


def _toml_key(name: str) -> str:
    """``name`` as a TOML key: bare where it may be (``my_phong``), else quoted (``"my phong"``)."""
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _show(value: Any) -> str:
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, datetime.datetime | datetime.date | datetime.time):  # as TOML writes it, not datetime.date(...)
        kind = ("a date-time" if isinstance(value, datetime.datetime)
                else "a date" if isinstance(value, datetime.date) else "a time")
        return f"{kind} {value.isoformat()}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):  # as TOML writes it: [true, 'a'], not Python's [True, 'a']
        return "[" + ", ".join(_show(v) for v in value) + "]"
    return repr(value)


