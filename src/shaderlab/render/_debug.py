"""Every value a fragment shader computes at one pixel, read from the driver that computes it.

:func:`debug_pixel` draws the scene once with the pixel scissored to find the node seen there (the
last draw whose samples passed the depth test, as the viewer's inspector does), then draws that
node alone with its program's fragment stage instrumented (:mod:`shaderlab.shaders._instrument`)
into a framebuffer with float32 attachments, once per window of the record, and reads the pixel
back. The other nodes are drawn with no instances, so nothing else writes there; blending is off
for those draws (a value is what the shader computed, not what the framebuffer blended).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import moderngl
import numpy as np
from numpy.typing import NDArray

from shaderlab._close import close_matches
from shaderlab.errors import SceneError, ShaderError, ShaderlabError
from shaderlab.gl import Program, create_headless_context
from shaderlab.gl._debug import DebugTargets, RewrittenProgram, max_draw_buffers
from shaderlab.render._debug_vertex import TriangleValues, VertexCapture
from shaderlab.render._headless import Offscreen
from shaderlab.render._renderer import Renderer
from shaderlab.render._semantics import FrameInputs
from shaderlab.scene import Camera, Node, Scene
from shaderlab.shaders import ShaderSource
from shaderlab.shaders._instrument import MAGIC, PIXEL, PREFIX, Instrumented, instrument
from shaderlab.shaders._readings import Reading, readings

__all__ = ["PixelDebug", "RewritingRenderer", "alone", "debug_pixel", "instrumented_picture", "named_node", "pick_node"]

# A record longer than this many floats is cut (a loop in a loop watched CAP runs each, say).
_MAX_STREAM = 1 << 16


@dataclass
class PixelDebug:
    """What :func:`debug_pixel` found at ``pixel`` (x, y from the top-left, as in the PNG):
    ``node`` and ``program`` drawn there, the fragment ``source`` (files and lines), one
    :class:`~shaderlab.shaders._readings.Reading` per watch in source order, the fragment
    ``output`` (the first colour output's value, as the shader wrote it) and ``colour``, the
    RGBA8 pixel of the picture; ``vertices`` the vertex stage's values at the three vertices of
    the triangle drawn there."""

    pixel: tuple[int, int]
    size: tuple[int, int]
    node: str
    program: str
    source: ShaderSource
    readings: list[Reading]
    output: list[float] | None
    colour: tuple[int, int, int, int]
    vertices: TriangleValues | None = None


class RewritingRenderer(Renderer):
    """A renderer that compiles each program named in ``rewrites`` with its fragment stage
    passed through the function given there."""

    def __init__(self, ctx: moderngl.Context, scene: Scene, rewrites: dict[str, Callable[[ShaderSource], ShaderSource]],
                 vertex_rewrites: dict[str, tuple[Callable[[ShaderSource], ShaderSource], tuple[str, ...]]] | None = None,
                 ) -> None:
        self._rewrites = rewrites
        self._vertex_rewrites = vertex_rewrites or {}
        super().__init__(ctx, scene, batching=False)

    def drawn_with(self, node: Node) -> tuple[moderngl.VertexArray | None, int]:
        """The vertex array ``node`` was last drawn with (None before its first draw) and its
        primitive (moderngl's constant)."""
        state = self._states.get(id(node))
        if state is None:
            return None, moderngl.TRIANGLES
        return state.vao, state.primitive if state.vertices else moderngl.TRIANGLES

    def program(self, name: str) -> Program:
        if name not in self._rewrites or name in self.programs:
            return super().program(name)
        spec = self.program_specs()[name]
        vertex_rewrite, varyings = self._vertex_rewrites.get(name, (None, ()))
        prog = RewrittenProgram(self.ctx, spec.vertex, spec.fragment, name, rewrite=self._rewrites[name],
                                vertex_rewrite=vertex_rewrite, varyings=varyings,
                                include_dirs=spec.include_dirs, defines=dict(spec.defines), root=spec.root,
                                style=spec.style, vertex_mode=spec.vertex_mode, check_interface=False,
                                trusted=spec.builtin and not spec.defines)
        self.programs[name] = prog
        return prog


def _check_pixel(pixel: tuple[int, int], size: tuple[int, int]) -> None:
    x, y = pixel
    width, height = size
    if not (0 <= x < width and 0 <= y < height):
        raise ShaderlabError(f"--pixel {x},{y} is outside the {width}x{height} picture; give x from 0 to {width - 1} "
                             f"and y from 0 to {height - 1}, counted from the top-left as in the PNG")


def named_node(scene: Scene, name: str) -> Node:
    nodes = {n.name: n for n in scene.all_nodes()}
    if name in nodes:
        return nodes[name]
    close = close_matches(name, list(nodes), n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise SceneError(f"--node {name}: the scene '{scene.name}' has no node of that name; {hint}"
                     f"nodes: {', '.join(nodes) or 'none'}")


def pick_node(ctx: moderngl.Context, scene: Scene, pixel: tuple[int, int], inputs: FrameInputs | None = None, *,
              camera: Camera | None = None, size: tuple[int, int] | None = None,
              ) -> tuple[Node | None, tuple[int, int, int, int]]:
    """The node seen at ``pixel`` (from the top-left) of a ``size`` picture (default: the scene's)
    seen by ``camera`` (default: the scene's), and the pixel's RGBA8 colour."""
    width, height = size or scene.render.size
    x, y = pixel
    gy = height - 1 - y
    renderer = Renderer(ctx, scene)
    target = Offscreen(ctx, (width, height))
    try:
        hits: list[tuple[Node, int]] = []
        target.framebuffer.scissor = (x, gy, 1, 1)
        renderer.draw(target.framebuffer, camera, inputs=inputs, samples=hits)
        target.framebuffer.scissor = None  # type: ignore[assignment]  # moderngl: None is the whole framebuffer
        data = target.framebuffer.read(viewport=(x, gy, 1, 1), components=4)
        r, g, b, a = (int(v) for v in data)
    finally:
        target.release()
        renderer.release()
    seen = [node for node, count in hits if count > 0]
    return (seen[-1] if seen else None), (r, g, b, a)


@contextmanager
def alone(scene: Scene, *nodes: Node) -> Iterator[None]:
    """``nodes`` drawn alone and unblended while the block runs: every other node draws no
    instances (their transforms still apply to their children), so nothing else writes the
    float attachments, whose values a draw that does not write them would leave undefined."""
    saved = [(n, n.instances, n.blend) for n in scene.all_nodes()]
    keep = {id(n) for n in nodes}
    try:
        for n in scene.all_nodes():
            if id(n) not in keep:
                n.instances = 0
            else:
                n.blend = "none"
        yield
    finally:
        for n, instances, blend in saved:
            n.instances = instances
            n.blend = blend


def debug_pixel(scene: Scene, pixel: tuple[int, int], *, node: str | None = None,
                inputs: FrameInputs | None = None, ctx: moderngl.Context | None = None,
                camera: Camera | None = None, size: tuple[int, int] | None = None) -> PixelDebug:
    """Every watched value of the fragment shader at ``pixel`` (x, y from the top-left of the
    ``scene.render.size`` picture), for the node seen there or the one named ``node``. Raises
    ShaderlabError for a pixel outside the picture, one that shows only the background, or a
    node that is not in the scene (with the close names). ``camera`` and ``size`` replace the
    scene's (the viewer's own view)."""
    size = size or scene.render.size
    _check_pixel(pixel, size)
    own = ctx is None
    context = create_headless_context() if ctx is None else ctx
    try:
        seen, colour = pick_node(context, scene, pixel, inputs, camera=camera, size=size)
        if node is not None:
            target = named_node(scene, node)
        elif seen is None:
            names = ", ".join(n.name for n in scene.all_nodes() if n.visible) or "none"
            raise ShaderlabError(f"--pixel {pixel[0]},{pixel[1]} shows only the background of '{scene.name}': no node "
                                 f"is drawn there; pick a pixel on a shape (render the scene to see where they "
                                 f"are) or name one with --node (nodes: {names})")
        else:
            target = seen
        return _run(context, scene, target, pixel, colour, inputs, camera, size)
    finally:
        if own:
            context.release()


def _run(ctx: moderngl.Context, scene: Scene, node: Node, pixel: tuple[int, int],
         colour: tuple[int, int, int, int], inputs: FrameInputs | None, camera: Camera | None,
         size: tuple[int, int]) -> PixelDebug:
    width, height = size
    x, y = pixel
    gy = height - 1 - y
    made: list[Instrumented] = []
    buffers = max_draw_buffers(ctx)

    def rewrite(fs: ShaderSource) -> ShaderSource:
        found = instrument(fs, (x, gy), max_draw_buffers=buffers)
        made.append(found)
        return found.source

    capture = VertexCapture(ctx)
    vertex: VertexCapture | None = capture
    with alone(scene, node):
        try:
            try:
                renderer = RewritingRenderer(ctx, scene, {node.program: rewrite}, {node.program: capture.rewrite()})
            except ShaderError:
                # The fragment values need no vertex values: without them, say so, and go on.
                made.clear()
                vertex = None
                renderer = RewritingRenderer(ctx, scene, {node.program: rewrite})
        except ShaderError as exc:
            raise ShaderError(f"program '{node.program}' could not be instrumented for debugging (this is shaderlab's "
                              f"fault; please report it with the shader):\n{exc}") from None
        try:
            prog = renderer.programs[node.program]
            info = made[-1]
            targets = DebugTargets(ctx, (width, height), info.location, info.slots)
            try:
                stream = _read_stream(renderer, prog, info, targets, (x, gy), inputs, node, camera)
                original = renderer.programs[node.program].sources
                found = readings(info, stream)
                # With the node's uniforms still set, and a complete framebuffer bound (a draw,
                # even one that rasterizes nothing, needs one).
                vertices = vertex.triangle(*renderer.drawn_with(node), prog, node, found) if vertex is not None else \
                    TriangleValues(None, None, note="its vertex shader could not be instrumented (please report it "
                                   "with the shader)")
            finally:
                targets.release()
        finally:
            renderer.release()
    order = sorted(found, key=lambda r: (r.watch.kind == "output", r.watch.number, r.watch.line, r.watch.column))
    outputs = [r for r in found if r.watch.kind == "output" and r.values]
    output = outputs[0].values[0] if outputs else None
    source = original[1] if original is not None else info.source
    return PixelDebug(pixel, (width, height), node.name, node.program, source, order,
                      output if isinstance(output, list) else None, colour, vertices)


def _read_stream(renderer: Renderer, prog: Program, info: Instrumented, targets: DebugTargets,
                 gl_pixel: tuple[int, int], inputs: FrameInputs | None, node: Node,
                 camera: Camera | None = None) -> list[float]:
    """The whole record of ``info``'s program at ``gl_pixel``, drawn into ``targets`` once per window."""
    per_window = info.window  # vec4s of the record per draw, in outputs 1 on: output 0 is the header
    stream: list[float] = []
    first = 0
    set_pixel(prog, info)
    # A window is a few vec4s (each costs the compiler code at every write), so there are many
    # draws: each fills only the one pixel read.
    targets.framebuffer.scissor = (gl_pixel[0], gl_pixel[1], 1, 1)
    try:
        while True:
            member = prog.gl.get(PREFIX + "first", None)
            if isinstance(member, moderngl.Uniform):
                member.value = first
            renderer.draw(targets.framebuffer, camera, inputs=inputs)
            window = targets.read_floats(*gl_pixel, 1 + per_window)
            if float(window[0]) != MAGIC:
                raise ShaderlabError(f"node '{node.name}' (program '{node.program}') wrote nothing at this pixel when "
                                     "drawn alone: it does not cover the pixel, or it discards the fragment there; "
                                     "pick another pixel (or leave out --node to debug the node seen there)")
            total = int(window[1])
            stream.extend(float(v) for v in window[4:4 + 4 * min(per_window, total - first)])
            first += per_window
            if first >= min(total, _MAX_STREAM):
                return stream
    finally:
        targets.framebuffer.scissor = None  # type: ignore[assignment]  # moderngl: None is the whole framebuffer


def set_pixel(prog: Program, info: Instrumented) -> None:
    """Tell ``prog`` (instrumented as ``info``) which pixel to record."""
    member = prog.gl.get(PIXEL, None)
    if isinstance(member, moderngl.Uniform):
        member.value = (float(info.pixel[0]), float(info.pixel[1]))


def instrumented_picture(ctx: moderngl.Context, scene: Scene, program: str, pixel: tuple[int, int],
                         inputs: FrameInputs | None = None) -> NDArray[np.uint8]:
    """The whole picture of ``scene`` (every node, blending as usual) with ``program``'s fragment
    stage instrumented for ``pixel`` (from the top-left), as (H, W, 3) uint8: what the tests hold
    equal to the plain render, bit for bit."""
    width, height = scene.render.size
    made: list[Instrumented] = []
    buffers = max_draw_buffers(ctx)

    def rewrite(fs: ShaderSource) -> ShaderSource:
        made.append(instrument(fs, (pixel[0], height - 1 - pixel[1]), max_draw_buffers=buffers))
        return made[-1].source

    renderer = RewritingRenderer(ctx, scene, {program: rewrite})
    try:
        info = made[-1]
        set_pixel(renderer.program(program), info)
        targets = DebugTargets(ctx, (width, height), info.location, info.slots)
        try:
            renderer.draw(targets.framebuffer, inputs=inputs)
            return targets.read_image()
        finally:
            targets.release()
    finally:
        renderer.release()
