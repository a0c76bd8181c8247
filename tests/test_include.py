"""``#include`` and injected defines: the text the driver gets, numbering, errors, and real Mesa
compiles that put every message at the right file and line."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

from shaderlab.errors import ShaderError
from shaderlab.shaders import (
    LINE_STRIDE,
    IncludeError,
    ShaderSource,
    library_dir,
    load_source,
    parse_define,
    parse_log,
    preprocess,
)

_LINE_RE = re.compile(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?[ \t]*$")


def driver_view(source: ShaderSource, new_rule: bool = True) -> dict[tuple[int, int], str]:
    """(file number, file line) -> the text a driver compiles there, by GLSL's ``#line`` rule and
    the stride numbering of included files."""
    number, line = 0, 1
    seen: dict[tuple[int, int], str] = {}
    for physical in source.text.split("\n"):
        match = _LINE_RE.match(physical)
        if match:
            line = int(match.group(1)) + (0 if new_rule else 1)
            number = int(match.group(2)) if match.group(2) else number
            continue
        seen[source.origin(number, line)] = physical
        line += 1
    return seen


def assert_every_line_kept(source: ShaderSource, new_rule: bool = True, skip: tuple[str, ...] = ("#include",)) -> None:
    """Each file's line k is what the driver sees as that file's line k (includes and
    ``#pragma once`` become other text)."""
    seen = driver_view(source, new_rule)
    for number, original in enumerate(source.originals):
        for k, expected in enumerate(original.split("\n"), start=1):
            stripped = expected.strip()
            if stripped.startswith(skip) or stripped == "#pragma once" or stripped.startswith("#version"):
                continue
            if number and k == len(original.split("\n")) and expected == "":
                continue  # the end of a file's last line
            assert seen.get((number, k)) == expected, f"{source.files[number]}:{k}"


def write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))


MAIN = """\
#version 410
out vec4 frag_color;
#include "lib/a.glsl"
#include "lib/b.glsl"
void main() { frag_color = vec4(f() + g(), 1.0); }
"""


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    write(tmp_path, {
        "main.frag": MAIN,
        "lib/a.glsl": "// a\n#pragma once\nvec3 f() { return vec3(1.0); }\n#include \"b.glsl\"\n",
        "lib/b.glsl": "vec3 g() {\n    return vec3(0.5);\n}\n",
    })
    return tmp_path


# --- the text -----------------------------------------------------------------------------------


def test_includes_are_numbered_in_order_met_and_read_once(tree: Path) -> None:
    source = load_source(tree / "main.frag")
    assert source.files == (str(tree / "main.frag"), str(tree / "lib/a.glsl"), str(tree / "lib/b.glsl"))
    assert source.paths == (tree / "main.frag", tree / "lib/a.glsl", tree / "lib/b.glsl")
    assert source.text.count("vec3 g()") == 1  # b.glsl from a.glsl, then skipped in main.frag
    assert "#include" not in source.text and "#pragma once" not in source.text
    assert f"#line {LINE_STRIDE + 1} 1" in source.text and f"#line {2 * LINE_STRIDE + 1} 2" in source.text
    assert_every_line_kept(source)


def test_text_without_includes_or_defines_is_unchanged() -> None:
    text = "#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
    assert preprocess(text, "a.frag", "fragment").text == text


def test_old_glsl_versions_number_the_line_after_line_n_as_n_plus_1(tree: Path) -> None:
    (tree / "main.frag").write_text(MAIN.replace("#version 410", "#version 150"))
    source = load_source(tree / "main.frag")
    assert f"#line {LINE_STRIDE} 1" in source.text  # the next line is N + 1 below GLSL 3.30
    assert_every_line_kept(source, new_rule=False)


def test_search_order_including_folder_then_include_dirs_then_library(tmp_path: Path) -> None:
    write(tmp_path, {
        "shaders/main.frag": '#include "common.glsl"\n#include <only_dir.glsl>\n#include "shaderlab/lighting.glsl"\n',
        "shaders/common.glsl": "// next to main\n",
        "extra/common.glsl": "// in the include folder\n",
        "extra/only_dir.glsl": "// angled: include folders only\n",
        "shaders/only_dir.glsl": "// never: <> skips the including file's folder\n",
    })
    source = load_source(tmp_path / "shaders/main.frag", include_dirs=[tmp_path / "extra"])
    assert source.files[1:] == (
        str(tmp_path / "shaders/common.glsl"),
        str(tmp_path / "extra/only_dir.glsl"),
        str(library_dir() / "shaderlab/lighting.glsl"),
    )


