"""One driver message, as a value: the ground floor that errors, shaders and the viewer all name.

It lives here, below :mod:`shaderlab.errors` and :mod:`shaderlab.shaders`, so that imports run one
way: ``ShaderError`` carries diagnostics without the error module reaching up into the shader
package. :mod:`shaderlab.shaders` parses logs into it and exports it.
"""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["Diagnostic", "Hint"]


def _place(file: str | None, source: int | None, line: int | None, column: int | None) -> str:
    """``path:line:col: `` with the parts that are known (``<source N>`` for a file without a name)."""
    place: list[str] = []
    if file is not None:
        place.append(file)
    elif source is not None:
        place.append(f"<source {source}>")
    if line is not None:
        place.append(str(line))
        if column is not None:
            place.append(str(column))
    return ":".join(place) + ": " if place else ""


class Hint(NamedTuple):
    """What shaderlab reads into a driver message: a likely fix, and the place it is about.

    The place may differ from the message's: a missing ``;`` is reported at the next line's first
    token, and its hint points at the end of the line before (``file``, ``line``, ``column`` as in
    :class:`Diagnostic`, the column just past the line's last character).
    """

    message: str
    file: str | None = None
    line: int | None = None
    column: int | None = None
    source: int | None = None

    def format(self) -> str:
        """``path:line:col: hint: message``, leaving out the parts that are not known."""
        return f"{_place(self.file, self.source, self.line, self.column)}hint: {self.message}"


class Diagnostic(NamedTuple):
    """One driver message.

    ``severity`` is ``"error"``, ``"warning"`` or ``"info"``. ``file`` is the display path of the
    file the message is about, ``line`` and ``column`` are 1-based (None where the driver gave
    none), ``source`` is the source-string number of that file (the driver's, corrected where the
    line names an included file) and ``raw`` the log line(s) it came from. ``stage`` is the shader stage, None for link messages.
    ``hint`` is shaderlab's reading of the message (a missing ``;``, a misspelt name), or None.
    """

    severity: str
    message: str
    file: str | None
    line: int | None
    column: int | None
    source: int | None
    raw: str
    stage: str | None = None
    hint: Hint | None = None

    def format(self) -> str:
        """``path:line:col: severity: message``, leaving out the parts that are not known; the
        hint is not part of it (:func:`shaderlab.shaders.format_diagnostic` shows it)."""
        return f"{_place(self.file, self.source, self.line, self.column)}{self.severity}: {self.message}"
