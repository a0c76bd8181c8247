"""The GPU objects a scene needs, made once and kept for every frame that follows.

Programs are compiled on first use and resolved against the conventions table once per compile
(:mod:`shaderlab.render._bindings`); textures, meshes and the blank textures that unbound
samplers read are made once each, named by the scene. Errors name the scene file, the node or
texture, and the fix. :class:`~shaderlab.render.Renderer` draws with what this holds.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import moderngl

from shaderlab import _log
from shaderlab.assets import load_cube_faces, load_image, load_model
from shaderlab.errors import AssetError, GeometryError, SceneError, ShaderError
from shaderlab.gl import (
    AttributelessDraws,
    GpuMesh,
    InstanceBuffers,
    Program,
    TextureSlot,
    cube_map,
    texture_2d,
    upload,
)
from shaderlab.gl._lifetime import Releasable
from shaderlab.render._bindings import ProgramBindings, bind_program
from shaderlab.render._shared import SharedResources
from shaderlab.render._vertex_draw import VertexDraw, infer_vertex_draw, unknown_count_message
from shaderlab.scene import (
    SHAPES,
    DrawSpec,
    Node,
    ProgramSpec,
    Scene,
    ShapeSpec,
    TextureSpec,
    UniformValue,
    builtin_programs,
)

__all__ = ["SceneResources"]

log = _log.get(__name__)


class SceneResources(Releasable):
    """Programs, textures and meshes of ``scene`` on ``ctx``, each made on first use and kept.

    ``strict=False`` records a program's failed first compile in its ``error`` instead of raising
    (``Program.ok`` is then false); problems the caller may skip go to ``report`` once each
    (:meth:`report_once`). With ``shared``, the programs and textures it keeps are taken from it
    (and made into it) and left to it at ``release()``: see :mod:`shaderlab.render._shared`.
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        scene: Scene,
        *,
        strict: bool = True,
        report: Callable[[str], None] | None = None,
        shared: SharedResources | None = None,
    ) -> None:
        self.ctx = ctx
        self.scene = scene
        self.strict = strict
        self.shared = shared
        self._report = report or (lambda message: log.warning("%s", message))
        self._reported: set[str] = set()
        self._blanks: dict[str, moderngl.Texture | moderngl.TextureCube] = {}
        self.programs: dict[str, Program] = {}
        self.textures: dict[str, moderngl.Texture | moderngl.TextureCube] = {}
        # Render passes' outputs by name (owned by the pass runner, not released here), and the
        # samplers a pass binds for the nodes it draws: (sampler, texture name).
        self.pass_textures: dict[str, TextureSlot] = {}
        self.pass_bindings: tuple[tuple[str, str], ...] = ()
        self.pass_uniforms: tuple[tuple[str, UniformValue], ...] = ()  # set on every node a pass draws
        self.meshes: dict[ShapeSpec, GpuMesh] = {}
        # Per node's instance_attributes (by the arrays' identities): their buffers.
        self._instances: dict[tuple[tuple[str, int], ...], InstanceBuffers] = {}
        self._bindings: dict[int, ProgramBindings] = {}
        self.attributeless = AttributelessDraws(ctx)
        self._vertex_draws: dict[tuple[int, int, DrawSpec | None], VertexDraw] = {}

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
            found = spec

            def make() -> Program:
                return Program(self.ctx, found.vertex, found.fragment, name, strict=self.strict,
                               include_dirs=found.include_dirs, defines=dict(found.defines), root=found.root,
                               style=found.style, vertex_mode=found.vertex_mode,
                               trusted=found.builtin and not found.defines)

            prog = make() if self.shared is None else self.shared.program(spec, self.strict, make)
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

    def texture(self, name: str) -> moderngl.Texture | moderngl.TextureCube | TextureSlot:
        slot = self.pass_textures.get(name)
        if slot is not None:
            return slot
        tex = self.textures.get(name)
        if tex is None:
            spec = self.scene.textures.get(name)
            if spec is None:
                raise SceneError(f"texture '{name}' is not defined; known textures: {', '.join(sorted(self.scene.textures)) or 'none'}")
            try:
                tex = self._make_texture(spec)
            except AssetError as exc:
                raise AssetError(f"{self.scene.path or self.scene.name}: texture '{name}': {exc}") from None
            self.textures[name] = tex
        return tex

    def _make_texture(self, spec: TextureSpec) -> moderngl.Texture | moderngl.TextureCube:
        """``spec``'s texture: decoded (assets keep decoded files), then uploaded, or taken from
        ``shared`` where it keeps it."""
        if spec.kind == "2d":
            image = spec.image if spec.image is not None else load_image(spec.file) if spec.file is not None else None
            if image is not None:
                def make_2d() -> moderngl.Texture | moderngl.TextureCube:
                    return texture_2d(self.ctx, image, wrap=spec.wrap, filter=spec.filter)

                shared = self.shared is not None and self.shared.share(spec)
                return self.shared.texture(spec, image, make_2d) if shared and self.shared else make_2d()
        source: Path | dict[str, Path] = spec.cube_folder if spec.cube_folder else dict(spec.cube_faces)
        faces = load_cube_faces(source)

        def make_cube() -> moderngl.Texture | moderngl.TextureCube:
            return cube_map(self.ctx, faces, filter=spec.filter)

        return self.shared.texture(spec, faces, make_cube) if self.shared and self.shared.share(spec) else make_cube()

    def mesh(self, shape: ShapeSpec, node_name: str = "") -> GpuMesh:
        gpu = self.meshes.get(shape)
        if gpu is None:
            # A model file was read by the scene loader already; load_model remembers it.
            make = ((lambda file: load_model(file).mesh) if shape.type == "model"
                    else (lambda data: data.mesh) if shape.type == "mesh" else SHAPES.get(shape.type))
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

    def vertex_draw(self, node: Node, prog: Program) -> VertexDraw | None:
        """How ``node`` is drawn without its mesh when ``prog``'s vertex shader reads no vertex
        inputs (:mod:`shaderlab.render._vertex_draw`), decided once per program compile; None
        where it reads inputs and the mesh is drawn. Needs a bound framebuffer (the first time a
        count is inferred from where the vertices land). Reports an unknown count once."""
        if prog.reads_vertex_inputs:
            if node.draw is not None:
                inputs = ", ".join(prog.inputs)
                where = self.scene.path or self.scene.name
                self.report_once(f"{where}: warning: node '{node.name}': draw = {{ vertices = {node.draw.vertices} }} is for a "
                                 f"vertex shader that reads no vertex inputs, but program '{prog.name}' reads "
                                 f"{inputs}; its shape is drawn instead: remove the draw key, or the inputs")
            return None
        key = (id(prog), prog.generation, node.draw)
        found = self._vertex_draws.get(key)
        if found is None:
            found = infer_vertex_draw(prog.vertex_text, node.draw,
                                      lambda count: self.attributeless.vertex_positions(prog, count))
            self._vertex_draws[key] = found
            log.info("program '%s' reads no vertex inputs: node '%s' drawn once as %d vertices (%s): %s",
                     prog.name, node.name, found.vertices, found.primitive, found.how)
        if not found.known:
            self.report_once(unknown_count_message(str(prog.vertex_path), node.name, prog.name, found))
        return found

    def instance_buffers(self, node: Node) -> InstanceBuffers | None:
        """The buffers of ``node``'s per-instance arrays (made once per set of arrays), or None."""
        if not node.instance_attributes:
            return None
        key = tuple((name, id(values)) for name, values in node.instance_attributes.items())
        found = self._instances.get(key)
        if found is None:
            where = self.scene.path or self.scene.name
            for name, values in node.instance_attributes.items():
                if values.count < node.instances:  # the GPU would read past the buffer's end
                    raise SceneError(f"{where}: node '{node.name}': instance_attributes.{name} has {values.count} "
                                     f"elements, but the node draws {node.instances} instances: give one per "
                                     "instance (or leave instances to default to the arrays' length)")
            found = self._instances[key] = InstanceBuffers(
                self.ctx, {name: values.values for name, values in node.instance_attributes.items()})
        return found

    def _prepare(self, node: Node) -> None:
        self.program(node.program)
        self.mesh(node.shape, node.name)
        for tex in node.textures.values():
            self.texture(tex)

    def bindings(self, prog: Program) -> ProgramBindings:
        """``prog`` resolved against the conventions table, for its current compile."""
        if self.shared is not None and self.shared.owns_program(prog):
            return self.shared.bindings(prog)
        found = self._bindings.get(id(prog))
        if found is None or found.generation != prog.generation:
            if found is not None:
                found.release()
            found = self._bindings[id(prog)] = bind_program(self.ctx, prog)
        return found

    def report_once(self, message: str) -> None:
        """Pass ``message`` to ``report`` unless it was already reported."""
        if message not in self._reported:
            self._reported.add(message)
            self._report(message)

    def blank_texture(self, cube: bool) -> moderngl.Texture | moderngl.TextureCube:
        """A 1x1 opaque black 2D texture or cube map, made once."""
        key = "cube" if cube else "2d"
        tex = self._blanks.get(key)
        if tex is None:
            black = bytes((0, 0, 0, 255))
            tex = self.ctx.texture_cube((1, 1), 4, black * 6) if cube else self.ctx.texture((1, 1), 4, black)
            self._blanks[key] = tex
        return tex

    def release(self) -> None:
        self.attributeless.release()
        self._vertex_draws.clear()
        for tex in self._blanks.values():
            tex.release()
        self._blanks.clear()
        for mesh in self.meshes.values():
            mesh.release()
        for buffers in self._instances.values():
            buffers.release()
        self._instances.clear()
        for tex in self.textures.values():
            if self.shared is None or not self.shared.owns_texture(tex):
                tex.release()
        for prog in self.programs.values():
            if self.shared is None or not self.shared.owns_program(prog):
                prog.release()
        for bindings in self._bindings.values():
            bindings.release()
        self._bindings.clear()
        self.meshes.clear()
        self.textures.clear()
        self.programs.clear()
