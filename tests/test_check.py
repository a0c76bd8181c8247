"""``shaderlab check`` on the corpus of broken shaders in tests/corpus/, its JSON, exit codes,
``-D``, ``--werror``, ``--strict`` and the built-ins.

Each corpus case is a folder (or, for the uniforms, a scene) whose diagnostics are listed below
with the exact file, line, column and severity and a stable part of the message: Mesa's words for
the driver's messages (recorded with Mesa 22.3.6 llvmpipe), shaderlab's own for the rest. The
command runs as a real subprocess (``python -m shaderlab check``) in tests/corpus/.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from shaderlab.cli import main
from shaderlab.shaders import find_glslang

pytestmark = pytest.mark.gpu

CORPUS = Path(__file__).parent / "corpus"
ROOT = Path(__file__).parent.parent

# case -> diagnostics: (file relative to tests/corpus, line, column, severity, message part).
CASES: dict[str, list[tuple[str | None, int | None, int | None, str, str]]] = {
    "syntax_error": [
        ("syntax_error/shader.frag", 8, 2, "error", "syntax error, unexpected IDENTIFIER (a name), expecting ',' or ';'"),
    ],
    "missing_semicolon": [
        ("missing_semicolon/shader.frag", 10, 2, "error",
         "syntax error, unexpected BASIC_TYPE_TOK (a type name), expecting ',' or ';'"),
    ],
    "misspelt_function": [
        ("misspelt_function/shader.frag", 8, 11, "error", "no function with name 'normalise'"),
    ],
    "undeclared": [
        ("undeclared/shader.frag", 8, 20, "error", "`color' undeclared"),
    ],
    "type_mismatch": [
        ("type_mismatch/shader.frag", 7, 2, "error", "initializer of type vec3 cannot be assigned to variable of type float"),
    ],
    "nested_include": [
        ("nested_include/lib/inner.glsl", 4, 16, "error", "`light_direction' undeclared"),
        ("nested_include/lib/inner.glsl", 4, 2, "error", "`return' with wrong type error, in function `half_lambert'"),
        ("nested_include/shader.frag", 10, 42, "error", "`brightnes' undeclared"),
    ],
    "include_cycle": [
        ("include_cycle/b.glsl", 3, 11, "error", "#include cycle: a.glsl -> b.glsl -> a.glsl (reached from "),
    ],
    "missing_include": [
        ("missing_include/shader.frag", 3, 11, "error",
         'cannot find include file "shaderlab/lightning.glsl" (did you mean "shaderlab/lighting.glsl"?); looked in: '),
    ],
    "interface_mismatch": [
        ("interface_mismatch/shader.frag", 2, 9, "error",
         "fragment input 'shde' (vec3) has no matching vertex output (did you mean the vertex output 'shade' at "),
        ("interface_mismatch/shader.vert", 4, 10, "warning", "vertex output 'shade' (vec3) is never read"),
        (None, None, None, "warning", "fragment shader varying shde not written by vertex shader"),
    ],
    "block_mismatch": [
        (None, None, None, "error", "definitions of interface block `VS_OUT' do not match"),
        ("block_mismatch/shader.frag", 4, 7, "info",
         "interface block 'VS_OUT': member 'normal' (vec3) is not in the vertex shader's block at "),
        ("block_mismatch/shader.frag", 2, 4, "info",
         "interface block 'VS_OUT': member 'world_normal' (vec3) of the vertex shader's block ("),
    ],
    "misnamed_uniforms/scene.toml": [
        ("misnamed_uniforms/shaders/lit.vert", 6, 14, "warning",
         "uniform 'model_to_world' is never set (did you mean 'vertex_model_to_world'?)"),
        ("misnamed_uniforms/shaders/lit.frag", 4, 14, "warning",
         "uniform 'light_pos' is never set (did you mean 'light_position'?)"),
        ("misnamed_uniforms/shaders/lit.frag", 6, 19, "warning",
         "sampler 'diffuse_tex' samples no texture (did you mean 'diffuse_texture'?)"),
    ],
    "unused_output": [
        ("unused_output/shader.vert", 4, 10, "warning", "vertex output 'shade' (vec3) is never read"),
    ],
    "clean": [],
}


def run_check(*args: str, cwd: Path = CORPUS, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    environment = dict(os.environ, **(env or {}))
    environment.pop("PYTHONWARNINGS", None)
    return subprocess.run([sys.executable, "-m", "shaderlab", "check", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120, env=environment)


def relative(file: str | None) -> str | None:
    if file is None:
        return None
    path = Path(file) if Path(file).is_absolute() else CORPUS / file
    return path.resolve().relative_to(CORPUS.resolve()).as_posix()


@pytest.fixture(scope="module")
def corpus_run() -> dict[str, list[dict[str, object]]]:
    """One run over the whole corpus; its diagnostics by case."""
    result = run_check(*CASES, "--format", "json")
    assert result.returncode == 1, result.stderr
    assert result.stderr == ""
    rows = json.loads(result.stdout)["diagnostics"]
    by_case: dict[str, list[dict[str, object]]] = {case: [] for case in CASES}
    for row in rows:
        # Folder cases are programs named <case>/shader; the scene's program is "lit".
        program = str(row["program"])
        by_case["misnamed_uniforms/scene.toml" if program == "lit" else program.split("/")[0]].append(row)
    return by_case


@pytest.mark.parametrize("case", list(CASES))
def test_corpus_case(corpus_run, case: str) -> None:
    got = [(relative(r["file"]), r["line"], r["column"], r["severity"], r["message"]) for r in corpus_run[case]]  # type: ignore[arg-type]
    for file, line, column, severity, part in CASES[case]:
        assert any((g[0], g[1], g[2], g[3]) == (file, line, column, severity) and part in str(g[4]) for g in got), (
            f"{case}: no {severity} at {file}:{line}:{column} containing {part!r}; got:\n" + "\n".join(map(str, got)))
    expected_errors = any(e[3] == "error" for e in CASES[case])
    assert any(g[3] == "error" for g in got) == expected_errors, got
    if not CASES[case]:
        assert got == []


def test_json_is_exactly_the_documented_shape() -> None:
    result = run_check("interface_mismatch", "--format", "json")
    data = json.loads(result.stdout)
    assert list(data) == ["diagnostics"]
    for row in data["diagnostics"]:
        assert list(row) == ["file", "line", "column", "severity", "message", "program", "hint"]
        assert row["program"] == "interface_mismatch/shader"
        assert row["severity"] in ("error", "warning", "info")
        assert all(row[k] is None or isinstance(row[k], int) for k in ("line", "column"))
    assert {"file": None, "line": None, "column": None, "severity": "warning",
            "message": "fragment shader varying shde not written by vertex shader",
            "program": "interface_mismatch/shader", "hint": None} in data["diagnostics"]
    (row,) = json.loads(run_check("missing_semicolon", "--format", "json").stdout)["diagnostics"]
    assert row["hint"] == {"message": "missing ';' at the end of line 8?", "file": "missing_semicolon/shader.frag",
                           "line": 8, "column": 63}


def test_text_output_has_carets_and_a_summary() -> None:
    result = run_check("undeclared")
    assert result.returncode == 1 and result.stderr == ""
    lines = result.stdout.splitlines()
    assert lines[:3] == [
        "undeclared/shader.frag:8:20: error: `color' undeclared",
        "\tfrag_color = vec4(color, 1.0);",
        "\t                  ^",
    ]
    assert lines[-1] == "checked 1 program: 2 errors, 0 warnings"


def test_a_missing_semicolon_is_pointed_at_the_end_of_the_line_before() -> None:
    """Mesa reports the missing ';' at the next statement's first token (line 10, after a comment
    line); the hint names line 8's end, where the ';' goes, with its line and a caret."""
    result = run_check("missing_semicolon")
    assert result.returncode == 1 and result.stderr == ""
    assert result.stdout.splitlines() == [
        "missing_semicolon/shader.frag:10:2: error: syntax error, unexpected BASIC_TYPE_TOK (a type name), "
        "expecting ',' or ';'",
        "\tvec3 colour = vec3(k);",
        "\t^",
        "missing_semicolon/shader.frag:8:63: hint: missing ';' at the end of line 8?",
        "\tfloat k = max(dot(light_direction, vec3(0.0, 0.0, 1.0)), 0.0)",
        "\t                                                             ^",
        "checked 1 program: 1 error, 0 warnings",
    ]


