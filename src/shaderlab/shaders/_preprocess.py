"""Preparing a shader file for the driver: ``#version``, injected defines, ``#include``.

What the driver gets, for a main file with ``#version`` on line V::

    lines 1..V of the file
    #define NAME VALUE          (each injected define)
    #line V+1 0                 (only when defines were inserted)
    the file's lines, each #include "x.glsl" replaced by:
        #line (n * LINE_STRIDE + 1) n      (x.glsl is source n)
        x.glsl's lines (its own includes expanded the same way)
        #line (L + 1) m                    (back to the includer, m, after its line L)

A file without ``#version`` gets ``#version 410`` (or ``default_version``) first, then the defines,
then ``#line 1 0``. Below GLSL 3.30 every ``#line`` value is one less, by that version's rule.
Each file is included once per stage: a second ``#include`` of it becomes an empty line, like
``#pragma once`` (which is removed the same way). An include inside a branch that the
preprocessor skips (``#ifdef USE_FOG`` with no ``USE_FOG``) is not read; one whose condition cannot
be decided here is (see :mod:`shaderlab.shaders._conditionals`).

A file's own ``#line N`` (or ``#line N S``) never reaches the driver: it is replaced by
shaderlab's ``#line`` for the line after it, so the driver keeps counting each file by its real
lines and no value a user writes (``#line 1000003``, ``#line 4294967295``) can collide with
another file's numbers or overflow. Where it stood is kept in ``ShaderSource.line_maps``: a message
is still reported at the file's real line, and says the line number the file's ``#line`` gives it.

Includes nest at most :data:`MAX_INCLUDE_DEPTH` deep; the error past it names the chain. Should
any file have :data:`LINE_STRIDE` lines or more, the stride of that source grows by powers of ten
(``ShaderSource.stride``), so a far line of the main file is never taken for an included one.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from shaderlab._lazy import lazy_pattern
from shaderlab.errors import ShaderError
from shaderlab.shaders._conditionals import ConditionStack, DefineValue, DirectiveLimitError, define_text
from shaderlab.shaders._hosts import hosts_for, prelude_text
from shaderlab.shaders._include import IncludeResolver, include_error, library_dir, missing_message, parse_include
from shaderlab.shaders._locals import file_place, zero_initialise
from shaderlab.shaders._source import (
    LINE_STRIDE,
    STAGES,
    ShaderSource,
    blank_comments,
    check_nul,
    line_after_directive_is_n,
    normalize_text,
    parse_version,
    read_shader_text,
    stage_for_path,
    version_of,
)
from shaderlab.shaders._styles import Wrapping, wrapping

__all__ = ["MAX_INCLUDE_DEPTH", "load_source", "preprocess"]

#: How deep ``#include`` may nest (a file including one including one...); C compilers allow 200.
MAX_INCLUDE_DEPTH = 100

_DIRECTIVE_RE = lazy_pattern(r"^[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)$")
# A ``#line`` of plain numbers (a macro there is left for the driver to expand).
_USER_LINE_RE = lazy_pattern(r"^[ \t]+\d+(?:[ \t]+\d+)?[ \t]*$")

Defines = Mapping[str, DefineValue]


def _check_stage(stage: str) -> None:
    if stage not in STAGES:
        raise ShaderError(f"unknown shader stage {stage!r}; known stages: {', '.join(STAGES)}")


class _Walker:
    """Writes one stage's text file by file, numbering each file and following its includes."""

    def __init__(self, stage: str, version: str, resolver: IncludeResolver, defines: list[tuple[str, str]],
                 stride: int = LINE_STRIDE, wrap: Wrapping | None = None) -> None:
        number, profile = parse_version(version)
        self.stage = stage
        self.new_rule = line_after_directive_is_n(version)
        self.resolver = resolver
        self.conditions = ConditionStack(number, profile, defines)
        self.files: list[str] = []
        self.originals: list[str] = []
        self.paths: list[Path] = []
        self.out: list[str] = []
        self.included: set[Path] = set()
        # The include chain being expanded: (resolved path, name as written), main file first.
        self.stack: list[tuple[Path, str]] = []
        self.stride = stride
        self.rewrite = wrap.rewrite if wrap is not None and wrap.rewrites else None
        self.wrappers: set[int] = set()  # file numbers of a style's library files
        # Per file, where its own #line directives renumber it: (first line after one, its number).
        self.line_maps: dict[int, list[tuple[int, int]]] = {}

    def add_file(self, display: str, text: str, path: Path) -> int:
        check_nul(text, display)
        while text.count("\n") + 1 >= self.stride:
            self.stride *= 10
        self.files.append(display)
        self.originals.append(text)
        self.paths.append(path)
        return len(self.files) - 1

    def line_directive(self, number: int, next_line: int) -> str:
        """The ``#line`` after which the driver counts ``next_line`` of file ``number``."""
        value = number * self.stride + next_line - (0 if self.new_rule else 1)
        return f"#line {value} {number}"

    def fail(self, message: str, number: int, line: int, column: int | None) -> ShaderError:
        return include_error(message, self.files[number], number, line, column, self.originals[number],
                             self.paths, self.stage)

    def emit_file(self, number: int, inject_after: int | None = None, inject: Sequence[str] = ()) -> None:
        text = self.originals[number]
        lines = text.split("\n")
        codes = blank_comments(text).split("\n")
        if number and lines[-1] == "":
            lines.pop()  # an included file's last new-line ends its last line; it adds none
        if self.rewrite is not None and number not in self.wrappers:
            lines = [self.rewrite(line) for line in lines]  # same length: columns hold
        i = 0
        while i < len(lines):
            first = i
            match = _DIRECTIVE_RE.match(codes[i]) if "#" in codes[i] else None
            if match is None:
                self.out.append(lines[i])
                i += 1
            else:
                name, rest = match.group(1) or "", match.group(2)
                while rest.rstrip().endswith("\\") and i + 1 < len(lines):  # continued directive
                    i += 1
                    rest = rest.rstrip()[:-1] + " " + codes[i]
                i += 1
                if name == "include":
                    self.include(number, first + 1, lines[first])
                elif name == "pragma" and rest.split() == ["once"]:
                    self.out.append("")  # every file is included once anyway
                elif name == "version" and number:
                    raise self.fail(
                        "an included file must not have #version: the main file's #version applies to "
                        "everything it includes; remove this line", number, first + 1, None)
                elif name == "line" and self.conditions.active is not False and _USER_LINE_RE.match(rest):
                    self.user_line(number, first, i, rest)
                else:
                    try:
                        self.conditions.directive(name, rest)
                    except DirectiveLimitError as exc:
                        raise self.fail(str(exc), number, first + 1, None) from None
                    self.out.extend(lines[first:i])
            if inject_after is not None and first < inject_after <= i:
                self.out.extend(inject)

    def user_line(self, number: int, first: int, stop: int, rest: str) -> None:
        """The file's own ``#line N [S]`` on its lines ``first..stop-1`` (0-based): the driver gets
        shaderlab's ``#line`` for the next line instead, so that no value a user writes can land on
        another file's numbers or past 2^32, and the file's line map remembers that the user's
        numbering starts at N there (N + 1 below GLSL 3.30, as that version says)."""
        value = int(rest.split()[0])
        self.out.extend([""] * (stop - first - 1))
        self.out.append(self.line_directive(number, stop + 1))
        start = value + (0 if self.new_rule else 1)
        self.line_maps.setdefault(number, []).append((stop + 1, start))

    def include(self, number: int, line: int, raw: str) -> None:
        if self.conditions.active is False:
            self.out.append("")  # a skipped branch: the driver would not read it either
            return
        directive = parse_include(raw)
        if isinstance(directive, str):
            raise self.fail(f"malformed #include: {directive}", number, line, None)
        found = self.resolver.find(directive.name, self.paths[number], directive.angled)
        if isinstance(found, list):
            raise self.fail(missing_message(directive.name, found), number, line, directive.column)
        path, display = found
        leaves = self.resolver.leaves_root(directive.name, path)
        if leaves is not None:
            raise self.fail(leaves, number, line, directive.column)
        key = path.resolve()
        keys = [k for k, _ in self.stack]
        if key in keys:
            start = keys.index(key)
            chain = " -> ".join([name for _, name in self.stack[start:]] + [directive.name])
            via = f" (reached from {self.files[0]})" if start else ""
            raise self.fail(
                f"#include cycle: {chain}{via}; a file cannot include itself, directly or through "
                "others: remove this #include, or move what both files need into a third one",
                number, line, directive.column)
        if key in self.included:
            self.out.append("")  # included once per stage, like #pragma once
            return
        if len(self.stack) > MAX_INCLUDE_DEPTH:
            names = [name for _, name in self.stack[1:]] + [directive.name]
            shown = names if len(names) <= 8 else [*names[:3], f"... {len(names) - 6} more ...", *names[-3:]]
            raise self.fail(
                f"#include nested more than {MAX_INCLUDE_DEPTH} deep: {self.files[0]} -> {' -> '.join(shown)}; "
                "include the files side by side from one file instead of each from the one before",
                number, line, directive.column)
        try:
            text = read_shader_text(path, "include file")
        except ShaderError as exc:
            raise self.fail(f"cannot read include file \"{directive.name}\": {exc}", number, line,
                            directive.column) from None
        child = self.add_file(display, text, path)
        self.included.add(key)
        self.stack.append((key, directive.name))
        self.out.append(self.line_directive(child, 1))
        self.emit_file(child)
        self.stack.pop()
        self.out.append(self.line_directive(number, line + 1))

    def wrapper_lines(self, paths: Sequence[Path], generated: Sequence[tuple[str, str]] = ()) -> list[str]:
        """A style's library files, then generated preludes (display name, text), as source
        strings of their own: ``#line`` and their text."""
        out: list[str] = []
        texts = [(f"shaderlab/{p.name}", read_shader_text(p, "shaderlab library file"), p) for p in paths]
        texts += [(name, text, library_dir() / name) for name, text in generated]
        for display, text, path in texts:
            number = self.add_file(display, text, path)
            self.wrappers.add(number)
            lines = text.split("\n")
            if lines[-1] == "":
                lines.pop()
            out += [self.line_directive(number, 1), *lines]
        return out


