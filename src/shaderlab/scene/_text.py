"""Scene-file text helpers: finding a key's line, showing a value as TOML writes it, did-you-mean."""

from __future__ import annotations

import bisect
import math
import re
import tomllib
from collections.abc import Sequence
from typing import Any

from shaderlab._close import close_matches
from shaderlab.errors import SceneError
from shaderlab.scene._model import UniformValue
from shaderlab.scene._values import show as _show

__all__ = ["_Locator", "_did_you_mean", "_show", "_toml_key", "_uniform_value", "_vec", "is_clock_table", "parse_uniform_value",
           "uniform_entries"]


def parse_uniform_value(text: str) -> UniformValue:
    """A uniform value written as on the command line: ``0.5``, ``true``, ``[1, 0, 0]``,
    ``[[1, 0, 0], [0, 1, 0]]`` (an array of vectors, or a matrix by rows)."""
    try:
        data = tomllib.loads(f"v = {text}")
        if list(data) != ["v"]:  # a new-line in the text went on to set other keys: not one value
            raise tomllib.TOMLDecodeError("more than one value")
        value = data["v"]
    except tomllib.TOMLDecodeError:
        raise SceneError(
            f"cannot read uniform value {text!r}; write a number (0.5), a bool (true), a list of numbers "
            "([1.0, 0.0, 0.0]) or a list of such lists ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])"
        ) from None
    result = _uniform_value(value)
    if result is None:
        raise SceneError(f"uniform value {text!r} is not a number, a bool, a list of numbers or a list of equal "
                         "lists of numbers")
    return result


# The most values one uniform takes: a mat4 array of 256 elements, far past what drivers allow.
_MAX_VALUES = 4096


def _number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and (isinstance(v, int) or math.isfinite(v))


