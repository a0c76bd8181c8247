"""``#include "file.glsl"``: the directive, where files are looked for, and the errors.

Search order for ``#include "name"``: the folder of the file that includes it, then each include
folder in the order given (for a scene: the scene file's folder, then every ``--shader-dir``),
then shaderlab's built-in library (the package's ``glsl/`` folder, so
``#include "shaderlab/lighting.glsl"`` works anywhere). ``#include <name>`` skips the including
file's folder, as in C. An absolute name is used as it is.

Confined (``root`` given, as ``shaderlab grade`` reads a student's submission): an include must
resolve to a file inside ``root`` or in shaderlab's own library; an absolute name, or one whose
file (symbolic links followed) lies elsewhere, is an error naming the directive.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from shaderlab._close import close_matches
from shaderlab._lazy import lazy_pattern
from shaderlab.errors import ShaderError
from shaderlab.shaders._diagnostics import Diagnostic, format_diagnostic
from shaderlab.shaders._source import ShaderSource

__all__ = [
    "IncludeDirective",
    "IncludeError",
    "IncludeResolver",
    "include_error",
    "is_inside",
    "library_dir",
    "missing_message",
    "parse_include",
]

_INCLUDE_RE = lazy_pattern(r'^[ \t]*#[ \t]*include[ \t]*(?:"(?P<quoted>[^"\n]*)"|<(?P<angled>[^>\n]*)>)(?P<rest>.*)$')
_NAME_MAX = 255  # bytes in one path component on Linux, macOS and Windows file systems
_REST_OK_RE = lazy_pattern(r"^[ \t]*(?://.*|/\*.*)?$")


def library_dir() -> Path:
    """The folder of shaderlab's built-in GLSL files; ``shaderlab/lighting.glsl`` is in it."""
    return Path(__file__).resolve().parent.parent / "glsl"


def is_inside(path: Path, root: Path) -> bool:
    """Whether ``path`` (symbolic links followed) is ``root`` or lies under it."""
    try:
        path.resolve().relative_to(root.resolve())
    except (ValueError, OSError, RuntimeError):
        return False
    return True


class IncludeError(ShaderError):
    """An ``#include`` that cannot be followed: a missing file, a cycle, a malformed directive.

    ``diagnostics`` holds one located error; ``paths`` every file read before the error, so a
    file watcher can still watch them and try again when one is saved.
    """

    def __init__(self, diagnostic: Diagnostic, paths: Sequence[Path], text: str | None = None) -> None:
        super().__init__(text or diagnostic.format(), [diagnostic])
        self.paths: tuple[Path, ...] = tuple(paths)


class IncludeDirective(NamedTuple):
    """An ``#include`` line: the ``name`` between the quotes (or angle brackets) and the 1-based
    ``column`` of that name's first character."""

    name: str
    angled: bool
    column: int


def parse_include(raw: str) -> IncludeDirective | str:
    """Read an ``#include`` line (known to be one); a string says what is wrong with it.

    The name is read from the raw line, not the comment-blanked one: ``//`` may be part of it.
    """
    match = _INCLUDE_RE.match(raw)
    if match is None:
        return 'write the file name in double quotes: #include "file.glsl"'
    if not _REST_OK_RE.match(match.group("rest")):
        return f"unexpected text after the file name: {match.group('rest').strip()!r}"
    angled = match.group("quoted") is None
    name = match.group("angled") if angled else match.group("quoted")
    column = match.start("angled" if angled else "quoted") + 1
    if not name.strip():
        return "the file name is empty"
    longest = max((len(part.encode("utf-8", "surrogateescape")) for part in re.split(r"[/\\]", name)), default=0)
    if longest > _NAME_MAX:
        return (f"the file name holds a part {longest} bytes long, longer than file systems allow "
                f"({_NAME_MAX} bytes per folder or file name); check the name")
    return IncludeDirective(name, angled, column)


def _display(path: Path) -> str:
    return os.path.normpath(path)


class _Candidate(NamedTuple):
    path: Path
    base: Path
    why: str


class IncludeResolver:
    """Finds include files: next to the including file, in ``include_dirs``, in the library."""

    def __init__(self, include_dirs: Sequence[os.PathLike[str] | str] = (),
                 root: os.PathLike[str] | str | None = None) -> None:
        self.include_dirs = tuple(Path(d) for d in include_dirs)
        self.root = Path(root) if root is not None else None

    def leaves_root(self, name: str, path: Path) -> str | None:
        """With a ``root``, why the include ``name`` found at ``path`` may not be read; else None."""
        if self.root is None or is_inside(path, self.root) or is_inside(path, library_dir()):
            return None
        return (f"#include \"{name}\" reads {_display(path.resolve())}, outside the folder {_display(self.root)}; "
                "a submission may read only its own files: copy the file into the folder and include it from there")

    def candidates(self, name: str, including: Path | None, angled: bool) -> list[_Candidate]:
        rel = Path(name)
        if rel.is_absolute():
            return [_Candidate(rel, rel.parent, "as written")]
        out: list[_Candidate] = []
        if including is not None and not angled:
            out.append(_Candidate(including.parent / rel, including.parent, "the including file's folder"))
        out.extend(_Candidate(d / rel, d, "include folder") for d in self.include_dirs)
        out.append(_Candidate(library_dir() / rel, library_dir(), "shaderlab's library"))
        return out

    def find(self, name: str, including: Path | None, angled: bool) -> tuple[Path, str] | list[_Candidate]:
        """The path and display path of the file, or the candidates tried when none exists."""
        tried = self.candidates(name, including, angled)
        for candidate in tried:
            try:
                if candidate.path.is_file():
                    return candidate.path, _display(candidate.path)
            except (OSError, ValueError):  # a name the file system refuses (too long, a NUL): not there
                continue
        return tried


def _nearby(name: str, tried: Sequence[_Candidate]) -> str | None:
    """A file next to where ``name`` was looked for whose name is close to it (a misspelling)."""
    parent = Path(name).parent
    options: list[str] = []
    for candidate in tried:
        folder = candidate.path.parent
        try:
            options += [(parent / f.name).as_posix() for f in folder.iterdir() if f.is_file()]
        except OSError:
            continue
    close = close_matches(Path(name).as_posix(), options, n=1, cutoff=0.6)
    return close[0] if close else None


def missing_message(name: str, tried: Sequence[_Candidate]) -> str:
    """What to say about an include found in none of the folders tried."""
    folders = "; ".join(f"{_display(c.base)} ({c.why})" for c in tried)
    close = _nearby(name, tried)
    hint = f" (did you mean \"{close}\"?)" if close else ""
    return (
        f"cannot find include file \"{name}\"{hint}; looked in: {folders}. Check the name, or add the "
        "folder that holds it with --shader-dir (scene programs also search the scene's folder)"
    )


def include_error(
    message: str,
    file: str,
    number: int,
    line: int,
    column: int | None,
    original: str,
    paths: Sequence[Path],
    stage: str,
) -> IncludeError:
    """An :class:`IncludeError` at ``file:line:column``; its text shows the line and a caret."""
    diagnostic = Diagnostic("error", message, file, line, column, number, message, stage)
    shown = ShaderSource(text="", files=(file,), originals=(original,), stage=stage)
    return IncludeError(diagnostic, paths, format_diagnostic(diagnostic, shown))
