"""Global ``in``, ``out`` and ``uniform`` declarations of a prepared stage, each with its file and line.

Read from the text the driver gets (includes expanded, defines inserted), so a declaration in an
included file is found there. Lines in a branch the preprocessor skips are left out, as far as
:mod:`shaderlab.shaders._conditionals` can tell; macros are not expanded inside declarations
(``out VEC3 x;`` with ``#define VEC3 vec3`` has the type ``VEC3``). Declarations inside functions
are not global and are never looked at.

Forms understood: ``[layout(...)] [qualifiers] in|out|uniform|varying TYPE name[N] [= init], ...;``
(and ``TYPE[N] name``) and interface blocks ``in|out|uniform NAME { members } [instance[N]];``.
"""

from __future__ import annotations

import bisect
import functools
import re
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern
from shaderlab.shaders._conditionals import ConditionStack, DirectiveLimitError
from shaderlab.shaders._source import (
    ShaderSource,
    blank_comments,
    line_after_directive_is_n,
    parse_version,
    version_of,
)

__all__ = ["Declaration", "InterfaceBlock", "StageDeclarations", "declarations"]

_TOKEN_RE = lazy_pattern(r"[A-Za-z_]\w*|\d[\w.]*|\S")
_DIRECTIVE_RE = lazy_pattern(r"^[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)$")
_LINE_RE = lazy_pattern(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?", re.MULTILINE)
_STORAGE = ("in", "out", "uniform", "varying", "buffer", "attribute")
_QUALIFIERS = frozenset({
    "const", "inout", "shared", "centroid", "sample", "patch", "flat", "smooth", "noperspective",
    "invariant", "precise", "highp", "mediump", "lowp", "coherent", "volatile", "restrict",
    "readonly", "writeonly", *_STORAGE,
})


class Declaration(NamedTuple):
    """One declared variable (or block member): ``storage`` is ``in``, ``out`` or ``uniform``
    (``varying`` is read as ``out`` in a vertex and ``in`` in a fragment shader), ``type`` the
    type as written with any array size (``vec3[2]``), ``location`` its ``layout(location = N)``.
    ``file``/``line``/``column`` (1-based) say where the name is; ``source`` is the file's number.
    """

    storage: str
    type: str
    name: str
    location: int | None
    file: str | None
    line: int | None
    column: int | None
    source: int | None
    has_initializer: bool = False
    block: str | None = None

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}" if self.file is not None else "<unknown place>"


class InterfaceBlock(NamedTuple):
    """An interface block ``storage NAME { members } instance;``; the place is the block name's."""

    storage: str
    name: str
    instance: str | None
    members: tuple[Declaration, ...]
    file: str | None
    line: int | None
    column: int | None
    source: int | None

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}" if self.file is not None else "<unknown place>"


class StageDeclarations(NamedTuple):
    """Every global declaration of one stage, in text order."""

    stage: str
    variables: tuple[Declaration, ...]
    blocks: tuple[InterfaceBlock, ...]

    def named(self, storage: str) -> list[Declaration]:
        return [d for d in self.variables if d.storage == storage]

    def blocks_of(self, storage: str) -> list[InterfaceBlock]:
        return [b for b in self.blocks if b.storage == storage]


class _Token(NamedTuple):
    text: str
    row: int  # line of the prepared text, 0-based
    column: int  # 1-based


