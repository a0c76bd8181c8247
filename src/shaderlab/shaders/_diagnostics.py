"""Driver compile and link logs parsed into :class:`Diagnostic` values, and shown with a caret.

Formats understood, one message per line:

=============  =========================================================
Mesa           ``0:7(10): error: `x' undeclared`` (also ``warning``, ``preprocessor error``)
NVIDIA         ``0(7) : error C1008: undefined variable "x"``
AMD            ``ERROR: 0:7: error(#143) Undeclared identifier: x``
Apple/glslang  ``ERROR: 0:7: 'x' : undeclared identifier`` (an optional ``:column`` too)
no location    ``error: linking with uncompiled/unspecialized shader``
=============  =========================================================

Decisions, so nothing a driver says is lost by surprise:

* A line in no known format is kept whole as the message, with no location; its severity is
  ``error`` or ``warning`` when it has that word, else ``info``.
* Pure count summaries (``ERROR: 1 compilation errors.  No code generated.``, AMD's
  ``ERROR: error(#273) 1 compilation errors.  No code generated``) are dropped, because they repeat
  what the messages before them say. A log with nothing else keeps them, as errors, so a failed
  compile never parses to an empty list.
* A line that starts with white space and fits no format continues the message before it, and so
  does a Mesa line at the same place whose text is indented (Mesa lists overload candidates so).
* A source-string number that names no file (or any number, when no :class:`ShaderSource` is
  given) leaves ``file`` None and keeps ``source``; :meth:`Diagnostic.format` shows it as
  ``<source N>``.
* A line of an included file is numbered ``n * LINE_STRIDE + k`` in the text the driver got
  (see :mod:`shaderlab.shaders._source`); it is mapped to line ``k`` of file ``n`` whatever source
  number the driver wrote (Mesa writes 0 for many messages about included files).
* A file's own ``#line`` never reaches the driver (see :mod:`shaderlab.shaders._preprocess`):
  a message is at the file's real line, and its text ends with the number that ``#line`` gives
  the line, ``(the file's #line numbers this line 1000003)``.
* Mesa's linker ends one warning with a new-line and then a full stop, so the next message
  starts with ``.`` and a lone ``.`` closes the log: that stray full stop is dropped.
* Lines are the driver's. Columns are 1-based character columns in the file's line: Mesa's
  compiler counts columns in its preprocessor's output, where each run of white space and comments
  is one space, and its preprocessor counts bytes; with the source at hand both are mapped back.
  A column inside a macro expansion cannot be mapped and is kept as the driver gave it.
* With the source at hand, an error gets a hint where its words call for one (a missing ``;``,
  a misspelt name: :mod:`shaderlab.shaders._hints`); the driver's message stays, its parser
  token names followed by words. :func:`format_diagnostic` shows the hint under the caret.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from shaderlab._diagnostic import Diagnostic, Hint
from shaderlab._lazy import lazy_pattern
from shaderlab.shaders._source import ShaderSource, blank_comments

__all__ = ["MAX_SHOWN", "Diagnostic", "Hint", "format_diagnostic", "format_diagnostics", "parse_log"]


# Each pattern is matched against the line with its surrounding white space removed. Named groups:
# sev (severity word), src (source-string number), line, col, code (vendor message code), msg.
_SEV = r"(?P<sev>fatal error|error|warning|info|note|unimplemented)"
_MESA_RE = lazy_pattern(
    r"^(?P<src>\d+):(?P<line>\d+)(?:\((?P<col>\d+)\))?:[ \t]*(?P<pp>preprocessor[ \t]+)?"
    + _SEV
    + r"[ \t]*:[ \t]?(?P<msg>.*)$"
)
_NVIDIA_RE = lazy_pattern(
    r"^(?P<src>\d*)\((?P<line>\d+)\)[ \t]*:[ \t]*"
    + _SEV
    + r"[ \t]*(?P<code>[A-Z]+\d+)?[ \t]*:[ \t]*"
    r"(?P<msg>.*)$",
    re.IGNORECASE,
)
_AMD_RE = lazy_pattern(
    r"^(?:ERROR|WARNING|INFO|NOTE)[ \t]*:[ \t]*(?P<src>\d+):(?P<line>\d+):[ \t]*"
    + _SEV
    + r"\(#(?P<code>\d+)\)[ \t]*(?P<msg>.*)$",
    re.IGNORECASE,
)
_GLSLANG_RE = lazy_pattern(
    r"^" + _SEV + r"[ \t]*:[ \t]*(?P<src>\d+):(?P<line>\d+):(?:(?P<col>\d+):)?[ \t]*(?P<msg>.*)$",
    re.IGNORECASE,
)
_UNLOCATED_RE = lazy_pattern(
    r"^" + _SEV + r"[ \t]*:[ \t]*(?:(?:error|warning)\(#(?P<code>\d+)\)[ \t]*)?(?P<msg>.*)$",
    re.IGNORECASE,
)
_SUMMARY_RE = lazy_pattern(
    r"^(?:error|warning)[ \t]*:[ \t]*(?:(?:error|warning)\(#\d+\)[ \t]*)?\d+[ \t]+compilation[ \t]+"
    r"(?:errors?|warnings?)\.?(?:[ \t]*no code generated\.?)?$",
    re.IGNORECASE,
)
_LOCATED = (_MESA_RE, _NVIDIA_RE, _AMD_RE, _GLSLANG_RE)
_SEVERITY_WORD_RE = lazy_pattern(r"\b(error|warning)", re.IGNORECASE)


def _severity(word: str) -> str:
    word = word.lower()
    if word in ("error", "fatal error", "unimplemented"):
        return "error"
    return "warning" if word == "warning" else "info"


def _guess_severity(text: str) -> str:
    match = _SEVERITY_WORD_RE.search(text)
    return match.group(1).lower() if match else "info"


def _utf8_len(char: str) -> int:
    return len(char.encode("utf-8"))


def _column_from_bytes(line: str, column: int) -> int | None:
    """Map a 1-based UTF-8 byte column in ``line`` to a 1-based character column."""
    offset = 0
    for index, char in enumerate(line):
        if offset == column - 1:
            return index + 1
        offset += _utf8_len(char)
    return len(line) + 1 if offset == column - 1 else None


def _column_from_collapsed(code_line: str, column: int) -> int | None:
    """Map a column of Mesa's preprocessed line back to ``code_line`` (comments already blanked).

    Mesa's preprocessor writes each run of white space (a comment counts as white space) as one
    space, indentation included, and its compiler counts columns in that output.
    """
    offset, index = 0, 0
    while index < len(code_line):
        start = index
        if code_line[index].isspace():
            while index < len(code_line) and code_line[index].isspace():
                index += 1
            width = 1
        else:
            width = _utf8_len(code_line[index])
            index += 1
        if offset == column - 1:
            return start + 1
        offset += width
    return len(code_line) + 1 if offset == column - 1 else None


class _Files:
    """Source-number to file lookups for one parse, with each file's comments blanked once."""

    def __init__(self, source: ShaderSource | None) -> None:
        self.source = source
        self._code: dict[int, list[str]] = {}

    def path(self, number: int | None) -> str | None:
        if self.source is None or number is None or not 0 <= number < len(self.source.files):
            return None
        return self.source.files[number]

    def mesa_column(self, number: int, line: int, column: int, preprocessor: bool) -> int:
        """The file column for a Mesa column, or Mesa's own where it cannot be mapped."""
        if self.source is None:
            return column
        text = self.source.original_line(number, line)
        if text is None:
            return column
        if preprocessor:
            mapped = _column_from_bytes(text, column)
        else:
            if number not in self._code:
                self._code[number] = blank_comments(self.source.originals[number]).split("\n")
            mapped = _column_from_collapsed(self._code[number][line - 1], column)
        return column if mapped is None else mapped


