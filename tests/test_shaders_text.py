"""Pure tests of shaderlab.shaders: version insertion, log parsing and formatting, on strings.

The Mesa logs below were recorded from Mesa 22.3.6 llvmpipe (LLVM 15) through moderngl 5.13 on an
EGL context, together with the shader text that produced each of them.
"""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from shaderlab.errors import ShaderError
from shaderlab.shaders import (
    STAGES,
    Diagnostic,
    ShaderSource,
    format_diagnostic,
    format_diagnostics,
    load_source,
    parse_log,
    preprocess,
    stage_for_path,
)

# --- helpers ---------------------------------------------------------------------------------

_LINE_RE = re.compile(r"^[ \t]*#[ \t]*line[ \t]+(\d+)(?:[ \t]+(\d+))?[ \t]*$")
_VERSION_RE = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)(?:[ \t]+(\w+))?")


def driver_numbering(text: str) -> dict[tuple[int, int], str]:
    """Map (source, line) to the text a driver sees there, applying GLSL's ``#line`` rule.

    From GLSL 3.30 (and GLSL ES 3.00) the line after ``#line N`` is line N, before that N + 1.
    Directive lines themselves are left out. Block comments spanning a ``#line`` are not handled;
    the tests do not need them.
    """
    new_rule = True
    number, line = 0, 1
    seen: dict[tuple[int, int], str] = {}
    for physical in text.split("\n"):
        version = _VERSION_RE.match(physical)
        if version:
            value, profile = int(version.group(1)), version.group(2) or ""
            new_rule = value >= 330 or (profile == "es" and value >= 300)
        directive = _LINE_RE.match(physical)
        if directive:
            line = int(directive.group(1)) + (0 if new_rule else 1)
            if directive.group(2) is not None:
                number = int(directive.group(2))
            continue
        if not version:
            seen[(number, line)] = physical
        line += 1
    return seen


def assert_lines_kept(source: ShaderSource) -> None:
    """Every line k of the main file is line k of source 0 in the driver's numbering."""
    seen = driver_numbering(source.text)
    for k, expected in enumerate(source.originals[0].split("\n"), start=1):
        if _VERSION_RE.match(expected):
            continue
        assert seen[(0, k)] == expected, f"line {k}"


def where(d: Diagnostic) -> tuple[str | None, int | None, int | None, str, str]:
    return d.file, d.line, d.column, d.severity, d.message


BODY = "out vec4 frag;\nvoid main() {\n    frag = vec4(1.0);\n}\n"

# --- preprocess ------------------------------------------------------------------------------


def test_inserts_version_and_line_when_missing() -> None:
    source = preprocess(BODY, "a.frag", "fragment")
    assert source.text == "#version 410\n#line 1 0\n" + BODY
    assert source.files == ("a.frag",)
    assert source.originals == (BODY,)
    assert source.stage == "fragment"
    assert_lines_kept(source)


def test_leaves_existing_version_alone() -> None:
    text = "#version 330 core\n" + BODY
    source = preprocess(text, "a.frag", "fragment")
    assert source.text == text
    assert_lines_kept(source)


@pytest.mark.parametrize(
    "head",
    [
        "// phong.frag\n// by a student\n\n",
        "/* a block\n   comment */\n",
        "  \n\t\n",
        "/* one */ /* two */\n",
    ],
)
def test_version_after_comments_and_blank_lines_is_first(head: str) -> None:
    text = head + "  #  version 410\n" + BODY
    assert preprocess(text, "a.frag", "fragment").text == text


def test_version_inside_a_comment_does_not_count() -> None:
    text = "// #version 330\n/*\n#version 330\n*/\n" + BODY
    source = preprocess(text, "a.frag", "fragment")
    assert source.text.startswith("#version 410\n#line 1 0\n")
    assert_lines_kept(source)


def test_version_that_is_not_first_is_left_for_the_driver() -> None:
    # Mesa: "0:3(1): preprocessor error: #version must appear on the first line", at the file's line.
    text = "out vec4 frag;\n\n#version 410\nvoid main() {}\n"
    assert preprocess(text, "a.frag", "fragment").text == text


