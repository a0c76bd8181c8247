"""Drawing a program that reads no vertex inputs: no mesh, ``gl_VertexID`` 0 to N-1 only.

A vertex array with no buffers draws ``vertices`` vertices unindexed, so ``gl_VertexID`` runs
0, 1, 2... (an indexed draw would give the mesh's indices instead). :func:`vertex_positions`
runs the vertex stage alone with transform feedback to see where its first vertices land, for the
renderer's rule about how many a shader means (:mod:`shaderlab.render._vertex_draw`).
"""

from __future__ import annotations

import moderngl
import numpy as np
from numpy.typing import NDArray

from shaderlab import _log
from shaderlab.gl._program import Program

__all__ = ["AttributelessDraws"]

log = _log.get(__name__)


class AttributelessDraws:
    """Per program generation: an empty vertex array to draw with, and where vertices land."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._vaos: dict[int, tuple[int, moderngl.VertexArray]] = {}

    def vertex_array(self, program: Program) -> moderngl.VertexArray:
        """A vertex array of ``program`` with no buffers: render it with ``vertices=N``."""
        cached = self._vaos.get(id(program))
        if cached is not None and cached[0] == program.generation:
            return cached[1]
        if cached is not None:
            cached[1].release()
        vao = self.ctx.vertex_array(program.gl, [])
        self._vaos[id(program)] = (program.generation, vao)
        return vao

    def vertex_positions(self, program: Program, count: int) -> NDArray[np.float32] | None:
        """``gl_Position`` of vertices 0 to ``count``-1 as (count, 4) clip coordinates, from the
        vertex stage alone with its uniforms at zero; None where that stage cannot be built so.

        A framebuffer must be bound (transform feedback is a draw; moderngl discards its pixels).
        """
        text = program.vertex_text
        if text is None:
            return None
        try:
            probe = self.ctx.program(vertex_shader=text, varyings=("gl_Position",))
        except moderngl.Error as exc:  # the program itself linked; this is only a probe
            log.debug("program '%s': no transform feedback probe: %s", program.name, exc)
            return None
        out = self.ctx.buffer(reserve=16 * count)
        vao = self.ctx.vertex_array(probe, [])
        try:
            vao.transform(out, mode=moderngl.POINTS, vertices=count)
            return np.frombuffer(out.read(), dtype=np.float32).reshape(count, 4).copy()
        finally:
            vao.release()
            out.release()
            probe.release()

    def release(self) -> None:
        for _, vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