def test_an_included_file_includes_relative_to_itself(tree: Path) -> None:
    source = load_source(tree / "main.frag")
    assert source.files[2] == str(tree / "lib/b.glsl")  # "b.glsl" written in lib/a.glsl


def test_include_in_a_skipped_branch_is_not_read_and_guards_work(tmp_path: Path) -> None:
    write(tmp_path, {
        "main.frag": '#version 410\n#ifdef USE_FOG\n#include "fog.glsl"\n#endif\n#include "guarded.glsl"\n#include "guarded.glsl"\n',
        "fog.glsl": "float fog() { return 1.0; }\n",
        "guarded.glsl": "#ifndef GUARDED\n#define GUARDED\nfloat guarded;\n#endif\n",
    })
    plain = load_source(tmp_path / "main.frag")
    assert [Path(f).name for f in plain.files] == ["main.frag", "guarded.glsl"]  # fog.glsl not even read
    foggy = load_source(tmp_path / "main.frag", defines={"USE_FOG": True})
    assert [Path(f).name for f in foggy.files] == ["main.frag", "fog.glsl", "guarded.glsl"]
    assert foggy.text.count("float guarded;") == 1
    assert_every_line_kept(foggy)


def test_missing_include_names_file_line_and_folders(tmp_path: Path) -> None:
    write(tmp_path, {"shaders/main.frag": '#version 410\n\n  #include "lib/lights.glsl"\n', "shaders/lib/light.glsl": ""})
    with pytest.raises(IncludeError) as caught:
        load_source(tmp_path / "shaders/main.frag", include_dirs=[tmp_path / "dir"])
    (d,) = caught.value.diagnostics
    assert (d.file, d.line, d.column, d.severity) == (str(tmp_path / "shaders/main.frag"), 3, 13, "error")
    assert 'cannot find include file "lib/lights.glsl" (did you mean "lib/light.glsl"?)' in d.message
    for folder in (tmp_path / "shaders", tmp_path / "dir", library_dir()):
        assert str(folder) in d.message
    text = str(caught.value)
    assert text.splitlines()[1:] == ['  #include "lib/lights.glsl"', "            ^"]
    assert caught.value.paths == (tmp_path / "shaders/main.frag",)


def test_cycle_shows_the_chain_at_the_include_that_closes_it(tmp_path: Path) -> None:
    write(tmp_path, {
        "main.frag": '#include "a.glsl"\n',
        "a.glsl": '#include "b.glsl"\n',
        "b.glsl": '// b\n#include "a.glsl"\n',
    })
    with pytest.raises(IncludeError) as caught:
        load_source(tmp_path / "main.frag")
    (d,) = caught.value.diagnostics
    assert (d.file, d.line, d.column) == (str(tmp_path / "b.glsl"), 2, 11)
    assert d.message.startswith("#include cycle: a.glsl -> b.glsl -> a.glsl (reached from ")
    assert caught.value.paths == (tmp_path / "main.frag", tmp_path / "a.glsl", tmp_path / "b.glsl")


def test_a_file_including_itself_is_a_cycle(tmp_path: Path) -> None:
    write(tmp_path, {"main.frag": '#version 410\n#include "main.frag"\n'})
    with pytest.raises(IncludeError, match=r"#include cycle: main.frag -> main.frag;"):
        load_source(tmp_path / "main.frag")


@pytest.mark.parametrize(
    ("line", "problem"),
    [
        ("#include lights.glsl", 'write the file name in double quotes: #include "file.glsl"'),
        ('#include ""', "the file name is empty"),
        ('#include "a.glsl" junk', "unexpected text after the file name: 'junk'"),
    ],
)
def test_malformed_include(tmp_path: Path, line: str, problem: str) -> None:
    write(tmp_path, {"main.frag": f"#version 410\n{line}\n"})
    with pytest.raises(IncludeError) as caught:
        load_source(tmp_path / "main.frag")
    assert caught.value.diagnostics[0].message == f"malformed #include: {problem}"
    assert caught.value.diagnostics[0].line == 2


def test_include_name_may_hold_slashes_and_be_followed_by_a_comment(tmp_path: Path) -> None:
    write(tmp_path, {"main.frag": '#include "lib//x.glsl" // the helpers\n', "lib/x.glsl": "float x;\n"})
    assert load_source(tmp_path / "main.frag").files[1] == str(tmp_path / "lib/x.glsl")


