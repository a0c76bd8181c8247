"""Drawing a scene into a framebuffer: the one draw loop the viewer and headless renders share.

Programs, textures and meshes are made once (:mod:`shaderlab.render._resources`), and each
program is resolved against the conventions table once per compile
(:mod:`shaderlab.render._bindings`). Per frame the renderer computes the frame semantics (camera,
light, clock, screen) once and writes them once per program; per node it writes bytes packed
earlier: the node's matrices, material, texture flags and extra uniforms are packed when they
change (compared by value), not every frame. Only matrices that depend on the camera
(``modelViewMatrix``, ``MVP``...) and uniform blocks are computed per draw.

Draw state follows OpenGL's defaults and the course: no culling unless a node asks, depth test
``LEQUAL`` (so a skybox at ``gl_Position = pos.xyww`` is drawn behind everything). Blended nodes
are drawn after the opaque ones, farthest first.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from shaderlab.conventions import DEFAULT_UNIFORMS
from shaderlab.errors import SceneError, ShaderError, UniformError
from shaderlab.gl import Program, UniformInfo, pack_uniform
from shaderlab.math import compose
from shaderlab.render._batching import INSTANCE_ATTRIBUTES, Batch, alike, instance_bytes
from shaderlab.render._bindings import (
    BlockBinding,
    ProgramBindings,
    block_member_bytes,
    frame_writes,
    uniform_bytes,
)
from shaderlab.render._resources import SceneResources
from shaderlab.render._semantics import (
    VIEW_DEPENDENT,
    VIEW_SEMANTICS,
    FrameInputs,
    fit,
    frame_values,
    material_values,
    node_values,
    without_translation,
)
from shaderlab.scene import Camera, Node, Scene, builtin_programs

__all__ = ["FrameStats", "Renderer"]

log = logging.getLogger(__name__)


@dataclass
class FrameStats:
    """What one ``Renderer.draw`` did."""

    draw_calls: int = 0
    triangles: int = 0


@dataclass
class _NodeState:
    """Cached per-node GPU state; ``key`` says which node values it was packed from."""

    transform_key: Any = None
    parent_version: int = -1
    version: int = 0
    world: np.ndarray = field(default_factory=lambda: np.eye(4))
    draw_key: Any = None
    writes: list[tuple[moderngl.Uniform, bytes]] = field(default_factory=list)
    textures: list[tuple[Any, int]] = field(default_factory=list)
    vao: moderngl.VertexArray | None = None
    triangles: int = 0
    # Camera-dependent node uniforms, computed per draw.
    view_writes: list[tuple[UniformInfo, str]] = field(default_factory=list)
    # Frame uniforms this node's ``uniforms`` override (the next node of the program restores them).
    frame_overrides: frozenset[str] = frozenset()
    # Per uniform block: its node-scope bytes, then the members the node's uniforms set.
    blocks: dict[str, tuple[bytes, list[tuple[int, bytes]], frozenset[int]]] = field(default_factory=dict)
    instance_bytes: bytes = b""  # model and normal matrices for an instanced draw
    instance_version: int = -1


@dataclass
class _Run:
    """One ``draw``'s state shared by its nodes: the frame's values and the GL state set so far."""

    framebuffer: moderngl.Framebuffer
    frame: dict[str, np.ndarray]
    mode: int
    diagnose: bool
    samples: list[tuple[Node, int]] | None
    stats: FrameStats
    restore: dict[int, dict[str, tuple[moderngl.Uniform, bytes]]] = field(default_factory=dict)
    overridden: dict[int, frozenset[str]] = field(default_factory=dict)
    fixed_frame: dict[str, np.ndarray] | None = None  # the frame seen from a view without translation
    queried: list[tuple[Node, str]] = field(default_factory=list)  # (node, program) per query, in draw order
    batches: set[Any] = field(default_factory=set)  # the keys of the runs drawn batched
    cull: str | None = None
    blend: str = "none"
    depth_write: bool = True
    bound: dict[int, Any] = field(default_factory=dict)  # texture unit -> what this frame bound there


class Renderer(SceneResources):
    """Turns a Scene into GPU objects once and draws it into any framebuffer.

    Programs, textures and meshes are created in the constructor: a compile error, a missing
    texture or bad shape parameters raise here (ShaderError, AssetError, SceneError), before any
    frame. Nodes may be edited between frames; new shapes, programs or textures are loaded on use.

    ``strict=False`` is the live viewer's mode: a program whose first compile fails draws its nodes
    with the built-in ``fallback`` program until it compiles, and a node uniform that does not fit
    its program's type is skipped; each such problem goes to ``report`` once instead of raising.
    ``batching=False`` draws every node with a call of its own (the batched picture is the same).
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        scene: Scene,
        *,
        strict: bool = True,
        report: Callable[[str], None] | None = None,
        batching: bool = True,
    ) -> None:
        super().__init__(ctx, scene, strict=strict, report=report)
        self.batching = batching
        self._states: dict[int, _NodeState] = {}
        self._queries: list[moderngl.Query] = []
        self._frame_key: Any = None
        self._frame: dict[str, np.ndarray] = {}
        self._builtin_names = frozenset(builtin_programs())
        self._variants: dict[str, Program] = {}  # built-in program -> its instanced variant
        self._unbatchable: set[str] = set()
        self._batches: dict[Any, Batch] = {}
        for node in scene.all_nodes():
            self._prepare(node)

    def release(self) -> None:
        for variant in self._variants.values():
            variant.release()
        self._variants.clear()
        for batch in self._batches.values():
            batch.release()
        self._batches.clear()
        self._states.clear()
        super().release()

    # -- drawing ------------------------------------------------------------------------------

    def draw(
        self,
        framebuffer: moderngl.Framebuffer,
        camera: Camera | None = None,
        *,
        mode: int = moderngl.TRIANGLES,
        inputs: FrameInputs | None = None,
        diagnose: bool = False,
        samples: list[tuple[Node, int]] | None = None,
    ) -> FrameStats:
        """Clear ``framebuffer`` to the scene's background and draw every visible node into it.

        ``camera`` overrides the scene's camera (the viewer's free camera); ``mode`` POINTS draws
        each mesh's vertices (the viewer's point mode); ``inputs`` are the clock and mouse
        (time 0 by default). ``diagnose`` reports (through ``report``, once each) what would make
        the picture silently wrong: uniforms nothing sets, vertex inputs nothing feeds, nodes that
        drew no pixels. Raises UniformError when a node's extra uniform does not fit the
        program's type for it (strict mode). ``samples``, given a list, receives (node, samples
        that passed the depth test) for each draw, in draw order: the viewer's pixel inspector
        draws one scissored pixel so and takes the last node with samples as the one seen there.
        """
        ctx = self.ctx
        scene = self.scene
        cam = camera or scene.camera
        framebuffer.use()
        width, height = framebuffer.size
        ctx.viewport = (0, 0, width, height)
        bg = scene.render.background
        framebuffer.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        stats = FrameStats()
        if width == 0 or height == 0:
            return stats
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="

        inputs = inputs or FrameInputs()
        light = scene.light
        # The frame's values are computed again only when the camera, light, size or clock change.
        frame_key = (cam.position, cam.target, cam.up, cam.fov_y, cam.near, cam.far, light.position, light.colour,
                     light.ambient, light.diffuse, light.specular, light.direction, light.constant, light.linear,
                     light.quadratic, width, height, inputs)
        if frame_key != self._frame_key:
            self._frame = frame_values(cam, light, (width, height), inputs)
            self._frame_key = frame_key
        run = _Run(framebuffer, self._frame, mode, diagnose, samples, stats)
        # Runs of consecutive nodes that share everything but their transforms are drawn as one
        # instanced call (built-in programs only): never across another node, so the picture is
        # the same as one draw per node. Diagnosis and the inspector count samples per node.
        batching = self.batching and not diagnose and samples is None and mode == moderngl.TRIANGLES
        pending: list[tuple[Node, _NodeState]] = []
        leader: Node | None = None
        leader_prog: Program | None = None  # what the run's nodes are drawn with
        chosen: dict[str, tuple[Program, bool]] = {}  # program name -> (what draws it, batchable)
        for node, state in self._ordered(cam):
            found = chosen.get(node.program)
            if found is None:
                prog = self.programs.get(node.program) or self.program(node.program)
                if not prog.ok:  # never compiled (non-strict only): show the silhouette meanwhile
                    prog = self.program("fallback")
                found = chosen[node.program] = (prog, batching and self._batchable(prog))
            prog, batchable = found
            if batchable and node.instances == 1:
                if leader is not None and alike(node, leader):
                    pending.append((node, state))
                    continue
                self._flush(run, pending, leader_prog)
                pending, leader, leader_prog = [(node, state)], node, prog
                continue
            self._flush(run, pending, leader_prog)
            pending, leader, leader_prog = [], None, None
            self._draw_node(run, node, state, prog)
        self._flush(run, pending, leader_prog)
        ctx.disable(moderngl.CULL_FACE)
        ctx.disable(moderngl.BLEND)
        framebuffer.depth_mask = True
        for (node, prog_name), query in zip(run.queried, self._queries):
            count = query.samples
            if run.samples is not None:
                run.samples.append((node, count))
            if diagnose and count == 0:
                self.report_once(self._no_pixels(node, prog_name, cam, width / height))
        for key in [k for k in self._batches if k not in run.batches]:  # runs that are gone (an edit)
            self._batches.pop(key).release()
        return stats

    # -- one draw -----------------------------------------------------------------------------

    def _use_program(self, run: _Run, prog: Program) -> tuple[ProgramBindings, dict[str, tuple[moderngl.Uniform, bytes]]]:
        """``prog``'s bindings and frame writes, writing the frame uniforms on its first use this frame."""
        b = self.bindings(prog)
        key = id(prog)
        writes = run.restore.get(key)
        if writes is None:
            writes = run.restore[key] = frame_writes(b, run.frame)
            for member, data in writes.values():
                member.write(data)
            run.overridden[key] = frozenset()
            if run.diagnose:
                self._diagnose_program(prog, b)
        return b, writes

    def _setup_draw(self, run: _Run, node: Node, state: _NodeState, prog: Program) -> tuple[ProgramBindings, dict[str, np.ndarray]]:
        """Everything but the draw call: uniforms, overrides, draw state, textures. Returns the
        program's bindings and the frame this node sees."""
        ctx = self.ctx
        b, writes = self._use_program(run, prog)
        key = id(prog)
        draw_key = (prog.generation, prog.name, node.shape, _material_key(node),
                    tuple(node.uniforms.items()), tuple(node.textures.items()), state.version)
        if draw_key != state.draw_key and self.strict and b.wrong_type:
            self._refuse_wrong_types(prog)
        if draw_key != state.draw_key:
            self._pack(node, state, prog, b)
            state.draw_key = draw_key
        # Frame uniforms an earlier node of this program set from its own uniforms (or from
        # a view without translation) come back; this node's own take their place.
        node_frame = run.frame
        own = state.frame_overrides
        fixed: dict[str, tuple[moderngl.Uniform, bytes]] = {}
        if not node.view_translation:
            if run.fixed_frame is None:
                run.fixed_frame = without_translation(run.frame)
            node_frame = run.fixed_frame
            fixed = frame_writes(b, node_frame, only=VIEW_SEMANTICS, skip=own)
            own = own | frozenset(fixed)
        if run.overridden[key] or own:
            for name in run.overridden[key] - own:
                member, data = writes[name]
                member.write(data)
            for member, data in fixed.values():
                member.write(data)
            run.overridden[key] = own
        if node.cull != run.cull:
            if node.cull == "none":
                ctx.disable(moderngl.CULL_FACE)
            else:
                ctx.enable(moderngl.CULL_FACE)
                ctx.cull_face = "back" if node.cull == "back" else "front"
            run.cull = node.cull
        if node.blend != run.blend:
            if node.blend == "none":
                ctx.disable(moderngl.BLEND)
            else:
                ctx.enable(moderngl.BLEND)
                ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA) if node.blend == "alpha" \
                    else (moderngl.SRC_ALPHA, moderngl.ONE)
            run.blend = node.blend
        if node.depth_write != run.depth_write:
            run.framebuffer.depth_mask = node.depth_write
            run.depth_write = node.depth_write
        for tex, unit in state.textures:
            if run.bound.get(unit) is not tex:  # nodes sharing textures skip the rebind
                tex.use(unit)
                run.bound[unit] = tex
        for member, data in state.writes:
            member.write(data)
        return b, node_frame

    def _draw_node(self, run: _Run, node: Node, state: _NodeState, prog: Program) -> None:
        b, node_frame = self._setup_draw(run, node, state, prog)
        if state.view_writes:
            values = node_values(state.world, node_frame, frozenset(s for _, s in state.view_writes))
            for info, semantic in state.view_writes:
                view_data = uniform_bytes(values[semantic], info)
                if view_data is not None:
                    info.member.write(view_data)
        for block in b.blocks:
            self._write_block(block, state, node_frame)
        assert state.vao is not None
        if run.diagnose or run.samples is not None:
            # A query per draw from a pool (moderngl cannot release one), read after the frame so
            # that no draw waits for the one before it.
            if len(run.queried) == len(self._queries):
                self._queries.append(self.ctx.query(samples=True))
            query = self._queries[len(run.queried)]
            with query:
                state.vao.render(run.mode, instances=node.instances)
            run.queried.append((node, prog.name))
        else:
            state.vao.render(run.mode, instances=node.instances)
        run.stats.draw_calls += 1
        run.stats.triangles += state.triangles * node.instances

    # -- batches ------------------------------------------------------------------------------

    def _batchable(self, prog: Program) -> bool:
        """Whether nodes of ``prog`` may be batched: a built-in program whose instanced variant
        works (user programs keep one draw per node; so do nodes with instances of their own)."""
        name = prog.name
        return name in self._builtin_names and name not in self._unbatchable and name not in self.scene.programs

    @staticmethod
    def _batch_key(node: Node, prog: Program) -> Any:
        """What the nodes of one batch share (see :func:`_alike`), for finding its buffers again."""
        return (prog.name, prog.generation, node.shape, _material_key(node), tuple(node.uniforms.items()),
                tuple(node.textures.items()), node.cull, node.blend, node.depth_write, node.view_translation)

    def _flush(self, run: _Run, items: list[tuple[Node, _NodeState]], prog: Program | None) -> None:
        """Draw a run of alike nodes, all drawn with ``prog``: batched, or one by one."""
        if not items or prog is None:
            return
        batched = self._instanced(prog) if len(items) > 1 else None
        if batched is None:
            for node, state in items:
                self._draw_node(run, node, state, prog)
            return
        leader, _ = items[0]
        key = self._batch_key(leader, prog)
        batch = self._batches.get(key)
        if batch is None:
            batch = self._batches[key] = Batch(_NodeState())
        run.batches.add(key)
        b, _ = self._setup_draw(run, leader, batch.state, batched)
        data = b"".join(instance_bytes(state) for _, state in items)
        mesh = self.mesh(leader.shape, leader.name)
        batch.upload(self.ctx, mesh, batched, data)
        assert batch.vao is not None
        batch.vao.render(moderngl.TRIANGLES, instances=len(items))
        run.stats.draw_calls += 1
        run.stats.triangles += mesh.triangle_count * len(items)

    def _instanced(self, prog: Program) -> Program | None:
        """The instanced variant of built-in ``prog`` (``SHADERLAB_INSTANCED`` defined: matrices per
        instance), compiled on first use; None where it does not compile or still reads the
        matrices as uniforms (normal_mapping's fragment stage does)."""
        variant = self._variants.get(prog.name)
        if variant is None and prog.name not in self._unbatchable:
            spec = self.program_specs()[prog.name]
            try:
                variant = Program(self.ctx, spec.vertex, spec.fragment, prog.name, strict=True,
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

    def _ordered(self, camera: Camera) -> list[tuple[Node, _NodeState]]:
        """Visible nodes, opaque ones first in scene order, then blended ones farthest first."""
        visible = self._visible(self.scene.nodes)
        if all(node.blend == "none" for node, _ in visible):
            return visible
        eye = np.asarray(camera.position, dtype=np.float64)
        opaque = [(n, s) for n, s in visible if n.blend == "none"]
        blended = [(n, s) for n, s in visible if n.blend != "none"]
        blended.sort(key=lambda item: -float(np.linalg.norm(item[1].world[:3, 3] - eye)))
        return opaque + blended

    def _write_block(self, block: BlockBinding, state: _NodeState, frame: dict[str, np.ndarray]) -> None:
        if block.buffer is None:
            return
        base, parts, taken = state.blocks.get(block.name, (b"", [], frozenset()))
        data = bytearray(base.ljust(block.buffer.size, b"\0"))
        view = frozenset(s for _, s in block.semantics if s in VIEW_DEPENDENT)
        values = {**frame, **node_values(state.world, frame, view)} if view else frame
        for member, semantic in block.semantics:
            value = values.get(semantic)
            if value is None or member.offset in taken:
                continue
            fitted = fit(value, member.type)
            packed = block_member_bytes(member, fitted) if fitted is not None else None
            if packed is not None:
                data[member.offset:member.offset + len(packed)] = packed
        for offset, packed in parts:
            data[offset:offset + len(packed)] = packed
        block.buffer.write(bytes(data))
        block.buffer.bind_to_uniform_block(block.binding)

    def _visible(self, nodes: Iterable[Node], parent: _NodeState | None = None,
                 out: list[tuple[Node, _NodeState]] | None = None) -> list[tuple[Node, _NodeState]]:
        """Visible nodes with their states, world matrices brought up to date, parents first."""
        out = [] if out is None else out
        states = self._states
        parent_version = parent.version if parent is not None else 0
        for node in nodes:
            if not node.visible:
                continue
            state = states.get(id(node))
            if state is None:
                state = states[id(node)] = _NodeState()
            key = state.transform_key
            # Identity first: a transform nobody touched is the same tuple as last frame.
            if key is None or parent_version != state.parent_version or not (
                    (node.translate is key[0] or node.translate == key[0])
                    and (node.rotate is key[1] or node.rotate == key[1])
                    and (node.scale is key[2] or node.scale == key[2])):
                local = compose(node.translate, node.rotate, node.scale)
                state.world = parent.world @ local if parent is not None else local
                state.transform_key = (node.translate, node.rotate, node.scale)
                state.parent_version = parent_version
                state.version += 1
            out.append((node, state))
            if node.children:
                self._visible(node.children, state, out)
        return out

    def _pack(self, node: Node, state: _NodeState, prog: Program, b: ProgramBindings) -> None:
        """Pack everything this node writes per draw, for the current program generation."""
        for tex_name in node.textures.values():
            self.texture(tex_name)
        mesh = self.mesh(node.shape, node.name)
        writes: dict[str, bytes] = {}
        uniforms = prog.uniforms
        where = self.scene.path or self.scene.name

        def put(name: str, value: Any) -> None:
            info = uniforms.get(name)
            if info is None or info.is_sampler:
                return
            try:
                data = _packed(info, _active_part(info, value, b.declared_lengths.get(name)), node, prog, where)
                # A uniform array given fewer elements than it has (pack_uniform allows that):
                # moderngl writes whole arrays only, so the rest are zeros. (element_size is
                # missing from moderngl's type stubs.)
                full = info.member.array_length * int(getattr(info.member, "element_size", 0) or 0)
                writes[name] = data.ljust(full, b"\0")
            except UniformError as exc:
                if self.strict:
                    raise
                self.report_once(f"{exc}; the value is not sent")

        wanted = b.node_semantics
        values = {**material_values(node.material), **node_values(state.world, None, wanted - VIEW_DEPENDENT)}
        view_writes: list[tuple[UniformInfo, str]] = []
        for info, semantic in b.node:
            if info.name in node.uniforms:
                continue
            if semantic in VIEW_DEPENDENT:
                view_writes.append((info, semantic))
                continue
            data = uniform_bytes(values[semantic], info)
            if data is not None:
                writes[info.name] = data
        textures = self._node_textures(node, prog, b)
        bound_samplers = {sampler for sampler, _ in textures}
        for name in uniforms:
            if name.startswith("has_"):
                put(name, 1 if name[4:] in bound_samplers or name[4:] in node.textures else 0)
        for name, default in DEFAULT_UNIFORMS.items():
            put(name, default)
        for name, value in node.uniforms.items():
            put(name, value)

        state.blocks = {}
        for block in b.blocks:
            state.blocks[block.name] = self._pack_block(block, node, values, prog)
        state.writes = [(uniforms[name].member, data) for name, data in writes.items()]
        state.view_writes = view_writes
        frame_names = {info.name for info, _ in b.frame}
        state.frame_overrides = frozenset(name for name in node.uniforms if name in frame_names)
        state.textures = [(texture, unit) for _, (texture, unit) in textures]
        state.vao = mesh.vertex_array(prog)
        state.triangles = mesh.triangle_count

    def _node_textures(self, node: Node, prog: Program, b: ProgramBindings) -> list[tuple[str, tuple[Any, int]]]:
        """(sampler, (texture, unit)) for every sampler of ``prog``: the node's texture of that
        name (or of the name it aliases), else black, so a picture never depends on draw order."""
        out: list[tuple[str, tuple[Any, int]]] = []
        blanks: list[tuple[str, tuple[Any, int]]] = []
        for sampler, (info, unit) in prog.samplers.items():
            tex_name = node.textures.get(sampler)
            if tex_name is None and sampler in b.aliases:
                tex_name = node.textures.get(b.aliases[sampler])
            if tex_name is None:
                if info.is_2d_sampler or info.is_cube_sampler:
                    blanks.append(("", (self.blank_texture(info.is_cube_sampler), unit)))
                continue
            texture = self.texture(tex_name)
            is_cube = isinstance(texture, moderngl.TextureCube)
            if not (info.is_2d_sampler or info.is_cube_sampler):
                problem = (
                    f"{self.scene.path or self.scene.name}: node '{node.name}': sampler '{sampler}' is declared "
                    f"{info.type_name} in program '{prog.name}', and texture '{tex_name}' is bound to it, but shaderlab "
                    f"binds 2D textures and cube maps only: declare it {'samplerCube' if is_cube else 'sampler2D'}"
                )
                if self.strict:
                    raise SceneError(problem)
                self.report_once(problem + " (left unbound)")
                continue
            if (is_cube and not info.is_cube_sampler) or (not is_cube and not info.is_2d_sampler):
                kind = "a cube map" if is_cube else "a 2D texture"
                problem = (
                    f"{self.scene.path or self.scene.name}: node '{node.name}': sampler '{sampler}' is a "
                    f"{info.type_name} in program "
                    f"'{prog.name}', but texture '{tex_name}' is {kind}; bind a "
                    f"{'2D texture' if is_cube else 'cube map'} or change the sampler's type"
                )
                if self.strict:
                    raise SceneError(problem)
                self.report_once(problem + " (left unbound)")
                if info.is_2d_sampler or info.is_cube_sampler:
                    blanks.append(("", (self.blank_texture(info.is_cube_sampler), unit)))
                continue
            out.append((sampler, (texture, unit)))
        return out + blanks

    def _pack_block(self, block: BlockBinding, node: Node, values: dict[str, np.ndarray],
                    prog: Program) -> tuple[bytes, list[tuple[int, bytes]], frozenset[int]]:
        """A block's node-scope bytes and the members the node's uniforms set."""
        if block.buffer is None or not block.layout.members:
            return b"", [], frozenset()
        data = bytearray(block.layout.size)
        for member, semantic in block.semantics:
            value = values.get(semantic)
            if value is None or semantic in VIEW_DEPENDENT:
                continue
            fitted = fit(value, member.type)
            packed = block_member_bytes(member, fitted) if fitted is not None else None
            if packed is not None:
                data[member.offset:member.offset + len(packed)] = packed
        parts: list[tuple[int, bytes]] = []
        for name, given in node.uniforms.items():
            found = block.names.get(name)
            if found is None:
                continue
            packed = block_member_bytes(found, np.asarray(given, dtype=np.float64))
            if packed is None:
                problem = (f"{self.scene.path or self.scene.name}: node '{node.name}', program '{prog.name}': uniform "
                           f"block '{block.name}' member '{name}' is {found.type}"
                           f"{f'[{found.count}]' if found.count > 1 else ''}: {given!r} does not fit it")
                if self.strict:
                    raise UniformError(problem)
                self.report_once(problem + "; the value is not sent")
                continue
            parts.append((found.offset, packed))
        return bytes(data), parts, frozenset(offset for offset, _ in parts)

    # -- diagnosis ----------------------------------------------------------------------------

    def diagnose_programs(self, names: Iterable[str] | None = None) -> None:
        """Report (once each) the uniforms nothing sets, the inputs nothing feeds and the blocks
        that cannot be filled, for the compiled programs ``names`` (all loaded ones by default):
        the checks of ``draw(diagnose=True)`` that need no frame, for after a recompile."""
        for name in list(names if names is not None else self.programs):
            prog = self.programs.get(name)
            if prog is not None and prog.ok:
                self._diagnose_program(prog, self.bindings(prog))

    def _refuse_wrong_types(self, prog: Program) -> None:
        """Strict mode: a uniform of the renderer's name declared with another type is an error,
        as in ``check`` (the viewer reports it among the diagnoses and draws on)."""
        from shaderlab.render._diagnose import program_errors

        errors = program_errors(self.scene, prog)
        if errors:
            raise ShaderError(f"program '{prog.name}' cannot be drawn:\n" + "\n".join(errors))

    def _diagnose_program(self, prog: Program, b: ProgramBindings) -> None:
        from shaderlab.render._diagnose import program_warnings

        for message in program_warnings(self.scene, prog, b):
            self.report_once(message)

    def _no_pixels(self, node: Node, prog_name: str, camera: Camera, aspect: float) -> str:
        from shaderlab.render._diagnose import no_pixels_message

        state = self._states[id(node)]
        mesh = self.meshes.get(node.shape)
        return no_pixels_message(self.scene, node, prog_name, camera, aspect, state.world,
                                 mesh.bounds if mesh is not None else None)


def _active_part(info: UniformInfo, value: Any, declared: int | None) -> Any:
    """The elements of an array value the driver kept: it drops a uniform array's unused tail (and
    reports ``vec3 lights[8]`` read up to lights[2] as 3 long), so a value that fits the declared
    length is cut to the active one. A value longer than declared is left for pack_uniform to refuse."""
    if declared is None or declared <= info.array_length:
        return value
    arr = np.asarray(value)
    per = info.components
    if arr.ndim == 1 and per * info.array_length < arr.size <= per * declared:
        return arr[: per * info.array_length]
    if arr.ndim >= 2 and info.array_length < arr.shape[0] <= declared and (
            arr.ndim == 3 or arr[0].size == per):
        return arr[: info.array_length]
    return value


def _material_key(node: Node) -> tuple[Any, ...]:
    m = node.material
    return (m.ambient, m.diffuse, m.specular, m.emissive, m.shininess)


def _packed(info: UniformInfo, value: Any, node: Node, prog: Program, where: Path | str) -> bytes:
    try:
        return pack_uniform(info, value)
    except UniformError as exc:
        raise UniformError(f"{where}: node '{node.name}', program '{prog.name}': {exc}") from None
