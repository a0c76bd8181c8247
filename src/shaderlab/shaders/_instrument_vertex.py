"""Instrumenting a vertex shader so that it reports its values at the vertices it is run for.

The same watches as the fragment stage's (:mod:`shaderlab.shaders._instrument`): locals,
assignments, loops, branches, calls, with the vertex inputs (``gl_VertexID`` and
``gl_InstanceID`` among them) as ``main`` starts and every output (``gl_Position`` too, where it
is written) after it. The record goes to ``slots`` extra ``vec4`` outputs (:data:`VARYINGS`),
captured with transform feedback: the debugger runs the vertex stage for just the three vertices
of the triangle under the pixel. Every vertex records (there is no pixel to test).
"""

from __future__ import annotations

from shaderlab.shaders._instrument import PREFIX, Instrumented, _Instrumenter, finish, fragment_outline
from shaderlab.shaders._record import WINDOW
from shaderlab.shaders._source import ShaderSource

__all__ = ["instrument_vertex", "varyings"]


def varyings(slots: int) -> tuple[str, ...]:
    """The names transform feedback captures, in order."""
    return tuple(f"{PREFIX}out{s}" for s in range(slots))


def instrument_vertex(source: ShaderSource, slots: int) -> Instrumented:
    """``source`` (a prepared vertex stage) rewritten to record every watched value of each
    vertex into ``slots`` vec4 outputs (``window`` vec4s of the record per run, after the header)."""
    out, mains = fragment_outline(source, "vertex")
    ins = _Instrumenter(source, out)
    for f in out.reachable("main"):
        ins.run_function(f)
    outputs = [v for v in out.variables.values() if v.storage in ("out", "varying")]
    toks = out.tokens
    main = mains[0]
    if any(toks[k].text == "gl_Position" for k in range(main.open, main.close)):
        outputs.append(ins.lookup("gl_Position") or out.variables["gl_Position"])
    declarations = " ".join(f"out highp vec4 {name};" for name in varyings(slots))
    text = finish(ins, main, outputs, slots, declarations, "true")
    return Instrumented(source._replace(text=text), tuple(ins.watches), slots, 0, (0, 0), min(WINDOW, slots - 1))
