"""One driver message, as a value: the ground floor that errors, shaders and the viewer all name.

It lives here, below :mod:`shaderlab.errors` and :mod:`shaderlab.shaders`, so that imports run one
way: ``ShaderError`` carries diagnostics without the error module reaching up into the shader
package. :mod:`shaderlab.shaders` parses logs into it and exports it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Diagnostic"]


@dataclass(frozen=True)
class Diagnostic:
    """One driver message.

    ``severity`` is ``"error"``, ``"warning"`` or ``"info"``. ``file`` is the display path of the
    file the message is about, ``line`` and ``column`` are 1-based (None where the driver gave
    none), ``source`` is the source-string number of that file (the driver's, corrected where the
    line names an included file) and ``raw`` the log line(s) it came from. ``stage`` is the shader stage, None for link messages.
    """

    severity: str
    message: str
    file: str | None
    line: int | None
    column: int | None
    source: int | None
    raw: str
    stage: str | None = None

    def format(self) -> str:
        """``path:line:col: severity: message``, leaving out the parts that are not known."""
        place: list[str] = []
        if self.file is not None:
            place.append(self.file)
        elif self.source is not None:
            place.append(f"<source {self.source}>")
        if self.line is not None:
            place.append(str(self.line))
            if self.column is not None:
                place.append(str(self.column))
        prefix = ":".join(place) + ": " if place else ""
        return f"{prefix}{self.severity}: {self.message}"
