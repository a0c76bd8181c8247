"""``shaderlab check``: compile and link shaders headless, and say everything that is wrong.

Targets: a scene (a ``.toml`` file or a built-in name: every program it defines or its nodes use,
with the uniform and sampler checks against what its nodes set), a folder (every ``NAME.vert`` +
``NAME.frag`` pair in it, not recursive; a stage without its partner is checked alone), or a
shader file (with the partner of the same name beside it, else alone). A stage checked alone is
linked with a stub partner from the library (``shaderlab/stub.vert`` / ``stub.frag``) and its
interface is not checked. Without a scene, uniforms are compared with the framework's names only.

Exit status (:class:`~shaderlab.cli._common.ExitStatus`): 0 clean (warnings allowed); 1 on any error
(or any warning with ``--werror``), and 1 too when a target cannot be checked (one that does not
exist, a folder with no shaders, ``--strict`` without glslangValidator: one message on stderr and
nothing on stdout); 2 on a wrong command line.
"""

from __future__ import annotations

import argparse
import json
import os
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from shaderlab._close import close_matches
from shaderlab._lazy import lazy_pattern
from shaderlab.cli._common import ExitStatus, add_common_flags, include_dir, shader_dir
from shaderlab.cli._progress import load_progress
from shaderlab.errors import ShaderError, ShaderlabError, what_is

if TYPE_CHECKING:
    import moderngl

    from shaderlab.cli._check_build import WorkerBuilt
    from shaderlab.gl import Program
    from shaderlab.scene import Scene
    from shaderlab.shaders import Diagnostic, ShaderSource, UniformSetters

__all__ = ["register"]

_SHADER_STAGES = ("vertex", "fragment")
_EXTENSIONS = {"vertex": ".vert", "fragment": ".frag"}


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    check = sub.add_parser(
        "check", help="compile and link shaders headless; report errors, warnings, interface and uniform problems",
        description="Compile and link every program of the scenes, or every NAME.vert + NAME.frag pair in the "
                    "folders, and report errors and warnings at the right file and line.")
    check.add_argument("targets", nargs="+", metavar="SCENE|DIR|FILE",
                       help="a scene .toml file or built-in scene name, a folder of shaders, or a shader file")
    check.add_argument("-D", dest="defines", action="append", default=[], type=_define, metavar="NAME[=VALUE]",
                       help="insert #define NAME VALUE after #version in every stage (NAME alone: 1; repeatable)")
    check.add_argument("--shader-dir", action="append", default=[], type=shader_dir, metavar="DIR",
                       help="also look for shader files and #include files here (repeatable)")
    check.add_argument("-I", dest="include_dirs", action="append", default=[], type=include_dir, metavar="DIR",
                       help="also look for #include files here (repeatable)")
    check.add_argument("--werror", action="store_true", help="exit with status 1 on warnings too")
    check.add_argument("--strict", action="store_true",
                       help="also compile each stage with glslangValidator, the Khronos reference compiler")
    check.add_argument("--format", choices=("text", "json"), default="text",
                       help='text (messages with source lines and carets) or json ({"diagnostics": [...]})')
    check.add_argument("--watch", action="store_true",
                       help="keep running: check again each time a file the check read is saved (Ctrl-C ends it)")
    add_common_flags(check, top=False)
    check.set_defaults(run=cmd_check)


def _define(text: str) -> tuple[str, str]:
    from shaderlab.shaders import parse_define

    try:
        return parse_define(text)
    except ShaderError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


class _Job(NamedTuple):
    """One program to build: its files, how to prepare them, and what sets its uniforms."""

    program: str
    vertex: Path
    fragment: Path
    include_dirs: tuple[Path, ...]
    defines: dict[str, str]
    setters: UniformSetters
    alone: str | None = None  # the stage checked on its own, linked with a stub
    style: str = ""  # a file written for Shadertoy or The Book of Shaders (see shaders._styles)
    vertex_mode: str = ""  # a vertex shader written for a lone fragment file

    def key(self) -> tuple[object, ...]:
        return (self.vertex.resolve(), self.fragment.resolve(), self.include_dirs,
                tuple(sorted(self.defines.items())), self.alone, self.style, self.vertex_mode)