class _Origins:
    """(file number, file line) of a line of ``source.text``; None for a ``#line`` line.

    Only the ``#line`` directives are found (one regex pass over the text), and a line is placed by
    a bisection among them: a declaration's line is asked for, not every line of a 10 MB file."""

    def __init__(self, source: ShaderSource) -> None:
        self.source = source
        found = version_of(blank_comments(source.text))
        new_rule = line_after_directive_is_n(found[1]) if found is not None and found[1] is not None else True
        self.at: list[int] = []  # the 0-based line of each #line directive
        self.marks: list[tuple[int, int]] = []  # the (number, line) the line after it has
        number, index, offset = 0, 0, 0
        for match in _LINE_RE.finditer(source.text):
            index += source.text.count("\n", offset, match.start())
            offset = match.start()
            number = int(match.group(2)) if match.group(2) else number
            self.at.append(index)
            self.marks.append((number, int(match.group(1)) + (0 if new_rule else 1)))

    def __call__(self, index: int) -> tuple[int, int] | None:
        k = bisect.bisect_right(self.at, index) - 1
        if k < 0:
            return self.source.origin(0, index + 1)
        if self.at[k] == index:
            return None
        number, line = self.marks[k]
        return self.source.origin(number, line + index - self.at[k] - 1)


def _code_lines(source: ShaderSource) -> list[str]:
    """The prepared text's lines with comments, directives and skipped branches blanked."""
    code = blank_comments(source.text).split("\n")
    found = version_of("\n".join(code))
    version, profile = (410, "")
    if found is not None and found[1] is not None:
        version, profile = parse_version(found[1])
    conditions = ConditionStack(version, profile)
    out: list[str] = []
    i = 0
    while i < len(code):
        match = _DIRECTIVE_RE.match(code[i]) if "#" in code[i] else None
        if match is None:
            out.append(code[i] if conditions.active is not False else "")
            i += 1
            continue
        rest = match.group(2)
        out.append("")
        while rest.rstrip().endswith("\\") and i + 1 < len(code):
            i += 1
            rest = rest.rstrip()[:-1] + " " + code[i]
            out.append("")
        try:
            conditions.directive(match.group(1) or "", rest)
        except DirectiveLimitError:
            pass  # the preprocessor reported it first; the branch counts as unknown here
        i += 1
    return out


def _tokens(lines: list[str]) -> list[_Token]:
    # Blank lines skipped before the regex: a file of comments is a file of blank lines here.
    return [_Token(m.group(), i, m.start() + 1) for i, text in enumerate(lines) if text and not text.isspace()
            for m in _TOKEN_RE.finditer(text)]


def _statements(tokens: list[_Token]) -> list[list[_Token]]:
    """Global statements: token runs ending in ``;`` at depth 0. Function bodies are skipped."""
    out: list[list[_Token]] = []
    current: list[_Token] = []
    depth = 0
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if depth == 0 and token.text == "{" and current and current[-1].text == ")":
            level = 0  # a function definition: skip its body
            while i < len(tokens):
                level += {"{": 1, "}": -1}.get(tokens[i].text, 0)
                i += 1
                if level == 0:
                    break
            current = []
            continue
        if token.text in "({[":
            depth += 1
        elif token.text in ")}]":
            depth = max(depth - 1, 0)
        if depth == 0 and token.text == ";":
            if current:
                out.append(current)
            current = []
        else:
            current.append(token)
        i += 1
    return out


def _split(tokens: list[_Token], separator: str) -> list[list[_Token]]:
    """``tokens`` split at ``separator`` outside brackets."""
    parts: list[list[_Token]] = [[]]
    depth = 0
    for token in tokens:
        if token.text in "({[":
            depth += 1
        elif token.text in ")}]":
            depth -= 1
        if depth == 0 and token.text == separator:
            parts.append([])
        else:
            parts[-1].append(token)
    return [p for p in parts if p]


def _array(tokens: list[_Token], start: int) -> tuple[str, int]:
    """Array dimensions written from ``tokens[start]`` (``[2][3]``) and the index after them."""
    text = ""
    i = start
    while i < len(tokens) and tokens[i].text == "[":
        depth = 0
        while i < len(tokens):
            text += tokens[i].text
            depth += {"[": 1, "]": -1}.get(tokens[i].text, 0)
            i += 1
            if depth == 0:
                break
    return text, i


