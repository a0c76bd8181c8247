"""Meshes on the GPU: uploaded once, one vertex array per program that draws them."""

from __future__ import annotations

import moderngl

from shaderlab.geometry import MeshData
from shaderlab.gl._lifetime import Releasable, require_current
from shaderlab.gl._program import ATTRIBUTE_SLOTS, Program

__all__ = ["GpuMesh", "upload"]


class GpuMesh(Releasable):
    """A mesh's vertex buffers (one per attribute slot) and index buffer.

    Vertex arrays are made per program on first use and kept until that program recompiles,
    because the attribute locations can change with the source. A slot's vertex buffer is uploaded
    when the first program that reads it needs a vertex array, so a mesh whose tangents were left
    to be generated (a loaded model) generates them only for a program that reads them.
    """

    def __init__(self, ctx: moderngl.Context, mesh: MeshData) -> None:
        require_current(ctx, "uploading a mesh")
        self.ctx = ctx
        self.vertex_count = mesh.vertex_count
        self.triangle_count = mesh.triangle_count
        # Model-space bounding box (min, max), for saying why a node drew nothing.
        self.bounds: tuple[tuple[float, ...], tuple[float, ...]] | None = (
            (tuple(mesh.positions.min(axis=0).tolist()), tuple(mesh.positions.max(axis=0).tolist()))
            if mesh.vertex_count else None
        )
        self._mesh: MeshData | None = mesh  # until every slot is uploaded
        self._buffers: dict[int, moderngl.Buffer] = {}
        self.index_buffer = ctx.buffer(mesh.indices.tobytes())
        self._vaos: dict[int, tuple[int, moderngl.VertexArray]] = {}

    @property
    def buffers(self) -> list[moderngl.Buffer]:
        """The vertex buffers uploaded so far, in slot order."""
        return [self._buffers[slot] for slot in sorted(self._buffers)]

    def buffer(self, slot: int) -> moderngl.Buffer:
        """The vertex buffer of attribute slot ``slot`` (an index into ``ATTRIBUTE_SLOTS``),
        uploaded on first use."""
        buf = self._buffers.get(slot)
        if buf is None:
            if self._mesh is None:
                raise RuntimeError("GpuMesh was released: upload the mesh again")
            buf = self._buffers[slot] = self.ctx.buffer(getattr(self._mesh, ATTRIBUTE_SLOTS[slot]).tobytes())
            if len(self._buffers) == len(ATTRIBUTE_SLOTS):
                self._mesh = None  # every slot is on the GPU: the arrays need not be kept alive here
        return buf

    def vertex_array(self, program: Program) -> moderngl.VertexArray:
        key = id(program)
        cached = self._vaos.get(key)
        if cached is not None and cached[0] == program.generation:
            return cached[1]
        if cached is not None:
            cached[1].release()
        content = [(self.buffer(slot), "3f", name) for name, slot in program.attribute_slots.items()]
        vao = self.ctx.vertex_array(program.gl, content, index_buffer=self.index_buffer, index_element_size=4)
        self._vaos[key] = (program.generation, vao)
        return vao

    def instanced_array(self, program: Program, instances: moderngl.Buffer,
                        attributes: tuple[str, str]) -> moderngl.VertexArray:
        """A vertex array of this mesh for ``program`` that also reads two mat4 inputs per instance
        (``attributes``, inactive ones skipped) from ``instances``: 128 bytes an instance."""
        content: list[tuple[moderngl.Buffer, str, *tuple[str, ...]]] = [
            (self.buffer(slot), "3f", name) for name, slot in program.attribute_slots.items()]
        active = [name in program.gl for name in attributes]
        fmt = " ".join("16f" if on else "64x" for on in active) + "/i"
        content.append((instances, fmt, *(name for name, on in zip(attributes, active) if on)))
        return self.ctx.vertex_array(program.gl, content, index_buffer=self.index_buffer, index_element_size=4)

    def release(self) -> None:
        for _, vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        for buf in self._buffers.values():
            buf.release()
        self.index_buffer.release()
        self._mesh = None


def upload(ctx: moderngl.Context, mesh: MeshData) -> GpuMesh:
    """Upload ``mesh`` once; draw it with any program through ``GpuMesh.vertex_array``."""
    return GpuMesh(ctx, mesh)
