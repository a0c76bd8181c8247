"""Hints read from the compiler's own words: where a missing ``;`` is, which name was meant.

Two kinds, for every driver format :mod:`shaderlab.shaders._diagnostics` parses; each keeps the
driver's message and adds a :class:`~shaderlab._diagnostic.Hint`:

* **A syntax error at a line's first token** after a line that does not end a statement: drivers
  report a missing ``;`` where the next token starts, on the next line. When the previous
  non-blank, non-comment line of the same file does not end in ``;``, ``{``, ``}``, ``,`` or
  ``(`` and is no preprocessor line, the hint points at that line's end: ``missing ';' at the end
  of line 6?``. Which token the error is at comes from the column (Mesa; glslang with columns),
  else from the token the message quotes (NVIDIA ``at token "vec3"``, AMD ``"vec3" parse error``,
  Apple ``'vec3' : syntax error``), else from the token's kind (glslang ``unexpected VEC3``);
  without any of these no hint is given. The parser's token names in the message
  (``unexpected BASIC_TYPE_TOK``) get words beside them: ``BASIC_TYPE_TOK (a type name)``.
* **An undeclared name** (Mesa ``'x' undeclared``, ``no function with name 'x'``; NVIDIA
  ``undefined variable "x"``, ``unable to find compatible overloaded function "x(vec3)"``; AMD
  ``Undeclared identifier: x``, ``No matching overloaded function found: x``; glslang and Apple
  ``'x' : undeclared identifier``, ``'x' : no matching overloaded function found``, ``Use of
  undeclared identifier 'x'``) gets ``did you mean 'normalize'?``: the closest name by
  :func:`difflib.get_close_matches` (cutoff 0.75) among GLSL 4.10's built-ins
  (:mod:`shaderlab.shaders._builtins`) and the names the stage declares
  (:mod:`shaderlab.shaders._names`). A name followed by ``(`` on its line is matched against
  functions and types, any other against variables. A name that exists (a built-in called with
  the wrong arguments) gets no hint, and no name is suggested for itself. The first
  :data:`MAX_LOOKUPS` different names of a log are looked up (each a pass over every name the
  stage declares); a log of thousands of undeclared names is fixed from its first ones.
  A name that a host declares (three.js's ``position``, GLSL Sandbox's ``mouse``: see
  :mod:`shaderlab.shaders._hosts`) gets, instead, which host declares it and what makes shaderlab
  add that host's declarations.
"""

from __future__ import annotations

import re

from shaderlab._close import close_matches
from shaderlab._diagnostic import Diagnostic, Hint
from shaderlab.shaders._builtins import FUNCTIONS, KEYWORDS, TYPES, VARIABLES
from shaderlab.shaders._hosts import host_hint
from shaderlab.shaders._names import declared_names
from shaderlab.shaders._source import ShaderSource, blank_comments

__all__ = ["add_hints"]

#: How close a name must be to be suggested (:func:`difflib.get_close_matches`' ratio).
CUTOFF = 0.75
#: Different undeclared names looked up per log.
MAX_LOOKUPS = 10

_SYNTAX_RE = re.compile(r"\b(?:syntax|parse) error\b", re.IGNORECASE)
# The token the message quotes, per driver: NVIDIA, AMD, then Apple/older glslang (a non-empty
# token before " : "; today's glslang writes '' there and names the token's kind instead).
_QUOTED_RE = (
    re.compile(r"\bat token \"(?P<tok>[^\"]+)\""),
    re.compile(r"\bsyntax error: [\"'](?P<tok>[^\"']+)[\"'] parse error", re.IGNORECASE),
    re.compile(r"^(?:glslang: )?'(?P<tok>[^']+)' : ", re.IGNORECASE),
)
_UNEXPECTED_RE = re.compile(r"\bunexpected (?P<tok>'[^']+'|\$?[A-Za-z_]\w*)")
_CODE_TOKEN_RE = re.compile(
    r"[A-Za-z_]\w*|\d[\w.]*|\.\d[\w]*|<<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|[-+*/%&|^]=|\S")