def test_crlf_and_lone_cr_become_lf_and_keep_line_numbers() -> None:
    crlf = BODY.replace("\n", "\r\n")
    source = preprocess(crlf, "a.frag", "fragment")
    assert source.text == "#version 410\n#line 1 0\n" + BODY
    assert source.originals == (BODY,)
    assert_lines_kept(source)
    assert preprocess(BODY.replace("\n", "\r"), "a.frag", "fragment").originals == (BODY,)


def test_bom_is_dropped() -> None:
    source = preprocess("\ufeff#version 410\r\n" + BODY, "a.frag", "fragment")
    assert source.text == "#version 410\n" + BODY
    inserted = preprocess("\ufeff" + BODY, "a.frag", "fragment")
    assert inserted.text == "#version 410\n#line 1 0\n" + BODY
    assert_lines_kept(inserted)


@pytest.mark.parametrize(
    ("version", "directive"),
    [
        ("410", "#line 1 0"),
        ("330", "#line 1 0"),
        ("300 es", "#line 1 0"),
        ("150", "#line 0 0"),
        ("100", "#line 0 0"),
    ],
)
def test_line_directive_follows_the_rule_of_the_inserted_version(
    version: str, directive: str
) -> None:
    # Mesa numbers the next line N + 1 after "#line N" below 3.30 (checked on Mesa 22.3.6).
    source = preprocess(BODY, "a.frag", "fragment", default_version=version)
    assert source.text.split("\n")[:2] == [f"#version {version}", directive]
    assert_lines_kept(source)


def test_bad_default_version_and_stage_raise() -> None:
    with pytest.raises(ShaderError, match="'4.1'.*'410'"):
        preprocess(BODY, "a.frag", "fragment", default_version="4.1")
    with pytest.raises(ShaderError, match="'pixel'.*fragment"):
        preprocess(BODY, "a.frag", "pixel")


def test_original_line() -> None:
    source = preprocess(BODY, "a.frag", "fragment")
    assert source.original_line(0, 3) == "    frag = vec4(1.0);"
    assert source.original_line(0, 99) is None
    assert source.original_line(1, 1) is None
    assert source.original_line(0, 0) is None


# --- stages and files ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "stage"),
    [
        ("a.vert", "vertex"),
        ("a.frag", "fragment"),
        ("a.geom", "geometry"),
        ("a.tesc", "tess_control"),
        ("a.tese", "tess_evaluation"),
        ("a.comp", "compute"),
        ("dir.d/Phong.FRAG", "fragment"),
        ("phong.frag.glsl", "fragment"),
    ],
)
def test_stage_for_path(name: str, stage: str) -> None:
    assert stage_for_path(name) == stage
    assert stage in STAGES


@pytest.mark.parametrize("name", ["phong.glsl", "phong.txt", "phong"])
def test_stage_for_unknown_extension_names_the_valid_ones(name: str) -> None:
    with pytest.raises(ShaderError) as caught:
        stage_for_path(name)
    message = str(caught.value)
    assert message.startswith(name + ":")
    for ext in (".vert", ".frag", ".geom", ".tesc", ".tese", ".comp"):
        assert ext in message


def test_load_source_reads_utf8(tmp_path: Path) -> None:
    path = tmp_path / "phong.frag"
    path.write_bytes(("// é\r\n" + BODY.replace("\n", "\r\n")).encode("utf-8"))
    source = load_source(path)
    assert source.stage == "fragment"
    assert source.files == (str(path),)
    assert source.originals == ("// é\n" + BODY,)
    assert load_source(str(path), "vertex").stage == "vertex"


def test_load_source_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.frag"
    with pytest.raises(ShaderError, match=re.escape(str(path)) + ": shader file not found"):
        load_source(path, "fragment")


def test_load_source_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.frag"
    path.write_bytes(b"// ok\n// caf\xe9\n" + BODY.encode())
    with pytest.raises(ShaderError, match=re.escape(f"{path}:2: ") + ".*0xe9.*save it as UTF-8"):
        load_source(path, "fragment")


