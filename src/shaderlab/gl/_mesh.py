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
    because the attribute locations can change with the source.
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
        self.buffers = [ctx.buffer(getattr(mesh, slot).tobytes()) for slot in ATTRIBUTE_SLOTS]
        self.index_buffer = ctx.buffer(mesh.indices.tobytes())
        self._vaos: dict[int, tuple[int, moderngl.VertexArray]] = {}

    def vertex_array(self, program: Program) -> moderngl.VertexArray:
        key = id(program)
        cached = self._vaos.get(key)
        if cached is not None and cached[0] == program.generation:
            return cached[1]
        if cached is not None:
            cached[1].release()
        content = [(self.buffers[slot], "3f", name) for name, slot in program.attribute_slots.items()]
        vao = self.ctx.vertex_array(program.gl, content, index_buffer=self.index_buffer, index_element_size=4)
        self._vaos[key] = (program.generation, vao)
        return vao

    def instanced_array(self, program: Program, instances: moderngl.Buffer,
                        attributes: tuple[str, str]) -> moderngl.VertexArray:
        """A vertex array of this mesh for ``program`` that also reads two mat4 inputs per instance
        (``attributes``, inactive ones skipped) from ``instances``: 128 bytes an instance."""
        content: list[tuple[moderngl.Buffer, str, *tuple[str, ...]]] = [
            (self.buffers[slot], "3f", name) for name, slot in program.attribute_slots.items()]
        active = [name in program.gl for name in attributes]
        fmt = " ".join("16f" if on else "64x" for on in active) + "/i"
        content.append((instances, fmt, *(name for name, on in zip(attributes, active) if on)))
        return self.ctx.vertex_array(program.gl, content, index_buffer=self.index_buffer, index_element_size=4)

    def release(self) -> None:
        for _, vao in self._vaos.values():
            vao.release()
        self._vaos.clear()
        for buf in self.buffers:
            buf.release()
        self.index_buffer.release()


def upload(ctx: moderngl.Context, mesh: MeshData) -> GpuMesh:
    """Upload ``mesh`` once; draw it with any program through ``GpuMesh.vertex_array``."""
    return GpuMesh(ctx, mesh)