_NAME_RE = re.compile(r"[A-Za-z_]\w*")
_TOKEN_NAME_RE = re.compile(r"\"[^\"]*\"|'[^']*'|`[^']*'|\b(?P<name>[A-Z][A-Z0-9_]*[A-Z0-9])\b")
_NUMBER_RE = re.compile(r"\d[\w.]*|\.\d\w*")

# Parser token names (Mesa's glsl_parser.yy, glslang's glslang.y) -> what a student reads, and
# what the token is in the source: a literal, or one of <type>, <name>, <number>.
_TOKENS: dict[str, tuple[str, str]] = {
    "BASIC_TYPE_TOK": ("a type name", "<type>"),
    "TYPE_IDENTIFIER": ("a struct type name", "<name>"),
    "TYPE_NAME": ("a struct type name", "<name>"),
    "IDENTIFIER": ("a name", "<name>"),
    "NEW_IDENTIFIER": ("a name", "<name>"),
    "FIELD_SELECTION": ("a field name", "<name>"),
    "FLOATCONSTANT": ("a number", "<number>"),
    "DOUBLECONSTANT": ("a number", "<number>"),
    "INTCONSTANT": ("a whole number", "<number>"),
    "UINTCONSTANT": ("a whole number", "<number>"),
    "INT64CONSTANT": ("a whole number", "<number>"),
    "UINT64CONSTANT": ("a whole number", "<number>"),
    "BOOLCONSTANT": ("true or false", "<bool>"),
    "VERSION_TOK": ("'#version'", "#"),
    "EXTENSION": ("'#extension'", "#"),
    "DOT_TOK": ("'.'", "."),
    "INC_OP": ("'++'", "++"), "DEC_OP": ("'--'", "--"),
    "LEFT_OP": ("'<<'", "<<"), "RIGHT_OP": ("'>>'", ">>"),
    "LE_OP": ("'<='", "<="), "GE_OP": ("'>='", ">="), "EQ_OP": ("'=='", "=="), "NE_OP": ("'!='", "!="),
    "AND_OP": ("'&&'", "&&"), "OR_OP": ("'||'", "||"), "XOR_OP": ("'^^'", "^^"),
    "MUL_ASSIGN": ("'*='", "*="), "DIV_ASSIGN": ("'/='", "/="), "ADD_ASSIGN": ("'+='", "+="),
    "SUB_ASSIGN": ("'-='", "-="), "MOD_ASSIGN": ("'%='", "%="), "LEFT_ASSIGN": ("'<<='", "<<="),
    "RIGHT_ASSIGN": ("'>>='", ">>="), "AND_ASSIGN": ("'&='", "&="), "XOR_ASSIGN": ("'^='", "^="),
    "OR_ASSIGN": ("'|='", "|="),
    # glslang names its punctuation
    "LEFT_PAREN": ("'('", "("), "RIGHT_PAREN": ("')'", ")"), "LEFT_BRACKET": ("'['", "["),
    "RIGHT_BRACKET": ("']'", "]"), "LEFT_BRACE": ("'{'", "{"), "RIGHT_BRACE": ("'}'", "}"),
    "DOT": ("'.'", "."), "COMMA": ("','", ","), "COLON": ("':'", ":"), "EQUAL": ("'='", "="),
    "SEMICOLON": ("';'", ";"), "BANG": ("'!'", "!"), "DASH": ("'-'", "-"), "TILDE": ("'~'", "~"),
    "PLUS": ("'+'", "+"), "STAR": ("'*'", "*"), "SLASH": ("'/'", "/"), "PERCENT": ("'%'", "%"),
    "LEFT_ANGLE": ("'<'", "<"), "RIGHT_ANGLE": ("'>'", ">"), "VERTICAL_BAR": ("'|'", "|"),
    "CARET": ("'^'", "^"), "AMPERSAND": ("'&'", "&"), "QUESTION": ("'?'", "?"),
}
# Keyword tokens are the keyword in capitals, Mesa's sometimes with _TOK (VOID_TOK, IN_TOK).
_UPPER_WORDS = {word.upper(): word for word in (*TYPES, *KEYWORDS)}