def _located(
    text: str, raw: str, files: _Files, stage: str | None
) -> tuple[Diagnostic, str] | None:
    """Parse a line in one of the located formats; also return its message text unstripped."""
    for pattern in _LOCATED:
        match = pattern.match(text)
        if match is None:
            continue
        groups = match.groupdict()
        number = int(groups["src"]) if groups["src"] else 0
        line = int(groups["line"])
        renumbered = None
        if files.source is not None:
            number, line = files.source.origin(number, line)
            renumbered = files.source.user_line(number, line)
        column = int(groups["col"]) if groups.get("col") else None
        message = body = groups["msg"]
        if renumbered is not None and renumbered != line:
            message = f"{message.rstrip()} (the file's #line numbers this line {renumbered})"
        if groups.get("code"):
            code = groups["code"]
            # AMD writes the bare number; "#143" keeps it recognisable next to NVIDIA's "C1008".
            message = f"{code if code[0].isalpha() else '#' + code}: {message}"
        if pattern is _MESA_RE and column is not None:
            column = files.mesa_column(number, line, column, bool(groups.get("pp")))
        diagnostic = Diagnostic(
            severity=_severity(groups["sev"]),
            message=message.strip(),
            file=files.path(number),
            line=line,
            column=column,
            source=number,
            raw=raw,
            stage=stage,
        )
        return diagnostic, body
    return None