def test_load_source_directory(tmp_path: Path) -> None:
    with pytest.raises(ShaderError, match="directory"):
        load_source(tmp_path, "fragment")


# --- Mesa, recorded --------------------------------------------------------------------------

MESA_VERTEX = """#version 410
layout(location=0) in vec3 vertex;
out vec3 v_normal;
void main() {
\tvec3 n = foo * vertex;
\tv_normal = n;
\tgl_Position = vec4(vertex, 1.0);
}
"""
MESA_VERTEX_LOG = (
    "0:5(11): error: `foo' undeclared\n"
    "0:5(11): error: operands to arithmetic operators must be numeric\n"
    "0:6(13): warning: `n' used uninitialized\n\n"
)


def test_mesa_compile_log_with_tabs() -> None:
    source = preprocess(MESA_VERTEX, "shaders/normal.vert", "vertex")
    diags = parse_log(MESA_VERTEX_LOG, source)
    # Mesa counts the tab as one column here, so its columns equal the file's.
    assert [where(d) for d in diags] == [
        ("shaders/normal.vert", 5, 11, "error", "`foo' undeclared"),
        ("shaders/normal.vert", 5, 11, "error", "operands to arithmetic operators must be numeric"),
        ("shaders/normal.vert", 6, 13, "warning", "`n' used uninitialized"),
    ]
    assert {d.stage for d in diags} == {"vertex"}
    assert diags[0].source == 0
    assert diags[0].raw == "0:5(11): error: `foo' undeclared"


MESA_FRAGMENT = """#version 410
out vec4 frag;
void main() {
    vec3 c = undefined_thing;
    frag = vec4(c, 1.0);
}
"""
MESA_FRAGMENT_LOG = (
    "0:4(11): error: `undefined_thing' undeclared\n0:5(14): warning: `c' used uninitialized\n\n"
)


def test_mesa_columns_are_mapped_back_through_indentation() -> None:
    # Mesa counts columns after its preprocessor wrote the four-space indent as one space.
    source = preprocess(MESA_FRAGMENT, "phong.frag", "fragment")
    assert [where(d) for d in parse_log(MESA_FRAGMENT_LOG, source)] == [
        ("phong.frag", 4, 14, "error", "`undefined_thing' undeclared"),
        ("phong.frag", 5, 17, "warning", "`c' used uninitialized"),
    ]
    # Without the text there is nothing to map against: the driver's numbers stay.
    assert [(d.file, d.source, d.line, d.column) for d in parse_log(MESA_FRAGMENT_LOG)] == [
        (None, 0, 4, 11),
        (None, 0, 5, 14),
    ]


def test_mesa_columns_are_mapped_back_through_comments() -> None:
    # Each line and Mesa's column for its `x' were recorded.
    recorded = [
        ("frag = vec4(/**/x);", 14, 17),
        ("frag  =   vec4(x);", 13, 16),
        ("  \t frag = vec4(x);", 14, 17),
        ("  /* a */  /* b */ frag = vec4(x);", 14, 32),
        ("frag=vec4(x);", 11, 11),
    ]
    for line, mesa, real in recorded:
        text = f"#version 410\nout vec4 frag;\nvoid main() {{\n{line}\n}}\n"
        source = preprocess(text, "a.frag", "fragment")
        (d,) = parse_log(f"0:4({mesa}): error: `x' undeclared\n", source)
        assert d.column == real
        assert line[real - 1] == "x"


def test_mesa_syntax_error_in_file_without_version() -> None:
    text = "// no version here\nout vec4 frag;\nvoid main() { frag = vec4(1.0) }\n"
    source = preprocess(text, "a.frag", "fragment")
    # Recorded from the inserted text: the #line keeps Mesa's line equal to the file's.
    log = "0:3(32): error: syntax error, unexpected '}', expecting ',' or ';'\n\n"
    (d,) = parse_log(log, source)
    assert where(d) == (
        "a.frag",
        3,
        32,
        "error",
        "syntax error, unexpected '}', expecting ',' or ';'",
    )
    assert text.split("\n")[2][31] == "}"


