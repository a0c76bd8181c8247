"""Every name a prepared stage declares: functions, variables (global, local, parameters, block
members and instances), struct types and macros, for the did-you-mean of an undeclared name.

Read from the text the driver gets (includes expanded, defines inserted), with comments,
directives and branches the preprocessor skips blanked as :mod:`shaderlab.shaders._declarations`
does. A name is declared where it follows a type (built-in or a ``struct`` of the stage), its
array size aside, or follows a comma in such a declaration: ``float a = 1.0, b;``. A name followed
by ``(`` there is a function. Scopes are not tracked: a local of one function counts for every
function, which at worst leaves a suggestion out (a name that exists is never suggested for
itself). Macros are names too: ``#define SCALE 2.0`` declares ``SCALE``.
"""

from __future__ import annotations

import re
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern
from shaderlab.shaders._builtins import KEYWORDS, TYPES
from shaderlab.shaders._declarations import _code_lines, declarations
from shaderlab.shaders._source import ShaderSource, blank_comments

__all__ = ["DeclaredNames", "declared_names"]

_TOKEN_RE = lazy_pattern(r"[A-Za-z_]\w*|\d[\w.]*|\S")
_NAME_RE = lazy_pattern(r"[A-Za-z_]\w*")
_DEFINE_RE = lazy_pattern(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)", re.MULTILINE)
_NOT_NAMES = frozenset(KEYWORDS) | frozenset(TYPES)
_OPEN, _CLOSE = "([{", ")]}"


class DeclaredNames(NamedTuple):
    """What a stage declares: ``functions`` (and struct types, both called like functions) and
    ``variables`` (and macros)."""

    functions: frozenset[str]
    variables: frozenset[str]


def _is_name(token: str) -> bool:
    return _NAME_RE.fullmatch(token) is not None and token not in _NOT_NAMES


def _skip_arrays(tokens: list[str], i: int) -> int:
    """The index after any ``[...]`` that start at ``tokens[i]``."""
    while i < len(tokens) and tokens[i] == "[":
        depth = 0
        while i < len(tokens):
            depth += (tokens[i] == "[") - (tokens[i] == "]")
            i += 1
            if depth == 0:
                break
    return i


def _more_declarators(tokens: list[str], i: int, types: set[str]) -> list[str]:
    """Names after commas of the declaration that goes on at ``tokens[i]`` (``= 1.0, b[2], c;``),
    up to its ``;`` or the bracket that closes around it (a parameter list ends there)."""
    found: list[str] = []
    depth = 0
    while i < len(tokens):
        token = tokens[i]
        if token in _OPEN:
            depth += 1
        elif token in _CLOSE:
            depth -= 1
            if depth < 0:
                break
        elif depth == 0 and token in (";", "{"):
            break
        elif depth == 0 and token == ",":
            following = tokens[i + 1] if i + 1 < len(tokens) else ""
            if following in types or not _is_name(following):
                break  # the next parameter, with its own type
            found.append(following)
        i += 1
    return found


def declared_names(source: ShaderSource) -> DeclaredNames:
    """The names ``source`` (a prepared stage, :func:`~shaderlab.shaders.load_source`) declares."""
    tokens = [m.group() for line in _code_lines(source) for m in _TOKEN_RE.finditer(line)]
    structs = {tokens[i + 1] for i, t in enumerate(tokens[:-1]) if t == "struct" and _is_name(tokens[i + 1])}
    types = set(TYPES) | structs
    functions: set[str] = set(structs)
    variables: set[str] = set(_DEFINE_RE.findall(blank_comments(source.text)))
    for i, token in enumerate(tokens):
        if token not in types or (i > 0 and tokens[i - 1] == "."):
            continue
        j = _skip_arrays(tokens, i + 1)
        if j >= len(tokens) or not _is_name(tokens[j]):
            continue  # a constructor call, vec3(...), or a cast
        if j + 1 < len(tokens) and tokens[j + 1] == "(":
            functions.add(tokens[j])
        else:
            variables.add(tokens[j])
            variables.update(_more_declarators(tokens, j + 1, types))
    stage = declarations(source)
    variables.update(d.name for d in stage.variables)
    for block in stage.blocks:
        variables.update(m.name for m in block.members)
        if block.instance is not None:
            variables.add(block.instance)
    return DeclaredNames(frozenset(functions), frozenset(variables))