def preprocess(
    text: str,
    path: str,
    stage: str,
    default_version: str = "410",
    *,
    include_dirs: Sequence[os.PathLike[str] | str] = (),
    defines: Defines | None = None,
    root: os.PathLike[str] | str | None = None,
    style: str = "",
    hosts: bool = True,
) -> ShaderSource:
    """Prepare one shader file's text for the driver.

    A file without ``#version`` gets ``#version {default_version}`` inserted at the top, followed by
    a ``#line`` directive so the driver still numbers the file's first line 1 in source 0. A file
    with ``#version`` keeps it. ``defines`` (name -> value; booleans become 1 and 0) are inserted
    right after the ``#version``, followed by a ``#line`` that keeps the file's numbering.
    ``#include`` is expanded (see the module docstring); relative includes start at ``path``'s
    folder, then ``include_dirs``, then the library. A byte-order mark is dropped and CR LF or CR
    line endings become LF. Raises :class:`~shaderlab.shaders.IncludeError` (a ShaderError) for an
    include that is missing, unreadable or closes a cycle, or, with ``root``, that leaves that
    folder (shaderlab's own library excepted).

    ``style`` (:data:`~shaderlab.shaders._styles.STYLES`) adapts a file written for another host:
    Shadertoy's ``mainImage``, or GLSL ES 1.00 as The Book of Shaders writes it. The library files
    it wraps around the code are source strings of their own (the ones before the code numbered 1..,
    then the includes, then the ones after), so the file's lines keep their numbers (see :mod:`shaderlab.shaders._styles`).

    With ``hosts`` (the default), a stage that uses a host's names without declaring them (three.js's
    ``projectionMatrix``, GLSL Sandbox's ``surfacePosition``...) gets that host's declarations of
    them, a generated source string after the style's files (:mod:`shaderlab.shaders._hosts`);
    ``ShaderSource.hosts`` names the hosts. A file written for WebGL (no ``#version``, an ES one, or
    Shadertoy's style) gets WebGL's zero-initialised locals (:mod:`shaderlab.shaders._locals`).
    """
    _check_stage(stage)
    wrap = wrapping(style, stage) if style else None
    text = normalize_text(text)
    injected = [(name, define_text(name, value)) for name, value in (defines or {}).items()]
    source = _prepare(text, path, stage, default_version, include_dirs, injected, root, wrap, ())
    declared = version_of(blank_comments(text))
    number, profile = parse_version(declared[1] if declared is not None and declared[1] is not None
                                    else default_version)
    found = hosts_for(source) if hosts else {}
    if found:
        preludes = [(f"shaderlab/{key}_declarations.glsl", prelude_text(key, stage, names, es=profile == "es"))
                    for key, names in found.items()]
        source = _prepare(text, path, stage, default_version, include_dirs, injected, root, wrap,
                          preludes)._replace(hosts=tuple(found))
    if declared is None or profile == "es" or number == 100 or style == "shadertoy":
        # Written for WebGL, whose locals start at zero (see shaderlab.shaders._locals).
        zeroed = zero_initialise(source.text, arrays=number != 100)
        skipped = tuple((*file_place(source, at), what) for at, what in zeroed.skipped)
        source = source._replace(text=zeroed.text, webgl=True, webgl_zeroed=zeroed.zeroed, webgl_skipped=skipped)
    return source


