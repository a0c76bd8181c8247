"""Shader programs from files: compile, report every diagnostic, recompile keeping the last good one."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import moderngl

from shaderlab import _log
from shaderlab.conventions import ATTRIBUTE_LOCATIONS
from shaderlab.errors import ShaderError
from shaderlab.gl._build_report import (
    build_warnings,
    failure_error,
    for_driver,
    lacks_main_file,
    load_stages,
    named,
    refusal,
    version_mismatch,
)
from shaderlab.gl._feeds import VertexInput, resolve_feeds, vertex_inputs
from shaderlab.gl._infolog import BuildLogs, build_logs
from shaderlab.gl._lifetime import Releasable, require_current
from shaderlab.gl._types import active_attributes
from shaderlab.gl._uniforms import UniformInfo
from shaderlab.shaders import (
    DefineValue,
    Diagnostic,
    ShaderSource,
    check_interface,
    format_diagnostics,
    parse_log,
)

__all__ = ["ATTRIBUTE_SLOTS", "Program"]

log = _log.get(__name__)

# Mesh vertex arrays by attribute location, as in the course framework.
ATTRIBUTE_SLOTS = ATTRIBUTE_LOCATIONS
_STAGE_HEADERS = {"vertex_shader": "vertex", "fragment_shader": "fragment", "geometry_shader": "geometry"}
_PROBE_VERTEX = "#version 410\nvoid main() { gl_Position = vec4(0.0); }\n"


class Program(Releasable):
    """A GL program built from a vertex and a fragment file.

    ``compile()`` raises ShaderError carrying every parsed diagnostic and leaves the previous GL
    program in place, so a live view keeps drawing the last good picture. ``generation`` counts
    successful compiles; objects derived from the GL program (vertex arrays) key on it.
    With ``strict=False`` a failed first compile is recorded in ``error`` instead of raised, and
    ``ok`` says whether there is any program to draw with yet.

    ``#include`` resolves relative to the including file, then each of ``include_dirs``, then the
    built-in library; ``defines`` (name -> value) are inserted after ``#version`` in both stages.
    With ``root``, an include that leaves that folder (other than into the library) is an error.
    After each attempt, ``source_files`` lists every file it read (for a file watcher),
    ``sources`` the prepared stages (None where a file could not be read), and after a success
    ``warnings`` the driver's warnings plus the link-interface findings of
    :func:`~shaderlab.shaders.check_interface` (``check_interface=False`` leaves those out).

    ``style`` adapts files written for another host (``"shadertoy"``, ``"legacy"``: see
    :mod:`shaderlab.shaders._styles`). ``vertex_mode`` ``"fullscreen"`` or ``"surface"`` ignores
    ``vertex`` and writes a vertex shader for the fragment file at each compile, feeding its inputs
    by their names (on the full-screen triangle, or on a shape in a scene).
    """

    #: Vertex outputs transform feedback captures (the debugger's; none for drawing).
    varyings: tuple[str, ...] = ()

    def __init__(
        self,
        ctx: moderngl.Context,
        vertex: str | os.PathLike[str],
        fragment: str | os.PathLike[str],
        name: str | None = None,
        *,
        strict: bool = True,
        include_dirs: Sequence[os.PathLike[str] | str] = (),
        defines: Mapping[str, DefineValue] | None = None,
        check_interface: bool = True,
        root: os.PathLike[str] | str | None = None,
        style: str = "",
        vertex_mode: str = "",
        trusted: bool = False,
    ) -> None:
        self.ctx = ctx
        # shaderlab's own shaders cannot crash the driver: they skip the compile worker (a process
        # and a context of its own, a quarter of a second of a cold render) and the uncached build
        # that reads the driver's logs (see _build).
        self.trusted = trusted
        self.vertex_path = Path(vertex)
        self.fragment_path = Path(fragment)
        self.name = name or self.vertex_path.stem
        self.include_dirs: tuple[Path, ...] = tuple(Path(d) for d in include_dirs)
        self.root = Path(root) if root is not None else None
        self.defines: dict[str, DefineValue] = dict(defines or {})
        self.check_interface = check_interface
        self.style = style
        self.vertex_mode = vertex_mode
        self.generation = 0
        self.error: ShaderError | None = None
        self.uniforms: dict[str, UniformInfo] = {}
        self.samplers: dict[str, tuple[UniformInfo, int]] = {}
        # Active vertex inputs (the renderer resolves what feeds them per mesh and node), and what
        # the five arrays alone feed: an input by its name or location -> the array's slot.
        self.inputs: dict[str, VertexInput] = {}
        self.attribute_slots: dict[str, int] = {}
        # Active vertex inputs that no array of a plain mesh feeds (they read the GL default, 0, 0, 0, 1).
        self.unfed_inputs: list[str] = []
        # The driver text of the vertex stage that linked (the last good one, as ``gl``).
        self.vertex_text: str | None = None
        self.warnings: list[Diagnostic] = []
        self.sources: tuple[ShaderSource, ShaderSource] | None = None
        self._warning_sources: tuple[ShaderSource, ...] = ()
        self._source_files: tuple[Path, ...] = tuple(dict.fromkeys(self.files))
        self._gl: moderngl.Program | None = None
        self._texts: tuple[str, str] | None = None
        self._logs: BuildLogs | None = None  # the driver's logs of the last build
        if strict:
            self.compile()
        else:
            # The live loop: a program that has never compiled still exists, so that the next save
            # of its files can bring it up; ``ok`` stays False until then.
            self.reload()

    @property
    def gl(self) -> moderngl.Program:
        if self._gl is None:  # only reachable when the first compile failed and was caught
            raise ShaderError(f"program '{self.name}' has never compiled")
        return self._gl

    @property
    def ok(self) -> bool:
        """True once a compile has succeeded (the last good program may be older than the files)."""
        return self._gl is not None

    @property
    def reads_vertex_inputs(self) -> bool:
        """Whether the linked vertex shader has any active input (``gl_VertexID`` and the like aside)."""
        return bool(self.inputs)

    @property
    def files(self) -> tuple[Path, ...]:
        """The main files: vertex and fragment (only the fragment with a written vertex shader)."""
        return (self.fragment_path,) if self.vertex_mode else (self.vertex_path, self.fragment_path)

    @property
    def source_files(self) -> tuple[Path, ...]:
        """Every file the last compile attempt read: both main files, then the included ones.

        The main files are listed even when they could not be read, so that a watcher sees them
        appear; an include that could not be found is not (its including file is).
        """
        return self._source_files

    def compile(self) -> None:
        """Compile and link from the files now; on failure raise ShaderError, keeping the old program.
        Raises ContextError when no OpenGL context is current in this thread."""
        require_current(self.ctx, f"compiling program '{self.name}'")
        try:
            vs, fs = self._load()
            self._texts = (vs.text, fs.text)
            glprog = self._build(vs, fs)
            warnings = self._warnings(vs, fs)
            if any(d.severity == "error" for d in warnings):
                # Linked, but it would draw garbage (a fragment input nothing writes, no
                # gl_Position): refused like a failed link, so render, check and the viewer agree.
                glprog.release()
                text = format_diagnostics(warnings, (vs, fs))
                raise ShaderError(f"program '{self.name}' failed to link:\n{text}", warnings)
        except ShaderError as exc:
            self.error = exc
            raise
        if self._gl is not None:
            self._gl.release()
        self._gl = glprog
        self.error = None
        self.generation += 1
        self._introspect(vs)
        self.vertex_text = for_driver(vs.text)
        self.warnings = warnings
        self._warning_sources = (vs, fs)
        # info, not debug: "what shaderlab does" for `shaderlab render -v`, and each reload in the viewer's log.
        log.info("compiled program '%s' (generation %d, %d warnings)", self.name, self.generation, len(self.warnings))

    def reload(self, *, only_if_changed: bool = False) -> ShaderError | None:
        """Recompile for the live loop: returns the error instead of raising (None on success or
        when ``only_if_changed`` and no file's text changed, includes and defines counted)."""
        if only_if_changed and self._texts is not None and self.error is None:
            try:
                vs, fs = self._load()
            except ShaderError as exc:
                self.error = exc
                return exc
            if (vs.text, fs.text) == self._texts:
                return None
        try:
            self.compile()
        except ShaderError as exc:
            return exc
        return None

    def uniform(self, name: str) -> UniformInfo | None:
        """The active uniform ``name``, or None when the program lacks it (drivers strip unused ones)."""
        return self.uniforms.get(name)

    def set(self, name: str, value: Any) -> bool:
        """Set a uniform by name; False (and nothing done) when the program has no such uniform."""
        info = self.uniforms.get(name)
        if info is None:
            return False
        info.write(value)
        return True

    def release(self) -> None:
        if self._gl is not None:
            self._gl.release()
            self._gl = None

    def format_warnings(self) -> str:
        """``warnings`` as ``path:line:col: severity: message`` with source lines and carets."""
        return format_diagnostics(self.warnings, self._warning_sources) if self.warnings else ""

    # -- internals ----------------------------------------------------------------------------

    def _load(self) -> tuple[ShaderSource, ShaderSource]:
        """Both stages prepared; ``source_files`` and ``sources`` follow what was read."""
        read: list[Path] = list(self.files)
        self.sources = None
        try:
            vs, fs = load_stages(self.vertex_path, self.fragment_path, include_dirs=self.include_dirs,
                                 defines=self.defines, root=self.root, style=self.style,
                                 vertex_mode=self.vertex_mode, read=read)
        finally:
            self._source_files = tuple(dict.fromkeys(read))
        self.sources = (vs, fs)
        return vs, fs

    def worker_timeout(self) -> float | None:
        """The compile worker's time limit for this program's compile and trial draw (None: the
        worker's own, ``SHADERLAB_COMPILE_TIMEOUT_S``)."""
        return None

    def _build(self, vs: ShaderSource, fs: ShaderSource) -> moderngl.Program:
        mismatch = version_mismatch(vs, fs)
        if mismatch is not None:  # Mesa: "all shaders must use same shading language version", naming neither
            raise ShaderError(f"program '{self.name}' failed to link:\n{format_diagnostics([mismatch], (vs, fs))}",
                              [mismatch])
        stages = [("vertex", for_driver(vs.text)), ("fragment", for_driver(fs.text))]
        # A driver crash or hang ends the worker, not us; so does one in the first draw, which the
        # worker tries too (llvmpipe generates the program's code there). Imported here: a render
        # of trusted (built-in) programs pays for neither the worker nor its module (subprocess, threads).
        outcome: BuildLogs | None = None
        if not self.trusted:
            from shaderlab.gl._compile_worker import WorkerFailure, checked_build_logs

            answer = checked_build_logs(stages, draw=True, timeout=self.worker_timeout())
            if isinstance(answer, WorkerFailure):
                raise failure_error(self.name, answer, vs, fs, kept=self._gl is not None)
            outcome = answer
        # Where the worker cannot tell, the same GL calls here: a failure then costs no GL objects
        # (moderngl's own failed compiles leak a program and its shaders each). Not for shaderlab's
        # own shaders: the logs of a build that the driver cannot cache (build_logs' nonce) would
        # say nothing a user can act on, and cost a cold render a second compile (14 ms); should
        # one fail anyway, moderngl's error carries the log.
        logs = outcome if outcome is not None or self.trusted else build_logs(self.ctx, stages)
        self._logs = logs
        if logs is not None and not logs.ok:
            self._refuse(logs, vs, fs)
        try:
            return self.ctx.program(vertex_shader=stages[0][1], fragment_shader=stages[1][1], varyings=self.varyings)
        except moderngl.Error as exc:
            diags, source = self._diagnostics(str(exc), vs, fs)
            diags = [lacks_main_file(d, vs, fs) for d in diags]
            if source is vs:
                # moderngl stops at the first stage that fails; compile the fragment stage on its
                # own too, so one run shows the errors of both files.
                diags += self._probe_fragment(fs)
            if source is None and self.check_interface:
                # A link error: the interface findings say where the mismatched declarations are.
                diags += check_interface(vs, fs, named(diags))
            text = format_diagnostics(diags, (vs, fs))
            what = "link" if source is None else "compile"
            raise ShaderError(f"program '{self.name}' failed to {what}:\n{text}", diags) from None

    def _refuse(self, logs: BuildLogs, vs: ShaderSource, fs: ShaderSource) -> None:
        """Raise ShaderError for a build the driver refused, from its logs (both stages' messages)."""
        raise refusal(self.name, logs, vs, fs, interface=self.check_interface)

    def _warnings(self, vs: ShaderSource, fs: ShaderSource) -> list[Diagnostic]:
        """The driver's messages about a successful build, and the interface findings."""
        return build_warnings(self._logs, vs, fs, interface=self.check_interface)

    def _diagnostics(self, message: str, vs: ShaderSource, fs: ShaderSource) -> tuple[list[Diagnostic], ShaderSource | None]:
        stage, body = _split_moderngl_error(message)
        source = {"vertex": vs, "fragment": fs}.get(stage or "")
        diags = parse_log(body, source, stage or "link")
        if not diags:
            diags = parse_log(message.strip(), None, stage or "link")
        return diags, source

    def _probe_fragment(self, fs: ShaderSource) -> list[Diagnostic]:
        try:
            self.ctx.program(vertex_shader=_PROBE_VERTEX, fragment_shader=for_driver(fs.text)).release()
        except moderngl.Error as exc:
            stage, body = _split_moderngl_error(str(exc))
            if stage == "fragment":
                return parse_log(body, fs, "fragment")
        return []

    def _introspect(self, vs: ShaderSource) -> None:
        glprog = self.gl
        self.uniforms = {}
        self.samplers = {}
        for name in glprog:
            member = glprog[name]
            if isinstance(member, moderngl.Uniform):
                key = name.removesuffix("[0]")
                self.uniforms[key] = UniformInfo.of(key, member)
        # One texture unit per sampler, fixed for this generation, so nodes only bind textures.
        for unit, (name, info) in enumerate(sorted((n, i) for n, i in self.uniforms.items() if i.is_sampler)):
            info.member.value = unit
            self.samplers[name] = (info, unit)
        self.inputs = vertex_inputs(active_attributes(glprog), vs.text)
        feeds, findings = resolve_feeds(self.inputs.values(), mesh_arrays={}, has_colours=False)
        slots = {array: slot for slot, array in enumerate(ATTRIBUTE_SLOTS)}
        self.attribute_slots = {f.input: slots[f.source] for f in feeds if f.source in slots}
        self.unfed_inputs = [f.input for f in findings if f.unfed]
        for name in self.unfed_inputs:
            log.debug("program '%s': vertex input '%s' matches no mesh array", self.name, name)


def _split_moderngl_error(message: str) -> tuple[str | None, str]:
    """moderngl wraps the driver log as 'GLSL Compiler failed\\n\\nvertex_shader\\n=====\\n<log>'."""
    lines = message.strip("\n").splitlines()
    for i, line in enumerate(lines[:-1]):
        if re.fullmatch(r"=+", lines[i + 1].strip()):
            header = line.strip()
            body = "\n".join(lines[i + 2:]).strip("\n")
            return _STAGE_HEADERS.get(header), body
    return None, message.strip()
