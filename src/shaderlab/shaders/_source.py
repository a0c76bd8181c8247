"""Shader source text: the :class:`ShaderSource` sent to a driver, and the text basics under it.

A :class:`ShaderSource` is what goes to the driver (``text``) together with what is needed to point
a driver message back at a file: the display path of every source-string number (``files``), the
original text of each file (``originals``) and where each was read from (``paths``). The main file
is number 0; every ``#include``d file gets the next number, announced to the driver with
``#line LINE SOURCE``: the portable way to name a file (file names in ``#line`` need an extension).

Line numbering rule used throughout: in GLSL 3.30 and later (and GLSL ES 3.00 and later) the line
after ``#line N`` is line N; before that it is line N + 1. Mesa follows both rules by version.

Included file ``n`` (n >= 1) has its lines numbered from ``n * LINE_STRIDE``: its line ``k`` is
driver line ``n * LINE_STRIDE + k``. Mesa (22.3, and its parser has not changed there since)
reports source 0 for every message located by a grammar rule rather than a single token, so the
source number alone cannot say which file a message is about; the line can. Drivers that report
the right source number are mapped the same way. The main file's lines stay its own.
"""

from __future__ import annotations

import functools
import os
import re
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern
from shaderlab.errors import ShaderError, what_is

__all__ = [
    "LINE_STRIDE",
    "STAGES",
    "ShaderSource",
    "blank_comments",
    "check_nul",
    "line_after_directive_is_n",
    "normalize_text",
    "parse_version",
    "read_shader_text",
    "shader_stage",
    "split_shader_name",
    "stage_for_path",
    "stage_from_text",
    "version_of",
]

#: Stage names, in pipeline order. They match moderngl's keyword arguments less ``_shader``.
STAGES: tuple[str, ...] = (
    "vertex",
    "tess_control",
    "tess_evaluation",
    "geometry",
    "fragment",
    "compute",
)

#: Driver lines of included file ``n`` start at ``n * LINE_STRIDE``; no shader file is this long.
LINE_STRIDE = 1_000_000

_STAGE_BY_EXTENSION: dict[str, str] = {
    ".vert": "vertex",
    ".tesc": "tess_control",
    ".tese": "tess_evaluation",
    ".geom": "geometry",
    ".frag": "fragment",
    ".comp": "compute",
}

_VERSION_DIRECTIVE_RE = lazy_pattern(r"^[ \t]*#[ \t]*version\b[ \t]*(?P<arg>[^\n]*)", re.MULTILINE)
_VERSION_ARG_RE = lazy_pattern(r"^\s*(\d+)(?:\s+(core|compatibility|es))?\s*$")


class _SourceFields(NamedTuple):
    text: str
    files: tuple[str, ...]
    originals: tuple[str, ...]
    stage: str
    paths: tuple[Path, ...] = ()
    stride: int = LINE_STRIDE
    hosts: tuple[str, ...] = ()
    webgl: bool = False  # written for WebGL: its locals start at zero (see shaderlab.shaders._locals)
    webgl_zeroed: int = 0  # locals given WebGL's zero
    webgl_skipped: tuple[tuple[str, int, str], ...] = ()  # locals left as written: (file, line, "'name' (type)")
    line_maps: tuple[tuple[tuple[int, int], ...], ...] = ()


