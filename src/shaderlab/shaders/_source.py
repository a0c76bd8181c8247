"""Shader source text: reading a file, inserting ``#version``, and numbering source strings.

A :class:`ShaderSource` is what goes to the driver (``text``) together with what is needed to point
a driver message back at a file: the display path of every source-string number (``files``) and the
original text of each file (``originals``). Today every source has one file, number 0; ``#include``
will add more through :class:`_Assembler`, each announced to the driver with ``#line LINE SOURCE``,
which is the portable way to name a file (file names in ``#line`` need an extension).

Line numbering rule used throughout: in GLSL 3.30 and later (and GLSL ES 3.00 and later) the line
after ``#line N`` is line N; before that it is line N + 1. Mesa follows both rules by version.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from shaderlab.errors import ShaderError

__all__ = ["STAGES", "ShaderSource", "load_source", "preprocess", "stage_for_path"]

#: Stage names, in pipeline order. They match moderngl's keyword arguments less ``_shader``.
STAGES: tuple[str, ...] = (
    "vertex",
    "tess_control",
    "tess_evaluation",
    "geometry",
    "fragment",
    "compute",
)

_STAGE_BY_EXTENSION: dict[str, str] = {
    ".vert": "vertex",
    ".tesc": "tess_control",
    ".tese": "tess_evaluation",
    ".geom": "geometry",
    ".frag": "fragment",
    ".comp": "compute",
}

# A comment is replaced by spaces, not removed, so offsets and line numbers survive. GLSL has no
# string literals (before the include extension), so nothing else can hide a comment opener.
_COMMENT_RE = re.compile(r"//[^\n]*|/\*.*?(?:\*/|\Z)", re.DOTALL)
_VERSION_DIRECTIVE_RE = re.compile(r"^[ \t]*#[ \t]*version\b", re.MULTILINE)
_VERSION_ARG_RE = re.compile(r"^\s*(\d+)(?:\s+(core|compatibility|es))?\s*$")


@dataclass(frozen=True)
class ShaderSource:
    """One shader stage's text as sent to the driver, and the files it came from.

    ``text`` is what the driver compiles. ``files[n]`` is the display path of source-string number
    ``n`` (``files[0]`` is the main file) and ``originals[n]`` that file's text as read, less any
    byte-order mark and with line endings made ``\\n``, so that line k of it is the line a driver
    message about ``n:k`` refers to. ``stage`` is one of :data:`STAGES`.
    """

    text: str
    files: tuple[str, ...]
    originals: tuple[str, ...]
    stage: str

    def __post_init__(self) -> None:
        if not self.files or len(self.files) != len(self.originals):
            raise ValueError(
                f"ShaderSource needs one original text per file, got {len(self.files)} files "
                f"and {len(self.originals)} originals"
            )

    def original_line(self, number: int, line: int) -> str | None:
        """Line ``line`` (1-based) of file ``number``, without its newline; None if there is none."""
        if not 0 <= number < len(self.originals) or line < 1:
            return None
        lines = self.originals[number].split("\n")
        return lines[line - 1] if line <= len(lines) else None


def normalize_text(text: str) -> str:
    """Drop a UTF-8 byte-order mark and make every line ending ``\\n``.

    Mesa rejects a BOM before ``#version``. GLSL counts CR, LF and CR LF each as one new-line, so
    rewriting them as LF keeps the driver's line numbers and makes ours easy to count.
    """
    text = text.removeprefix("\ufeff")
    return text.replace("\r\n", "\n").replace("\r", "\n")


def blank_comments(text: str) -> str:
    """``text`` with every comment character replaced by a space; new-lines and offsets are kept."""
    return _COMMENT_RE.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)


def _version_number(version: str) -> tuple[int, str]:
    """Split a ``#version`` argument such as ``"410"`` or ``"300 es"`` into number and profile."""
    match = _VERSION_ARG_RE.match(version)
    if match is None:
        raise ShaderError(
            f"default GLSL version {version!r} is not a #version argument; "
            f"write a number with an optional profile, such as '410', '410 core' or '300 es'"
        )
    return int(match.group(1)), match.group(2) or ""


def _line_after_directive_is_n(version: str) -> bool:
    """True where the line after ``#line N`` is N (GLSL 3.30+, GLSL ES 3.00+), not N + 1."""
    number, profile = _version_number(version)
    return number >= 330 or (profile == "es" and number >= 300)


def _line_directive(next_line: int, number: int, new_rule: bool) -> str:
    """A ``#line`` directive after which the driver counts ``next_line`` in source ``number``."""
    return f"#line {next_line if new_rule else next_line - 1} {number}\n"


