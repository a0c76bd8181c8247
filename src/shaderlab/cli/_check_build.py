"""``check``'s build of one program in the compile worker alone: no moderngl, numpy or context here.

The worker compiles, links and draws the program once under its time limit (a driver crash or a
hang ends the worker, not ``check``), and answers with the driver's logs and the drawn program's
active uniforms: everything ``check`` of shader files reports. The diagnostics come from the same
functions :class:`~shaderlab.gl.Program` uses (:mod:`shaderlab.gl._build_report`), so the messages
are the same as ``render``'s and the viewer's. Where the worker cannot answer (turned off with
``SHADERLAB_COMPILE_WORKER=0``, no context in a new process, logs it cannot read) this gives None,
and ``check`` builds a :class:`~shaderlab.gl.Program` in its own context as before.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from shaderlab.errors import ShaderError

if TYPE_CHECKING:
    from shaderlab.gl._feeds import VertexInput
    from shaderlab.shaders import DefineValue, Diagnostic, ShaderSource

__all__ = ["WorkerBuilt", "build_in_worker"]


class WorkerBuilt:
    """What ``check`` reads of a :class:`~shaderlab.gl.Program`, from the worker's answer (filled
    in as the answer is read)."""

    def __init__(self, files: tuple[Path, ...], source_files: tuple[Path, ...]) -> None:
        self.files = files
        self.source_files = source_files
        self.sources: tuple[ShaderSource, ShaderSource] | None = None
        self.error: ShaderError | None = None
        self.warnings: list[Diagnostic] = []
        self.uniform_types: dict[str, str] = {}  # active uniform -> GLSL type
        # The active vertex inputs as the worker told them (name, location, size, integer), if it did.
        self.input_rows: tuple[tuple[str, int, int, bool], ...] | None = None

    @property
    def inputs(self) -> dict[str, VertexInput] | None:
        """The active vertex inputs, read when a pair's scene is judged (not for every program)."""
        if self.input_rows is None or self.sources is None:
            return None
        from shaderlab.gl._feeds import vertex_inputs

        return vertex_inputs(self.input_rows, self.sources[0].text)

    @property
    def ok(self) -> bool:
        return self.error is None

    def release(self) -> None:
        """Nothing to release: no GL object lives in this process."""


def build_in_worker(name: str, vertex: Path, fragment: Path, *, include_dirs: tuple[Path, ...],
                    defines: Mapping[str, DefineValue], interface: bool, style: str,
                    vertex_mode: str) -> WorkerBuilt | None:
    """The program built by the compile worker, or None where it cannot say (see the module docstring)."""
    from shaderlab.gl._build_report import (
        build_warnings,
        failure_error,
        for_driver,
        load_stages,
        refusal,
        version_mismatch,
    )
    from shaderlab.gl._compile_worker import WorkerFailure, checked_build_logs
    from shaderlab.shaders import format_diagnostics

    files = (fragment,) if vertex_mode else (vertex, fragment)
    read: list[Path] = list(files)
    built = WorkerBuilt(files, files)
    try:
        try:
            vs, fs = load_stages(vertex, fragment, include_dirs=include_dirs, defines=defines, root=None, style=style,
                                 vertex_mode=vertex_mode, read=read)
        finally:
            built.source_files = tuple(dict.fromkeys(read))
        built.sources = (vs, fs)
        mismatch = version_mismatch(vs, fs)
        if mismatch is not None:
            raise ShaderError(f"program '{name}' failed to link:\n{format_diagnostics([mismatch], (vs, fs))}",
                              [mismatch])
        answer = checked_build_logs([("vertex", for_driver(vs.text)), ("fragment", for_driver(fs.text))], draw=True)
        if answer is None:
            return None
        if isinstance(answer, WorkerFailure):
            raise failure_error(name, answer, vs, fs, kept=False)
        if not answer.ok:
            raise refusal(name, answer, vs, fs, interface=interface)
        if answer.uniforms is None:  # linked, but moderngl could not draw it there: Program says why
            return None
        warnings = build_warnings(answer, vs, fs, interface=interface)
        if any(d.severity == "error" for d in warnings):
            # Linked, but it would draw garbage: refused like a failed link, as Program.compile does.
            raise ShaderError(f"program '{name}' failed to link:\n{format_diagnostics(warnings, (vs, fs))}", warnings)
    except ShaderError as exc:
        built.error = exc
        return built
    built.warnings = warnings
    built.uniform_types = dict(answer.uniforms)
    built.input_rows = answer.inputs
    return built