class ShaderSource(_SourceFields):
    """One shader stage's text as sent to the driver, and the files it came from.

    ``text`` is what the driver compiles. ``files[n]`` is the display path of source-string number
    ``n`` (``files[0]`` is the main file, includes follow in the order first met) and
    ``originals[n]`` that file's text as read, less any byte-order mark and with line endings made
    ``\\n``, so that line k of it is the line a driver message about file ``n``, line ``k`` refers
    to. ``paths[n]`` is where file ``n`` was read (empty for text that came from no file).
    ``stage`` is one of :data:`STAGES`. ``hosts`` names the hosts whose declarations were added
    (:mod:`shaderlab.shaders._hosts`: ``"threejs"``, ``"sandbox"``...), each a generated source
    string ``shaderlab/<host>_declarations.glsl`` whose path is in no folder. ``webgl_zeroed`` counts the
    locals a WebGL file's text gives a zero, ``webgl_skipped`` the ones it could not.
    ``line_maps[n]`` lists where file ``n``'s own ``#line`` directives renumber it, as (first file
    line after one, the number GLSL gives that line), in file order (the preprocessor replaced each
    with its own ``#line``: see :func:`user_line`).
    """

    # An immutable record of its fields (a NamedTuple: ``_replace`` makes a changed copy), with an
    # instance dictionary of its own for the cached split lines. Not a dataclass: check of one pair
    # then imports neither dataclasses nor inspect (about 8 ms of its CPU).

    def __new__(cls, text: str, files: tuple[str, ...], originals: tuple[str, ...], stage: str,
                paths: tuple[Path, ...] = (), stride: int = LINE_STRIDE, hosts: tuple[str, ...] = (),
                webgl: bool = False, webgl_zeroed: int = 0, webgl_skipped: tuple[tuple[str, int, str], ...] = (),
                line_maps: tuple[tuple[tuple[int, int], ...], ...] = ()) -> ShaderSource:
        if not files or len(files) != len(originals):
            raise ValueError(
                f"ShaderSource needs one original text per file, got {len(files)} files "
                f"and {len(originals)} originals"
            )
        return super().__new__(cls, text, files, originals, stage, paths, stride, hosts, webgl, webgl_zeroed,
                               webgl_skipped, line_maps)

    def original_line(self, number: int, line: int) -> str | None:
        """Line ``line`` (1-based) of file ``number``, without its newline; None if there is none."""
        if not 0 <= number < len(self.originals) or line < 1:
            return None
        lines = self._lines[number]
        return lines[line - 1] if line <= len(lines) else None

    @cached_property
    def _lines(self) -> tuple[list[str], ...]:
        # Split once: a log of many messages looks up many lines (a dataclass field it is not).
        return tuple(text.split("\n") for text in self.originals)

    def origin(self, number: int, line: int) -> tuple[int, int]:
        """The (file number, file line) that a driver's (source number, line) means.

        A line of ``n * stride + k`` is line ``k`` of included file ``n``, whatever source
        number the driver wrote; any other pair is taken as the driver gave it.
        """
        if line > self.stride:
            n, k = divmod(line, self.stride)
            if 0 < n < len(self.files) and k > 0:
                return n, k
        return number, line


    def user_line(self, number: int, line: int) -> int | None:
        """The number a ``#line`` in file ``number`` gives its line ``line`` (GLSL's rule: the
        line after ``#line N`` is N from GLSL 3.30 on), or None where no ``#line`` renumbers it."""
        marks = self.line_maps[number] if 0 <= number < len(self.line_maps) else ()
        found = None
        for start, value in marks:
            if start > line:
                break
            found = value + line - start
        return found


def normalize_text(text: str) -> str:
    """Drop a UTF-8 byte-order mark and make every line ending ``\\n``.

    Mesa rejects a BOM before ``#version``. GLSL counts CR, LF and CR LF each as one new-line, so
    rewriting them as LF keeps the driver's line numbers and makes ours easy to count.
    """
    text = text.removeprefix("\ufeff")
    return text.replace("\r\n", "\n").replace("\r", "\n")


@functools.lru_cache(maxsize=8)
def blank_comments(text: str) -> str:
    """``text`` with every comment character replaced by a space; new-lines and offsets are kept.

    A comment is ``//`` to the end of its line, or ``/*`` to the next ``*/`` (or the end of the
    text); GLSL has no string literals (an #include name aside, read from the raw line), so nothing
    else can hide a comment opener.

    One pass of :meth:`str.find` from comment to comment, each blanked in one piece: linear in the
    text, and a few hundred MB/s on a file of nothing but comments (``bench/preprocess.py``), where
    a regex with a callback per comment took seconds per 10 MB. Every check asks again for the
    same text, so the last few answers are kept."""
    if "/" not in text:
        return text
    out: list[str] = []
    start = 0  # the text from here on is not yet copied
    at = text.find("/")
    end = len(text)
    while 0 <= at < end - 1:
        after = text[at + 1]
        if after == "/":
            close = text.find("\n", at)
            close = end if close < 0 else close
        elif after == "*":
            close = text.find("*/", at + 2)
            close = end if close < 0 else close + 2
        else:
            at = text.find("/", at + 1)
            continue
        out.append(text[start:at])
        out.append(_spaces(text, at, close))
        start = close
        at = text.find("/", close)
    out.append(text[start:])
    return "".join(out)