def _qualifiers(tokens: list[_Token]) -> tuple[set[str], int | None, int]:
    """Qualifier words, the layout location, and the index of the first token after them."""
    words: set[str] = set()
    location: int | None = None
    i = 0
    while i < len(tokens):
        text = tokens[i].text
        if text == "layout" and i + 1 < len(tokens) and tokens[i + 1].text == "(":
            end = i + 1
            depth = 0
            while end < len(tokens):
                depth += {"(": 1, ")": -1}.get(tokens[end].text, 0)
                if depth == 0:
                    break
                end += 1
            inner = [t.text for t in tokens[i + 2:end]]
            for k, word in enumerate(inner):
                if word == "location" and k + 2 < len(inner) and inner[k + 1] == "=" and inner[k + 2].isdigit():
                    location = int(inner[k + 2])
            i = end + 1
        elif text in _QUALIFIERS:
            words.add(text)
            i += 1
        else:
            break
    return words, location, i


class _Reader:
    def __init__(self, source: ShaderSource) -> None:
        self.source = source
        self.origins = _Origins(source)

    def place(self, token: _Token) -> tuple[str | None, int | None, int | None, int | None]:
        origin = self.origins(token.row)
        if origin is None:
            return None, None, None, None
        number, line = origin
        file = self.source.files[number] if 0 <= number < len(self.source.files) else None
        return file, line, token.column, number

    def variables(self, storage: str, tokens: list[_Token], location: int | None,
                  block: str | None = None) -> list[Declaration]:
        """Declarators of ``TYPE a[N] = x, b`` (``tokens`` start at the type)."""
        if not tokens or not re.match(r"[A-Za-z_]", tokens[0].text):
            return []
        type_array, i = _array(tokens, 1)
        base = tokens[0].text + type_array
        out: list[Declaration] = []
        for part in _split(tokens[i:], ","):
            if not re.match(r"[A-Za-z_]", part[0].text):
                continue
            array, end = _array(part, 1)
            initial = end < len(part) and part[end].text == "="
            out.append(Declaration(storage, base + array, part[0].text, location, *self.place(part[0]),
                                   has_initializer=initial, block=block))
        return out

    def statement(self, tokens: list[_Token]) -> tuple[list[Declaration], InterfaceBlock | None]:
        words, location, i = _qualifiers(tokens)
        storage = next((s for s in _STORAGE if s in words), None)
        if storage is None or storage in ("attribute", "buffer"):
            return [], None
        if storage == "varying":
            storage = "out" if self.source.stage == "vertex" else "in"
        rest = tokens[i:]
        if len(rest) >= 2 and rest[1].text == "{":
            close = next((k for k in range(len(rest) - 1, 1, -1) if rest[k].text == "}"), None)
            if close is None:
                return [], None
            members: list[Declaration] = []
            for member in _split(rest[2:close], ";"):
                _, member_location, j = _qualifiers(member)
                members.extend(self.variables(storage, member[j:], member_location, rest[0].text))
            after = rest[close + 1:]
            instance = after[0].text if after and re.match(r"[A-Za-z_]", after[0].text) else None
            return [], InterfaceBlock(storage, rest[0].text, instance, tuple(members), *self.place(rest[0]))
        return self.variables(storage, rest, location), None


@functools.lru_cache(maxsize=128)
def declarations(source: ShaderSource) -> StageDeclarations:
    """The global declarations of a prepared stage (:func:`~shaderlab.shaders.load_source`).

    Kept by source (a frozen value; the result is too): binding a program, checking its interface
    and its uniforms each ask for the same stages, and parsing is most of what they cost."""
    reader = _Reader(source)
    variables: list[Declaration] = []
    blocks: list[InterfaceBlock] = []
    for statement in _statements(_tokens(_code_lines(source))):
        found, block = reader.statement(statement)
        variables.extend(found)
        if block is not None:
            blocks.append(block)
    return StageDeclarations(source.stage, tuple(variables), tuple(blocks))
