"""Drawing a scene into a framebuffer: the one draw loop the viewer and headless renders share.

Per frame the renderer sets the camera and light uniforms once per program, then per node only
writes bytes it packed earlier: the node's matrices, material, texture flags and extra uniforms are
packed when they change (compared by value), not every frame.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from shaderlab.assets import load_cube_faces, load_image, load_model
from shaderlab.conventions import DEFAULT_UNIFORMS, FRAME_UNIFORMS, MATERIAL_UNIFORMS, NODE_UNIFORMS
from shaderlab.errors import AssetError, GeometryError, SceneError, ShaderError, UniformError
from shaderlab.gl import GpuMesh, Program, UniformInfo, cube_map, pack_uniform, texture_2d, upload
from shaderlab.math import compose, normal_matrix
from shaderlab.scene import SHAPES, Camera, Node, ProgramSpec, Scene, ShapeSpec, builtin_programs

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
    matrix_bytes: tuple[bytes, bytes] = (b"", b"")
    draw_key: Any = None
    writes: list[tuple[moderngl.Uniform, bytes]] = field(default_factory=list)
    textures: list[tuple[Any, int]] = field(default_factory=list)
    vao: moderngl.VertexArray | None = None
    triangles: int = 0


class Renderer:
    """Turns a Scene into GPU objects once and draws it into any framebuffer.

    Programs, textures and meshes are created in the constructor: a compile error, a missing
    texture or bad shape parameters raise here (ShaderError, AssetError, SceneError), before any
    frame. Nodes may be edited between frames; new shapes, programs or textures are loaded on use.

    ``strict=False`` is the live viewer's mode: a program whose first compile fails draws its nodes
    with the built-in ``fallback`` program until it compiles, and a node uniform that does not fit
    its program's type is skipped; each such problem goes to ``report`` once instead of raising.
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        scene: Scene,
        *,
        strict: bool = True,
        report: Callable[[str], None] | None = None,
    ) -> None:
        self.ctx = ctx
        self.scene = scene
        self.strict = strict
        self._report = report or (lambda message: log.warning("%s", message))
        self._reported: set[str] = set()
        self._blanks: dict[str, moderngl.Texture | moderngl.TextureCube] = {}
        self.programs: dict[str, Program] = {}
        self.textures: dict[str, moderngl.Texture | moderngl.TextureCube] = {}
        self.meshes: dict[ShapeSpec, GpuMesh] = {}
        self._states: dict[int, _NodeState] = {}
        for node in scene.all_nodes():
            self._prepare(node)

    # -- resources ----------------------------------------------------------------------------

    def program_specs(self) -> dict[str, ProgramSpec]:
        """Every program a node may use: the built-ins, then the scene's (which win)."""
        return {**builtin_programs(), **self.scene.programs}

    def program(self, name: str) -> Program:
        """The compiled program ``name``, compiling it on first use (raises ShaderError)."""
        prog = self.programs.get(name)
        if prog is None:
            spec = self.program_specs().get(name)
            if spec is None:
                known = ", ".join(sorted(self.program_specs()))
                raise SceneError(f"program '{name}' is not defined; known programs: {known}")
            prog = Program(self.ctx, spec.vertex, spec.fragment, name, strict=self.strict,
                           include_dirs=spec.include_dirs, defines=dict(spec.defines), root=spec.root)
            self.programs[name] = prog
        return prog

    def reload(self, *, only_if_changed: bool = False) -> dict[str, ShaderError]:
        """Recompile every loaded program; those that fail keep drawing their last good version."""
        errors: dict[str, ShaderError] = {}
        for name, prog in self.programs.items():
            err = prog.reload(only_if_changed=only_if_changed)
            if err is not None:
                errors[name] = err
        return errors

    def texture(self, name: str) -> moderngl.Texture | moderngl.TextureCube:
        tex = self.textures.get(name)
        if tex is None:
            spec = self.scene.textures.get(name)
            if spec is None:
                raise SceneError(f"texture '{name}' is not defined; known textures: {', '.join(sorted(self.scene.textures)) or 'none'}")
            try:
                if spec.kind == "2d" and spec.image is not None:  # embedded in a model file
                    tex = texture_2d(self.ctx, spec.image)
                elif spec.kind == "2d" and spec.file is not None:
                    tex = texture_2d(self.ctx, load_image(spec.file))
                else:
                    source: Path | dict[str, Path] = spec.cube_folder if spec.cube_folder else dict(spec.cube_faces)
                    tex = cube_map(self.ctx, load_cube_faces(source))
            except AssetError as exc:
                raise AssetError(f"{self.scene.path or self.scene.name}: texture '{name}': {exc}") from None
            self.textures[name] = tex
        return tex

    def mesh(self, shape: ShapeSpec, node_name: str = "") -> GpuMesh:
        gpu = self.meshes.get(shape)
        if gpu is None:
            # A model file was read by the scene loader already; load_model remembers it.
            make = (lambda file: load_model(file).mesh) if shape.type == "model" else SHAPES.get(shape.type)
            if make is None:
                raise SceneError(f"node '{node_name}': unknown shape type '{shape.type}'; shapes: {', '.join(SHAPES)}, model")
            try:
                data = make(**shape.kwargs())
            except (GeometryError, AssetError) as exc:
                where = self.scene.path or self.scene.name
                raise SceneError(f"{where}: node '{node_name}': shape: {exc}") from None
            gpu = upload(self.ctx, data)
            self.meshes[shape] = gpu
        return gpu

    def _prepare(self, node: Node) -> None:
        self.program(node.program)
        self.mesh(node.shape, node.name)
        for tex in node.textures.values():
            self.texture(tex)

    def report_once(self, message: str) -> None:
        """Pass ``message`` to ``report`` unless it was already reported."""
        if message not in self._reported:
            self._reported.add(message)
            self._report(message)

    def _blank_texture(self, cube: bool) -> moderngl.Texture | moderngl.TextureCube:
        """A 1x1 opaque black 2D texture or cube map, made once."""
        key = "cube" if cube else "2d"
        tex = self._blanks.get(key)
        if tex is None:
            black = bytes((0, 0, 0, 255))
            tex = self.ctx.texture_cube((1, 1), 4, black * 6) if cube else self.ctx.texture((1, 1), 4, black)
            self._blanks[key] = tex
        return tex

    def release(self) -> None:
        for tex in self._blanks.values():
            tex.release()
        self._blanks.clear()
        for mesh in self.meshes.values():
            mesh.release()
        for tex in self.textures.values():
            tex.release()
        for prog in self.programs.values():
            prog.release()
        self.meshes.clear()
        self.textures.clear()
        self.programs.clear()
        self._states.clear()

    # -- drawing ------------------------------------------------------------------------------

    def draw(
        self, framebuffer: moderngl.Framebuffer, camera: Camera | None = None, *, mode: int = moderngl.TRIANGLES
    ) -> FrameStats:
        """Clear ``framebuffer`` to the scene's background and draw every visible node into it.

        ``camera`` overrides the scene's camera (the viewer's free camera); ``mode`` POINTS draws
        each mesh's vertices (the viewer's point mode). Raises UniformError when a node's extra
        uniform does not fit the program's type for it (strict mode).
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

        clip = cam.world_to_clip(width / height).T.astype(np.float32).tobytes()
        eye = np.asarray(cam.position, dtype=np.float32).tobytes()
        light = np.asarray(scene.light.position, dtype=np.float32).tobytes()
        frame = (clip, eye, light)
        prepared: set[int] = set()

        cull: str | None = None
        bound: dict[int, Any] = {}  # texture unit -> what this frame bound there
        for node, state in self._visible(scene.nodes):
            prog = self.programs.get(node.program) or self.program(node.program)
            if not prog.ok:  # never compiled (non-strict only): show the silhouette meanwhile
                prog = self.program("fallback")
            if id(prog) not in prepared:
                for name, data in zip(FRAME_UNIFORMS, frame):
                    info = prog.uniforms.get(name)
                    if info is not None:
                        info.member.write(data)
                prepared.add(id(prog))
            draw_key = (prog.generation, prog.name, node.shape, _material_key(node),
                        tuple(node.uniforms.items()), tuple(node.textures.items()), state.version)
            if draw_key != state.draw_key:
                self._pack(node, state, prog)
                state.draw_key = draw_key
            if node.cull != cull:
                if node.cull == "none":
                    ctx.disable(moderngl.CULL_FACE)
                else:
                    ctx.enable(moderngl.CULL_FACE)
                    ctx.cull_face = "back" if node.cull == "back" else "front"
                cull = node.cull
            for tex, unit in state.textures:
                if bound.get(unit) is not tex:  # nodes sharing textures skip the rebind
                    tex.use(unit)
                    bound[unit] = tex
            for member, data in state.writes:
                member.write(data)
            assert state.vao is not None
            state.vao.render(mode)
            stats.draw_calls += 1
            stats.triangles += state.triangles
        ctx.disable(moderngl.CULL_FACE)
        return stats

    def _visible(self, nodes: Iterable[Node], parent: _NodeState | None = None) -> Iterable[tuple[Node, _NodeState]]:
        """Visible nodes with their states, world matrices brought up to date, parents first."""
        for node in nodes:
            if not node.visible:
                continue
            state = self._states.get(id(node))
            if state is None:
                state = self._states[id(node)] = _NodeState()
            key = (node.translate, node.rotate, node.scale)
            parent_version = parent.version if parent is not None else 0
            if key != state.transform_key or parent_version != state.parent_version:
                local = compose(node.translate, node.rotate, node.scale)
                state.world = parent.world @ local if parent is not None else local
                state.matrix_bytes = (
                    state.world.T.astype(np.float32).tobytes(),
                    normal_matrix(state.world).T.astype(np.float32).tobytes(),
                )
                state.transform_key = key
                state.parent_version = parent_version
                state.version += 1
            yield node, state
            if node.children:
                yield from self._visible(node.children, state)

    def _pack(self, node: Node, state: _NodeState, prog: Program) -> None:
        """Pack everything this node writes per draw, for the current program generation."""
        for tex_name in node.textures.values():
            self.texture(tex_name)
        mesh = self.mesh(node.shape, node.name)
        writes: dict[str, bytes] = {}
        uniforms = prog.uniforms

        def put(name: str, value: Any) -> None:
            info = uniforms.get(name)
            if info is None or info.is_sampler:
                return
            try:
                data = _packed(info, value, node, prog, self.scene.path or self.scene.name)
                # A uniform array given fewer elements than it has (pack_uniform allows that):
                # moderngl writes whole arrays only, so the rest are zeros. (element_size is
                # missing from moderngl's type stubs.)
                full = info.member.array_length * int(getattr(info.member, "element_size", 0) or 0)
                writes[name] = data.ljust(full, b"\0")
            except UniformError as exc:
                if self.strict:
                    raise
                self.report_once(f"{exc}; the value is not sent")

        for name, data in zip(NODE_UNIFORMS, state.matrix_bytes):
            if name in uniforms:
                writes[name] = data
        m = node.material
        for field_name, names in MATERIAL_UNIFORMS.items():
            for name in names:
                put(name, getattr(m, field_name))
        for name in uniforms:
            if name.startswith("has_"):
                put(name, 1 if name[4:] in node.textures else 0)
        for name, default in DEFAULT_UNIFORMS.items():
            put(name, default)
        for name, value in node.uniforms.items():
            put(name, value)

        textures: list[tuple[Any, int]] = []
        for sampler, tex_name in node.textures.items():
            bound = prog.samplers.get(sampler)
            if bound is None:
                continue  # the program does not sample it (or the driver stripped it)
            info, unit = bound
            texture = self.textures[tex_name]
            is_cube = isinstance(texture, moderngl.TextureCube)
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
                continue
            textures.append((texture, unit))
        # Samplers the node binds nothing to read black, whatever an earlier node or frame left on
        # their unit: the same picture in any draw order, in the viewer as headless.
        taken = {unit for _, unit in textures}
        for info, unit in prog.samplers.values():
            if unit not in taken and (info.is_2d_sampler or info.is_cube_sampler):
                textures.append((self._blank_texture(info.is_cube_sampler), unit))
        state.writes = [(uniforms[name].member, data) for name, data in writes.items()]
        state.textures = textures
        state.vao = mesh.vertex_array(prog)
        state.triangles = mesh.triangle_count


def _material_key(node: Node) -> tuple[Any, ...]:
    m = node.material
    return (m.ambient, m.diffuse, m.specular, m.emissive, m.shininess)


def _packed(info: UniformInfo, value: Any, node: Node, prog: Program, where: Path | str) -> bytes:
    try:
        return pack_uniform(info, value)
    except UniformError as exc:
        raise UniformError(f"{where}: node '{node.name}', program '{prog.name}': {exc}") from None