def _spaces(text: str, start: int, stop: int) -> str:
    """``text[start:stop]`` as spaces, its new-lines kept."""
    first = text.find("\n", start, stop)
    if first < 0:
        return " " * (stop - start)
    return "\n".join(" " * len(part) for part in text[start:stop].split("\n"))


def check_nul(text: str, path: str, what: str = "shader file") -> None:
    """Raise ShaderError at the line and column of the first NUL character in ``text``, if any.

    A driver takes the text as a C string and would stop reading at the NUL, reporting errors at
    lines that are not the file's.
    """
    at = text.find("\0")
    if at < 0:
        return
    line = text.count("\n", 0, at) + 1
    column = at - (text.rfind("\n", 0, at) + 1) + 1
    raise ShaderError(f"{path}:{line}:{column}: the {what} holds a NUL byte (0x00), which GLSL does not allow; "
                      "remove it (was the file saved by a tool that writes binary or UTF-16?)")


def parse_version(version: str) -> tuple[int, str]:
    """Split a ``#version`` argument such as ``"410"`` or ``"300 es"`` into number and profile."""
    match = _VERSION_ARG_RE.match(version)
    if match is None:
        raise ShaderError(
            f"default GLSL version {version!r} is not a #version argument; "
            f"write a number with an optional profile, such as '410', '410 core' or '300 es'"
        )
    return int(match.group(1)), match.group(2) or ""


def line_after_directive_is_n(version: str) -> bool:
    """True where the line after ``#line N`` is N (GLSL 3.30+, GLSL ES 3.00+), not N + 1."""
    number, profile = parse_version(version)
    return number >= 330 or (profile == "es" and number >= 300)


def version_of(code: str) -> tuple[int, str | None] | None:
    """The 1-based line of the first ``#version`` directive in ``code`` (comments blanked) and its
    argument (None when it is not a valid one); None when there is no ``#version``.

    If the directive is not the first token the driver reports that at the right line, so it is
    found and left alone rather than hidden behind an inserted one.
    """
    match = _VERSION_DIRECTIVE_RE.search(code)
    if match is None:
        return None
    line = code.count("\n", 0, match.start()) + 1
    arg = match.group("arg").strip()
    return line, arg if _VERSION_ARG_RE.match(arg) else None


# Whole-name endings (lower case) that name a stage besides the extensions above: what tutorials,
# engines and editors call their files. Longest first, so ".vert.glsl" wins over ".glsl".
_STAGE_BY_ENDING: tuple[tuple[str, str], ...] = tuple(sorted({
    **{f"{sep}{word}.glsl": "vertex" for sep in "._-" for word in ("vert", "vs", "vertex", "vsh")},
    **{f"{sep}{word}.glsl": "fragment" for sep in "._-" for word in ("frag", "fs", "fragment", "fsh", "pixel", "ps")},
    **{f"{sep}{word}.glsl": "geometry" for sep in "._-" for word in ("geom", "gs", "geometry")},
    ".vs": "vertex", ".vsh": "vertex", ".vertexshader": "vertex", ".vertex": "vertex", ".vshader": "vertex",
    ".fs": "fragment", ".fsh": "fragment", ".fragmentshader": "fragment", ".fragment": "fragment",
    ".fshader": "fragment", ".ps": "fragment",
    ".gs": "geometry", ".gsh": "geometry", ".geometryshader": "geometry",
    **{f"{ext}.glsl": stage for ext, stage in _STAGE_BY_EXTENSION.items()},
    **_STAGE_BY_EXTENSION,
}.items(), key=lambda item: -len(item[0])))
# A plain .glsl file named after its stage alone: "vertex.glsl", "fs.glsl".
_STAGE_BY_STEM = {"vert": "vertex", "vertex": "vertex", "vs": "vertex",
                  "frag": "fragment", "fragment": "fragment", "fs": "fragment", "pixel": "fragment"}