def _unlocated(text: str, raw: str, stage: str | None) -> Diagnostic:
    match = _UNLOCATED_RE.match(text)
    if match is None:
        severity, message = _guess_severity(text), text
    else:
        severity, message = _severity(match.group("sev")), match.group("msg").strip()
        if match.group("code"):
            message = f"#{match.group('code')}: {message}"
    return Diagnostic(severity, message, None, None, None, None, raw, stage)


def _same_place(a: Diagnostic, b: Diagnostic) -> bool:
    return (a.source, a.line, a.column, a.severity) == (b.source, b.line, b.column, b.severity)


def _continued(previous: Diagnostic, text: str, raw: str) -> Diagnostic:
    return previous._replace(message=f"{previous.message}\n{text}", raw=f"{previous.raw}\n{raw}")


def parse_log(
    log: str, source: ShaderSource | None = None, stage: str | None = None
) -> list[Diagnostic]:
    """Parse a driver's info log into diagnostics, in log order.

    ``source`` maps source-string numbers to files, lets columns be mapped to the file's text
    and hints be read from it; ``stage`` defaults to ``source.stage``. Pass ``stage=None`` and no
    source for a link log.
    """
    if stage is None and source is not None:
        stage = source.stage
    files = _Files(source)
    diagnostics: list[Diagnostic] = []
    summaries: list[Diagnostic] = []
    for raw in log.splitlines():
        text = raw.strip()
        if text.startswith(".") and not raw[:1].isspace():
            text = text[1:].lstrip()  # Mesa's linker: "...not written by vertex shader\n."
        if not text:
            continue
        if _SUMMARY_RE.match(text):
            summaries.append(_unlocated(text, raw, stage))
            continue
        located = _located(text, raw, files, stage)
        if located is not None:
            diagnostic, body = located
            if body[:1].isspace() and diagnostics and _same_place(diagnostics[-1], diagnostic):
                # Mesa's overload candidates: same place, indented text; keep the indent.
                diagnostics[-1] = _continued(diagnostics[-1], body.rstrip(), raw)
            else:
                diagnostics.append(diagnostic)
        elif raw[:1].isspace() and diagnostics:
            diagnostics[-1] = _continued(diagnostics[-1], raw.rstrip(), raw)
        else:
            diagnostics.append(_unlocated(text, raw, stage))
    if source is not None and any(d.severity == "error" and d.hint is None for d in diagnostics):
        # Hints are for errors only (their tables and patterns are loaded when one comes).
        from shaderlab.shaders._hints import add_hints

        diagnostics = add_hints(diagnostics, source)
    return diagnostics or summaries


def _caret(line: str, column: int | None) -> str:
    """A caret under ``column`` (1-based), or under the first non-blank character if unknown.

    Tabs before the caret are copied so it lines up wherever the terminal puts tab stops.
    """
    if column is None or column < 1:
        index = len(line) - len(line.lstrip())
    else:
        index = min(column - 1, len(line))
    return "".join("\t" if char == "\t" else " " for char in line[:index]) + "^"