class _Finding(NamedTuple):
    diagnostic: Diagnostic
    program: str | None
    sources: tuple[ShaderSource, ...] = ()


class _Run:
    """One check's state, filled in as it goes."""

    def __init__(self, args: argparse.Namespace, glslang: str | None) -> None:
        self.args = args
        self.glslang = glslang
        self.findings: list[_Finding] = []
        self.programs = 0
        self.scenes: list[tuple[Scene, Path]] = []
        # Vertex + fragment pairs named as files, drawn on the single-file scene's sphere once built.
        self.pairs: list[_Job] = []
        self.progress: Callable[[str, int, int], None] | None = None  # told how loading goes (a bar past a second)
        # Made on first need (a scene's frame, a program the compile worker cannot build): a pair of
        # shader files is checked in the worker alone, and this process imports no GL and no numpy.
        self.ctx: moderngl.Context | None = None

    def context(self) -> moderngl.Context:
        if self.ctx is None:
            from shaderlab.gl import create_headless_context

            self.ctx = create_headless_context()
        return self.ctx

    def add(self, diagnostics: Sequence[Diagnostic], program: str | None, sources: Sequence[ShaderSource] = ()) -> None:
        self.findings.extend(_Finding(d, program, tuple(sources)) for d in diagnostics)


def _error_diagnostic(exc: ShaderlabError, files: Sequence[Path]) -> Diagnostic:
    """A located diagnostic for an error that carries none (a missing file, a bad scene file)."""
    from shaderlab.shaders import Diagnostic

    text = str(exc)
    for path in files:
        match = re.match(re.escape(str(path)) + r"(?::(\d+))?(?::(\d+))?: (.*)$", text, re.DOTALL)
        if match:
            line = int(match.group(1)) if match.group(1) else None
            column = int(match.group(2)) if match.group(2) else None
            return Diagnostic("error", match.group(3), str(path), line, column, None, text)
    return Diagnostic("error", text, None, None, None, None, text)


# -- targets ------------------------------------------------------------------------------------


def _stage_of(path: Path) -> str | None:
    """The stage by the file's name, else by its contents (a plain .glsl that writes gl_Position)."""
    from shaderlab.shaders import shader_stage

    return shader_stage(path)


def _stem(path: Path) -> str:
    from shaderlab.shaders import split_shader_name

    return split_shader_name(path)[0]


# Matched in the lower-cased stem: as fast to compile as a case-insensitive pattern is slow (1 ms).
_STAGE_WORDS = lazy_pattern(r"(vertex|fragment|vert|frag|pixel|shader|vs|fs)(?=[a-z_\-.]|$)|[_\-.]+$")


def _pair_key(path: Path) -> str:
    """What a vertex and a fragment file of one program share: the stem without stage words, so
    opengl-tutorial's SimpleVertexShader.vertexshader pairs with SimpleFragmentShader.fragmentshader."""
    stem = _stem(path).lower()
    key = _STAGE_WORDS.sub("", stem).strip("_-.")
    return key or stem


def _pairs(paths: list[Path]) -> dict[str, dict[str, Path]]:
    """Vertex and fragment files grouped into programs by :func:`_pair_key`; a folder with one
    vertex and one fragment file left unpaired pairs those two."""
    groups: dict[str, dict[str, Path]] = {}
    for path in paths:
        stage = _stage_of(path)
        if stage in _SHADER_STAGES:
            groups.setdefault(_pair_key(path), {}).setdefault(stage, path)
    lone = [key for key, files in groups.items() if len(files) == 1]
    vertex = [k for k in lone if "vertex" in groups[k]]
    fragment = [k for k in lone if "fragment" in groups[k]]
    if len(vertex) == 1 and len(fragment) == 1:
        groups[vertex[0]].update(groups.pop(fragment[0]))
    return groups