def _token(name: str) -> tuple[str, str] | None:
    """(words, what it is in the source) for a parser token name; None for one not known."""
    if name in _TOKENS:
        return _TOKENS[name]
    word = _UPPER_WORDS.get(name.removesuffix("_TOK"))
    if word is None:
        return None
    return (f"the type name '{word}'" if word in TYPES else f"the keyword '{word}'"), word


def _with_words(message: str) -> str:
    """Token names after ``unexpected`` (and in the ``expecting`` list) followed by words."""
    start = message.find("unexpected ")
    if start < 0:
        return message

    def words(match: re.Match[str]) -> str:
        known = None if match.group("name") is None else _token(match.group("name"))
        return f"{match.group()} ({known[0]})" if known is not None else match.group()

    # Quoted text (NVIDIA's ``at token "MAX"``) is the source's, never a token name.
    return message[:start] + _TOKEN_NAME_RE.sub(words, message[start:])


def _is_kind(kind: str, text: str) -> bool:
    """Whether source token ``text`` is a token of parser kind ``kind`` (``'}'``, ``VEC3``)."""
    if kind.startswith("'"):
        return kind[1:-1] == text
    known = _token(kind)
    if known is None:
        return False
    what = known[1]
    if what == "<type>":
        return text in TYPES
    if what == "<name>":
        return _NAME_RE.fullmatch(text) is not None and text not in TYPES and text not in KEYWORDS
    if what == "<number>":
        return _NUMBER_RE.fullmatch(text) is not None
    if what == "<bool>":
        return text in ("true", "false")
    return what == text


def _first_token(code_line: str) -> tuple[str, int] | None:
    match = _CODE_TOKEN_RE.search(code_line)
    return (match.group(), match.start() + 1) if match else None


def _at_first_token(d: Diagnostic, code_line: str) -> bool:
    """Whether the error ``d`` is at the first token of its (comment-blanked) line."""
    first = _first_token(code_line)
    if first is None or first[0] == "#":
        return False  # a blank line, or a directive (the preprocessor's own error)
    if d.column is not None:
        return d.column == first[1]
    for pattern in _QUOTED_RE:
        match = pattern.search(d.message)
        if match:
            return match.group("tok") == first[0]
    match = _UNEXPECTED_RE.search(d.message)
    return match is not None and _is_kind(match.group("tok"), first[0])


def _is_directive(code: list[str], index: int) -> bool:
    """Whether line ``index`` is a preprocessor line, or the continuation of one."""
    while index > 0 and code[index - 1].rstrip().endswith("\\"):
        index -= 1
    return code[index].lstrip().startswith("#")


def _missing_semicolon(d: Diagnostic, line: int, code: list[str]) -> Hint | None:
    """The hint for syntax error ``d`` at ``line`` of its file (the file's text: ``code``)."""
    index = line - 1
    if not 0 <= index < len(code) or not _at_first_token(d, code[index]):
        return None
    previous = index - 1
    while previous >= 0 and not code[previous].strip():
        previous -= 1
    if previous < 0:
        return None
    text = code[previous].rstrip()
    if text.endswith((";", "{", "}", ",", "(", "\\")) or _is_directive(code, previous):
        return None
    return Hint(f"missing ';' at the end of line {previous + 1}?", d.file, previous + 1, len(text) + 1, d.source)


# The undeclared name, per driver wording (see the module docstring); the first that matches wins.
_UNDECLARED_RE = (
    re.compile(r"[`']([A-Za-z_]\w*)' undeclared"),
    re.compile(r"\bno function with name '([A-Za-z_]\w*)'"),
    re.compile(r"'([A-Za-z_]\w*)' : (?:undeclared identifier|no matching overloaded function found)", re.IGNORECASE),
    re.compile(r"\buse of undeclared identifier '([A-Za-z_]\w*)'", re.IGNORECASE),
    re.compile(r"\bundefined variable \"([A-Za-z_]\w*)\""),
    re.compile(r"\bunable to find compatible overloaded function \"([A-Za-z_]\w*)\s*\("),
    re.compile(r"\b(?:undeclared identifier|no matching overloaded function found):?\s+([A-Za-z_]\w*)",
               re.IGNORECASE),
)
_BUILTIN_CALLS = frozenset(FUNCTIONS) | frozenset(TYPES)
_BUILTIN_VARIABLES = frozenset(VARIABLES)