def test_version_in_an_included_file_is_an_error_there(tmp_path: Path) -> None:
    write(tmp_path, {"main.frag": '#version 410\n#include "lib.glsl"\n', "lib.glsl": "// lib\n#version 410\n"})
    with pytest.raises(IncludeError) as caught:
        load_source(tmp_path / "main.frag")
    d = caught.value.diagnostics[0]
    assert (d.file, d.line) == (str(tmp_path / "lib.glsl"), 2)
    assert "must not have #version" in d.message


def test_unreadable_include_names_the_include(tmp_path: Path) -> None:
    write(tmp_path, {"main.frag": '#include "bad.glsl"\n'})
    (tmp_path / "bad.glsl").write_bytes(b"float \xe9;\n")
    with pytest.raises(IncludeError, match=r'cannot read include file "bad.glsl": .*not valid UTF-8'):
        load_source(tmp_path / "main.frag")


# --- defines -------------------------------------------------------------------------------------


def test_defines_go_after_version_with_a_line_directive() -> None:
    text = "// header\n#version 410 core\nout vec4 c;\n"
    source = preprocess(text, "a.frag", "fragment", defines={"USE_FOG": True, "OFF": False, "STEPS": 8, "K": 0.5, "NAME": "vec3"})
    assert source.text.split("\n")[:9] == [
        "// header", "#version 410 core", "#define USE_FOG 1", "#define OFF 0", "#define STEPS 8",
        "#define K 0.5", "#define NAME vec3", "#line 3 0", "out vec4 c;",
    ]
    assert_every_line_kept(source)


def test_defines_in_a_file_without_version() -> None:
    source = preprocess("out vec4 c;\n", "a.frag", "fragment", defines={"X": 1})
    assert source.text == "#version 410\n#define X 1\n#line 1 0\nout vec4 c;\n"


@pytest.mark.parametrize(
    ("text", "expected"),
    [("USE_FOG", ("USE_FOG", "1")), ("STEPS=8", ("STEPS", "8")), ("TINT=vec3(1.0, 0.5, 0.2)", ("TINT", "vec3(1.0, 0.5, 0.2)")),
     ("EMPTY=", ("EMPTY", ""))],
)
def test_parse_define(text: str, expected: tuple[str, str]) -> None:
    assert parse_define(text) == expected


@pytest.mark.parametrize(
    ("text", "problem"),
    [("3D=1", "is not a macro name"), ("GL_FOO", "reserved by GLSL"), ("A__B", "reserved by GLSL"), ("=1", "write -D NAME")],
)
def test_bad_defines_say_why(text: str, problem: str) -> None:
    with pytest.raises(ShaderError, match=problem):
        parse_define(text)


# --- mapping messages back ----------------------------------------------------------------------


def test_mesa_source_zero_messages_about_includes_map_by_line(tree: Path) -> None:
    """Recorded from Mesa 22.3.6: messages located by grammar rules say source 0 even inside an
    included file; the line (2 * LINE_STRIDE + 2) still names lib/b.glsl."""
    (tree / "lib/b.glsl").write_text("vec3 g() {\n    return   vec3(zz);\n}\n")
    source = load_source(tree / "main.frag")
    log = (
        "0:2000002(14): error: `zz' undeclared\n"
        "2:2000002(2): error: `return' with wrong type error, in function `g' returning vec3\n"
        "0:5(30): error: `yy' undeclared\n"
    )
    got = [(d.file, d.source, d.line, d.column) for d in parse_log(log, source)]
    assert got == [
        (str(tree / "lib/b.glsl"), 2, 2, 19),  # Mesa's column 14 counts the indent as one space
        (str(tree / "lib/b.glsl"), 2, 2, 5),
        (str(tree / "main.frag"), 0, 5, 30),
    ]


# --- real compiles (Mesa llvmpipe) --------------------------------------------------------------

VERT = "#version 410\nlayout (location = 0) in vec3 vertex;\nvoid main() { gl_Position = vec4(vertex, 1.0); }\n"