def _files_job(files: dict[str, Path], run: _Run, shown: str) -> _Job:
    """A job for a folder's pair or a lone file; ``shown`` names it (the path without extension)."""
    from shaderlab.shaders import UniformSetters, library_dir

    stub = library_dir() / "shaderlab"
    alone = None if len(files) == 2 else next(iter(files))
    # Stages of one program must all be ES or all desktop GLSL: the partner follows the lone file.
    es = alone is not None and _is_es(files[alone])
    vertex = files.get("vertex", stub / ("stub_es.vert" if es else "stub.vert"))
    fragment = files.get("fragment", stub / ("stub_es.frag" if es else "stub.frag"))
    style = _pair_style(files) if alone is None else ""
    return _Job(shown, vertex, fragment, _include_dirs(run), dict(run.args.defines), UniformSetters(program=shown), alone,
                style=style)


def _pair_style(files: dict[str, Path]) -> str:
    """``"legacy"`` for a glslViewer-style pair (no #version; attribute, varying, gl_FragColor)."""
    from shaderlab.shaders._styles import detect_style

    for path in files.values():
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        if detect_style(text) == "legacy":
            return "legacy"
    return ""


def _include_dirs(run: _Run) -> tuple[Path, ...]:
    return tuple(Path(d) for d in [*run.args.include_dirs, *run.args.shader_dir])


def _single_file_job(path: Path, run: _Run, *, shadertoy_only: bool = False) -> _Job | None:
    """A lone fragment file checked as ``shaderlab render FILE`` draws it: a Shadertoy or Book of
    Shaders file wrapped, a 2D or surface shader with the vertex shader written for it. None when
    that vertex shader cannot feed its inputs (it is then checked alone, with a stub partner)."""
    from shaderlab.scene._passes import pass_uses
    from shaderlab.scene._single import NODE, single_file_scene
    from shaderlab.shaders import UniformSetters, declarations, load_source
    from shaderlab.shaders._styles import default_vertex

    try:
        scene, found = single_file_scene([path], defines=run.args.defines, include_dirs=_include_dirs(run))
        spec = scene.programs[next(iter(scene.programs))]
        if shadertoy_only and found.style != "shadertoy":
            return None
        if not found.style:
            source = load_source(path, "fragment", include_dirs=spec.include_dirs, defines=dict(spec.defines))
            default_vertex(declarations(source), spec.vertex_mode)  # inputs it cannot feed: a stub, as before
    except ShaderlabError:
        return None
    node = scene.find_node(NODE)
    if node is None:
        return None
    textures = {sampler: scene.textures[tex].kind for sampler, tex in node.textures.items()}
    for use in pass_uses(scene.passes, [node.program]):  # glslViewer's u_bufferN, Sandbox's backbuffer
        if use.program == spec.name:
            textures.update((s, scene.textures[t].kind if t in scene.textures else "cube" if s in use.cubes else "2d")
                            for s, t in use.textures)
    setters = UniformSetters(program=spec.name, scene=scene.name, nodes=(NODE,), uniforms=frozenset(node.uniforms),
                             textures=textures)
    return _Job(str(path.with_name(_stem(path))), spec.vertex, spec.fragment, spec.include_dirs, dict(spec.defines),
                setters, style=spec.style, vertex_mode=spec.vertex_mode)


def _is_es(path: Path) -> bool:
    """Whether the file's ``#version`` line says ``es`` (an OpenGL ES shader)."""
    try:
        with path.open(encoding="utf-8", errors="replace") as f:
            head = f.read(4096)
    except OSError:
        return False
    m = re.search(r"^\s*#\s*version\s+\d+\s+es\b", head, re.MULTILINE)
    return m is not None


def _folder_jobs(folder: Path, run: _Run) -> list[_Job]:
    try:
        entries = sorted(p for p in folder.iterdir() if p.is_file())
    except OSError as exc:
        raise ShaderlabError(f"{folder}: cannot list the folder ({exc.strerror}); check its permissions") from None
    groups = _pairs(entries)
    if not groups:
        raise ShaderlabError(f"{folder}: no vertex or fragment shaders in this folder (.vert/.frag, .vs/.fs, "
                             ".vsh/.fsh, .vertexshader/.fragmentshader, NAME_vs.glsl/NAME_fs.glsl, or .glsl with a "
                             "main); name a folder of shaders, a shader file or a scene")
    return [_files_job(files, run, str(folder / _stem(next(iter(files.values()))))) for files in groups.values()]


