"""Every driver's log format mapped through ``#include`` numbering, and glslangValidator for real.

The Mesa lines and the first glslang line were recorded here (Mesa 22.3.6 llvmpipe; glslangValidator
12.0.0 from Debian's glslang-tools) from the prepared text of the files below; glslang stops at
that first error, so its line about main.frag, and the NVIDIA and AMD lines, are written in those
formats for the same places (those compilers write the right source number, unlike Mesa, and the
line names the file either way).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from shaderlab.shaders import LINE_STRIDE, find_glslang, load_source, parse_log, run_glslang

MAIN = """\
#version 410
#include "lib/lighting.glsl"
out vec4 frag_color;

void main()
{
	frag_color = vec4(lit(vec3(0.0, 0.0, 1.0)) * brightnes, 1.0);
}
"""
LIB = """\
// lighting helpers
float lit(vec3 n)
{
    return max(dot(n, light_direction), 0.0);
}
"""
LIB_LINE = LINE_STRIDE + 4  # line 4 of source 1, as the driver numbers it


@pytest.fixture
def source(tmp_path: Path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "main.frag").write_text(MAIN)
    (tmp_path / "lib/lighting.glsl").write_text(LIB)
    return load_source(tmp_path / "main.frag")


@pytest.mark.parametrize(
    ("log", "expected"),
    [
        pytest.param(f"0:{LIB_LINE}(20): error: `light_direction' undeclared\n",
                     ("lib", 4, 23, "`light_direction' undeclared"), id="mesa-source-0"),
        pytest.param(f"0:{LIB_LINE}(13): error: no matching function for call to `dot(vec3, error)'\n",
                     ("lib", 4, 16, "no matching function for call to `dot(vec3, error)'"), id="mesa-source-0-call"),
        pytest.param(f"1:{LIB_LINE}(2): error: `return' with wrong type error, in function `lit' returning float\n",
                     ("lib", 4, 5, "`return' with wrong type error, in function `lit' returning float"),
                     id="mesa-source-1"),
        pytest.param("0:7(47): error: `brightnes' undeclared\n",
                     ("main", 7, 47, "`brightnes' undeclared"), id="mesa-main"),
        pytest.param(f'1({LIB_LINE}) : error C1503: undefined variable "light_direction"\n',
                     ("lib", 4, None, 'C1503: undefined variable "light_direction"'), id="nvidia"),
        pytest.param(f"ERROR: 1:{LIB_LINE}: error(#143) Undeclared identifier: light_direction\n",
                     ("lib", 4, None, "#143: Undeclared identifier: light_direction"), id="amd"),
        pytest.param(f"ERROR: 1:{LIB_LINE}: 'light_direction' : undeclared identifier \n",
                     ("lib", 4, None, "'light_direction' : undeclared identifier"), id="glslang"),
        pytest.param("ERROR: 0:7: 'brightnes' : undeclared identifier\n",
                     ("main", 7, None, "'brightnes' : undeclared identifier"), id="glslang-main"),
    ],
)
def test_each_format_maps_to_the_included_file(source, log: str, expected: tuple[object, ...]) -> None:
    (d,) = parse_log(log, source)
    file = source.files[1] if expected[0] == "lib" else source.files[0]
    assert (d.file, d.line, d.column, d.message) == (file, *expected[1:])
    assert d.severity == "error" and d.raw == log.rstrip("\n")


def test_a_caret_under_the_included_files_line(source) -> None:
    from shaderlab.shaders import format_diagnostic

    (d,) = parse_log(f"0:{LIB_LINE}(20): error: `light_direction' undeclared\n", source)
    assert format_diagnostic(d, source).splitlines() == [
        f"{source.files[1]}:4:23: error: `light_direction' undeclared",
        "    return max(dot(n, light_direction), 0.0);",
        "                      ^",
    ]


def test_unknown_lines_are_kept_among_mapped_ones(source) -> None:
    log = f"0:{LIB_LINE}(20): error: `light_direction' undeclared\nsomething no driver wrote before\n"
    diagnostics = parse_log(log, source)
    assert [(d.file, d.message) for d in diagnostics] == [
        (source.files[1], "`light_direction' undeclared"),
        (None, "something no driver wrote before"),
    ]


def test_mesa_linker_full_stop_after_a_new_line() -> None:
    # Recorded: Mesa's link log when a fragment input has no vertex output (three passes).
    log = ("warning: fragment shader varying shde not written by vertex shader\n"
           ".warning: fragment shader varying shde not written by vertex shader\n.")
    diagnostics = parse_log(log, None, "link")
    assert [(d.severity, d.message) for d in diagnostics] == [
        ("warning", "fragment shader varying shde not written by vertex shader")
    ] * 2


def test_a_line_number_past_the_last_file_is_kept_as_given(source) -> None:
    (d,) = parse_log(f"0:{9 * LINE_STRIDE + 1}(1): error: far away\n", source)
    assert (d.file, d.line) == (source.files[0], 9 * LINE_STRIDE + 1)


# --- glslangValidator ---------------------------------------------------------------------------

GLSLANG = find_glslang()
needs_glslang = pytest.mark.skipif(
    GLSLANG is None, reason="glslangValidator is not installed (apt-get install glslang-tools)"
)


@needs_glslang
def test_glslang_errors_map_to_the_included_file(source) -> None:
    assert GLSLANG is not None
    got = [(d.file, d.line, d.severity, d.message) for d in run_glslang(source, GLSLANG)]
    assert got[0] == (source.files[1], 4, "error", "glslang: 'light_direction' : undeclared identifier")
    assert got[-1][2:] == ("info", "glslang: compilation terminated (glslang stops at the error above)")
    assert all(severity != "error" or message.startswith("glslang: ") for _, _, severity, message in got)


@needs_glslang
def test_glslang_on_a_clean_stage_and_a_warning(tmp_path: Path) -> None:
    assert GLSLANG is not None
    (tmp_path / "ok.frag").write_text("#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    assert run_glslang(load_source(tmp_path / "ok.frag"), GLSLANG) == []
    (tmp_path / "warn.vert").write_text(textwrap.dedent("""\
        #version 410
        #extension GL_NOT_REAL : warn
        void main() { gl_Position = vec4(0.0); }
        """))
    (d,) = run_glslang(load_source(tmp_path / "warn.vert"), GLSLANG)
    assert (d.line, d.severity, d.message) == (2, "warning", "glslang: '#extension' : extension not supported: GL_NOT_REAL")


def test_glslang_that_cannot_run_is_one_error(source, tmp_path: Path) -> None:
    (d,) = run_glslang(source, str(tmp_path / "no-such-glslangValidator"))
    assert d.severity == "error" and d.message.startswith("glslang: could not run ")


def test_find_glslang_looks_beside_python_too(monkeypatch, tmp_path: Path) -> None:
    import shaderlab.shaders._glslang as glslang

    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    monkeypatch.setattr(glslang.sys, "executable", str(tmp_path / "venv/bin/python"))
    assert glslang.find_glslang() is None
    (tmp_path / "venv/bin").mkdir(parents=True)
    (tmp_path / "venv/bin/glslangValidator").write_text("")
    assert glslang.find_glslang() == str(tmp_path / "venv/bin/glslangValidator")
