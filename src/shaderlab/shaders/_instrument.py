"""Instrumenting a fragment shader so that it reports every variable's value at one pixel.

The program the driver runs computes the values, not shaderlab: :func:`instrument` rewrites a
prepared fragment stage so that, at the pixel whose ``gl_FragCoord.xy`` floors to the one asked
for, each watched value is appended to a stream of floats, and a window of that stream is written
to extra ``vec4`` outputs (float32 colour attachments: OpenGL 4.1 has neither storage buffers nor
images, and macOS stops at 4.1). Every other pixel writes zeros there. The colour outputs are
untouched: the instrumented program draws the same colour as the original at every pixel, bit for
bit (a test holds it to that).

What is watched, in ``main`` and every function it calls (directly or not), each at its own file
and line: a declared variable once its declaration ran (``vec3 L = ...``), an assigned one after
the statement (``c.rgb *= 2.0`` watches ``c`` whole; ``a[i] = x`` the element), ``x++``, the loop
variables of a ``for`` at the start of each iteration, a function's parameters when it is entered
and its return value, the fragment inputs as ``main`` starts, and the outputs once it returns. A branch or loop body records
that it ran; a watch that never ran is reported "not run". Each watch keeps its first :data:`CAP`
runs and counts the rest. Opaque values (samplers), doubles and arrays of unknown or large size are
listed as not watched, with the reason.

The stream, as vec4s: for each run of a watch, ``(id, 0, 0, 0)`` then its components, each
basic value in vec4s of its own (:func:`basic_width`: a float, bool or vector padded to one; an
``int`` or ``uint`` as two floats, the high and the low 16 bits, so every value is exact, two
components per vec4; a matrix one column per vec4); after ``main``, ``(-1 - id, runs, 0, 0)``
for each watch that ran more than :data:`CAP` times. Window ``first`` (the uniform
``shaderlab_debug_first``) holds stream vec4s ``first`` to ``first + window - 1`` in outputs 1
to ``window`` (:data:`~shaderlab.shaders._record.WINDOW`, fewer than the outputs: see there why;
the other outputs are zero); output 0 is ``(MAGIC, the stream's length in vec4s, 0, 0)``, so the caller draws again with
the next window until it has it all.

All the inserted code sits on existing lines (``main`` becomes ``shaderlab_debug_main``, and a
new ``main`` at the end calls it): every line keeps its number, so the line map still holds.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

from shaderlab.errors import ShaderError
from shaderlab.shaders._builtins import TYPES
from shaderlab.shaders._glsl_parse import (
    Function,
    Outline,
    Token,
    Variable,
    declaration_at,
    declarators,
    line_origins,
    match_bracket,
    outline,
    split_top,
)
from shaderlab.shaders._record import CAP, MAGIC, PREFIX, WINDOW, basic_width, is_basic, record_code
from shaderlab.shaders._source import ShaderSource, blank_comments, parse_version, version_of

__all__ = ["CAP", "MAGIC", "PIXEL", "PREFIX", "Instrumented", "Leaf", "Watch", "basic_width", "finish", "fragment_outline",
           "free_location", "instrument"]

_MAX_ARRAY = 16
#: The uniform that names the pixel recorded (window coordinates, as floor(gl_FragCoord.xy)).
PIXEL = PREFIX + "pixel"
_MAX_DRAW_BUFFERS = 8
_ASSIGN = frozenset({"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^="})
_NAME_RE = re.compile(r"[A-Za-z_]\w*")
_DEFINE_RE = re.compile(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)(\([^)]*\))?(.*)$", re.M)
_WRITES_RE = re.compile(r"(?<![=!<>])=(?!=)|\+\+|--|[-+*/%&|^]=|<<=|>>=")
_BUILTIN_OUTPUTS = {"gl_FragDepth": Variable("gl_FragDepth", "float", (), "out"),
                    "gl_Position": Variable("gl_Position", "vec4", (), "out")}


@dataclass(frozen=True)
class Leaf:
    """One basic-typed part of a watched value: ``path`` after the name (``""``, ``.colour``,
    ``[2]``) and its basic ``type``."""

    path: str
    type: str


@dataclass(frozen=True)
class Watch:
    """One place a value is recorded. ``kind``: ``value`` (a variable after it was declared or
    assigned), ``param`` (a parameter as its function is entered), ``input`` (a fragment input as ``main``
    starts: what the fragment received, interpolated), ``return``, ``output`` (a
    fragment output after ``main``), ``branch`` and ``loop`` (a body ran; no value), ``declared``
    (declared without a value) and ``unwatched`` (``note`` says why; no id in the program).
    ``number``/``line`` are the file number and line (1-based), ``column`` the 0-based column of
    the name in that line, for source order; ``function`` the enclosing function."""

    id: int
    kind: str
    name: str
    type: str
    number: int
    line: int
    column: int
    function: str
    leaves: tuple[Leaf, ...] = ()
    note: str = ""


@dataclass(frozen=True)
class Instrumented:
    """An instrumented fragment stage: ``source`` (the original's files and line map, new text),
    its ``watches`` by id, ``slots`` extra ``vec4`` outputs from ``location`` on, the pixel
    (GL window coordinates, from the bottom-left) it records at, and ``window``, the vec4s of
    the record one draw writes (in outputs 1 to ``window``)."""

    source: ShaderSource
    watches: tuple[Watch, ...]
    slots: int
    location: int
    pixel: tuple[int, int]
    window: int = WINDOW


class _Edits:
    """Text insertions (and deletions) at columns of lines, applied right to left."""

    def __init__(self) -> None:
        self.items: list[tuple[int, int, int, int, str]] = []  # line, col, seq, delete, text

    def insert(self, line: int, col: int, text: str, delete: int = 0) -> None:
        self.items.append((line, col, len(self.items), delete, text))

    def before(self, token: Token, text: str) -> None:
        self.insert(token.line, token.col, text)

    def after(self, token: Token, text: str) -> None:
        self.insert(token.line, token.end, text)

    def apply(self, text: str) -> str:
        lines = text.split("\n")
        for line, col, _, delete, inserted in sorted(self.items, reverse=True):
            s = lines[line]
            lines[line] = s[:col] + inserted + s[col + delete:]
        return "\n".join(lines)


class _Instrumenter:
    """Walks ``main`` and the functions it reaches, registering watches and editing the text.
    ``silent`` registers the watches without recording code (for ``--show``); ``at_return`` is
    code to run before each ``return`` of ``main``. ``ends`` lists every simple statement as
    (its first token, its ';')."""

    def __init__(self, source: ShaderSource, out: Outline, *, silent: bool = False, at_return: str = "") -> None:
        self.silent = silent
        self.at_return = at_return
        self.at_return_in = "main"
        self.ends: list[tuple[Token, Token, frozenset[str]]] = []  # with the names in scope after it
        self.final_scopes: dict[str, frozenset[str]] = {}  # each function's names at its end
        self.source = source
        self.out = out
        self.tokens = out.tokens
        self.origins = line_origins(source)
        self.edits = _Edits()
        self.watches: list[Watch] = []
        self.scope: dict[str, Variable] = {}
        self.function: Function | None = None
        self.user_functions = {f.name: f for f in out.functions}
        # Macros are not expanded: a statement that declares or assigns through one is said to be
        # unwatched, not skipped. name -> whether its body writes (an assignment, ++/--) or is a type.
        self.macros: dict[str, bool] = {}
        for m in _DEFINE_RE.finditer(blank_comments(source.text).replace("\\\n", " ")):
            body = m.group(3).split()
            self.macros[m.group(1)] = bool(_WRITES_RE.search(m.group(3))) or bool(body) and body[0] in (*TYPES, "const")
        found = version_of(blank_comments(source.text))
        number, profile = parse_version(found[1]) if found is not None and found[1] is not None else (410, "")
        if source.stage == "vertex":
            self.builtin_inputs = [Variable("gl_VertexID", "int"), Variable("gl_InstanceID", "int")]
        else:
            self.builtin_inputs = [Variable("gl_FragCoord", "vec4"), Variable("gl_FrontFacing", "bool")]
            if profile != "es" and number >= 150:  # gl_PrimitiveID reaches the fragment stage from GLSL 1.50
                self.builtin_inputs.append(Variable("gl_PrimitiveID", "int"))

    # -- watches ------------------------------------------------------------------------------

    def _where(self, token: Token) -> tuple[int, int]:
        origin = self.origins[token.line] if token.line < len(self.origins) else None
        return origin if origin is not None else (0, 0)

    def leaves(self, var: Variable, depth: int = 0) -> tuple[list[Leaf] | None, str]:
        """The basic parts of a value of ``var``'s type, or None and why it cannot be watched."""
        if var.array:
            size = var.array[0]
            if not size.isdigit():
                return None, f"an array of size {size or 'unknown'}" + (" (not a number shaderlab can read)" if size else "")
            if int(size) > _MAX_ARRAY:
                return None, f"an array of {size} elements (more than {_MAX_ARRAY})"
            element = replace(var, array=var.array[1:])
            inner, note = self.leaves(element, depth)
            if inner is None:
                return None, note
            return [Leaf(f"[{i}]{leaf.path}", leaf.type) for i in range(int(size)) for leaf in inner], ""
        t = var.type
        if is_basic(t):
            return [Leaf("", t)], ""
        if t in self.out.structs and depth < 4:
            found: list[Leaf] = []
            for member in self.out.structs[t]:
                inner, note = self.leaves(member, depth + 1)
                if inner is None:
                    return None, f"its member {member.name} is {note}"
                found.extend(Leaf(f".{member.name}{leaf.path}", leaf.type) for leaf in inner)
            return found, ""
        if t.startswith(("sampler", "isampler", "usampler", "image", "iimage", "uimage")):
            return None, f"a {t}: an opaque type has no value to show"
        if t.startswith(("double", "dvec", "dmat")):
            return None, f"a {t}: doubles are not watched"
        return None, f"of type {t}, which shaderlab does not know"

    def watch(self, kind: str, name: str, var: Variable | None, token: Token, expr: str | None = None) -> str:
        """Register a watch of ``var`` (None: a body marker) named ``name``; the GLSL that records it."""
        number, line = self._where(token)
        function = self.function.name if self.function is not None else "main"
        if function == PREFIX + "main":
            function = "main"
        type_text = (var.type + "".join(f"[{s}]" for s in var.array)) if var is not None else ""
        if var is None:
            leaves: list[Leaf] | None = []
            note = ""
        else:
            leaves, note = self.leaves(var)
        if leaves is None:
            self.watches.append(Watch(-1, "unwatched", name, type_text, number, line, token.col, function, note=note))
            return ""
        wid = len(self.watches)
        self.watches.append(Watch(wid, kind, name, type_text, number, line, token.col, function, tuple(leaves)))
        if self.silent:
            return ""
        expr = expr if expr is not None else name
        body = " ".join(f"{PREFIX}v({expr}{leaf.path});" for leaf in leaves)
        return f" if ({PREFIX}rec({wid})) {{ {body} }}" if body else f" {PREFIX}rec({wid});"

    def note(self, kind: str, name: str, var: Variable, token: Token, note: str) -> None:
        number, line = self._where(token)
        function = self.function.name if self.function is not None else "main"
        self.watches.append(Watch(-1, kind, name, var.type + "".join(f"[{s}]" for s in var.array), number, line,
                                  token.col, "main" if function == PREFIX + "main" else function, note=note))

    def lookup(self, name: str) -> Variable | None:
        return self.scope.get(name) or self.out.variables.get(name) or _BUILTIN_OUTPUTS.get(name)

    # -- statements ---------------------------------------------------------------------------

    def run_function(self, f: Function) -> None:
        self.function = f
        self.scope = {p.name: p for p in f.params}
        open_tok = self.tokens[f.open]
        code = ""
        if f.name == "main":
            # What the fragment received, interpolated: the inputs as main starts; then where it
            # is, which side of its triangle faces the camera, and which triangle it is.
            for var in self.out.variables.values():
                if var.storage in ("in", "varying"):
                    code += self.watch("input", var.name, var, self.tokens[f.name_at])
            for var in self.builtin_inputs:
                code += self.watch("input", var.name, var, self.tokens[f.name_at])
        else:
            code += self.watch("call", f.name, None, self.tokens[f.name_at])
            for p in f.params:
                if p.storage != "out":
                    code += self.watch("param", p.name, p, self.tokens[f.name_at])
        if code:
            self.edits.after(open_tok, code)
        self.block(f.open)
        self.final_scopes[f.name] = frozenset(self.scope)

    def block(self, i: int) -> int:
        """Walk the block opening at ``tokens[i]``; the index after its closing brace."""
        close = match_bracket(self.tokens, i)
        k = i + 1
        while k < close:
            k = self.statement(k, close)
        return close + 1

    def body(self, i: int, limit: int, prefix: str) -> int:
        """A branch or loop body at ``tokens[i]``: ``prefix`` runs first in it. A body that is one
        statement gets braces, so code can follow it."""
        toks = self.tokens
        if toks[i].text == "{":
            if prefix:
                self.edits.after(toks[i], prefix)
            return self.block(i)
        self.edits.before(toks[i], "{" + prefix + " ")
        end = self.statement(i, limit)
        self.edits.after(toks[end - 1], " }")
        return end

    def statement(self, i: int, limit: int) -> int:
        """Walk the statement at ``tokens[i]``; the index after it."""
        toks = self.tokens
        text = toks[i].text
        if text == "{":
            return self.block(i)
        if text == ";":
            return i + 1
        if text == "if":
            close = match_bracket(toks, i + 1)
            k = self.body(close + 1, limit, self.watch("branch", "if", None, toks[i]))
            if k < limit and toks[k].text == "else":
                k = self.body(k + 1, limit, self.watch("branch", "else", None, toks[k]))
            return k
        if text == "for":
            return self.for_loop(i, limit)
        if text == "while":
            close = match_bracket(toks, i + 1)
            return self.body(close + 1, limit, self.watch("loop", "while", None, toks[i]))
        if text == "do":
            k = self.body(i + 1, limit, self.watch("loop", "do", None, toks[i]))
            while k < limit and toks[k].text != ";":
                k += 1
            return k + 1
        if text == "switch":
            close = match_bracket(toks, i + 1)
            brace = close + 1
            end = match_bracket(toks, brace)
            k = brace + 1
            while k < end:
                if toks[k].text in ("case", "default"):
                    while k < end and toks[k].text != ":":
                        k += 1
                    k += 1
                    continue
                k = self.statement(k, end)
            return end + 1
        if text in ("case", "default"):  # a label outside a switch we walked: skip it
            while i < limit and toks[i].text != ":":
                i += 1
            return i + 1
        end = self._end(i, limit)
        if text == "return":
            self.return_statement(i, end)
        elif text not in ("break", "continue", "discard"):
            self.simple(i, end)
        self.ends.append((toks[i], toks[end], frozenset(self.scope)))
        return end + 1

    def _end(self, i: int, limit: int) -> int:
        toks = self.tokens
        depth = 0
        while i < limit:
            t = toks[i].text
            if t in "([{":
                depth += 1
            elif t in ")]}":
                depth -= 1
            elif t == ";" and depth == 0:
                return i
            i += 1
        raise ShaderError(f"{self.source.files[0]}: cannot read the statement at text line {toks[i - 1].line + 1} "
                          "for debugging: it has no ';' before the end of its block")

    def for_loop(self, i: int, limit: int) -> int:
        toks = self.tokens
        close = match_bracket(toks, i + 1)
        semis = [k for k in range(i + 2, close) if toks[k].text == ";"]
        prefix = ""
        init_end = semis[0] if semis else close
        if init_end > i + 2:
            found = declaration_at(self.out, i + 2, init_end)
            if found is not None:
                type_name, sizes, first = found
                for var, at, _ in declarators(toks, first, init_end, type_name, sizes):
                    self.scope[var.name] = var
                    prefix += self.watch("value", var.name, var, toks[at])
            else:
                for a, b in split_top(toks, i + 2, init_end, ","):
                    target = self._target(a, b)
                    if target is not None:
                        prefix += target
        if not prefix:
            prefix = self.watch("loop", "for", None, toks[i])
        return self.body(close + 1, limit, prefix)

    def return_statement(self, i: int, end: int) -> None:
        f = self.function
        toks = self.tokens
        if f is not None and f.name == self.at_return_in and self.at_return:
            self.edits.before(toks[i], self.at_return + " ")
        if f is None or f.name == "main" or f.return_type == "void" or end == i + 1 or self.silent:
            return
        var = Variable(PREFIX + "r", f.return_type.split("[")[0],
                       tuple(re.findall(r"\[([^\]]*)\]", f.return_type)))
        code = self.watch("return", "return", var, toks[i], PREFIX + "r")
        self.edits.before(toks[i], f"{{ {f.return_type} {PREFIX}r = ")
        self.edits.insert(toks[i].line, toks[i].col, "", delete=len("return"))
        self.edits.after(toks[end], f"{code} return {PREFIX}r; }}")

    def simple(self, i: int, end: int) -> None:
        """A declaration or an expression statement ``tokens[i:end]`` (``end`` is its ';')."""
        toks = self.tokens
        found = declaration_at(self.out, i, end)
        code = ""
        if found is not None:
            type_name, sizes, first = found
            for var, at, init in declarators(toks, first, end, type_name, sizes):
                self.scope[var.name] = var
                if init < 0:
                    self.note("declared", var.name, var, toks[at], "declared without a value")
                else:
                    code += self.watch("value", var.name, var, toks[at])
        else:
            for a, b in split_top(toks, i, end, ","):
                code += self._target(a, b) or ""
                code += self._out_arguments(a, b)
            if not code:
                self._made_by_macro(i, end)
        if code:
            self.edits.after(toks[end], code)

    def _made_by_macro(self, i: int, end: int) -> None:
        """List the statement ``tokens[i:end]``, which declares and assigns nothing shaderlab can
        see, as unwatched when a macro in it may (``DECLARE(x);``, ``VEC3 n = ...;``)."""
        toks = self.tokens
        names = [k for k in range(i, end) if toks[k].text in self.macros]
        if not names:
            return
        first = names[0]
        writes = self.macros[toks[first].text] or (first == i and any(toks[k].text in _ASSIGN for k in range(i, end)))
        if not writes:
            return
        line = self.source.text.split("\n")[toks[i].line]
        label = line[toks[i].col:toks[end].col].strip() if toks[end].line == toks[i].line else toks[i].text
        self.note("unwatched", label if len(label) <= 40 else label[:37] + "...", Variable(label, ""), toks[i],
                  f"made by a macro ({toks[first].text}), which shaderlab does not expand")

    def _target(self, a: int, b: int) -> str | None:
        """The watch of what the expression ``tokens[a:b]`` assigns (``x = ...``, ``x.y += ...``,
        ``x++``, ``--x``); None when it assigns nothing."""
        toks = self.tokens
        depth = 0
        op = -1
        for k in range(a, b):
            t = toks[k].text
            if t in "([{":
                depth += 1
            elif t in ")]}":
                depth -= 1
            elif depth == 0 and t in _ASSIGN:
                op = k
                break
        if op < 0:
            if b - a >= 2 and toks[a].text in ("++", "--"):
                root = a + 1
            elif b - a >= 2 and toks[b - 1].text in ("++", "--"):
                root = a
            else:
                return None
        else:
            root = a
        # x = y = 0.5 assigns y too (the right-hand side is an assignment of its own).
        chained = (self._target(op + 1, b) or "") if op >= 0 else ""
        name = toks[root].text
        var = self.lookup(name) if _NAME_RE.fullmatch(name) else None
        if var is None:
            return chained or None
        if var.array and root + 1 < b and toks[root + 1].text == "[":
            close = match_bracket(toks, root + 1)
            index = toks[root + 2:close]
            if len(index) == 1 and (index[0].text.isdigit() or index[0].text in self.scope):
                element = replace(var, array=var.array[1:])
                label = f"{name}[{index[0].text}]"
                return self.watch("value", label, element, toks[root], label) + chained
        members = self.out.structs.get(var.type) if not var.array else None
        if members and root + 2 < b and toks[root + 1].text == "." and toks[root + 2].text in {m.name for m in members}:
            # One member assigned (vs_out.normal = ...): the others may have no value yet.
            member = next(m for m in members if m.name == toks[root + 2].text)
            label = f"{name}.{member.name}"
            return self.watch("value", label, member, toks[root], label) + chained
        return self.watch("value", name, var, toks[root]) + chained

    def _out_arguments(self, a: int, b: int) -> str:
        """Watches of the variables a call ``f(x, y)`` passes to ``out``/``inout`` parameters."""
        toks = self.tokens
        if b - a < 3 or toks[a + 1].text != "(" or toks[a].text not in self.user_functions:
            return ""
        f = self.user_functions[toks[a].text]
        close = match_bracket(toks, a + 1)
        code = ""
        for param, (x, y) in zip(f.params, split_top(toks, a + 2, close, ",")):
            if param.storage in ("out", "inout") and y == x + 1:
                var = self.lookup(toks[x].text)
                if var is not None:
                    code += self.watch("value", toks[x].text, var, toks[x])
        return code


def fragment_outline(source: ShaderSource, stage: str = "fragment") -> tuple[Outline, list[Function]]:
    """The outline of a ``stage`` stage and its ``main`` definitions; ShaderError if it has none."""
    if source.stage != stage:
        raise ShaderError(f"{source.files[0]}: only a {stage} shader can be debugged this way, not a {source.stage} shader")
    out = outline(source)
    mains = [f for f in out.functions if f.name == "main"]
    if not mains:
        raise ShaderError(f"{source.files[0]}: the {stage} shader has no main() to debug")
    return out, mains


def free_location(ins: _Instrumenter, needed: int, max_draw_buffers: int) -> int:
    """The first colour location after the stage's own outputs (a lone output without a location
    is given location 0, which it has anyway, so the driver cannot move it once others exist).
    Raises ShaderError when fewer than ``needed`` draw buffers are left."""
    toks = ins.tokens
    outputs = ins.out.outputs
    explicit: list[int] = []
    for var, start in outputs:
        k = start
        while k < len(toks) and toks[k].text != var.name:
            if toks[k].text == "location" and k + 2 < len(toks) and toks[k + 2].text.isdigit():
                explicit.append(int(toks[k + 2].text))
            k += 1
    if len(outputs) == 1 and not explicit:
        ins.edits.before(toks[outputs[0][1]], "layout(location = 0) ")
        explicit = [0]
    location = max([len(outputs), *(e + 1 for e in explicit)])
    if max_draw_buffers - location < needed:
        raise ShaderError(f"{ins.source.files[0]}: the fragment shader writes {location} colour outputs; the debugger "
                          f"needs {needed} more of the driver's {max_draw_buffers} draw buffers for its values")
    return location


def instrument(source: ShaderSource, pixel: tuple[int, int], *, max_draw_buffers: int = _MAX_DRAW_BUFFERS) -> Instrumented:
    """``source`` (a prepared fragment stage) rewritten to record its values at ``pixel`` (window
    coordinates, x from the left and y from the bottom, as ``gl_FragCoord``), which the caller
    sets in the uniform :data:`PIXEL` (``Instrumented.pixel`` keeps it). Raises ShaderError
    when it cannot be: no ``main``, or no colour attachment left for the values."""
    out, mains = fragment_outline(source)
    ins = _Instrumenter(source, out)
    for f in out.reachable("main"):
        ins.run_function(f)
    location = free_location(ins, 1, max_draw_buffers)
    slots = max_draw_buffers - location
    outs = " ".join(f"layout(location = {location + s}) out highp vec4 {PREFIX}out{s};" for s in range(slots))
    # The pixel is a uniform (PIXEL), not written into the text: the text is then the same for
    # every pixel, and the driver's shader cache compiles it once.
    outs += f" uniform highp vec2 {PIXEL};"
    here = f"all(equal(floor(gl_FragCoord.xy), {PIXEL}))"
    text = finish(ins, mains[0], [var for var, _ in out.outputs], slots, outs, here)
    return Instrumented(source._replace(text=text), tuple(ins.watches), slots, location, pixel, min(WINDOW, slots - 1))


def finish(ins: _Instrumenter, main: Function, outputs: list[Variable], slots: int, declarations: str,
           here: str) -> str:
    """The instrumented text: ``main`` renamed, the helpers and ``declarations`` (of the
    ``slots`` outputs ``PREFIX outK``) before the first function, and a new ``main`` at the end
    that records where ``here`` holds, watches ``outputs`` after the user's main and writes the
    window."""
    out = ins.out
    toks = out.tokens
    ins.function = main
    after = ""
    for var in outputs:
        after += ins.watch("output", var.name, var, toks[main.name_at])
    ins.edits.insert(toks[main.name_at].line, toks[main.name_at].col, PREFIX + "main", delete=len("main"))
    count = max(len(ins.watches), 1)
    first_function = min(out.functions, key=lambda f: f.start)
    ins.edits.before(toks[first_function.start], record_code(count, slots))
    ins.edits.before(toks[first_function.start], declarations + " ")
    copy = " ".join(f"{PREFIX}out{s} = {PREFIX}buf[{s}];" for s in range(slots))
    # Every index into the record's arrays is a constant in the text (no loops over them): a
    # loop the driver does not unroll leaves the array indexed by a variable everywhere, which
    # llvmpipe compiles to far more code.
    hits = f"{PREFIX}hits"
    zero = " ".join(f"{PREFIX}buf[{s}] = vec4(0.0);" for s in range(slots))
    zero += " " + " ".join(f"{hits}[{i}] = 0;" for i in range(count))
    overflow = " ".join(f"if ({hits}[{i}] > {CAP}) {PREFIX}put(vec4({-1.0 - i:.1f}, float({hits}[{i}]), 0.0, 0.0));"
                        for i in range(count))
    wrapper = (
        f" void main() {{ {PREFIX}n = 0;"
        f" {PREFIX}here = {here};"
        f" {zero}"
        f" {PREFIX}main();{after}"
        f" if ({PREFIX}here) {{ {overflow}"
        f" {PREFIX}buf[0] = vec4({MAGIC}, float({PREFIX}n), 0.0, 0.0); }}"
        f" {copy} }}"
    )
    ins.edits.after(toks[-1], wrapper)
    return ins.edits.apply(ins.source.text)