@pytest.mark.gpu
def test_error_in_nested_include_and_after_include_on_mesa(ctx, tmp_path: Path) -> None:
    from shaderlab.gl import Program

    write(tmp_path, {
        "p.vert": VERT,
        "p.frag": '#version 410\nout vec4 frag_color;\n#include "lib/outer.glsl"\n\nvoid main()\n{\n'
                  "\tfrag_color = vec4(outer() * missing_here, 1.0);\n}\n",
        "lib/outer.glsl": '#include "inner.glsl"\nvec3 outer() { return inner(); }\n',
        "lib/inner.glsl": "// inner\nvec3 inner()\n{\n    return vec3(missing_inside);\n}\n",
    })
    with pytest.raises(ShaderError) as caught:
        Program(ctx, tmp_path / "p.vert", tmp_path / "p.frag")
    places = {(Path(d.file).name if d.file else None, d.line, d.column) for d in caught.value.diagnostics}
    assert ("inner.glsl", 4, 17) in places  # `missing_inside' undeclared, at its column
    assert ("p.frag", 7, 30) in places  # `missing_here' undeclared: line 7 of the main file
    text = str(caught.value)
    assert f"{tmp_path / 'lib/inner.glsl'}:4:17: error: `missing_inside' undeclared\n" \
           "    return vec3(missing_inside);\n                ^" in text


@pytest.mark.gpu
def test_program_source_files_and_reload_follow_includes(ctx, tmp_path: Path) -> None:
    from shaderlab.gl import Program

    write(tmp_path, {
        "p.vert": VERT,
        "p.frag": '#version 410\n#include "tint.glsl"\nout vec4 c;\nvoid main() { c = vec4(tint(), 1.0); }\n',
        "tint.glsl": "vec3 tint() { return vec3(1.0); }\n",
    })
    prog = Program(ctx, tmp_path / "p.vert", tmp_path / "p.frag", strict=False)
    assert prog.ok and prog.source_files == (tmp_path / "p.vert", tmp_path / "p.frag", tmp_path / "tint.glsl")
    assert prog.reload(only_if_changed=True) is None and prog.generation == 1
    (tmp_path / "tint.glsl").write_text("vec3 tint() { return vec3(0.5); }\n")
    assert prog.reload(only_if_changed=True) is None and prog.generation == 2  # an include changed
    (tmp_path / "p.frag").write_text((tmp_path / "p.frag").read_text().replace("tint.glsl", "gone.glsl"))
    err = prog.reload(only_if_changed=True)
    assert isinstance(err, IncludeError) and prog.generation == 2 and prog.ok
    assert prog.source_files == (tmp_path / "p.vert", tmp_path / "p.frag")
    prog.release()


@pytest.mark.gpu
def test_defines_reach_the_driver(ctx, tmp_path: Path) -> None:
    from shaderlab.gl import Program

    frag = "#version 410\nout vec4 c;\nvoid main() {\n#ifdef BRIGHT\n c = vec4(LEVEL);\n#else\n c = vec4(nope);\n#endif\n}\n"
    write(tmp_path, {"p.vert": VERT, "p.frag": frag})
    with pytest.raises(ShaderError) as caught:
        Program(ctx, tmp_path / "p.vert", tmp_path / "p.frag")
    assert caught.value.diagnostics[0].line == 7
    prog = Program(ctx, tmp_path / "p.vert", tmp_path / "p.frag", defines={"BRIGHT": True, "LEVEL": 0.5})
    assert prog.ok
    prog.release()


@pytest.mark.gpu
def test_warnings_of_a_successful_compile(ctx, tmp_path: Path) -> None:
    from shaderlab.gl import Program

    write(tmp_path, {
        "p.vert": VERT,
        "p.frag": '#version 410\n#extension GL_NOT_REAL : warn\n#include "lib.glsl"\nout vec4 c;\n'
                  "void main() { c = vec4(value()); }\n",
        "lib.glsl": "// a comment naming #include \"nothing.glsl\" must not upset moderngl\n"
                    "float value()\n{\n    float x;\n    return x;\n}\n",
    })
    for _ in range(2):  # the second build hits Mesa's shader cache; its warnings must not vanish
        prog = Program(ctx, tmp_path / "p.vert", tmp_path / "p.frag")
        got = [(Path(d.file).name if d.file else None, d.line, d.severity, d.message) for d in prog.warnings]
        assert ("p.frag", 2, "warning", "extension `GL_NOT_REAL' unsupported in fragment shader") in got
        assert ("lib.glsl", 5, "warning", "`x' used uninitialized") in got
        assert "lib.glsl:5:12: warning: `x' used uninitialized\n    return x;\n           ^" in prog.format_warnings()
        prog.release()


