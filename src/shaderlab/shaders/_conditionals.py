"""Just enough of the GLSL preprocessor to know which lines a driver will compile.

``#include`` needs it (an include inside ``#ifdef USE_FOG`` is only read when ``USE_FOG`` is
defined, and include guards work) and so do the interface checks (a ``#if 0``-ed declaration is
not part of the shader). Injected defines (``-D NAME=VALUE``) are validated and written here too.

What is understood: ``#define`` / ``#undef`` of object-like macros (function-like ones are known
to exist, their value is not), ``#if`` / ``#ifdef`` / ``#ifndef`` / ``#elif`` / ``#else`` /
``#endif`` with integer expressions in C's precedence (``defined``, ``! ~ - +``, ``* / %``,
``+ -``, ``<< >>``, comparisons, ``& ^ |``, ``&& ||``), ``__VERSION__``, ``GL_core_profile``,
``GL_compatibility_profile`` and ``GL_ES``. A condition that cannot be decided here (an
extension macro ``GL_ARB_...`` the driver may define, a function-like macro, ``__LINE__``, an
identifier that is not a macro) is *unknown*, and an unknown branch counts as taken: the text is
read, never silently dropped. The driver remains the judge of what really compiles.

Budgets, so that no saved file can blow the stack or freeze the caller: an ``#if`` expression may
nest unary operators and parentheses :data:`MAX_EXPRESSION_DEPTH` deep and expand, macros
included, to at most :data:`MAX_EXPANDED_TOKENS` tokens (a macro that doubles at each level
reaches that quickly); past either, :class:`DirectiveLimitError` says which. Nesting of the
conditionals themselves costs constant time per directive, however deep.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from shaderlab._lazy import lazy_pattern
from shaderlab.errors import ShaderError

__all__ = [
    "MAX_EXPANDED_TOKENS",
    "MAX_EXPRESSION_DEPTH",
    "ConditionStack",
    "DefineValue",
    "DirectiveLimitError",
    "define_text",
    "evaluate",
    "parse_define",
]

#: How deep ``!``, ``-``, ``~``, ``+`` and parentheses may nest in one ``#if`` (C asks for 63).
MAX_EXPRESSION_DEPTH = 256
#: How many tokens one ``#if`` may expand to, macro replacements included.
MAX_EXPANDED_TOKENS = 200_000

DefineValue = str | int | float | bool

_NAME_RE = lazy_pattern(r"^[A-Za-z_][A-Za-z0-9_]*$")
_TOKEN_RE = lazy_pattern(
    r"\s*(?:(?P<num>0[xX][0-9a-fA-F]+[uU]?|\d+[uU]?)|(?P<id>[A-Za-z_]\w*)"
    r"|(?P<op>\|\||&&|==|!=|<=|>=|<<|>>|[-+*/%<>!~&|^()]))"
)
_BINARY: dict[str, int] = {
    "||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6,
    "<": 7, ">": 7, "<=": 7, ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10,
}

class DirectiveLimitError(ShaderError):
    """A directive past one of the budgets above; the message says which and what to do."""


# A macro's replacement text; None for a function-like macro (defined, but no value to use).
Macros = dict[str, str | None]


def _check_name(name: str, where: str) -> None:
    if not _NAME_RE.match(name):
        raise ShaderError(f"{where}: '{name}' is not a macro name; use letters, digits and '_', not starting with a digit")
    if name.startswith("GL_") or "__" in name:
        raise ShaderError(
            f"{where}: macro name '{name}' is reserved by GLSL (names starting with GL_ or holding '__' "
            "belong to the implementation); pick another name"
        )


def define_text(name: str, value: DefineValue, where: str = "define") -> str:
    """The replacement text of an injected define: booleans become 1 and 0 (so ``#if NAME``
    works), numbers their GLSL literal, strings stay as written (one line)."""
    _check_name(name, where)
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ShaderError(f"{where}: {name} = {value} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        if "\n" in value or "\r" in value:
            raise ShaderError(f"{where}: the value of {name} must be one line, got {value!r}")
        return value.strip()
    raise ShaderError(f"{where}: {name} must be a string, a number or a bool, got {type(value).__name__}")


def parse_define(text: str) -> tuple[str, str]:
    """``NAME`` or ``NAME=VALUE`` as given to ``-D``; ``NAME`` alone means ``1``, as for a C compiler."""
    name, sep, value = text.partition("=")
    name = name.strip()
    where = f"-D {text}"
    if not name:
        raise ShaderError(f"{where}: write -D NAME or -D NAME=VALUE, e.g. -D USE_FOG or -D STEPS=8")
    value = value.strip() if sep else "1"
    return name, define_text(name, value, where)


class _Parser:
    """A Pratt parser over preprocessor tokens; every value is an int, or None for unknown."""

    __slots__ = ("depth", "pos", "tokens")

    def __init__(self, tokens: list[str]) -> None:
        self.tokens = tokens
        self.pos = 0
        self.depth = 0

    def peek(self) -> str | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self) -> str:
        token = self.tokens[self.pos]
        self.pos += 1
        return token

    def unary(self) -> int | None:
        token = self.take()
        if token in ("!", "~", "-", "+", "("):
            self.depth += 1
            if self.depth > MAX_EXPRESSION_DEPTH:
                raise DirectiveLimitError(
                    f"this #if nests operators or parentheses more than {MAX_EXPRESSION_DEPTH} deep; "
                    "write the condition more simply (or compute it into a macro)")
            if token == "(":
                value = self.expression(0)
                if self.take() != ")":
                    raise ValueError("missing )")
            else:
                inner = self.unary()
                value = None if inner is None else {"!": int(not inner), "~": ~inner, "-": -inner, "+": inner}[token]
            self.depth -= 1
            return value
        if token == "?":  # a name that is no macro, or one whose value is unknown
            return None
        return _number(token)

    def expression(self, floor: int) -> int | None:
        left = self.unary()
        while (op := self.peek()) in _BINARY and _BINARY[op] > floor:
            self.take()
            right = self.expression(_BINARY[op])
            left = _apply(op, left, right)
        return left


def _number(token: str) -> int:
    digits = token.rstrip("uU")
    if digits[:2].lower() == "0x":
        return int(digits, 16)
    return int(digits, 8) if len(digits) > 1 and digits[0] == "0" else int(digits)


def _apply(op: str, a: int | None, b: int | None) -> int | None:
    if op == "&&":
        return 0 if a == 0 or b == 0 else None if a is None or b is None else 1
    if op == "||":
        return 1 if (a not in (0, None)) or (b not in (0, None)) else None if a is None or b is None else 0
    if a is None or b is None:
        return None
    if op in ("/", "%"):
        if b == 0:
            return None
        quotient = abs(a) // abs(b) * (1 if (a >= 0) == (b >= 0) else -1)  # C truncates
        return quotient if op == "/" else a - b * quotient
    if op in ("<<", ">>"):
        if not 0 <= b < 64:
            return None
        return a << b if op == "<<" else a >> b
    return {
        "|": lambda: a | b, "^": lambda: a ^ b, "&": lambda: a & b, "==": lambda: int(a == b),
        "!=": lambda: int(a != b), "<": lambda: int(a < b), ">": lambda: int(a > b),
        "<=": lambda: int(a <= b), ">=": lambda: int(a >= b), "+": lambda: a + b,
        "-": lambda: a - b, "*": lambda: a * b,
    }[op]()


def _tokens(text: str) -> list[tuple[str, str]] | None:
    out: list[tuple[str, str]] = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        match = _TOKEN_RE.match(text, pos)
        if match is None or match.end() == pos:
            return None
        kind = match.lastgroup or "op"
        out.append((kind, match.group(kind)))
        pos = match.end()
    return out


def _defined(name: str, macros: Macros) -> str:
    if name in macros:
        return "1"
    # Extension macros are the driver's to define; whether it does is not known here.
    return "?" if name.startswith("GL_") else "0"


def _expand(tokens: list[tuple[str, str]], macros: Macros, depth: int = 0,
            out: list[str] | None = None) -> list[str] | None:
    """``tokens`` with ``defined`` decided and macros replaced (each in parentheses), appended to
    ``out``; None when the expression cannot be read. Past :data:`MAX_EXPANDED_TOKENS` it raises."""
    if out is None:
        out = []
    i = 0
    while i < len(tokens):
        if len(out) > MAX_EXPANDED_TOKENS:
            raise DirectiveLimitError(
                f"this #if expands to more than {MAX_EXPANDED_TOKENS} tokens (a macro that repeats "
                "another one several times, at each level, grows so); simplify the macros it uses")
        kind, value = tokens[i]
        if kind == "id" and value == "defined":
            rest = [v for _, v in tokens[i + 1:i + 4]]
            if rest[:1] == ["("] and len(rest) == 3 and rest[2] == ")":
                out.append(_defined(rest[1], macros))
                i += 4
                continue
            if rest and _NAME_RE.match(rest[0]):
                out.append(_defined(rest[0], macros))
                i += 2
                continue
            return None
        if kind == "id":
            replacement = macros.get(value)
            if replacement is None or depth > 32:
                out.append("?")
            else:
                inner = _tokens(replacement)
                mark = len(out)
                out.append("(")
                expanded = _expand(inner, macros, depth + 1, out) if inner else None
                if expanded is None:
                    del out[mark:]
                    out.append("?")
                else:
                    out.append(")")
        else:
            out.append(value)
        i += 1
    return out


def evaluate(expression: str, macros: Macros) -> bool | None:
    """The truth of an ``#if`` expression; None when it cannot be decided here.

    Raises :class:`DirectiveLimitError` for an expression past the budgets (module docstring).
    """
    tokens = _tokens(expression)
    expanded = _expand(tokens, macros) if tokens else None
    if not expanded:
        return None
    parser = _Parser(expanded)
    try:
        value = parser.expression(0)
    except (ValueError, IndexError, KeyError):
        return None
    if parser.pos != len(expanded) or value is None:
        return None
    return value != 0


class _Frame:
    __slots__ = ("branch", "outer", "seen")

    def __init__(self, branch: bool | None, seen: bool | None, outer: bool | None) -> None:
        self.branch = branch  # the current branch: taken, skipped, or unknown
        self.seen = seen  # whether an earlier branch was taken (None: perhaps)
        self.outer = outer  # whether the text around this conditional is compiled

    @property
    def active(self) -> bool | None:
        if self.outer is False or self.branch is False:
            return False
        return None if self.outer is None or self.branch is None else True


class ConditionStack:
    """Follows ``#define``, ``#undef`` and the conditionals through a stream of directives.

    Feed every directive with :meth:`directive`, in text order across all files; :attr:`active`
    says whether the lines after it are compiled (True), skipped (False) or perhaps (None).
    """

    def __init__(self, version: int, profile: str, defines: Iterable[tuple[str, str]] = ()) -> None:
        self.macros: Macros = {"__VERSION__": str(version)}
        if profile == "es":
            self.macros["GL_ES"] = "1"
        elif profile == "compatibility":
            self.macros["GL_compatibility_profile"] = "1"
        elif version >= 150:
            self.macros["GL_core_profile"] = "1"
        self.macros.update(defines)
        self._frames: list[_Frame] = []

    @property
    def active(self) -> bool | None:
        # Each frame knows the state around it, so this is constant time at any depth.
        return self._frames[-1].active if self._frames else True

    def directive(self, name: str, rest: str) -> None:
        """Apply directive ``#name rest`` (comments already blanked, continuation lines joined)."""
        rest = rest.strip()
        if name in ("if", "ifdef", "ifndef"):
            outer = self.active
            off = outer is False
            if off:
                value: bool | None = False
            elif name == "if":
                value = evaluate(rest, self.macros)
            else:
                word = rest.split()[0] if rest.split() else ""
                known = _defined(word, self.macros)
                value = None if known == "?" else (known == "1") == (name == "ifdef")
            self._frames.append(_Frame(value, value, outer))
        elif name in ("elif", "else") and self._frames:
            frame = self._frames[-1]
            if name == "else":
                value = True
            elif frame.outer is False or frame.seen is True:
                value = False  # as in C, the expression of a branch that cannot be taken is not read
            else:
                value = evaluate(rest, self.macros)
            if frame.seen is True or value is False:
                branch: bool | None = False
            elif frame.seen is None or value is None:
                branch = None
            else:
                branch = True
            frame.branch = branch
            if branch is True:
                frame.seen = True
            elif branch is None and frame.seen is False:
                frame.seen = None
        elif name == "endif" and self._frames:
            self._frames.pop()
        elif name == "define" and self.active is not False:
            match = re.match(r"([A-Za-z_]\w*)(\()?\s*(.*)$", rest)
            if match:
                self.macros[match.group(1)] = None if match.group(2) else match.group(3).strip()
        elif name == "undef" and self.active is not False:
            self.macros.pop(rest.split()[0] if rest.split() else "", None)
