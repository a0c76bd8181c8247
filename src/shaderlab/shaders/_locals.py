"""Local variables declared without a value: WebGL's zeroes, and a warning elsewhere.

WebGL zero-initialises every local variable (the browsers' ANGLE rewrites ``float acc;`` as
``float acc = 0.0;``), so GLSL Sandbox and Shadertoy code reads accumulators it never cleared;
a desktop driver leaves them undefined (Mesa: striped garbage). So:

- a file that comes from WebGL (no ``#version``, an ES ``#version``, or a Shadertoy ``mainImage``
  file) gets the same rewrite, on the tokens of the prepared text, in function bodies only:
  ``float a, b = 1.0, c[3];`` becomes ``float a = float(0), b = 1.0, c[3] = float[3](float(0),
  float(0), float(0));``. Scalars, vectors and matrices (``matN(0)`` is all zero) of every basic
  type, arrays of a literal size or of a ``#define``/``const int`` size, and structs declared in
  the stage (member by member, nested) are handled. Not handled, left as written: an array whose
  size is an expression, a struct with an array member of such a size, a declaration inside a
  ``for (...)`` header, and a type that comes from a macro; ES 1.00 (``#version 100``) arrays
  (it has no array constructors). The rewrite stays on the declaration's line, so line numbers
  hold; columns after it on that line move right.
- any other file gets a warning where a local is surely read before it is written: the first
  mention after its declaration, in the same block, in a statement that is no ``if``/``for``/
  ``while`` (so it runs on every path), reads it (an operand, ``+=``, ``++``) and is neither a
  plain ``=`` to it nor a ``.``/``[...]`` access nor an argument of a call (an ``out`` parameter
  writes). Anything less certain is not reported.
"""

from __future__ import annotations

import re
from typing import NamedTuple

from shaderlab._diagnostic import Diagnostic
from shaderlab._lazy import lazy_pattern
from shaderlab.shaders._builtins import TYPES
from shaderlab.shaders._source import ShaderSource, blank_comments, line_after_directive_is_n, version_of

__all__ = ["ZeroInit", "file_place", "uninitialised_reads", "zero_initialise"]

_TOKEN_RE = lazy_pattern(r"[A-Za-z_]\w*|\d[\w.]*|\.\d\w*|<<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|[-+*/%&|^]=|\S")
_QUALIFIERS = frozenset({"const", "highp", "mediump", "lowp", "precise"})
_CONTROL = frozenset({"if", "for", "while", "else", "do", "switch", "case", "default", "return"})
_ASSIGN = frozenset({"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^="})
_SCALAR_ZERO = {"float": "0.0", "int": "0", "uint": "0u", "bool": "false", "double": "0.0lf"}
_DEFINE_INT_RE = lazy_pattern(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)[ \t]+\(?(\d+)u?\)?[ \t]*$", re.MULTILINE)
_CONST_INT_RE = lazy_pattern(r"\bconst\s+(?:(?:highp|mediump|lowp)\s+)?u?int\s+([A-Za-z_]\w*)\s*=\s*(\d+)u?\s*;")
# How far past a declaration its first mention is looked for (tokens); past it, nothing is said.
_MAX_SCAN = 20000
_BASIC = frozenset(t for t in TYPES if t != "void" and not any(s in t for s in ("sampler", "image", "atomic")))


class _Token(NamedTuple):
    text: str
    start: int  # offset in the text
    line: int  # 1-based
    column: int  # 1-based


def _tokens(text: str) -> list[_Token]:
    """The code's tokens, comments and preprocessor lines left out."""
    out: list[_Token] = []
    code = blank_comments(text)
    offset = 0
    continued = False
    for number, line in enumerate(code.split("\n"), 1):
        directive = continued or line.lstrip().startswith("#")
        continued = directive and line.rstrip().endswith("\\")
        if not directive and line and not line.isspace():  # a file of comments is a file of blank lines here
            out += [_Token(m.group(), offset + m.start(), number, m.start() + 1) for m in _TOKEN_RE.finditer(line)]
        offset += len(line) + 1
    return out