def test_a_misspelt_builtin_function_gets_did_you_mean() -> None:
    result = run_check("misspelt_function")
    assert result.returncode == 1 and result.stderr == ""
    assert result.stdout.splitlines()[:4] == [
        "misspelt_function/shader.frag:8:11: error: no function with name 'normalise'",
        "\tvec3 l = normalise(light_direction);",
        "\t         ^",
        "misspelt_function/shader.frag:8:11: hint: did you mean 'normalize'?",
    ]


def test_exit_codes_clean_warnings_werror_and_errors() -> None:
    clean = run_check("clean")
    assert (clean.returncode, clean.stdout) == (0, "checked 1 program: 0 errors, 0 warnings\n")
    warned = run_check("unused_output")
    assert warned.returncode == 0 and warned.stdout.endswith("checked 1 program: 0 errors, 1 warning\n")
    assert run_check("unused_output", "--werror").returncode == 1
    assert run_check("clean", "--werror").returncode == 0
    assert run_check("clean", "undeclared").returncode == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("no_such_thing",), "no_such_thing: no such file or folder, and no built-in scene of that name"),
        (("defualt",), "(did you mean 'default'?)"),
        (("empty_folder",), "no vertex or fragment shaders in this folder"),
        (("nested_include/lib/inner.glsl",), "an include file has no stage of its own"),
    ],
)
def test_a_target_that_cannot_be_checked_exits_1_with_one_message(tmp_path: Path, args: tuple[str, ...],
                                                                   message: str) -> None:
    (tmp_path / "empty_folder").mkdir()
    (tmp_path / "nested_include/lib").mkdir(parents=True)
    (tmp_path / "nested_include/lib/inner.glsl").write_text("// lib\n")
    result = run_check(*args, cwd=tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    assert result.stdout == "" and "Traceback" not in result.stderr
    assert result.stderr.startswith("shaderlab: error: ") and message in result.stderr


def test_bad_define_is_a_usage_error() -> None:
    result = run_check("clean", "-D", "GL_MINE=1")
    assert result.returncode == 2 and "macro name 'GL_MINE' is reserved by GLSL" in result.stderr


def test_defines_from_the_command_line() -> None:
    without = run_check("defines", "--format", "json")
    rows = json.loads(without.stdout)["diagnostics"]
    assert without.returncode == 1
    assert (rows[0]["file"], rows[0]["line"], rows[0]["message"]) == (
        "defines/shader.frag", 10, "`undefined_without_steps' undeclared")
    assert run_check("defines", "-D", "STEPS=8").returncode == 0
    assert run_check("defines", "-D", "STEPS=1").returncode == 1
    assert run_check("defines", "-D", "STEPS").returncode == 1  # STEPS alone is 1


def test_scene_defines_reach_the_program(tmp_path: Path) -> None:
    shaders = CORPUS / "defines"
    (tmp_path / "scene.toml").write_text(
        f'[programs.steps]\nvertex = "{ROOT}/src/shaderlab/glsl/shaderlab/stub.vert"\n'
        f'fragment = "{shaders}/shader.frag"\ndefines = {{ STEPS = 4 }}\n'
        '[[nodes]]\nname = "a"\nshape = { type = "sphere", radius = 1.0 }\nprogram = "steps"\n')
    assert run_check("scene.toml", cwd=tmp_path).returncode == 0
    result = run_check("scene.toml", "-D", "STEPS=0", cwd=tmp_path)  # the command line wins
    assert result.returncode == 1 and "undefined_without_steps" in result.stdout


def test_a_broken_scene_file_is_an_error_found(tmp_path: Path) -> None:
    (tmp_path / "scene.toml").write_text('name = "x"\n[[nodes]]\nname = "a"\nshape = { type = "cube" }\n')
    result = run_check("scene.toml", "--format", "json", cwd=tmp_path)
    assert result.returncode == 1
    (row,) = json.loads(result.stdout)["diagnostics"]
    assert (Path(row["file"]).name, row["line"], row["severity"], row["program"]) == ("scene.toml", 4, "error", None)
    assert "must be one of" in row["message"]


def test_a_lone_stage_is_checked_with_a_stub_partner(tmp_path: Path) -> None:
    (tmp_path / "solo.frag").write_text("#version 410\nin vec3 shade;\nout vec4 c;\nvoid main() { c = vec4(shade, 1.0); }\n")
    result = run_check("solo.frag", cwd=tmp_path)
    assert (result.returncode, result.stdout) == (0, "checked 1 program: 0 errors, 0 warnings\n")


def test_builtin_scenes_and_shaders_check_clean() -> None:
    result = run_check("default", "shapes", "sphere")
    assert (result.returncode, result.stdout, result.stderr) == (0, "checked 3 programs: 0 errors, 0 warnings\n", "")
    folder = run_check(str(ROOT / "src/shaderlab/glsl"))
    assert folder.returncode == 0 and folder.stdout.endswith(": 0 errors, 0 warnings\n"), folder.stdout


GLSLANG = find_glslang()
needs_glslang = pytest.mark.skipif(
    GLSLANG is None, reason="glslangValidator is not installed (apt-get install glslang-tools)"
)


@needs_glslang
def test_strict_runs_glslang_and_maps_its_lines() -> None:
    rows = json.loads(run_check("nested_include", "--strict", "--format", "json").stdout)["diagnostics"]
    ours = [(r["file"], r["line"], r["severity"], r["message"]) for r in rows if str(r["message"]).startswith("glslang: ")]
    assert ("nested_include/lib/inner.glsl", 4, "error", "glslang: 'light_direction' : undeclared identifier") in ours


@needs_glslang
def test_strict_builtins_are_clean_too() -> None:
    result = run_check("default", "shapes", "sphere", str(ROOT / "src/shaderlab/glsl"), "--strict")
    assert result.returncode == 0 and result.stdout.endswith(": 0 errors, 0 warnings\n"), result.stdout


def test_strict_without_glslang_says_how_to_get_it(monkeypatch, capsys) -> None:
    import shaderlab.shaders

    monkeypatch.setattr(shaderlab.shaders, "find_glslang", lambda: None)
    assert main(["check", str(CORPUS / "clean"), "--strict"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "--strict needs glslangValidator" in captured.err and "apt-get install glslang-tools" in captured.err


def test_a_scene_folder_checks_its_scenes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`shaderlab init DIR` then `shaderlab check DIR`: the folder's scene, and the shaders it uses."""
    folder = tmp_path / "lab"
    assert main(["init", str(folder)]) == 0
    capsys.readouterr()
    assert main(["check", str(folder)]) == 0
    assert capsys.readouterr().out.strip().endswith("checked 3 programs: 0 errors, 0 warnings")
    frag = folder / "shaders" / "phong.frag"
    frag.write_text(frag.read_text().replace("vec3 n = normalize(", "vec3 n = light_pos + normalize(", 1))
    assert main(["check", str(folder)]) == 1
    assert f"{frag.resolve()}:" in capsys.readouterr().out


def test_a_lone_es_shader_gets_an_es_partner(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Stages of one program must all be ES or all desktop GLSL: the stub partner follows the file."""
    lone = tmp_path / "lone.frag"
    lone.write_text("#version 300 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    assert main(["check", str(lone)]) == 0
    assert capsys.readouterr().out.strip() == "checked 1 program: 0 errors, 0 warnings"
    lone.write_text("#version 300 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(x); }\n")
    assert main(["check", str(lone)]) == 1
    assert f"{lone}:4:" in capsys.readouterr().out


# -- shader files by their common names ---------------------------------------------------------

_PAIR_VERT = "#version 410\nin vec3 aPos;\nout vec3 shade;\nvoid main() { shade = aPos; gl_Position = vec4(aPos, 1.0); }\n"
_PAIR_FRAG = "#version 410\nin vec3 shade;\nout vec4 c;\nvoid main() { c = vec4(shade, 1.0); }\n"


@pytest.mark.parametrize("vertex, fragment", [
    ("a.vs", "a.fs"), ("a.vsh", "a.fsh"), ("a.vertexshader", "a.fragmentshader"), ("a.vert.glsl", "a.frag.glsl"),
    ("a_vs.glsl", "a_fs.glsl"), ("SimpleVertexShader.vertexshader", "SimpleFragmentShader.fragmentshader"),
    ("basic.glsl", "basic_colour.glsl"),  # plain .glsl, told by contents: writes gl_Position or not
])
def test_check_dir_pairs_common_file_names(tmp_path: Path, vertex: str, fragment: str) -> None:
    (tmp_path / vertex).write_text(_PAIR_VERT)
    # A mismatched interface is reported only when the two are linked as one program.
    (tmp_path / fragment).write_text(_PAIR_FRAG.replace("shade", "shde"))
    (tmp_path / "lighting.glsl").write_text("vec3 lambert(vec3 n, vec3 l) { return vec3(max(dot(n, l), 0.0)); }\n")
    result = run_check(".", "--format", "json", cwd=tmp_path)
    data = json.loads(result.stdout)
    programs = {row["program"] for row in data["diagnostics"]}
    assert len(programs) == 1, (programs, result.stderr)  # one program: the include file is no stage
    assert any("shde" in row["message"] for row in data["diagnostics"]), data
    single = run_check(vertex, "--format", "json", cwd=tmp_path)  # a file finds its partner by name
    assert any("shde" in row["message"] for row in json.loads(single.stdout)["diagnostics"])


def test_an_include_file_is_not_a_stage(tmp_path: Path) -> None:
    (tmp_path / "lighting.glsl").write_text("vec3 lambert(vec3 n, vec3 l) { return vec3(max(dot(n, l), 0.0)); }\n")
    result = run_check("lighting.glsl", cwd=tmp_path)
    assert result.returncode == 1 and "an include file has no stage of its own" in result.stderr


def test_every_suggested_uniform_fix_is_toml_that_loads(tmp_path: Path) -> None:
    """The fix a warning suggests, pasted into the node, loads and silences the warning."""
    from shaderlab.scene import load_scene

    (tmp_path / "m.vert").write_text(_PAIR_VERT)
    (tmp_path / "m.frag").write_text(
        "#version 410\nstruct S { float k; };\nuniform S s;\nuniform vec3 tint;\nuniform mat3 warp;\nuniform int steps;\n"
        "uniform bool on;\nuniform vec2 offsets[3];\nin vec3 shade;\nout vec4 c;\n"
        "void main() { c = vec4(warp * shade * tint * s.k + vec3(offsets[2], float(steps)) * float(on), 1.0); }\n")
    scene = tmp_path / "scene.toml"
    scene.write_text('[programs.m]\nvertex = "m.vert"\nfragment = "m.frag"\n'
                     '[[nodes]]\nname = "a"\nshape = { type = "quad" }\nprogram = "m"\n')
    first = run_check("scene.toml", cwd=tmp_path)
    fixes = [m.split("uniforms = { ", 1)[1].split(" })", 1)[0] for m in first.stdout.splitlines() if "uniforms = {" in m]
    assert len(fixes) == 6, first.stdout
    scene.write_text(scene.read_text() + "uniforms = { " + ", ".join(fixes) + " }\n")
    load_scene(scene)  # loads
    again = run_check("scene.toml", cwd=tmp_path)
    assert (again.returncode, again.stdout) == (0, "checked 1 program: 0 errors, 0 warnings\n"), again.stdout
