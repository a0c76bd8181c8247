"""Any expression of a fragment shader as the picture: ``shaderlab render SCENE --show EXPR``.

The nodes shown (the one named, or every visible one) are drawn alone with their programs'
fragment stages instrumented (:mod:`shaderlab.shaders._show`) into float32 attachments; the
value at each of their pixels becomes a colour (:func:`colourize`), over the scene's own picture
darkened to 30%, so the shape stays in its place. Nodes drawn alone are not hidden by the others.

Colours: a scalar on a viridis-like scale from its smallest value (dark blue) to its largest
(yellow), both printed; a bool black (false) or white (true); a vector as its components, red,
green and blue (a vec2 with blue 0, a vec4's alpha left out), mapped from [-1, 1] to [0, 1] when
any component is negative, as they are otherwise (and clipped to [0, 1], saying how many were).
NaN is magenta, +infinity white-pink (255, 192, 255), -infinity dark cyan (0, 96, 96); a fragment
where the chosen point did not run (a branch not taken) a dark grey checkerboard.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

import moderngl
import numpy as np
from numpy.typing import NDArray

from shaderlab._close import close_matches
from shaderlab.errors import ShaderError, ShaderlabError
from shaderlab.gl import create_headless_context
from shaderlab.gl._debug import DebugTargets, max_draw_buffers
from shaderlab.render._debug import RewritingRenderer, alone, named_node
from shaderlab.render._headless import render_image
from shaderlab.render._semantics import FrameInputs
from shaderlab.scene import Camera, Node, Scene
from shaderlab.shaders import ShaderSource
from shaderlab.shaders._instrument import MAGIC
from shaderlab.shaders._show import KINDS, ShowProgram, instrument_show

__all__ = ["NAN_COLOUR", "NEG_INF_COLOUR", "POS_INF_COLOUR", "ShownPicture", "colourize", "show_picture"]

NAN_COLOUR = (255, 0, 255)
POS_INF_COLOUR = (255, 192, 255)
NEG_INF_COLOUR = (0, 96, 96)
_NOT_RUN = ((40, 40, 40), (64, 64, 64))
# Five samples of matplotlib's viridis (dark blue, blue, teal, green, yellow), linearly blended.
_SCALE = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)], dtype=np.float64)


@dataclass(frozen=True)
class ShownPicture:
    """The picture (H, W, 3) uint8, top row first, and the lines that say how to read it."""

    pixels: NDArray[np.uint8]
    legend: tuple[str, ...]


def _scale(t: NDArray[np.float64]) -> NDArray[np.float64]:
    x = np.clip(t, 0.0, 1.0) * (len(_SCALE) - 1)
    i = np.minimum(x.astype(int), len(_SCALE) - 2)
    f = (x - i)[..., None]
    blended: NDArray[np.float64] = _SCALE[i] * (1.0 - f) + _SCALE[i + 1] * f
    return blended


def _number(v: float) -> str:
    return f"{v:.6g}"


def colourize(values: NDArray[np.float32], meta: NDArray[np.float32], context: NDArray[np.uint8],
              what: str) -> ShownPicture:
    """The picture of the value attachment ``values`` and its ``meta`` (both (H, W, 4) float32,
    top row first) over ``context`` (the scene's picture), and its legend. ``what`` names the
    expression and its place. Raises ShaderlabError for a matrix (it has no colour)."""
    drawn = meta[..., 3] == MAGIC
    ran = drawn & (meta[..., 0] > 0)
    out = context.astype(np.float64) * 0.3
    height, width = drawn.shape
    rows, cols = np.mgrid[0:height, 0:width]
    checker = ((rows // 4 + cols // 4) % 2).astype(bool)
    not_run = drawn & ~ran
    out[not_run & checker] = _NOT_RUN[0]
    out[not_run & ~checker] = _NOT_RUN[1]
    legend: list[str] = []
    if not ran.any():
        where = "no node of the shown programs covers any pixel" if not drawn.any() else \
            "that point of the shader ran at no pixel (every fragment took another branch or returned before it)"
        legend.append(f"{what}: nothing to show: {where}")
        return ShownPicture(np.clip(np.rint(out), 0, 255).astype(np.uint8), tuple(legend))
    dims = int(np.max(meta[..., 0][ran]))
    kind = KINDS[min(int(np.max(meta[..., 1][ran])), len(KINDS) - 1)]
    if kind == "matrix":
        raise ShaderlabError(f"{what} is a matrix, which has no colour; show one column, like m[0], or m * v")
    v = values[ran][:, :dims].astype(np.float64)
    nan = np.isnan(v).any(axis=1)
    pos_inf = np.isposinf(v).any(axis=1) & ~nan
    neg_inf = np.isneginf(v).any(axis=1) & ~nan & ~pos_inf
    finite = ~(nan | pos_inf | neg_inf)
    colour = np.zeros((len(v), 3))
    type_name = {1: kind}.get(dims, {"float": "vec", "int": "ivec", "bool": "bvec"}[kind] + str(dims))
    count = int(ran.sum())
    if dims == 1 and kind == "bool":
        colour[:] = np.where(v[:, :1] != 0.0, 255.0, 0.0)
        legend.append(f"{what} ({type_name}) over {count} pixels: white true ({int((v[:, 0] != 0).sum())}), "
                      f"black false ({int((v[:, 0] == 0).sum())})")
    elif dims == 1:
        good = v[finite, 0]
        lo, hi = (float(good.min()), float(good.max())) if len(good) else (0.0, 0.0)
        t = (v[:, 0] - lo) / (hi - lo) if hi > lo else np.full(len(v), 0.5)
        colour[:] = _scale(np.nan_to_num(t))
        legend.append(f"{what} ({type_name}) over {count} pixels: range [{_number(lo)}, {_number(hi)}], dark blue "
                      f"{_number(lo)} to yellow {_number(hi)}" + (" (one value: all teal)" if hi == lo else ""))
    else:
        rgb = np.zeros((len(v), 3))
        rgb[:, :min(dims, 3)] = v[:, :3]
        good = rgb[finite][:, :min(dims, 3)]
        signed = bool(len(good)) and bool((good < 0).any())
        mapped = (rgb + 1.0) / 2.0 if signed else rgb
        if dims == 2:
            mapped[:, 2] = 0.0
        clipped = int(((mapped < 0.0) | (mapped > 1.0))[finite].any(axis=1).sum())
        colour[:] = np.clip(np.nan_to_num(mapped), 0.0, 1.0) * 255.0
        rng = f"[{_number(float(good.min()))}, {_number(float(good.max()))}]" if len(good) else "none finite"
        how = "signed: mapped from [-1, 1] to [0, 1]" if signed else "as they are, [0, 1]"
        parts = "xy as red, green" if dims == 2 else "xyz as red, green, blue" + (" (w left out)" if dims == 4 else "")
        legend.append(f"{what} ({type_name}) over {count} pixels: {parts}, {how}; components range {rng}"
                      + (f"; {clipped} pixels outside the mapped range, clipped" if clipped else ""))
    colour[nan] = NAN_COLOUR
    colour[pos_inf] = POS_INF_COLOUR
    colour[neg_inf] = NEG_INF_COLOUR
    if nan.any() or pos_inf.any() or neg_inf.any():
        legend.append(f"NaN magenta: {int(nan.sum())} pixels; +inf pink: {int(pos_inf.sum())}; -inf dark cyan: "
                      f"{int(neg_inf.sum())}")
    if not_run.any():
        legend.append(f"grey checkerboard: {int(not_run.sum())} pixels where that point did not run")
    out[ran] = colour
    return ShownPicture(np.clip(np.rint(out), 0, 255).astype(np.uint8), tuple(legend))


def show_picture(scene: Scene, expression: str, *, node: str | None = None, line: int | None = None,
                 inputs: FrameInputs | None = None, ctx: moderngl.Context | None = None,
                 camera: Camera | None = None, size: tuple[int, int] | None = None) -> ShownPicture:
    """``expression`` of the fragment shader of ``node`` at ``line`` of its file (default: where
    ``main`` ends), as a picture of ``scene.render.size``. Without ``node``, every visible node
    whose program compiles the expression is shown (the legend names the programs left out); an
    error is raised when none does. ``camera`` and ``size`` replace the scene's (the viewer's view)."""
    own = ctx is None
    context = create_headless_context() if ctx is None else ctx
    try:
        nodes: list[Node] = [named_node(scene, node)] if node is not None else \
            [n for n in scene.all_nodes() if n.visible]
        if not nodes:
            raise ShaderlabError(f"scene '{scene.name}' has no visible node to show {expression} on")
        size = size or scene.render.size
        picture = render_image(scene, ctx=context, inputs=inputs, camera=camera, size=size)
        programs = sorted({n.program for n in nodes})
        skipped: list[tuple[str, str]] = []  # (program, why), shown in the legend
        while True:
            try:
                made, values, meta = _draw(context, scene, [n for n in nodes if n.program in programs], expression,
                                           line, inputs, camera, size)
                break
            except _NotShown as failure:
                message = _compile_message(expression, failure.error, failure.made, failure.program, programs, node)
                if node is not None or failure.program is None or (len(programs) == 1 and not skipped):
                    raise ShaderError(message) from None
                programs.remove(failure.program)
                skipped.append((failure.program, message))
                if not programs:
                    raise ShaderError(f"--show {expression}: no program of the scene's nodes can show it:\n"
                                      + "\n".join(f"  {why}" for _, why in skipped)) from None
        places = sorted({m.place for m in made.values()})
        shown = colourize(values, meta, picture, f"{expression} at {' and '.join(places)}")
        notes = tuple(f"program '{p}' does not show it (its nodes are drawn darkened): {_short(why)}"
                      for p, why in skipped)
        return ShownPicture(shown.pixels, shown.legend + notes)
    finally:
        if own:
            context.release()


def _short(message: str) -> str:
    """The reason of a :func:`_compile_message`, without the expression and the names in scope."""
    reason = message.split(": ", 1)[1] if ": " in message else message
    return reason.split("; variables there:")[0].split(" (the nodes shown use")[0]


class _NotShown(Exception):
    """The expression could not be compiled into ``program`` (None: not known which)."""

    def __init__(self, error: ShaderError, program: str | None, made: dict[str, ShowProgram]) -> None:
        super().__init__(str(error))
        self.error = error
        self.program = program
        self.made = made


def _draw(ctx: moderngl.Context, scene: Scene, nodes: list[Node], expression: str, line: int | None,
          inputs: FrameInputs | None, camera: Camera | None, size: tuple[int, int],
          ) -> tuple[dict[str, ShowProgram], NDArray[np.float32], NDArray[np.float32]]:
    """Draw ``nodes`` alone with the expression instrumented: the programs made, the value and
    meta attachments. Raises _NotShown naming the program that did not compile."""
    made: dict[str, ShowProgram] = {}
    order: list[str] = []
    buffers = max_draw_buffers(ctx)

    def rewriter(name: str) -> Callable[[ShaderSource], ShaderSource]:
        def rewrite(fs: ShaderSource) -> ShaderSource:
            order.append(name)
            made[name] = instrument_show(fs, expression, line, max_draw_buffers=buffers)
            return made[name].source
        return rewrite

    programs = sorted({n.program for n in nodes})
    with alone(scene, *nodes):
        try:
            renderer = RewritingRenderer(ctx, scene, {p: rewriter(p) for p in programs})
        except ShaderError as exc:
            raise _NotShown(exc, order[-1] if order else None, made) from None
        try:
            locations = {m.location for m in made.values()}
            if len(locations) > 1:
                raise ShaderlabError(f"--show {expression}: the programs shown ({', '.join(programs)}) write "
                                     "different numbers of colour outputs; show one at a time with --node")
            targets = DebugTargets(ctx, size, locations.pop(), 2)
            try:
                renderer.draw(targets.framebuffer, camera, inputs=inputs)
                return made, targets.read_float_image(0), targets.read_float_image(1)
            finally:
                targets.release()
        finally:
            renderer.release()


def _compile_message(expression: str, exc: ShaderError, made: dict[str, ShowProgram], failed: str | None,
                     programs: list[str], node: str | None) -> str:
    """Why ``expression`` does not compile, in one message: the driver's first error, the close
    names in scope, and which program; an error that is not the expression's is passed on whole."""
    errors = [d for d in exc.diagnostics if d.severity == "error"]
    shown = made.get(failed) if failed is not None else None
    if shown is None or not errors:
        return f"--show {expression}: {exc}"
    words = set(re.findall(r"[A-Za-z_]\w*", expression))
    hints = []
    for word in sorted(words - shown.names):
        close = close_matches(word, sorted(shown.names), n=1)
        if close:
            hints.append(f"did you mean '{close[0]}' for '{word}'?")
    others = "" if node is not None or len(programs) == 1 else \
        f" (the nodes shown use programs {', '.join(programs)}; pick one with --node)"
    names = ", ".join(sorted(n for n in shown.names if not n.startswith("shaderlab_")))
    return (f"--show {expression}: it does not compile at {shown.place} in program '{failed}': {errors[0].message}"
            + (f" ({' '.join(hints)})" if hints else "") + f"{others}; variables there: {names}")