def test_mesa_preprocessor_errors() -> None:
    text = "#version 410\n#if\nout vec4 frag;\nvoid main() { frag = vec4(1.0); }\n"
    log = "0:2(1): preprocessor error: #if with no expression\n0:2(1): preprocessor error: Unterminated #if\n\n\n"
    source = preprocess(text, "a.frag", "fragment")
    assert [where(d) for d in parse_log(log, source)] == [
        ("a.frag", 2, 1, "error", "#if with no expression"),
        ("a.frag", 2, 1, "error", "Unterminated #if"),
    ]


def test_mesa_preprocessor_columns_are_bytes() -> None:
    text = "#version 410\nout vec4 frag;\n/* éé */ #error x\nvoid main() { frag = vec4(1.0); }\n"
    (d,) = parse_log(
        "0:3(12): preprocessor error: #error x\n", preprocess(text, "a.frag", "fragment")
    )
    assert (d.line, d.column, d.message) == (3, 10, "#error x")


def test_mesa_overload_candidates_join_their_message() -> None:
    log = (
        "0:5(27): error: no matching function for call to `foo(float)'; candidates are:\n"
        "0:5(27): error:    float foo(vec2)\n"
        "0:5(27): error:    float foo(vec3)\n"
        "0:5(22): error: cannot construct `vec4' from a non-numeric data type\n\n"
    )
    diags = parse_log(log)
    assert [d.message for d in diags] == [
        (
            "no matching function for call to `foo(float)'; candidates are:\n"
            "   float foo(vec2)\n   float foo(vec3)"
        ),
        "cannot construct `vec4' from a non-numeric data type",
    ]
    assert diags[0].raw == "\n".join(log.splitlines()[:3])


def test_mesa_link_errors_have_no_location() -> None:
    logs = [
        (
            "error: vertex shader output `v_normal' declared as type `vec3', but fragment shader "
            "input declared as type `vec4'\n\n"
        ),
        "error: fragment shader lacks `main'\n\n",
        "error: linking with uncompiled/unspecialized shader",
    ]
    messages = [
        (
            "vertex shader output `v_normal' declared as type `vec3', but fragment shader input "
            "declared as type `vec4'"
        ),
        "fragment shader lacks `main'",
        "linking with uncompiled/unspecialized shader",
    ]
    for log, message in zip(logs, messages, strict=True):
        (d,) = parse_log(log)
        assert where(d) == (None, None, None, "error", message)
        assert (d.source, d.stage) == (None, None)
        assert d.format() == f"error: {message}"


# --- other drivers, in the formats their logs use -------------------------------------------


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        (
            '0(7) : error C1008: undefined variable "x"',
            ("a.frag", 7, None, "error", 'C1008: undefined variable "x"'),
        ),
        (
            '0(12) : warning C7050: "c" might be used before being initialized',
            ("a.frag", 12, None, "warning", 'C7050: "c" might be used before being initialized'),
        ),
        (
            "ERROR: 0:7: error(#143) Undeclared identifier: x",
            ("a.frag", 7, None, "error", "#143: Undeclared identifier: x"),
        ),
        (
            "WARNING: 0:9: warning(#402) Implicit truncation of vector from size: 4 to size: 3",
            (
                "a.frag",
                9,
                None,
                "warning",
                "#402: Implicit truncation of vector from size: 4 to size: 3",
            ),
        ),
        (
            "ERROR: 0:7: 'x' : undeclared identifier",
            ("a.frag", 7, None, "error", "'x' : undeclared identifier"),
        ),
        (
            "WARNING: 0:3: '#extension' : extension not supported: GL_foo",
            ("a.frag", 3, None, "warning", "'#extension' : extension not supported: GL_foo"),
        ),
        (
            "ERROR: 0:7:12: 'x' : undeclared identifier",
            ("a.frag", 7, 12, "error", "'x' : undeclared identifier"),
        ),
        (
            "ERROR: Linking fragment stage: Missing entry point: Each stage requires one entry point",
            (
                None,
                None,
                None,
                "error",
                "Linking fragment stage: Missing entry point: Each stage requires one entry point",
            ),
        ),
        (
            "ERROR: error(#272) Implicit version number 110 not supported by GL3 forward compatible context",
            (
                None,
                None,
                None,
                "error",
                "#272: Implicit version number 110 not supported by GL3 forward compatible context",
            ),
        ),
    ],
)
def test_vendor_formats(line: str, expected: tuple[object, ...]) -> None:
    source = preprocess(BODY, "a.frag", "fragment")
    (d,) = parse_log(line + "\n", source)
    assert where(d) == expected
    assert d.raw == line