def _file_job(path: Path, run: _Run) -> _Job:
    stage = _stage_of(path)
    if stage is None:  # no main: a Shadertoy shader (mainImage) saved as .glsl is checked as render draws it
        job = _single_file_job(path, run, shadertoy_only=True)
        if job is not None:
            return job
    if stage not in _SHADER_STAGES:
        if stage is None and path.suffix.lower() == ".glsl":
            raise ShaderlabError(f"{path}: an include file has no stage of its own (it has no main); check the "
                                 "shaders that #include it")
        what = f"a {stage} shader" if stage else "not a shader file (.vert or .frag)"
        raise ShaderlabError(f"{path}: {what}; check compiles vertex + fragment programs: name a .vert or .frag "
                             "file, a folder or a scene")
    files = {stage: path}
    try:
        siblings = sorted(p for p in path.parent.iterdir() if p.is_file() and p != path)
    except OSError:
        siblings = []
    partner = _pairs([path, *siblings]).get(_pair_key(path), {})
    if partner.get(stage) == path and len(partner) == 2:
        files = partner
    if stage == "fragment" and len(files) == 1:
        job = _single_file_job(path, run)
        if job is not None:
            return job
    return _files_job(files, run, str(path.with_name(_stem(path))))


def _scene_jobs(scene: Scene, run: _Run) -> list[_Job]:
    from shaderlab.scene import builtin_programs
    from shaderlab.scene._passes import pass_uses
    from shaderlab.shaders import UniformSetters

    specs = {**builtin_programs(), **scene.programs}
    users: dict[str, list[str]] = {}
    uniforms: dict[str, set[str]] = {}
    textures: dict[str, dict[str, str]] = {}
    for node in scene.all_nodes():
        users.setdefault(node.program, []).append(node.name)
        uniforms.setdefault(node.program, set()).update(node.uniforms)
        for sampler, tex in node.textures.items():
            if tex in scene.textures:
                textures.setdefault(node.program, {})[sampler] = scene.textures[tex].kind
    for use in pass_uses(scene.passes, [n.program for n in scene.all_nodes() if n.visible]):
        users.setdefault(use.program, []).append(use.label)
        uniforms.setdefault(use.program, set()).update(use.uniforms)
        for sampler, tex in use.textures:  # a pass's output: a 2D texture, or a cube target's cube map
            kind = scene.textures[tex].kind if tex in scene.textures else "cube" if sampler in use.cubes else "2d"
            textures.setdefault(use.program, {}).setdefault(sampler, kind)
    jobs = []
    for name in dict.fromkeys([*users, *scene.programs]):
        spec = specs[name]
        setters = UniformSetters(program=name, scene=scene.name, nodes=tuple(users.get(name, ())),
                                 uniforms=frozenset(uniforms.get(name, ())), textures=textures.get(name, {}))
        jobs.append(_Job(name, spec.vertex, spec.fragment, (*spec.include_dirs, *map(Path, run.args.include_dirs)),
                         {**dict(spec.defines), **dict(run.args.defines)}, setters, style=spec.style,
                         vertex_mode=spec.vertex_mode))
    return jobs