_MAIN_RE = lazy_pattern(r"\bvoid\s+main\s*\(")
_WRITES_POSITION_RE = lazy_pattern(r"\bgl_Position\s*(?:\.\s*\w+\s*)?=[^=]")


def split_shader_name(path: os.PathLike[str] | str) -> tuple[str, str | None]:
    """(stem, stage) as the file's name tells them: ``phong.vert``, ``phong.vs``, ``phong.vsh``,
    ``phong.vertexshader``, ``phong.vert.glsl`` and ``phong_vs.glsl`` are all ("phong", "vertex");
    a plain ``lighting.glsl`` is ("lighting", None): its contents decide (:func:`shader_stage`)."""
    name = Path(path).name
    lower = name.lower()
    for ending, stage in _STAGE_BY_ENDING:
        if lower.endswith(ending) and len(lower) > len(ending):
            return name[: -len(ending)], stage
    if lower.endswith(".glsl"):
        stem = name[:-5]
        return stem, _STAGE_BY_STEM.get(stem.lower())
    return Path(name).stem, None


def stage_from_text(text: str) -> str | None:
    """The stage a shader's text is written for: a ``main`` that writes ``gl_Position`` is a vertex
    shader, any other ``main`` a fragment shader; no ``main`` is an include file (None)."""
    code = blank_comments(text)
    if not _MAIN_RE.search(code):
        return None
    return "vertex" if _WRITES_POSITION_RE.search(code) else "fragment"


def stage_for_path(path: os.PathLike[str] | str) -> str:
    """The stage a file's name says (:func:`split_shader_name`): ``.vert``, ``.tesc``, ``.tese``,
    ``.geom``, ``.frag``, ``.comp``, their ``.glsl`` forms, and the common other spellings
    (``.vs``/``.fs``, ``.vsh``/``.fsh``, ``.vertexshader``/``.fragmentshader``, ``_vs.glsl``/``_fs.glsl``).
    Raises ShaderError when the name says nothing (see :func:`shader_stage` for contents)."""
    p = Path(path)
    stage = split_shader_name(p)[1]
    if stage is None:
        found = f"extension {p.suffix!r}" if p.suffix else "no extension"
        raise ShaderError(
            f"{p}: cannot tell the shader stage from {found}; name the file with one of "
            f"{', '.join(f'{ext} ({name})' for ext, name in _STAGE_BY_EXTENSION.items())} (or .vs/.fs, .vsh/.fsh, "
            ".vertexshader/.fragmentshader, NAME_vs.glsl/NAME_fs.glsl), or give the stage explicitly"
        )
    return stage


def shader_stage(path: os.PathLike[str] | str, text: str | None = None) -> str | None:
    """The stage of a shader file by its name, else by its contents (:func:`stage_from_text`; the
    file is read when ``text`` is not given); None for an include file or an unreadable one."""
    stage = split_shader_name(path)[1]
    if stage is not None:
        return stage
    if text is None:
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                text = f.read(1 << 20)
        except OSError:
            return None
    return stage_from_text(text)


def read_shader_text(path: Path, what: str = "shader file") -> str:
    """Read ``path`` as UTF-8 text, normalized (:func:`normalize_text`).

    Raises :class:`~shaderlab.errors.ShaderError` naming the path when the file is missing,
    unreadable or not UTF-8.
    """
    what_there = what_is(path)
    if what_there not in ("a file", "a folder", "nothing", "a broken link"):  # reading a FIFO or device blocks
        raise ShaderError(f"{path}: is {what_there}, not a {what}; name a shader file")
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise ShaderError(
            f"{path}: {what} not found; check the path (relative paths start at {Path.cwd()})"
        ) from None
    except IsADirectoryError:
        raise ShaderError(f"{path}: is a directory, not a {what}; name a file in it") from None
    except OSError as error:
        raise ShaderError(
            f"{path}: cannot read {what} ({error.strerror}); check its permissions"
        ) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise ShaderError(
            f"{path}:{line}: {what} is not valid UTF-8 (byte 0x{data[error.start]:02x} at "
            f"offset {error.start}); save it as UTF-8"
        ) from None
    return normalize_text(text)