def _prepare(text: str, path: str, stage: str, default_version: str, include_dirs: Sequence[os.PathLike[str] | str],
             injected: list[tuple[str, str]], root: os.PathLike[str] | str | None, wrap: Wrapping | None,
             preludes: Sequence[tuple[str, str]]) -> ShaderSource:
    """One pass of :func:`preprocess`, with host ``preludes`` (display name, text) after the
    style's library files."""
    inject = [f"#define {name} {value}".rstrip() for name, value in injected]
    found = version_of(blank_comments(text))
    version = found[1] if found is not None and found[1] is not None else default_version
    stride = LINE_STRIDE
    while True:  # once, unless a file turns out to have LINE_STRIDE lines or more
        walker = _Walker(stage, version, IncludeResolver(include_dirs, root), injected, stride, wrap)
        main = Path(path)
        number = walker.add_file(path, text, main)
        walker.stack.append((main.resolve(), main.name))
        walker.included.add(main.resolve())
        before = walker.wrapper_lines(wrap.before if wrap is not None else (), preludes)
        if found is None:
            walker.out.append(f"#version {default_version.strip()}")
            walker.out.extend(inject)
            walker.out.extend(before)
            walker.out.append(walker.line_directive(number, 1))
            walker.emit_file(number)
        else:
            after = [*inject, *before, walker.line_directive(number, found[0] + 1)] if inject or before else []
            walker.emit_file(number, found[0], after)
        if wrap is not None and wrap.after:
            walker.out.extend(walker.wrapper_lines(wrap.after))
        if walker.stride == stride:
            break
        stride = walker.stride
    return ShaderSource(
        text="\n".join(walker.out),
        files=tuple(walker.files),
        originals=tuple(walker.originals),
        stage=stage,
        paths=tuple(walker.paths),
        stride=walker.stride,
        line_maps=tuple(tuple(walker.line_maps.get(n, ())) for n in range(len(walker.files))),
    )


def load_source(
    path: os.PathLike[str] | str,
    stage: str | None = None,
    default_version: str = "410",
    *,
    include_dirs: Sequence[os.PathLike[str] | str] = (),
    defines: Defines | None = None,
    root: os.PathLike[str] | str | None = None,
    style: str = "",
) -> ShaderSource:
    """Read a shader file as UTF-8 and :func:`preprocess` it (``style``: see there).

    ``stage`` defaults to the one :func:`stage_for_path` reads from the extension. Raises
    :class:`~shaderlab.errors.ShaderError` naming the path when the file is missing, unreadable or
    not UTF-8, and :class:`~shaderlab.shaders.IncludeError` for an include that cannot be followed.
    """
    p = Path(path)
    if stage is None:
        stage = stage_for_path(p)
    text = read_shader_text(p)
    if not blank_comments(text).strip():  # else the driver says "0:10: syntax error, unexpected end of file"
        raise ShaderError(f"{p}: the {stage} shader file is empty; write a #version line and a void main() in it "
                          f"(start from a built-in one: shaderlab init writes copies)")
    return preprocess(text, str(p), stage, default_version, include_dirs=include_dirs, defines=defines, root=root,
                      style=style)
