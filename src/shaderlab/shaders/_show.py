"""Instrumenting a fragment shader to output the value of an expression at every pixel
(``shaderlab render --show EXPR``), as the driver computes it.

The expression is evaluated at one point of the shader: where ``main`` ends (before its closing
brace and before each of its ``return`` statements; for a Shadertoy file, where ``mainImage`` ends), or right after the last statement of the
fragment file's line ``--show-line`` (a statement in ``main`` or in a function it calls). Its
value goes to an extra float ``vec4`` output (:data:`SHOW`), and what it was to a second one
(:data:`META`): ``x`` the component count (0: the point did not run at this fragment), ``y`` the
kind (0 float, 1 int or uint, 2 bool, 3 a matrix, which is not shown), ``w`` :data:`MAGIC` on
every fragment the program ran for. The colour outputs are untouched; like the debugger's
instrumentation (:mod:`shaderlab.shaders._instrument`), all the code sits on existing lines.
"""

from __future__ import annotations

from dataclasses import dataclass

from shaderlab.errors import ShaderError
from shaderlab.shaders._instrument import MAGIC, PREFIX, _Instrumenter, fragment_outline, free_location
from shaderlab.shaders._source import ShaderSource

__all__ = ["KINDS", "META", "SHOW", "ShowProgram", "instrument_show"]

SHOW = PREFIX + "show"
META = PREFIX + "meta"
#: What ``META.y`` says the value is.
KINDS = ("float", "int", "bool", "matrix")


@dataclass(frozen=True)
class ShowProgram:
    """A fragment stage that outputs ``expression`` at ``line`` (None: where main ends) to the
    float outputs at ``location`` (the value) and ``location + 1`` (what it is)."""

    source: ShaderSource
    expression: str
    line: int | None
    location: int
    place: str  # where it is evaluated, in words: "the end of mainImage", "line 16 of a.frag"
    names: frozenset[str]  # the variables in scope there (globals too), for a did-you-mean


def _packers() -> str:
    """``PREFIX pack(x)``: any basic value as a vec4, noting its size and kind in META."""
    parts = []
    for kind, prefix, base in ((0, "", "float"), (1, "i", "int"), (1, "u", "uint"), (2, "b", "bool")):
        for n in (1, 2, 3, 4):
            t = base if n == 1 else f"{prefix}vec{n}"
            as_vec = "float(v)" if n == 1 else f"vec{n}(v)"
            pad = ", 0.0" * (4 - n)
            parts.append(f"highp vec4 {PREFIX}pack(highp {t} v) {{ {META}.x = {n}.0; {META}.y = {kind}.0; "
                         f"return vec4({as_vec}{pad}); }}")
    for t in ("mat2", "mat3", "mat4", "mat2x3", "mat2x4", "mat3x2", "mat3x4", "mat4x2", "mat4x3"):
        parts.append(f"highp vec4 {PREFIX}pack(highp {t} v) {{ {META}.x = 1.0; {META}.y = 3.0; return vec4(0.0); }}")
    return " ".join(parts) + " "


def instrument_show(source: ShaderSource, expression: str, line: int | None = None, *,
                    max_draw_buffers: int = 8) -> ShowProgram:
    """``source`` (a prepared fragment stage) rewritten to output ``expression`` at ``line`` of
    its main file (None: where ``main`` ends). Raises ShaderError for a line with no statement
    (naming the lines that have one) or a stage with no ``main``."""
    if not expression.strip() or ";" in expression or "{" in expression:
        raise ShaderError(f"--show {expression!r}: give one GLSL expression, such as n or dot(n, L) * 0.5")
    out, mains = fragment_outline(source)
    code = f"{SHOW} = {PREFIX}pack({expression});"
    ins = _Instrumenter(source, out, silent=True, at_return=code if line is None else "")
    toks = out.tokens
    main = mains[0]
    origin = ins.origins[toks[main.name_at].line]
    # A main the host wrote (Shadertoy's, around mainImage) ends after the user's code is done:
    # the user's "end of main" is the end of their entry point.
    entry = main
    if origin is not None and origin[0] != 0:
        entry = next((f for f in out.functions if f.name == "mainImage"), main)
    ins.at_return_in = entry.name
    for f in out.reachable("main"):
        ins.run_function(f)
    globals_ = frozenset(out.variables)
    if line is None:
        ins.edits.before(toks[entry.close], code + " ")
        place = f"the end of {entry.name}"
        names = ins.final_scopes.get(entry.name, frozenset()) | globals_
    else:
        origins = ins.origins
        lines: dict[int, tuple[int, int]] = {}
        for first, end, _ in ins.ends:
            a, b = origins[first.line], origins[end.line]
            if a is None or b is None or a[0] != 0 or b[0] != 0:
                continue
            for k in range(a[1], b[1] + 1):
                lines[k] = (first.line, end.line)
        chosen = [(first, end, scope) for first, end, scope in ins.ends
                  if (o := origins[end.line]) is not None and o[0] == 0 and lines.get(line) == (first.line, end.line)]
        if not chosen:
            near = sorted(set(lines), key=lambda k: (abs(k - line), k))[:5]
            listed = ", ".join(str(k) for k in sorted(near)) or "none"
            raise ShaderError(f"--show-line {line}: {source.files[0]} has no statement of main (or of a function it "
                              f"calls) on line {line}; lines with one nearby: {listed}")
        first, end, scope = chosen[-1]
        place = f"line {line} of {source.files[0]}"
        names = scope | globals_
        if first.text == "return":  # after it nothing runs: show the value as it returns
            ins.edits.before(first, code + " ")
        else:
            ins.edits.after(end, " " + code)
    location = free_location(ins, 2, max_draw_buffers)
    ins.edits.insert(toks[main.name_at].line, toks[main.name_at].col, PREFIX + "main", delete=len("main"))
    first_function = min(out.functions, key=lambda f: f.start)
    outs = (f"layout(location = {location}) out highp vec4 {SHOW}; "
            f"layout(location = {location + 1}) out highp vec4 {META}; ")
    ins.edits.before(toks[first_function.start], outs + _packers())
    wrapper = f" void main() {{ {SHOW} = vec4(0.0); {META} = vec4(0.0, 0.0, 0.0, {MAGIC}); {PREFIX}main(); }}"
    ins.edits.after(toks[-1], wrapper)
    return ShowProgram(source._replace(text=ins.edits.apply(source.text)), expression, line, location, place, names)