def _structs(tokens: list[_Token]) -> dict[str, list[tuple[str, str, str]]]:
    """Struct name -> members (type, name, array size as written or "")."""
    out: dict[str, list[tuple[str, str, str]]] = {}
    i = 0
    while i < len(tokens) - 2:
        if tokens[i].text == "struct" and tokens[i + 2].text == "{":
            name, members, j = tokens[i + 1].text, [], i + 3
            while j < len(tokens) and tokens[j].text != "}":
                k = j
                while k < len(tokens) and tokens[k].text in _QUALIFIERS:
                    k += 1
                if k + 1 >= len(tokens):
                    break
                kind, k = tokens[k].text, k + 1
                while k < len(tokens) and tokens[k].text not in (";", "}"):
                    if tokens[k].text == ",":
                        k += 1
                        continue
                    member, k = tokens[k].text, k + 1
                    size = ""
                    if k < len(tokens) and tokens[k].text == "[":
                        end = _close(tokens, k)
                        size = " ".join(t.text for t in tokens[k + 1:end])
                        k = end + 1
                    members.append((kind, member, size))
                j = k + 1
            out[name] = members
            i = j
        i += 1
    return out


def _close(tokens: list[_Token], i: int) -> int:
    """The index of the bracket that closes the one at ``tokens[i]``."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    opener, closer, depth = tokens[i].text, pairs[tokens[i].text], 0
    for j in range(i, len(tokens)):
        depth += (tokens[j].text == opener) - (tokens[j].text == closer)
        if depth == 0:
            return j
    return len(tokens) - 1


class _Declarator(NamedTuple):
    type: str
    name: _Token
    size: str  # the array size as written, "" for none
    end: int  # index of the last token of the declarator's name and size
    initialised: bool
    statement: int  # index of the statement's first token
    depth: int  # brace depth of the block
    at: int  # index of the name's token


def _locals(tokens: list[_Token], types: set[str]) -> list[_Declarator]:
    """Every local declaration's declarators in function bodies, in order."""
    out: list[_Declarator] = []
    stack: list[str] = []  # "function", "block" or "other" per open brace
    paren = 0
    start = True  # at a statement's first token
    i = 0
    while i < len(tokens):
        text = tokens[i].text
        in_body = "function" in stack and stack[-1] in ("function", "block")
        if text == "{":
            kind = "other"
            if stack and stack[-1] in ("function", "block"):
                kind = "block"
            elif not stack and i > 0 and tokens[i - 1].text == ")":
                kind = "function"
            stack.append(kind)
            start = True
        elif text == "}":
            if stack:
                stack.pop()
            start = True
        elif text in "()" and len(text) == 1:
            paren += 1 if text == "(" else -1
            start = False
        elif text == ";":
            start = paren == 0
        elif start and in_body and paren == 0:
            found = _declaration(tokens, i, types, len(stack))
            out += found
            if found:
                i = found[-1].end
                start = False
                i += 1
                continue
            start = text in ("else", "do")
        else:
            start = False
        i += 1
    return out


