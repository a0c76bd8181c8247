"""Shader programs from files: compile, report every diagnostic, recompile keeping the last good one."""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any

import moderngl

from shaderlab.conventions import ATTRIBUTE_LOCATIONS, ATTRIBUTE_NAMES
from shaderlab.errors import ShaderError
from shaderlab.gl._uniforms import UniformInfo
from shaderlab.shaders import Diagnostic, ShaderSource, format_diagnostics, load_source, parse_log

__all__ = ["ATTRIBUTE_SLOTS", "Program"]

log = logging.getLogger(__name__)

# Mesh vertex arrays by attribute location, as in the course framework.
ATTRIBUTE_SLOTS = ATTRIBUTE_LOCATIONS
_LAYOUT_IN = re.compile(r"layout\s*\(\s*location\s*=\s*(\d+)\s*\)\s*in\s+(?:\w+\s+)*?\w+\s+(\w+)\s*[;\[]")
_STAGE_HEADERS = {"vertex_shader": "vertex", "fragment_shader": "fragment", "geometry_shader": "geometry"}
_PROBE_VERTEX = "#version 410\nvoid main() { gl_Position = vec4(0.0); }\n"


class Program:
    """A GL program built from a vertex and a fragment file.

    ``compile()`` raises ShaderError carrying every parsed diagnostic and leaves the previous GL
    program in place, so a live view keeps drawing the last good picture. ``generation`` counts
    successful compiles; objects derived from the GL program (vertex arrays) key on it.
    With ``strict=False`` a failed first compile is recorded in ``error`` instead of raised, and
    ``ok`` says whether there is any program to draw with yet.
    """

    def __init__(
        self, ctx: moderngl.Context, vertex: Path, fragment: Path, name: str | None = None, *, strict: bool = True
    ) -> None:
        self.ctx = ctx
        self.vertex_path = Path(vertex)
        self.fragment_path = Path(fragment)
        self.name = name or self.vertex_path.stem
        self.generation = 0
        self.error: ShaderError | None = None
        self.uniforms: dict[str, UniformInfo] = {}
        self.samplers: dict[str, tuple[UniformInfo, int]] = {}
        self.attribute_slots: dict[str, int] = {}
        self._gl: moderngl.Program | None = None
        self._texts: tuple[str, str] | None = None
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
    def files(self) -> tuple[Path, Path]:
        return (self.vertex_path, self.fragment_path)

    def compile(self) -> None:
        """Compile and link from the files now; on failure raise ShaderError, keeping the old program."""
        try:
            vs = load_source(self.vertex_path, "vertex")
            fs = load_source(self.fragment_path, "fragment")
            self._texts = (vs.text, fs.text)
            glprog = self._build(vs, fs)
        except ShaderError as exc:
            self.error = exc
            raise
        if self._gl is not None:
            self._gl.release()
        self._gl = glprog
        self.error = None
        self.generation += 1
        self._introspect(vs)
        log.debug("compiled program '%s' (generation %d)", self.name, self.generation)

    def reload(self, *, only_if_changed: bool = False) -> ShaderError | None:
        """Recompile for the live loop: returns the error instead of raising (None on success or
        when ``only_if_changed`` and neither file's text changed)."""
        if only_if_changed and self._texts is not None and self.error is None:
            try:
                texts = (load_source(self.vertex_path, "vertex").text, load_source(self.fragment_path, "fragment").text)
            except ShaderError as exc:
                self.error = exc
                return exc
            if texts == self._texts:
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

    # -- internals ----------------------------------------------------------------------------

    def _build(self, vs: ShaderSource, fs: ShaderSource) -> moderngl.Program:
        try:
            return self.ctx.program(vertex_shader=vs.text, fragment_shader=fs.text)
        except moderngl.Error as exc:
            diags, source = self._diagnostics(str(exc), vs, fs)
            if source is vs:
                # moderngl stops at the first stage that fails; compile the fragment stage on its
                # own too, so one run shows the errors of both files.
                diags += self._probe_fragment(fs)
            text = "\n".join(
                format_diagnostics([d for d in diags if d.stage == s.stage], s) for s in (vs, fs)
                if any(d.stage == s.stage for d in diags)
            )
            other = [d for d in diags if d.stage not in ("vertex", "fragment")]
            if other:
                text = "\n".join(t for t in (text, format_diagnostics(other, None)) if t)
            what = "link" if source is None else "compile"
            raise ShaderError(f"program '{self.name}' failed to {what}:\n{text}", diags) from None

    def _diagnostics(self, message: str, vs: ShaderSource, fs: ShaderSource) -> tuple[list[Diagnostic], ShaderSource | None]:
        stage, body = _split_moderngl_error(message)
        source = {"vertex": vs, "fragment": fs}.get(stage or "")
        diags = parse_log(body, source, stage or "link")
        if not diags:
            diags = parse_log(message.strip(), None, stage or "link")
        return diags, source

    def _probe_fragment(self, fs: ShaderSource) -> list[Diagnostic]:
        try:
            self.ctx.program(vertex_shader=_PROBE_VERTEX, fragment_shader=fs.text).release()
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
        explicit = {m.group(2): int(m.group(1)) for m in _LAYOUT_IN.finditer(vs.text)}
        self.attribute_slots = {}
        for name in glprog:
            member = glprog[name]
            if not isinstance(member, moderngl.Attribute) or name.startswith("gl_"):
                continue
            slot = explicit.get(name, ATTRIBUTE_NAMES.get(name))
            if slot is None or not 0 <= slot < len(ATTRIBUTE_SLOTS):
                log.warning(
                    "program '%s': vertex attribute '%s' matches no mesh array (locations 0-4: %s); it stays unbound",
                    self.name, name, ", ".join(f"{i} {a}" for i, a in enumerate(("vertex", "normal", "texcoord", "tangent", "binormal"))),
                )
                continue
            self.attribute_slots[name] = slot


def _split_moderngl_error(message: str) -> tuple[str | None, str]:
    """moderngl wraps the driver log as 'GLSL Compiler failed\\n\\nvertex_shader\\n=====\\n<log>'."""
    lines = message.strip("\n").splitlines()
    for i, line in enumerate(lines[:-1]):
        if re.fullmatch(r"=+", lines[i + 1].strip()):
            header = line.strip()
            body = "\n".join(lines[i + 2:]).strip("\n")
            return _STAGE_HEADERS.get(header), body
    return None, message.strip()