def _jobs(run: _Run) -> list[_Job]:
    # The scene loader (and through its checks numpy and Pillow) only for a scene target: a pair of
    # shader files, what an editor checks on every save, needs neither.
    from shaderlab.scene import builtin_scenes

    jobs: list[_Job] = []
    targets = list(run.args.targets)
    for target in targets:
        path = Path(target)
        if path.is_dir() and not any(_stage_of(p) in _SHADER_STAGES for p in path.iterdir() if p.is_file()) \
                and any(path.glob("*.toml")):
            # A scene folder (what `shaderlab init` writes): check its scenes, and through them
            # the shaders they use wherever those live.
            targets += [str(p) for p in sorted(path.glob("*.toml"))]
        elif path.is_dir():
            jobs += _folder_jobs(path, run)
        elif path.is_file() and path.suffix.lower() != ".toml":
            job = _file_job(path, run)
            jobs.append(job)
            _pair_scene(job, run)
        elif path.is_file() or ("/" not in target and target in builtin_scenes()):
            from shaderlab.scene import load_scene, resolve_scene_source

            scene_path = resolve_scene_source(target)
            try:
                scene = load_scene(target, run.args.shader_dir, progress=run.progress)
                jobs += _scene_jobs(scene, run)
                run.scenes.append((scene, scene_path))
                _check_has_nodes(scene, scene_path, run)
            except ShaderlabError as exc:  # a broken scene file is an error found, not bad usage
                run.add([_error_diagnostic(exc, [scene_path])], None)
        elif os.path.exists(path):
            raise ShaderlabError(f"{target}: is {what_is(path)}; name a scene .toml file, a folder of shaders or a "
                                 "shader file")
        else:
            scenes = builtin_scenes()
            close = close_matches(target, scenes, n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ShaderlabError(f"{target}: no such file or folder, and no built-in scene of that name{hint}; "
                                 f"built-in scenes: {', '.join(scenes)}")
    return jobs


def _pair_scene(job: _Job, run: _Run) -> None:
    """A vertex + fragment pair is drawn by ``render`` on the single-file scene's sphere, and what
    feeds its vertex inputs (and what its lights leave unset) depends on that mesh: that scene is
    checked too (:func:`_pair_scenes`), so ``check`` says what ``render`` says. A lone file is its
    own scene already."""
    if job.alone is not None or job.setters.scene is not None or not job.vertex.is_file() \
            or any(j.vertex == job.vertex for j in run.pairs):  # both files named: one scene
        return
    run.pairs.append(job)


def _pair_scenes(run: _Run, built: dict[tuple[object, ...], Program | WorkerBuilt]) -> None:
    """The single-file scene of each pair, for :func:`_check_scene`; not for a program that the
    sphere can tell nothing more of (:mod:`shaderlab.render._sphere_screen`): then this process
    loads no scene, no numpy and no context."""
    if not run.pairs:
        return
    from shaderlab.cli._check_build import WorkerBuilt
    from shaderlab.render._sphere_screen import sphere_adds_nothing

    for job in run.pairs:
        program = built.get(job.key())
        inputs = program.inputs if isinstance(program, WorkerBuilt) else None
        if isinstance(program, WorkerBuilt) and (program.error is not None or (
                inputs is not None and sphere_adds_nothing(inputs, program.uniform_types))):
            continue  # a program that does not build is reported by its job
        from shaderlab.scene._single import single_file_scene

        try:
            scene, _ = single_file_scene([job.fragment, job.vertex], defines=run.args.defines,
                                         include_dirs=_include_dirs(run))
        except ShaderlabError:
            continue  # what makes it unloadable is the program's own error, reported by its job
        run.scenes.append((scene, job.vertex))


def _check_has_nodes(scene: Scene, path: Path, run: _Run) -> None:
    """A warning for a scene file with no nodes (empty, comments only, saved half-way)."""
    from shaderlab.scene import no_nodes_problem
    from shaderlab.shaders import Diagnostic

    problem = no_nodes_problem(scene)
    if problem is not None:
        run.add([Diagnostic("warning", problem, str(path), None, None, None, f"{path}: warning: {problem}")], None)


# -- building -----------------------------------------------------------------------------------


def _build(job: _Job, run: _Run) -> Program | WorkerBuilt:
    """The job's program, built once: by the compile worker alone where it can (see
    cli/_check_build.py), else as render builds it, in this process's context after the worker."""
    from shaderlab.cli._check_build import build_in_worker

    found = build_in_worker(job.program, job.vertex, job.fragment, include_dirs=job.include_dirs,
                            defines=job.defines, interface=job.alone is None, style=job.style,
                            vertex_mode=job.vertex_mode)
    if found is not None:
        return found
    from shaderlab.gl import Program

    return Program(run.context(), job.vertex, job.fragment, job.program, strict=False, include_dirs=job.include_dirs,
                   defines=job.defines, check_interface=job.alone is None, style=job.style,
                   vertex_mode=job.vertex_mode)


def _uniform_types(program: Program | WorkerBuilt) -> dict[str, str]:
    from shaderlab.cli._check_build import WorkerBuilt

    if isinstance(program, WorkerBuilt):
        return program.uniform_types
    return {name: info.type_name for name, info in program.uniforms.items()}


def _check_job(job: _Job, built: dict[tuple[object, ...], Program | WorkerBuilt], run: _Run) -> None:
    from shaderlab.shaders import check_uniforms
    from shaderlab.shaders._hosts import host_notes

    key = job.key()
    program = built.get(key)
    if program is None:
        program = built[key] = _build(job, run)
        run.programs += 1
        sources = program.sources or ()
        if program.error is not None:
            diagnostics = program.error.diagnostics or [_error_diagnostic(program.error, program.files)]
        else:
            diagnostics = program.warnings
        if job.alone is not None:  # the linker's warnings about a stub partner say nothing useful
            diagnostics = [d for d in diagnostics if d.stage != "link" or d.severity == "error"]
        run.add(diagnostics, job.program, sources)
        if run.glslang is not None:
            from shaderlab.shaders import run_glslang

            for source in sources:
                if job.alone in (None, source.stage):
                    run.add(run_glslang(source, run.glslang), job.program, sources)
    if program.ok and program.error is None and program.sources is not None:
        run.add(check_uniforms(program.sources, _uniform_types(program), job.setters), job.program, program.sources)
        run.add(host_notes(program.sources), job.program, program.sources)


def _check_scene(ctx: moderngl.Context, scene: Scene, path: Path, run: _Run) -> None:
    """What ``render`` refuses, found by the renderer itself: it loads the scene's textures and
    meshes, binds each node's textures to its samplers and packs its uniforms for one 1x1 frame.
    One validation for both commands, so a scene ``check`` passes is one ``render`` draws."""
    from shaderlab.render import Offscreen, Renderer
    from shaderlab.render._diagnose import input_diagnostics, light_findings

    renderer: Renderer | None = None
    target: Offscreen | None = None
    try:
        renderer = Renderer(ctx, scene)
        target = Offscreen(ctx, (1, 1))
        renderer.draw(target.framebuffer)
        # What feeds each vertex input depends on the nodes' meshes and arrays: said here, as render says it.
        for name, prog in renderer.programs.items():
            if prog.ok and prog.sources is not None:
                run.add(input_diagnostics(scene, prog), name, prog.sources)
        # What the scene's lights leave a shader dividing by 0, as render says it.
        for name, prog in renderer.programs.items():
            if prog.ok and any(node.program == name for node in scene.all_nodes()):
                run.add(light_findings(scene, prog), name, prog.sources or ())
    except ShaderError:
        pass  # a program that does not build: reported above with every diagnostic
    except ShaderlabError as exc:
        run.add([_error_diagnostic(exc, [path])], None)
    finally:
        if target is not None:
            target.release()
        if renderer is not None:
            renderer.release()


# -- output -------------------------------------------------------------------------------------


def _unique(findings: Sequence[_Finding]) -> list[_Finding]:
    seen: set[tuple[object, ...]] = set()
    out = []
    for f in findings:
        d = f.diagnostic
        key = (d.severity, d.message, d.file, d.line, d.column)
        if key not in seen:
            seen.add(key)
            out.append(f)
    return out


def _file_source(d: Diagnostic) -> ShaderSource | None:
    """The file ``d`` names, read from disk, for its source line (an include that was not found)."""
    from shaderlab.shaders import ShaderSource

    if d.file is None or d.line is None:
        return None
    try:
        text = Path(d.file).read_bytes().decode("utf-8").replace("\r\n", "\n")
    except (OSError, UnicodeDecodeError):  # not text: its "line" would print binary garbage
        return None
    return ShaderSource(text="", files=(d.file,), originals=(text,), stage=d.stage or "fragment")


def _plural(count: int, word: str) -> str:
    return f"{count} {word}{'' if count == 1 else 's'}"


def _hint_row(d: Diagnostic) -> dict[str, object] | None:
    """The JSON of ``d``'s hint: its message and place (a missing ';' is about the line before)."""
    if d.hint is None:
        return None
    return {"message": d.hint.message, "file": d.hint.file, "line": d.hint.line, "column": d.hint.column}


def _print(run: _Run, findings: Sequence[_Finding]) -> None:
    from shaderlab.shaders import format_diagnostic
    from shaderlab.shaders._diagnostics import MAX_SHOWN

    if run.args.format == "json":
        rows = [{"file": f.diagnostic.file, "line": f.diagnostic.line, "column": f.diagnostic.column,
                 "severity": f.diagnostic.severity, "message": f.diagnostic.message, "program": f.program,
                 "hint": _hint_row(f.diagnostic)}
                for f in findings]
        print(json.dumps({"diagnostics": rows}, indent=2))
        return
    for f in findings[:MAX_SHOWN]:
        print(format_diagnostic(f.diagnostic, f.sources or _file_source(f.diagnostic)))
    if len(findings) > MAX_SHOWN:
        print(f"... and {len(findings) - MAX_SHOWN} more; the first {MAX_SHOWN} are shown (--format json lists all)")
    counts = {s: sum(f.diagnostic.severity == s for f in findings) for s in ("error", "warning", "info")}
    notes = f", {_plural(counts['info'], 'note')}" if counts["info"] else ""
    print(f"checked {_plural(run.programs, 'program')}: {_plural(counts['error'], 'error')}, "
          f"{_plural(counts['warning'], 'warning')}{notes}")


def cmd_check(args: argparse.Namespace) -> int:
    from shaderlab.gl._compile_worker import prestart

    # Every program check builds goes through the compile worker: started first, its Python and its
    # context come up while this process reads and prepares the shaders.
    prestart()
    if args.watch:
        from shaderlab.cli._check_watch import watch

        return watch(args, _check_once)
    return _check_once(args)[0]


def _check_once(args: argparse.Namespace) -> tuple[ExitStatus, set[Path]]:
    """One check of the targets: its results printed, its exit status and every file it read."""
    run = _Run(args, None)
    read: set[Path] = set()
    # A bar only for a load over a second, on a terminal. A target that cannot be checked raises
    # ShaderlabError through it (the bar closes), before anything is printed on stdout.
    with load_progress("check", quiet=args.quiet) as progress:
        run.progress = progress
        if args.strict:
            from shaderlab.shaders import GLSLANG_HINT, find_glslang

            run.glslang = find_glslang()
            if run.glslang is None:
                raise ShaderlabError(f"--strict needs glslangValidator, which is not installed; {GLSLANG_HINT}")
        jobs = _jobs(run)
        if jobs:
            built: dict[tuple[object, ...], Program | WorkerBuilt] = {}
            try:
                for i, job in enumerate(jobs):
                    progress("compiling programs", i, len(jobs))
                    _check_job(job, built, run)
                _pair_scenes(run, built)
                for i, (scene, path) in enumerate(run.scenes):
                    progress("loading scenes' textures and meshes", i, len(run.scenes))
                    _check_scene(run.context(), scene, path, run)
            finally:
                for program in built.values():
                    read.update(program.source_files)
                    program.release()
                if run.ctx is not None:
                    run.ctx.release()
    read.update(path for _, path in run.scenes)
    findings = _unique(run.findings)
    _print(run, findings)
    errors = any(f.diagnostic.severity == "error" for f in findings)
    warnings = any(f.diagnostic.severity == "warning" for f in findings)
    return ExitStatus.FAILED if errors or (args.werror and warnings) else ExitStatus.OK, read
