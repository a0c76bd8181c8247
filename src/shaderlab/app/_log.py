"""The viewer's log: every compile and link message, kept whole, mirrored to stderr.

Pure (no ImGui): the Log panel draws ``LogBuffer.visible(...)``; tests read it directly.
"""

from __future__ import annotations

import re
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TextIO

from shaderlab.shaders import Diagnostic

__all__ = ["SEVERITIES", "VIEWER_GROUP", "LogBuffer", "LogEntry", "LogGroup", "hint_location", "line_location",
           "line_severity", "message_severity", "split_messages"]

SEVERITIES = ("error", "warning", "info")
VIEWER_GROUP = "viewer"
_HEAD = re.compile(r"^(?:\S.*?:\d+(?::\d+)?: )?(error|warning|info)\b")
# path:line: or path:line:col: at the start of a line (a shader message, a scene-file mistake).
_LOCATION = re.compile(r"^(?P<file>[^\s:][^:]*?|[A-Za-z]:[\\/][^:]*?):(?P<line>\d+)(?::\d+)?: ")


def line_location(line: str) -> tuple[str, int] | None:
    """The (file, line) a ``path:line[:col]: ...`` message points at, None for other lines."""
    m = _LOCATION.match(line)
    return (m.group("file"), int(m.group("line"))) if m else None


def hint_location(line: str) -> tuple[str, int] | None:
    """The (file, line) a ``path:line[:col]: hint: ...`` line (a diagnostic's hint) points at,
    None for other lines."""
    m = _LOCATION.match(line)
    return (m.group("file"), int(m.group("line"))) if m and line[m.end():].startswith("hint: ") else None


def message_severity(head: str, entry_severity: str) -> str:
    """The severity a message's first line is shown in: the one it announces, else its entry's
    (a scene-file mistake, ``scene.toml:12: node 'x': ...``, is an error: red like a shader's)."""
    return line_severity(head) or entry_severity


def split_messages(text: str) -> list[list[str]]:
    """An entry's text as messages: each starts at a line that names a place or a severity
    (``path:12:3: error: ...``) and holds the lines under it (the source line, the caret, and a
    hint, ``path:11:9: hint: ...``, with its own source line: a hint belongs to its message)."""
    blocks: list[list[str]] = []
    for line in text.split("\n"):
        starts = line_severity(line) is not None or line_location(line) is not None
        if not blocks or (starts and hint_location(line) is None):
            blocks.append([line])
        else:
            blocks[-1].append(line)
    return blocks


def line_severity(line: str) -> str | None:
    """The severity a ``path:line:col: severity: message`` line announces, None for other lines
    (the source line and caret under a message)."""
    m = _HEAD.match(line)
    return m.group(1) if m else None


@dataclass(frozen=True)
class LogEntry:
    """One message: its severity, its full text (message, source line, caret), when, and the
    group (one compile: the start, a reload, a scene reload) it belongs to."""

    severity: str
    text: str
    time: float = field(default_factory=time.time)
    group: int = 0


@dataclass(frozen=True)
class LogGroup:
    """One compile's messages go under one title (``reload: phong``)."""

    title: str
    time: float = field(default_factory=time.time)


class LogBuffer:
    """All messages of a session, oldest first, never truncated; each one also written to
    ``stream`` (stderr) as it arrives, so a terminal or a test sees exactly what the Log shows."""

    def __init__(self, stream: TextIO | None = None) -> None:
        self.entries: list[LogEntry] = []
        self.groups: list[LogGroup] = [LogGroup("start")]
        self._stream = stream if stream is not None else sys.stderr

    def begin_group(self, title: str) -> int:
        """Messages from now on go under ``title`` (the next compile); returns its number."""
        self.groups.append(LogGroup(title))
        return len(self.groups) - 1

    def add(self, severity: str, text: str) -> LogEntry:
        if severity not in SEVERITIES:
            raise ValueError(f"severity must be one of {SEVERITIES}, got {severity!r}")
        entry = LogEntry(severity, text.rstrip("\n"), group=len(self.groups) - 1)
        self.entries.append(entry)
        try:
            self._stream.write(entry.text + "\n")
            self._stream.flush()
        except (OSError, ValueError):  # a closed stderr must not take the viewer down
            pass
        return entry

    def note(self, severity: str, text: str) -> LogEntry:
        """A message of the viewer's own (a save, the Esc guard, the clock), not of a compile: it
        goes under a "viewer" group, begun anew after a compile's group, so a compile's counts
        are its own messages only."""
        if self.groups[-1].title != VIEWER_GROUP:
            self.begin_group(VIEWER_GROUP)
        return self.add(severity, text)

    def add_diagnostics(self, diagnostics: Iterable[Diagnostic], text: str) -> None:
        """Log a compile result: ``text`` is its formatted form; the worst severity wins."""
        severities = {d.severity for d in diagnostics}
        worst = next((s for s in SEVERITIES if s in severities), "info")
        self.add(worst, text)

    def clear(self) -> None:
        self.entries.clear()
        self.groups = [self.groups[-1]]  # the messages still to come belong to the current one

    def counts(self) -> dict[str, int]:
        out = dict.fromkeys(SEVERITIES, 0)
        for entry in self.entries:
            out[entry.severity] += 1
        return out

    def visible(self, text_filter: str = "", severities: Iterable[str] = SEVERITIES) -> list[LogEntry]:
        """Entries of the given severities whose text contains ``text_filter`` (case-insensitive)."""
        wanted = set(severities)
        needle = text_filter.lower()
        return [e for e in self.entries if e.severity in wanted and needle in e.text.lower()]

    def as_text(self, entries: Iterable[LogEntry] | None = None) -> str:
        """What Copy puts on the clipboard."""
        return "\n".join(e.text for e in (self.entries if entries is None else entries))
