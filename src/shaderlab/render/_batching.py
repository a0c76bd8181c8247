"""Batches: runs of nodes that share everything but their transforms, drawn as one instanced call.

A built-in program compiled with ``SHADERLAB_INSTANCED`` reads the model and normal matrices per
instance (glsl/shaderlab/model_to_world.glsl); the renderer gives it a buffer of those matrices, 128
bytes a node, and draws the run in one call. Only consecutive nodes form a run, so the draw order,
and with it the picture, is the same as one draw per node.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import moderngl
import numpy as np

from shaderlab import _log
from shaderlab.errors import ShaderError
from shaderlab.gl import GpuMesh, Program
from shaderlab.math import normal_matrix
from shaderlab.render._frame_runs import alike
from shaderlab.render._node_state import NodeState, material_key
from shaderlab.render._resources import SceneResources
from shaderlab.scene import Node, Scene, builtin_programs

__all__ = ["INSTANCE_ATTRIBUTES", "Batch", "Batches", "alike", "batch_key", "instance_bytes"]

log = _log.get(__name__)

# The instanced variant's per-instance inputs (see glsl/shaderlab/model_to_world.glsl).
INSTANCE_ATTRIBUTES = ("shaderlab_instance_model_to_world", "shaderlab_instance_normal_model_to_world")


def instance_bytes(state: NodeState) -> bytes:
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

    state: NodeState = field(default_factory=NodeState)  # the leader's, packed for the instanced variant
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


def batch_key(node: Node, prog: Program) -> Any:
    """What the nodes of one batch share (see :func:`alike`), for finding its buffers again."""
    return (prog.name, prog.generation, node.shape, material_key(node), tuple(node.uniforms.items()),
            tuple(node.textures.items()), node.cull, node.blend, node.depth_write, node.view_translation)


class Batches:
    """What batching keeps between frames: each built-in program's instanced variant (or that it
    has none), and the buffers of each run drawn batched, by :func:`batch_key`."""

    def __init__(self) -> None:
        self._builtin_names = frozenset(builtin_programs())
        self._variants: dict[str, Program] = {}  # built-in program -> its instanced variant
        self._unbatchable: set[str] = set()
        self._runs: dict[Any, Batch] = {}

    def batchable(self, prog: Program, scene: Scene) -> bool:
        """Whether nodes of ``prog`` may be batched: a built-in program whose instanced variant
        works (user programs keep one draw per node; so do nodes with instances of their own)."""
        name = prog.name
        return name in self._builtin_names and name not in self._unbatchable and name not in scene.programs

    def instanced(self, prog: Program, res: SceneResources) -> Program | None:
        """The instanced variant of built-in ``prog`` (``SHADERLAB_INSTANCED`` defined: matrices per
        instance), compiled on first use; None where it does not compile or still reads the
        matrices as uniforms (normal_mapping's fragment stage does)."""
        variant = self._variants.get(prog.name)
        if variant is None and prog.name not in self._unbatchable:
            spec = res.program_specs()[prog.name]
            try:
                variant = Program(res.ctx, spec.vertex, spec.fragment, prog.name, strict=True,
                                  include_dirs=spec.include_dirs, trusted=True,
                                  defines={**dict(spec.defines), "SHADERLAB_INSTANCED": "1"})
            except ShaderError as exc:
                log.debug("program '%s' draws one node per call: its instanced variant fails: %s", prog.name, exc)
                variant = None
            if variant is None or INSTANCE_ATTRIBUTES[0] not in variant.gl or any(
                    name in variant.uniforms for name in ("vertex_model_to_world", "normal_model_to_world")):
                self._unbatchable.add(prog.name)
                if variant is not None:
                    variant.release()
                return None
            self._variants[prog.name] = variant
        return variant

    def batch(self, key: Any) -> Batch:
        """The buffers of the run ``key``, made on first use."""
        batch = self._runs.get(key)
        if batch is None:
            batch = self._runs[key] = Batch()
        return batch

    def keep_only(self, keys: set[Any]) -> None:
        """Release the buffers of runs not in ``keys`` (the runs of the frame just drawn): those an
        edit made go away."""
        for key in [k for k in self._runs if k not in keys]:
            self._runs.pop(key).release()

    def release(self) -> None:
        for variant in self._variants.values():
            variant.release()
        self._variants.clear()
        for batch in self._runs.values():
            batch.release()
        self._runs.clear()