def _declaration(tokens: list[_Token], i: int, types: set[str], depth: int) -> list[_Declarator]:
    """The declarators of a declaration statement starting at ``tokens[i]``, or none."""
    first = i
    while i < len(tokens) and tokens[i].text in _QUALIFIERS:
        i += 1
    if i + 1 >= len(tokens) or tokens[i].text not in types:
        return []
    kind = tokens[i].text
    i += 1
    type_size = ""
    if tokens[i].text == "[":
        end = _close(tokens, i)
        type_size = " ".join(t.text for t in tokens[i + 1:end])
        i = end + 1
    out: list[_Declarator] = []
    while i < len(tokens):
        name = tokens[i]
        if not (name.text[0].isalpha() or name.text[0] == "_") or name.text in types:
            return out  # a constructor call, vec3(...), not a declaration
        i += 1
        size = type_size
        while i < len(tokens) and tokens[i].text == "[":  # an array of arrays: sized "a][b", not handled
            end = _close(tokens, i)
            size = (f"{size}][" if size else "") + " ".join(t.text for t in tokens[i + 1:end])
            i = end + 1
        initialised = i < len(tokens) and tokens[i].text == "="
        out.append(_Declarator(kind, name, size, i - 1, initialised, first, depth, i - 1 if not size else
                               _name_index(tokens, i - 1)))
        depth_here = 0
        while i < len(tokens):  # to this declarator's ',' or the statement's ';'
            t = tokens[i].text
            if t in "([{" and len(t) == 1:
                depth_here += 1
            elif t in ")]}" and len(t) == 1:
                depth_here -= 1
            elif depth_here == 0 and t in (",", ";"):
                break
            i += 1
        if i >= len(tokens) or tokens[i].text == ";":
            return [replace_end(d, i - 1) if d is out[-1] else d for d in out]
        i += 1
    return out


def replace_end(d: _Declarator, end: int) -> _Declarator:
    """``d`` with the statement's last token as its end (so scanning resumes after it)."""
    return _Declarator(d.type, d.name, d.size, end, d.initialised, d.statement, d.depth, d.at)


def _name_index(tokens: list[_Token], last: int) -> int:
    """The index of a declarator's name, from the index of its last token (an array size's ']')."""
    depth = 0
    for j in range(last, -1, -1):
        if tokens[j].text == "]":
            depth += 1
        elif tokens[j].text == "[":
            depth -= 1
        elif depth == 0:
            return j
    return last


class ZeroInit(NamedTuple):
    """The rewritten text, how many locals it gave a zero, and what it left as written: (line of
    the text, ``'name' (type)``)."""

    text: str
    zeroed: int
    skipped: tuple[tuple[int, str], ...]


def zero_initialise(text: str, *, arrays: bool = True) -> ZeroInit:
    """``text`` with every local declared without a value given WebGL's zero (see the module
    docstring); ``arrays=False`` for GLSL ES 1.00, which has no array constructors."""
    tokens = _tokens(text)
    structs = _structs(tokens)
    sizes = {name: int(value) for name, value in [*_DEFINE_INT_RE.findall(text), *_CONST_INT_RE.findall(text)]}
    types = set(_BASIC) | set(structs)
    inserts: list[tuple[int, str]] = []
    skipped: list[tuple[int, str]] = []
    for d in _locals(tokens, types):
        if d.initialised:
            continue
        zero = _zero(d.type, d.size, structs, sizes, arrays, set())
        if zero is None:
            skipped.append((d.name.line, f"'{d.name.text}' ({d.type}{f'[{d.size}]' if d.size else ''})"))
            continue
        inserts.append((_after_declarator(tokens, d), f" = {zero}"))
    out = text
    for at, insertion in sorted(inserts, reverse=True):
        out = out[:at] + insertion + out[at:]
    return ZeroInit(out, len(inserts), tuple(skipped))


def _after_declarator(tokens: list[_Token], d: _Declarator) -> int:
    """The text offset just after declarator ``d``'s name and its own array size."""
    i = d.at
    last = tokens[i]
    while i + 1 < len(tokens) and tokens[i + 1].text == "[":
        i = _close(tokens, i + 1)
        last = tokens[i]
    return last.start + len(last.text)


def _zero(kind: str, size: str, structs: dict[str, list[tuple[str, str, str]]], sizes: dict[str, int],
          arrays: bool, seen: set[str]) -> str | None:
    """A GLSL expression for a zero of ``kind`` (an array of ``size`` when given), or None."""
    if size:
        count = int(size) if size.isdigit() else sizes.get(size)
        if count is None or not arrays or count > 4096:
            return None
        one = _zero(kind, "", structs, sizes, arrays, seen)
        return None if one is None else f"{kind}[{count}]({', '.join([one] * count)})"
    if kind in _SCALAR_ZERO:
        return _SCALAR_ZERO[kind]
    if kind in _BASIC:
        base = {"b": "false", "i": "0", "u": "0u", "d": "0.0lf"}.get(kind[0], "0.0")
        return f"{kind}({base})"
    if kind in structs and kind not in seen:
        parts = [_zero(t, s, structs, sizes, arrays, seen | {kind}) for t, _, s in structs[kind]]
        if any(p is None for p in parts) or not parts:
            return None
        return f"{kind}({', '.join(p for p in parts if p is not None)})"
    return None


