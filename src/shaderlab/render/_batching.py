"""Batches: runs of nodes that share everything but their transforms, drawn as one instanced call.

A built-in program compiled with ``SHADERLAB_INSTANCED`` reads the model and normal matrices per
instance (glsl/shaderlab/model_to_world.glsl); the renderer gives it a buffer of those matrices, 128
bytes a node, and draws the run in one call. Only consecutive nodes form a run, so the draw order,
and with it the picture, is the same as one draw per node.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import moderngl
import numpy as np

from shaderlab.gl import GpuMesh, Program
from shaderlab.math import normal_matrix
from shaderlab.scene import Node

if TYPE_CHECKING:
    from shaderlab.render._renderer import _NodeState

__all__ = ["INSTANCE_ATTRIBUTES", "Batch", "alike", "instance_bytes"]

# The instanced variant's per-instance inputs (see glsl/shaderlab/model_to_world.glsl).
INSTANCE_ATTRIBUTES = ("shaderlab_instance_model_to_world", "shaderlab_instance_normal_model_to_world")


def instance_bytes(state: _NodeState) -> bytes:
    """The node's model and normal matrices, column-major float32, as one instance's inputs."""
    if state.instance_version != state.version:
        world = state.world
        state.instance_bytes = (world.T.astype(np.float32).tobytes()
                                + normal_matrix(world).T.astype(np.float32).tobytes())
        state.instance_version = state.version
    return state.instance_bytes


@dataclass
class Batch:
    """One run of nodes drawn as one instanced call: the leader's packed state, and a buffer of
    per-instance matrices with the vertex array that reads it."""

    state: Any = None  # the leader's _NodeState, packed for the instanced variant
    buffer: moderngl.Buffer | None = None
    vao: moderngl.VertexArray | None = None
    owner: tuple[int, int, int] = (0, 0, 0)  # (program, generation, mesh) the vertex array is for
    data: bytes = b""

    def upload(self, ctx: moderngl.Context, mesh: GpuMesh, prog: Program, data: bytes) -> None:
        owner = (id(prog), prog.generation, id(mesh))
        if self.buffer is None or self.buffer.size < len(data) or owner != self.owner:
            self.release()
            self.buffer = ctx.buffer(reserve=max(len(data), 128))
            self.vao = mesh.instanced_array(prog, self.buffer, INSTANCE_ATTRIBUTES)
            self.owner = owner
            self.data = b""
        if data != self.data:  # unchanged transforms write nothing
            assert self.buffer is not None
            self.buffer.write(data)
            self.data = data

    def release(self) -> None:
        if self.vao is not None:
            self.vao.release()
            self.vao = None
        if self.buffer is not None:
            self.buffer.release()
            self.buffer = None


def alike(a: Node, b: Node) -> bool:
    """Whether two nodes draw alike but for their transforms (identity first: it is the cheap
    answer for nodes that share their values)."""
    ma, mb = a.material, b.material
    return (a.program == b.program and (a.shape is b.shape or a.shape == b.shape)
            and (ma is mb or (ma.diffuse == mb.diffuse and ma.ambient == mb.ambient and ma.specular == mb.specular
                              and ma.emissive == mb.emissive and ma.shininess == mb.shininess))
            and (a.uniforms is b.uniforms or a.uniforms == b.uniforms)
            and (a.textures is b.textures or a.textures == b.textures)
            and a.cull == b.cull and a.blend == b.blend and a.depth_write == b.depth_write
            and a.view_translation == b.view_translation)