def _has_version_directive(code: str) -> bool:
    """Whether ``code`` (comments blanked) has a ``#version`` anywhere as a directive.

    If it is not the first token the driver reports that at the right line, so it is left alone
    rather than hidden behind an inserted one.
    """
    # With comments blanked, a first-token #version also starts a line after white space only.
    return _VERSION_DIRECTIVE_RE.search(code) is not None


class _Assembler:
    """Builds a :class:`ShaderSource` from files, giving each file its source-string number.

    ``#include`` will call :meth:`add_file` for every included file and emit
    :meth:`line_directive` before and after its text, so driver messages name the right file.
    """

    def __init__(self, stage: str, default_version: str) -> None:
        self.stage = stage
        self.default_version = default_version
        self.files: list[str] = []
        self.originals: list[str] = []
        self.chunks: list[str] = []

    def add_file(self, path: str, text: str) -> int:
        """Record a file and return its source-string number."""
        self.files.append(path)
        self.originals.append(text)
        return len(self.files) - 1

    def line_directive(self, next_line: int, number: int, version: str) -> str:
        """The ``#line`` text that makes the next line ``next_line`` of file ``number``."""
        return _line_directive(next_line, number, _line_after_directive_is_n(version))

    def emit(self, text: str) -> None:
        self.chunks.append(text)

    def build(self) -> ShaderSource:
        return ShaderSource(
            text="".join(self.chunks),
            files=tuple(self.files),
            originals=tuple(self.originals),
            stage=self.stage,
        )


def _check_stage(stage: str) -> None:
    if stage not in STAGES:
        raise ShaderError(f"unknown shader stage {stage!r}; known stages: {', '.join(STAGES)}")


def preprocess(text: str, path: str, stage: str, default_version: str = "410") -> ShaderSource:
    """Prepare one shader file's text for the driver.

    A file without ``#version`` gets ``#version {default_version}`` inserted at the top, followed by
    a ``#line`` directive so the driver still numbers the file's first line 1 in source 0. A file
    with ``#version`` is passed through. Either way a byte-order mark is dropped and CR LF or CR
    line endings become LF. ``path`` is only used for display.
    """
    _check_stage(stage)
    text = normalize_text(text)
    assembler = _Assembler(stage, default_version)
    number = assembler.add_file(path, text)
    if not _has_version_directive(blank_comments(text)):
        assembler.emit(f"#version {default_version.strip()}\n")
        assembler.emit(assembler.line_directive(1, number, default_version))
    assembler.emit(text)
    return assembler.build()


def stage_for_path(path: os.PathLike[str] | str) -> str:
    """The stage a file's extension names: ``.vert``, ``.tesc``, ``.tese``, ``.geom``, ``.frag``,
    ``.comp``; a trailing ``.glsl`` is looked through (``phong.frag.glsl`` is a fragment shader)."""
    p = Path(path)
    suffixes = [s.lower() for s in p.suffixes]
    if suffixes and suffixes[-1] == ".glsl":
        suffixes.pop()
    stage = _STAGE_BY_EXTENSION.get(suffixes[-1]) if suffixes else None
    if stage is None:
        known = ", ".join(f"{ext} ({name})" for ext, name in _STAGE_BY_EXTENSION.items())
        found = f"extension {p.suffix!r}" if p.suffix else "no extension"
        raise ShaderError(
            f"{p}: cannot tell the shader stage from {found}; name the file with one of "
            f"{known}, or give the stage explicitly"
        )
    return stage


def load_source(
    path: os.PathLike[str] | str, stage: str | None = None, default_version: str = "410"
) -> ShaderSource:
    """Read a shader file as UTF-8 and :func:`preprocess` it.

    ``stage`` defaults to the one :func:`stage_for_path` reads from the extension. Raises
    :class:`~shaderlab.errors.ShaderError` naming the path when the file is missing, unreadable or
    not UTF-8.
    """
    p = Path(path)
    if stage is None:
        stage = stage_for_path(p)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise ShaderError(
            f"{p}: shader file not found; check the path (relative paths start at {Path.cwd()})"
        ) from None
    except IsADirectoryError:
        raise ShaderError(f"{p}: is a directory, not a shader file; name a file in it") from None
    except OSError as error:
        raise ShaderError(
            f"{p}: cannot read shader file ({error.strerror}); check its permissions"
        ) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise ShaderError(
            f"{p}:{line}: shader file is not valid UTF-8 (byte 0x{data[error.start]:02x} at "
            f"offset {error.start}); save it as UTF-8"
        ) from None
    return preprocess(text, str(p), stage, default_version)