GLX_SCRIPT = """
import imgui_bundle  # before glfw, as the viewer does
import glfw, moderngl, sys, time
from shaderlab.gl import Program
for pause in (0.0, 0.1, 0.3, 0.6, 1.0):  # glfw.init() can fail for a moment on a busy X server
    time.sleep(pause)
    if glfw.init():
        break
else:
    sys.exit("glfw.init() failed 5 times on " + str(__import__("os").environ.get("DISPLAY")))
for hint, value in ((glfw.CONTEXT_VERSION_MAJOR, 4), (glfw.CONTEXT_VERSION_MINOR, 1),
                    (glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE), (glfw.OPENGL_FORWARD_COMPAT, True)):
    glfw.window_hint(hint, value)
window = glfw.create_window(64, 64, "warnings", None, None)
glfw.make_context_current(window)
ctx = moderngl.create_context()
prog = Program(ctx, sys.argv[1], sys.argv[2])
print(prog.format_warnings())
"""


@pytest.mark.gpu
def test_warnings_through_glx_in_a_window(display, tmp_path: Path) -> None:
    """A window's context is GLX here, not EGL: the info logs come through that context's own
    loader (the portable route: the same code fetches through WGL or CGL elsewhere)."""
    import subprocess
    import sys

    pytest.importorskip("glfw")
    pytest.importorskip("imgui_bundle")
    write(tmp_path, {"p.vert": VERT, "p.frag": "#version 410\n#extension GL_NOT_REAL : warn\nout vec4 c;\n"
                                                "void main() { c = vec4(1.0); }\n"})
    result = subprocess.run([sys.executable, "-c", GLX_SCRIPT, str(tmp_path / "p.vert"), str(tmp_path / "p.frag")],
                            env=display.env, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    assert f"{tmp_path / 'p.frag'}:2:12: warning: extension `GL_NOT_REAL' unsupported" in result.stdout


# --- defines and include folders on a scene's program ----------------------------------------------

SCENE = """\
[programs.p]
vertex = "p.vert"
fragment = "p.frag"
defines = {defines}

[[nodes]]
name = "a"
shape = {{ type = "sphere", radius = 1.0 }}
program = "p"
"""


def _scene(tmp_path: Path, defines: str, shader_dirs: tuple[Path, ...] = ()):
    from shaderlab.scene import load_scene

    write(tmp_path, {"p.vert": VERT, "p.frag": "#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n",
                     "scene.toml": SCENE.format(defines=defines)})
    return load_scene(tmp_path / "scene.toml", shader_dirs)


def test_scene_program_defines_and_include_dirs(tmp_path: Path) -> None:
    scene = _scene(tmp_path, '{ USE_FOG = true, OFF = false, STEPS = 8, K = 0.5, TINT = "vec3(1.0)" }',
                   (tmp_path / "more",))
    spec = scene.programs["p"]
    assert spec.defines == (("USE_FOG", "1"), ("OFF", "0"), ("STEPS", "8"), ("K", "0.5"), ("TINT", "vec3(1.0)"))
    assert spec.include_dirs == (tmp_path, tmp_path / "more")


@pytest.mark.parametrize(
    ("defines", "problem"),
    [
        ("{ GL_MINE = 1 }", "program 'p' defines.GL_MINE: macro name 'GL_MINE' is reserved by GLSL"),
        ("{ STEPS = [1, 2] }", "program 'p' defines.STEPS: must be a string, a number or a bool (a GLSL macro value), got [1, 2]"),
        ('{ "2X" = 1 }', "program 'p' defines.2X: '2X' is not a macro name"),
        ('{ S = "a\\nb" }', "program 'p' defines.S: the value of S must be one line"),
        ("3", "program 'p' defines: must be a table, got 3"),
    ],
)
def test_scene_defines_are_validated_at_their_line(tmp_path: Path, defines: str, problem: str) -> None:
    from shaderlab.errors import SceneError

    with pytest.raises(SceneError) as caught:
        _scene(tmp_path, defines)
    assert str(caught.value).startswith(f"{tmp_path / 'scene.toml'}:4: {problem}"), str(caught.value)


@pytest.mark.gpu
def test_renderer_builds_scene_programs_with_their_defines_and_folders(ctx, tmp_path: Path) -> None:
    from shaderlab.render import render_image

    scene = _scene(tmp_path, "{ LEVEL = 0.5 }", (tmp_path / "lib",))
    write(tmp_path, {
        "p.frag": '#version 410\n#include "level.glsl"\nout vec4 c;\nvoid main() { c = vec4(vec3(level()), 1.0); }\n',
        "lib/level.glsl": "#ifndef LEVEL\n#error LEVEL is not defined\n#endif\nfloat level() { return LEVEL; }\n",
    })
    pixels = render_image(scene, size=(16, 16), ctx=ctx)
    assert tuple(pixels[8, 8]) == (128, 128, 128)  # 0.5 from the define, through an include folder