def test_glslang_log_drops_the_count_summary() -> None:
    log = (
        "ERROR: 0:7: 'x' : undeclared identifier\n"
        "ERROR: 0:7: '' : compilation terminated\n"
        "ERROR: 2 compilation errors.  No code generated.\n\n"
    )
    assert [(d.line, d.message) for d in parse_log(log)] == [
        (7, "'x' : undeclared identifier"),
        (7, "'' : compilation terminated"),
    ]


def test_amd_log_drops_the_count_summary() -> None:
    log = "ERROR: 0:7: error(#143) Undeclared identifier: x\nERROR: error(#273) 1 compilation errors.  No code generated"
    assert [d.message for d in parse_log(log)] == ["#143: Undeclared identifier: x"]


def test_a_summary_alone_is_kept() -> None:
    (d,) = parse_log("ERROR: 1 compilation errors.  No code generated.\n")
    assert where(d) == (None, None, None, "error", "1 compilation errors.  No code generated.")


# --- source numbers, unknown lines -----------------------------------------------------------


def test_source_numbers_map_to_files() -> None:
    lib = "// lib\n  float half_lambert(float x) {\n\treturn y;\n}\n"
    source = ShaderSource(
        text="(assembled)",
        files=("phong.frag", "lib/light.glsl"),
        originals=(BODY, lib),
        stage="fragment",
    )
    log = "1:3(9): error: `y' undeclared\n0:3(2): warning: something\n2:1(1): error: elsewhere\n"
    diags = parse_log(log, source)
    assert [(d.file, d.source, d.line, d.column) for d in diags] == [
        ("lib/light.glsl", 1, 3, 9),
        ("phong.frag", 0, 3, 5),  # Mesa's 2 is after the indent it wrote as one space
        (None, 2, 1, 1),
    ]
    assert lib.split("\n")[2][8] == "y"
    assert diags[2].format() == "<source 2>:1:1: error: elsewhere"


def test_unknown_source_number_keeps_its_number() -> None:
    # Recorded: "#line 1 3" before the main() line made Mesa say source 3.
    log = "3:2(32): error: syntax error, unexpected '}', expecting ',' or ';'\n"
    (d,) = parse_log(log, preprocess(BODY, "a.frag", "fragment"))
    assert (d.file, d.source, d.line, d.column) == (None, 3, 2, 32)
    assert d.format().startswith("<source 3>:2:32: error: syntax error")


def test_unknown_lines_are_kept() -> None:
    log = (
        "Fragment shader failed to compile with the following errors:\n"
        '0(7) : error C1008: undefined variable "x"\n'
        "    while compiling main\n"
        "Vertex info\n"
        "-----------\n"
        "Some driver warning text\n"
        "\n"
    )
    diags = parse_log(log, stage="fragment")
    assert [(d.severity, d.message, d.line) for d in diags] == [
        ("error", "Fragment shader failed to compile with the following errors:", None),
        ("error", 'C1008: undefined variable "x"\n    while compiling main', 7),
        ("info", "Vertex info", None),
        ("info", "-----------", None),
        ("warning", "Some driver warning text", None),
    ]
    assert diags[1].raw == '0(7) : error C1008: undefined variable "x"\n    while compiling main'
    assert all(d.stage == "fragment" for d in diags)


def test_empty_log() -> None:
    assert parse_log("") == []
    assert parse_log("\n \n\t\n") == []


def test_stage_comes_from_the_source_or_the_argument() -> None:
    source = preprocess(BODY, "a.vert", "vertex")
    assert parse_log("0:1(1): error: x\n", source)[0].stage == "vertex"
    assert parse_log("0:1(1): error: x\n", source, stage="geometry")[0].stage == "geometry"
    assert parse_log("0:1(1): error: x\n")[0].stage is None