def _file_number(d: Diagnostic | Hint, source: ShaderSource) -> int | None:
    """The source number whose text ``d`` points into: its own, or the one its file name has."""
    number = d.source
    known = number is not None and 0 <= number < len(source.files)
    if number is not None and known and d.file in (None, source.files[number]):
        return number
    if d.file is not None and d.file in source.files:
        return source.files.index(d.file)
    return None


Sources = ShaderSource | Sequence[ShaderSource] | None


def _source_for(d: Diagnostic, sources: Sources) -> ShaderSource | None:
    """The source ``d`` points into: the one holding its file, else the one of its stage."""
    if sources is None or isinstance(sources, ShaderSource):
        return sources
    if d.file is not None:
        for source in sources:
            if d.file in source.files:
                return source
        return None
    return next((s for s in sources if s.stage == d.stage), None)


def format_diagnostic(d: Diagnostic, source: Sources = None) -> str:
    """``d.format()``, then the file's line and a caret under the column, when the line exists.

    ``source`` may be one source or several (a program's stages): the one that holds ``d.file``
    (or, for a diagnostic without a file, the one of ``d.stage``) is used. A diagnostic parsed
    without a source gets its file name from the source here.
    """
    chosen = _source_for(d, source)
    if chosen is not None and d.file is None and d.source is not None and d.line is not None:
        mapped = chosen.origin(d.source, d.line)  # parsed without the source: map it now
        d = d._replace(source=mapped[0], line=mapped[1])
    return _with_line(d, chosen)


def _with_line(d: Diagnostic, source: ShaderSource | None) -> str:
    number = _file_number(d, source) if source is not None else None
    if source is not None and number is not None and d.file is None:
        d = d._replace(file=source.files[number])
    return _quoted(d.format(), d, source) + _hint(d, source)


def _quoted(head: str, d: Diagnostic | Hint, source: ShaderSource | None) -> str:
    """``head``, then the line ``d`` is about and a caret under its column, when that line exists."""
    number = _file_number(d, source) if source is not None else None
    if source is None or number is None or d.line is None:
        return head
    text = source.original_line(number, d.line)
    if text is None:
        return head
    text = text.rstrip()
    return f"{head}\n{text}\n{_caret(text, d.column)}"


def _hint(d: Diagnostic, source: ShaderSource | None) -> str:
    """The hint's line, with its own source line and caret where it is about another line than
    ``d`` (``path:line:col: hint: ...``: the place, so it reads and clicks like a message)."""
    hint = d.hint
    if hint is None:
        return ""
    if hint.file is None and hint.source is None:
        hint = hint._replace(file=d.file, source=d.source)
    if (hint.file, hint.line) == (d.file, d.line):
        return f"\n{hint.format()}"
    return "\n" + _quoted(hint.format(), hint, source)


#: How many messages :func:`format_diagnostics` shows before it sums up the rest.
MAX_SHOWN = 100


def format_diagnostics(diagnostics: Iterable[Diagnostic], source: Sources = None, *,
                       limit: int | None = MAX_SHOWN) -> str:
    """The diagnostics formatted with :func:`format_diagnostic`, one after another.

    Past ``limit`` of them (None: no limit) a last line says how many more there are, of which
    severity: a shader with a hundred thousand errors is fixed from its first ones.
    """
    items = list(diagnostics)
    shown = items if limit is None else items[:limit]
    text = "\n".join(format_diagnostic(d, source) for d in shown)
    rest = items[len(shown):]
    if rest:
        counts: dict[str, int] = {}
        for d in rest:
            counts[d.severity] = counts.get(d.severity, 0) + 1
        kinds = ", ".join(f"{n} {sev}{'s' if n != 1 else ''}" for sev, n in counts.items())
        text += f"\n... and {len(rest)} more ({kinds}); the first {len(shown)} are shown above"
    return text
