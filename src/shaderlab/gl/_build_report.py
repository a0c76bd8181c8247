"""What a build of a program says, from its sources and the driver's logs: no moderngl, no numpy.

:class:`~shaderlab.gl.Program` and ``shaderlab check`` share these: the program prepares its
stages, asks the compile worker, and turns the logs into diagnostics here; ``check`` of files
(what an editor runs on every save) does the same with the worker's logs and reflection alone, so
it neither imports the GL layer nor compiles the program a second time in its own context.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from shaderlab._lazy import lazy_pattern
from shaderlab.errors import ShaderError
from shaderlab.shaders import (
    DefineValue,
    Diagnostic,
    IncludeError,
    ShaderSource,
    check_colour_output,
    check_interface,
    check_position,
    declarations,
    format_diagnostics,
    load_source,
    parse_log,
    preprocess,
)
from shaderlab.shaders._locals import uninitialised_reads
from shaderlab.shaders._source import blank_comments, parse_version, version_of
from shaderlab.shaders._styles import DEFAULT_VERTEX_NAME, default_vertex, fragment_version

if TYPE_CHECKING:  # a render of shaderlab's own programs loads neither the worker's module nor ctypes
    from shaderlab.gl._build_logs import BuildLogs
    from shaderlab.gl._compile_worker import WorkerFailure

__all__ = ["build_warnings", "failure_error", "for_driver", "lacks_main_file", "load_stages", "named", "refusal",
           "version_mismatch"]


def load_stages(vertex: Path, fragment: Path, *, include_dirs: Sequence[Path], defines: Mapping[str, DefineValue],
                root: Path | None, style: str, vertex_mode: str,
                read: list[Path]) -> tuple[ShaderSource, ShaderSource]:
    """Both stages prepared (a ``vertex_mode`` writes the vertex shader for the fragment file);
    every file read is appended to ``read``, also when a stage fails (for a file watcher)."""
    loaded = {}
    stages = ((fragment, "fragment"),) if vertex_mode else ((vertex, "vertex"), (fragment, "fragment"))
    for path, stage in stages:
        try:
            source = load_source(path, stage, include_dirs=include_dirs, defines=defines, root=root, style=style)
        except IncludeError as exc:
            read.extend(exc.paths)
            raise
        # A host's prelude is generated text, in no folder: nothing to watch.
        read.extend(p for n, p in enumerate(source.paths) if not source.files[n].endswith("_declarations.glsl")
                    or n == 0 or p.is_file())
        loaded[stage] = source
    fs = loaded["fragment"]
    if vertex_mode:
        text = default_vertex(declarations(fs), vertex_mode, fragment_version(fs.originals[0]))
        loaded["vertex"] = preprocess(text, DEFAULT_VERTEX_NAME, "vertex", defines=defines)
    return loaded["vertex"], fs


def failure_error(name: str, answer: WorkerFailure, vs: ShaderSource, fs: ShaderSource, *, kept: bool) -> ShaderError:
    """The error for a compile (or trial draw) that crashed the worker or ran past its time limit."""
    files = f"{vs.files[0]} and {fs.files[0]}"
    still = "; the last good program stays" if kept else ""
    if answer.drawing:
        message = (f"drawing {files} {answer.describe()} (in a trial draw of one pixel, after they "
                   f"compiled and linked){still}. Something in them is too much for the driver to generate "
                   "code for (a huge local array, a very long loop): make it smaller")
    else:
        message = (f"the driver {answer.describe()} compiling {files}{still}. Something in them is too "
                   "much for it (a very long expression, a huge array, deep nesting): simplify it")
    # Drawing: the fragment shader's file (a lone one's vertex shader is shaderlab's own).
    d = Diagnostic("error", message, fs.files[0] if answer.drawing else vs.files[0], None, None, 0, message, None)
    what = "draw" if answer.drawing else "compile"
    return ShaderError(f"program '{name}' failed to {what}: {message}", [d])


def refusal(name: str, logs: BuildLogs, vs: ShaderSource, fs: ShaderSource, *, interface: bool) -> ShaderError:
    """The error for a build the driver refused, from its logs (both stages' messages)."""
    diags: list[Diagnostic] = []
    for source in (vs, fs):
        diags += parse_log(logs.stages.get(source.stage, ""), source)
    compiled = not any(d.severity == "error" for d in diags) and bool(logs.link)
    if compiled:
        link = [lacks_main_file(d, vs, fs) for d in parse_log(logs.link, None, "link")]
        diags = [d for d in diags if d.severity != "info"] + link
        if interface:
            # A link error: the interface findings say where the mismatched declarations are.
            diags += check_interface(vs, fs, named(link))
    if not any(d.severity == "error" for d in diags):
        message = "the driver refused it without saying why"
        diags.append(Diagnostic("error", message, None, None, None, None, message, "link" if compiled else None))
    text = format_diagnostics(diags, (vs, fs))
    return ShaderError(f"program '{name}' failed to {'link' if compiled else 'compile'}:\n{text}", diags)


def build_warnings(logs: BuildLogs | None, vs: ShaderSource, fs: ShaderSource, *, interface: bool) -> list[Diagnostic]:
    """The driver's messages about a successful build, and the interface and source findings."""
    found: list[Diagnostic] = []
    if logs is not None:
        for source in (vs, fs):
            found += parse_log(logs.stages.get(source.stage, ""), source)
        found += parse_log(logs.link, None, "link")
    if interface:
        found += check_interface(vs, fs)
    found += check_position(vs)
    for source in (vs, fs):
        if not source.webgl:  # a WebGL file's locals start at zero
            said = {(d.file, d.line) for d in found if "uninitialized" in d.message}  # Mesa's own words
            found += [d for d in uninitialised_reads(source) if (d.file, d.line) not in said]
    found += check_colour_output(fs)
    # Mesa's linker repeats some warnings once per pass; one of each is enough.
    unique = {(d.severity, d.message, d.file, d.line, d.column, d.stage): d for d in reversed(found)}
    return [d for d in found if unique[(d.severity, d.message, d.file, d.line, d.column, d.stage)] is d]


# moderngl replaces every `#include "name"` in a program's text from ctx.includes, comments
# included, and raises KeyError for a name it does not know; Mesa, seeing "#include" anywhere,
# keys its shader cache on the preprocessed text (which defeats build_logs' nonce comment). The
# preprocessor has already expanded every real include, so what is left is inside comments, where
# any spelling is the same to GLSL.
_INCLUDE_WORD = lazy_pattern(r"#(include)")


def for_driver(text: str) -> str:
    return _INCLUDE_WORD.sub(r"# \1", text)


def version_mismatch(vs: ShaderSource, fs: ShaderSource) -> Diagnostic | None:
    """An error at the fragment file's ``#version`` when the stages cannot link for their versions.

    Desktop GLSL versions link with one another; GLSL ES (``300 es``, and ``100``, GLSL ES 1.00)
    links only with GLSL ES of the same version.
    """
    found = []
    for source in (vs, fs):
        where = version_of(blank_comments(source.originals[0]))
        if where is not None and where[1] is None:
            return None  # not a valid #version: the compiler says so, at its line
        line, arg = where if where is not None else (None, None)
        number, profile = parse_version(arg or "410")
        es = profile == "es" or number == 100
        found.append((line, arg, number if es else None, es))
    (_, v_arg, v_es_number, v_es), (f_line, f_arg, f_es_number, f_es) = found
    if v_es == f_es and v_es_number == f_es_number:
        return None

    def shown(arg: str | None) -> str:
        return f"#version {arg}" if arg else "#version 410 (the default for a file without #version)"

    message = (f"this fragment shader is {shown(f_arg)} but its vertex shader {vs.files[0]} is {shown(v_arg)}: GLSL ES "
               "links only with GLSL ES of the same version, not with desktop GLSL; give both files the same #version")
    return Diagnostic("error", message, fs.files[0], f_line, None, 0, message, "fragment")


_LACKS_MAIN = lazy_pattern(r"(vertex|fragment) shader lacks `main'")


def lacks_main_file(d: Diagnostic, vs: ShaderSource, fs: ShaderSource) -> Diagnostic:
    """Mesa's link error "fragment shader lacks `main'" names no file: put the stage's file on it."""
    match = _LACKS_MAIN.search(d.message)
    if d.file is not None or match is None:
        return d
    source = vs if match.group(1) == "vertex" else fs
    return d._replace(file=source.files[0], message=f"{d.message}: define void main() in it")


_QUOTED_NAME = lazy_pattern(r"[`'\"]([A-Za-z_]\w*)['\"]")


def named(diagnostics: Sequence[Diagnostic]) -> set[str]:
    """Identifiers the driver quoted in its messages (Mesa: `name', others 'name' or "name")."""
    return {m.group(1) for d in diagnostics for m in _QUOTED_NAME.finditer(d.message)}