# --- formatting ------------------------------------------------------------------------------


def test_diagnostic_format_leaves_out_missing_parts() -> None:
    full = Diagnostic("error", "m", "a.frag", 7, 10, 0, "raw")
    assert full.format() == "a.frag:7:10: error: m"
    assert (
        Diagnostic("warning", "m", "a.frag", 7, None, 0, "raw").format() == "a.frag:7: warning: m"
    )
    assert Diagnostic("error", "m", None, None, None, None, "raw").format() == "error: m"
    assert Diagnostic("info", "m", "a.frag", None, None, 0, "raw").format() == "a.frag: info: m"


def test_format_with_caret_under_the_column() -> None:
    source = preprocess(MESA_FRAGMENT, "phong.frag", "fragment")
    (error, _) = parse_log(MESA_FRAGMENT_LOG, source)
    assert format_diagnostic(error, source) == (
        "phong.frag:4:14: error: `undefined_thing' undeclared\n"
        "    vec3 c = undefined_thing;\n"
        "             ^"
    )


def test_caret_keeps_tabs() -> None:
    source = preprocess(MESA_VERTEX, "normal.vert", "vertex")
    first = parse_log(MESA_VERTEX_LOG, source)[0]
    assert format_diagnostic(first, source).split("\n")[1:] == [
        "\tvec3 n = foo * vertex;",
        "\t         ^",
    ]


def test_caret_under_first_non_blank_without_a_column() -> None:
    source = preprocess(MESA_VERTEX, "normal.vert", "vertex")
    (d,) = parse_log('0(6) : warning C7050: "n" might be used before being initialized\n', source)
    assert format_diagnostic(d, source) == (
        'normal.vert:6: warning: C7050: "n" might be used before being initialized\n'
        "\tv_normal = n;\n"
        "\t^"
    )


def test_caret_past_the_end_stops_after_the_line() -> None:
    source = preprocess("void main() {}   \n", "a.frag", "fragment")
    d = Diagnostic("error", "m", "a.frag", 1, 80, 0, "raw")
    assert format_diagnostic(d, source).split("\n")[1:] == ["void main() {}", " " * 14 + "^"]


def test_no_source_line_without_source_or_line() -> None:
    source = preprocess(BODY, "a.frag", "fragment")
    outside = Diagnostic("error", "m", "a.frag", 99, 1, 0, "raw")
    link = Diagnostic("error", "m", None, None, None, None, "raw")
    assert format_diagnostic(outside, source) == "a.frag:99:1: error: m"
    assert format_diagnostic(link, source) == "error: m"
    assert format_diagnostic(outside, None) == "a.frag:99:1: error: m"


def test_format_names_the_file_of_a_diagnostic_parsed_without_source() -> None:
    source = preprocess(BODY, "a.frag", "fragment")
    (d,) = parse_log("0:3(5): error: bad\n")
    assert format_diagnostic(d, source).split("\n")[0] == "a.frag:3:5: error: bad"


def test_format_diagnostics_joins() -> None:
    source = preprocess(MESA_FRAGMENT, "phong.frag", "fragment")
    diags = parse_log(MESA_FRAGMENT_LOG + "error: fragment shader lacks `main'\n", source)
    assert format_diagnostics(diags, source) == textwrap.dedent(
        """\
        phong.frag:4:14: error: `undefined_thing' undeclared
            vec3 c = undefined_thing;
                     ^
        phong.frag:5:17: warning: `c' used uninitialized
            frag = vec4(c, 1.0);
                        ^
        error: fragment shader lacks `main'"""
    )
    assert format_diagnostics([], source) == ""


# --- layering --------------------------------------------------------------------------------


def test_imports_without_moderngl() -> None:
    code = (
        "import sys\n"
        "for name in ('moderngl', 'glfw', 'imgui_bundle'):\n"
        "    sys.modules[name] = None\n"
        "import shaderlab.shaders as s\n"
        "print(sorted(s.__all__))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert "parse_log" in result.stdout