# -- read before written --------------------------------------------------------------------------


def uninitialised_reads(source: ShaderSource) -> list[Diagnostic]:
    """Warnings for locals that are surely read before any write, in the user's files of a
    prepared stage (shaderlab's library files and generated preludes left out)."""
    found: list[Diagnostic] = []
    for number, (display, text) in enumerate(zip(source.files, source.originals, strict=True)):
        if display.startswith("shaderlab/") or display.startswith("<"):
            continue
        tokens = _tokens(text)
        types = set(_BASIC) | set(_structs(tokens))
        for d in _locals(tokens, types):
            if d.initialised:
                continue
            use = _first_use(tokens, d)
            if use is None:
                continue
            message = (f"local '{d.name.text}' (declared at line {d.name.line}) is read here before anything is written "
                       f"to it, so its value is undefined (WebGL would give it 0; desktop drivers do not): give it a "
                       f"value where it is declared, e.g. {d.type} {d.name.text} = {_zero(d.type, '', {}, {}, True, set()) or '...'};")
            found.append(Diagnostic("warning", message, display, use.line, use.column, number, message, source.stage))
    return found


def _first_use(tokens: list[_Token], d: _Declarator) -> _Token | None:
    """The first mention of ``d`` after its declaration when it is surely a read, else None."""
    statement = d.end + 1  # index of the current statement's first token
    level = 0  # braces opened since the declaration
    paren = 0
    calls: list[bool] = []  # per open '(': whether it is a call's argument list
    for i in range(d.end + 1, min(len(tokens), d.end + 1 + _MAX_SCAN)):
        t = tokens[i].text
        if t == "{":
            level += 1
            statement = i + 1
        elif t == "}":
            level -= 1
            if level < 0:
                return None  # the block ended: never used
            statement = i + 1
        elif t == ";" and paren == 0:
            statement = i + 1
        elif t == "(":
            previous = tokens[i - 1].text if i > 0 else ""
            calls.append(bool(re.fullmatch(r"[A-Za-z_]\w*", previous)) and previous not in _CONTROL
                         and previous not in TYPES)
            paren += 1
        elif t == ")":
            paren -= 1
            if calls:
                calls.pop()
        elif t == d.name.text and tokens[i - 1].text != ".":
            if level != 0 or tokens[statement].text in _CONTROL or any(calls) or any(
                    t.text in ("?", "&&", "||") for t in tokens[statement:i]):
                return None  # conditional, in a loop, or maybe an out argument: not sure
            after = tokens[i + 1].text if i + 1 < len(tokens) else ""
            if after in (".", "[") or after == "=":
                return None  # a write (or a part of one)
            return tokens[i]
    return None


_LINE_RE = lazy_pattern(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?")


def file_place(source: ShaderSource, text_line: int) -> tuple[str, int]:
    """The (display file, line) that line ``text_line`` of ``source.text`` is, by its ``#line``s."""
    found = version_of(blank_comments(source.text))
    new_rule = line_after_directive_is_n(found[1] if found is not None and found[1] is not None else "410")
    number, value, at = 0, text_line, 0
    for index, text in enumerate(source.text.split("\n")[:text_line - 1], 1):
        match = _LINE_RE.match(text)
        if match:
            value, number, at = int(match.group(1)), int(match.group(2) or number), index
    driver = value + (text_line - at - 1) + (0 if new_rule else 1) if at else text_line
    file, line = source.origin(number, driver)
    return source.files[file] if 0 <= file < len(source.files) else source.files[0], line