def _undeclared(message: str) -> str | None:
    for pattern in _UNDECLARED_RE:
        match = pattern.search(message)
        if match:
            return match.group(1)
    return None


def _occurrence(text: str, name: str, column: int | None) -> tuple[int, bool] | None:
    """Where ``name`` is in line ``text`` (at ``column`` if it is there, else its first place),
    and whether a ``(`` follows it (a call); None when it is not in the line."""
    found: tuple[int, bool] | None = None
    for match in _NAME_RE.finditer(text):
        if match.group() == name:
            place = (match.start() + 1, text[match.end():].lstrip().startswith("("))
            if column is None or place[0] == column:
                return place
            found = found or place
    return found


class _Context:
    """What the hints of one log read, each worked out once: the files' comment-blanked lines,
    the names to suggest from, and the suggestion for each undeclared (name, called) pair."""

    def __init__(self, source: ShaderSource) -> None:
        self.source = source
        self._code: dict[int, list[str]] = {}
        self._pools: dict[bool | None, list[str]] = {}
        self._known: frozenset[str] = frozenset()
        self._suggestions: dict[tuple[str, bool | None], str | None] = {}

    def lines(self, number: int) -> list[str]:
        if number not in self._code:
            self._code[number] = blank_comments(self.source.originals[number]).split("\n")
        return self._code[number]

    def suggestion(self, name: str, called: bool | None) -> str | None:
        """The name meant by undeclared ``name``: a function or type when it is ``called``, a
        variable when not (either when unknown); None when it exists or nothing is close."""
        key = (name, called)
        if key not in self._suggestions:
            if len(self._suggestions) >= MAX_LOOKUPS:
                return None
            if not self._pools:
                names = declared_names(self.source)
                calls = _BUILTIN_CALLS | names.functions
                variables = _BUILTIN_VARIABLES | names.variables
                self._known = calls | variables
                self._pools = {True: sorted(calls), False: sorted(variables), None: sorted(self._known)}
            # A name that exists gets none: the trouble is elsewhere (its arguments, its scope).
            close = [] if name in self._known else close_matches(
                name, self._pools[called], n=1, cutoff=CUTOFF)
            self._suggestions[key] = close[0] if close else None
        return self._suggestions[key]


def add_hints(diagnostics: list[Diagnostic], source: ShaderSource) -> list[Diagnostic]:
    """``diagnostics`` (parsed against ``source``) with hints where the messages call for one."""
    context = _Context(source)
    return [_hinted(d, context) for d in diagnostics]


def _hinted(d: Diagnostic, context: _Context) -> Diagnostic:
    if d.severity != "error" or d.hint is not None:
        return d
    # Where in the stage's files the message is: a hint needs the file's text around it.
    number, line = d.source, d.line
    if d.file is None or number is None or not 0 <= number < len(context.source.files) or line is None:
        number = line = None
    if _SYNTAX_RE.search(d.message):
        d = d._replace(message=_with_words(d.message))
        code = None if number is None else context.lines(number)
        hint = None if code is None or line is None else _missing_semicolon(d, line, code)
        return d if hint is None else d._replace(hint=hint)
    name = _undeclared(d.message)
    if name is None:
        return d
    text = None if number is None or line is None else context.source.original_line(number, line)
    place = None if text is None else _occurrence(text, name, d.column)
    # A driver without columns: the hint points at the name.
    column = d.column if d.column is not None or place is None else place[0]
    host = host_hint(name, context.source.stage)
    if host is not None:  # a name a host declares: what was meant is that host's declaration
        return d._replace(hint=Hint(host, d.file, d.line, column, d.source))
    meant = context.suggestion(name, None if place is None else place[1])
    if meant is None:
        return d
    return d._replace(hint=Hint(f"did you mean '{meant}'?", d.file, d.line, column, d.source))