def _uniform_value(value: Any) -> UniformValue | None:
    """A number, a bool, a list of numbers, or a list of equal lists of numbers (one level deeper
    for arrays of matrices); None when ``value`` is none of these."""
    if isinstance(value, bool | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if not isinstance(value, list) or not value:
        return None
    if all(_number(v) for v in value):
        if len(value) > _MAX_VALUES:
            return None
        if all(isinstance(v, int) for v in value):
            return tuple(int(v) for v in value)
        return tuple(float(v) for v in value)
    rows = [_uniform_value(v) if isinstance(v, list) else None for v in value]
    if any(not isinstance(r, tuple) for r in rows):
        return None
    shapes = {_shape(r) for r in rows}
    if len(shapes) != 1 or len(value) * _count(rows[0]) > _MAX_VALUES:
        return None
    if any(isinstance(x, float) for r in rows for x in _leaves(r)):  # one type for all: ints become floats
        rows = [_as_float(r) for r in rows]
    return tuple(rows)


def _shape(value: Any) -> tuple[int, ...]:
    return (len(value), *_shape(value[0])) if isinstance(value, tuple) else ()


def _count(value: Any) -> int:
    return len(value) * _count(value[0]) if isinstance(value, tuple) else 1


def _leaves(value: Any) -> list[Any]:
    return [x for v in value for x in _leaves(v)] if isinstance(value, tuple) else [value]


def _as_float(value: Any) -> Any:
    return tuple(_as_float(v) for v in value) if isinstance(value, tuple) else float(value)


def uniform_entries(name: str, value: Any) -> list[tuple[str, UniformValue | None, Any]]:
    """``(uniform name, parsed value or None, raw value)`` for one entry of a ``uniforms`` table.

    A table is a struct: ``material = { shininess = 32.0 }`` sets ``material.shininess``; a list of
    tables an array of structs: ``lights = [{ position = [0, 1, 0] }]`` sets ``lights[0].position``.
    A quoted dotted key (``"material.shininess" = 32.0``) means the same member.
    """
    if is_clock_table(value):  # checked by the parser, which can name its line
        return [(name, None, value)]
    if isinstance(value, dict):
        return [entry for key, member in value.items() for entry in uniform_entries(f"{name}.{key}", member)]
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        return [entry for i, member in enumerate(value) for entry in uniform_entries(f"{name}[{i}]", member)]
    return [(name, _uniform_value(value), value)]


def is_clock_table(value: Any) -> bool:
    """Whether a ``uniforms`` entry is a clock table (``{ clock = "seconds" }``) rather than a struct:
    a struct member named ``clock`` would be a number, never a string."""
    return isinstance(value, dict) and isinstance(value.get("clock"), str)


class _Locator:
    """Finds the line of a key in the scene text, for pointing the reader at it.

    Every lookup reads indexes built once per file (table headers, ``key =`` tokens and
    ``name = "..."`` values, each mapped to the lines holding them), so a scene's load stays linear
    in its size however many nodes ask. The answers are those of scanning the lines with the
    patterns in each method's docstring; what the indexes cannot hold (a key with a space, a name
    with a quote) falls back to that scan.
    """

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines
        self._headers: list[int] = []  # 1-based lines whose text starts with "[" (after indentation)
        self._header_names: dict[str, list[int]] = {}  # what a [header] line can be read as -> its lines
        self._keys: dict[str, list[int]] = {}  # bare key -> lines with "key =" (comments cut)
        self._names: dict[str, list[int]] = {}  # quote-free NAME -> lines with name = "NAME"
        self._sections: dict[str, int | None] = {}
        keys, names, headers, header_names = self._keys, self._names, self._headers, self._header_names
        for number, line in enumerate(lines, 1):
            if line.lstrip().startswith("["):
                headers.append(number)
                for header in _header_readings(line):
                    _add(header_names, header, number)
            if "=" not in line:
                continue
            for key in _KEY.findall(line.split("#", 1)[0]):
                _add(keys, key, number)
            if "name" in line:
                for m in _NAME_VALUE.finditer(line):
                    close = _QUOTE.search(line, m.end())
                    if close is not None and close.start() > m.end():
                        _add(names, line[m.end():close.start()], number)

    def table(self, header: str, nth: int = 0) -> int | None:
        """The line of the ``nth`` ``[header]`` or ``[[header]]`` line (a comment may follow)."""
        if not header or header[0].isspace() or header[0] == "[":  # not what the index reads
            pattern = re.compile(r"^\s*\[+\s*" + re.escape(header) + r"\s*\]+\s*(#.*)?$")
            hits = [i + 1 for i, line in enumerate(self.lines) if pattern.match(line)]
        else:
            hits = self._header_names.get(header, [])
        return hits[nth] if nth < len(hits) else None

    def section(self, name: str) -> int | None:
        """The line of a top-level key: its ``[name]`` header, a ``[name.sub]`` header or ``name =``."""
        if name not in self._sections:  # a handful of names per file: one scan each
            header = re.compile(r"^\s*\[+\s*" + re.escape(name) + r"\s*[.\]]")
            assign = re.compile(r"^\s*" + re.escape(name) + r"\s*[.=]")
            self._sections[name] = next(
                (i + 1 for i, line in enumerate(self.lines) if header.match(line) or assign.match(line)), None)
        return self._sections[name]

    def name(self, name: str, start: int | None = None, nth: int = 0) -> int | None:
        """The line of the ``nth`` ``name = "NAME"`` at or after line ``start``."""
        if not name or '"' in name or "'" in name:
            pattern = re.compile(r"(^|[{,\s])name\s*=\s*[\"']" + re.escape(name) + r"[\"']")
            hits = [i + 1 for i in range((start or 1) - 1, len(self.lines)) if pattern.search(self.lines[i])]
            return hits[nth] if nth < len(hits) else None
        lines = self._names.get(name, [])
        i = bisect.bisect_left(lines, start or 1) + nth
        return lines[i] if i < len(lines) else None

    def key(self, key: str, start: int | None = None) -> int | None:
        """The first line from ``start`` with ``key =`` outside a comment, up to the next table header
        (a header line itself still counts); ``start`` when there is none."""
        if not key or _NOT_BARE.search(key):
            return self._scan_key(key, start)
        begin = start or 1
        lines = self._keys.get(key, [])
        i = bisect.bisect_left(lines, begin)
        if i == len(lines):
            return start
        if start is not None:
            h = bisect.bisect_right(self._headers, begin)
            if h < len(self._headers) and lines[i] > self._headers[h]:
                return start
        return lines[i]

    def _scan_key(self, key: str, start: int | None) -> int | None:
        pattern = re.compile(r"(^|[{,\s])" + re.escape(key) + r"\s*=")
        begin = (start or 1) - 1
        for i in range(begin, len(self.lines)):
            if pattern.search(self.lines[i].split("#", 1)[0]):
                return i + 1
            if i > begin and start is not None and self.lines[i].lstrip().startswith("["):
                break
        return start


# A key: a run of characters after "{", "," or white space (or the line's start), up to an "=" (white
# space between allowed). Keys holding one of those characters are looked up by a scan instead.
_KEY = re.compile(r"(?<![^{,\s])[^{,\s=]+(?=\s*=)")
_NOT_BARE = re.compile(r"[{,=\s]")
_NAME_VALUE = re.compile(r"(?:^|(?<=[{,\s]))name\s*=\s*[\"']")
_QUOTE = re.compile(r"[\"']")
_HEADER_OPEN = re.compile(r"\s*\[+\s*")
_HEADER_CLOSE = re.compile(r"\s*\]+\s*(#.*)?")


def _header_readings(line: str) -> list[str]:
    """Every ``header`` (not starting with a space or "[") that ``[header]`` or ``[[header]]`` reads
    ``line`` as, a comment allowed after: the text after the opening brackets up to any closing run
    of brackets that only a comment follows."""
    opened = _HEADER_OPEN.match(line)
    if opened is None:
        return []
    s = opened.end()
    return [line[s:r] for r in range(s + 1, len(line))
            if (line[r] == "]" or line[r].isspace()) and _HEADER_CLOSE.fullmatch(line, r)]


def _add(index: dict[str, list[int]], word: str, line: int) -> None:
    lines = index.setdefault(word, [])
    if not lines or lines[-1] != line:
        lines.append(line)


def _did_you_mean(word: str, options: Sequence[str]) -> str:

    close = close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _vec(values: Sequence[float]) -> str:
    return "[" + ", ".join(f"{v:g}" for v in values) + "]"


def _toml_key(name: str) -> str:
    """``name`` as a TOML key: bare where it may be (``my_phong``), else quoted (``"my phong"``)."""
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
