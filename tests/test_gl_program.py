"""Programs from files: compile errors at the right file and line, live recompile keeping the
last good program, uniforms by name from every value kind, attribute binding by location."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pyglm import glm

from shaderlab.errors import ShaderError, UniformError
from shaderlab.gl import Program, pack_uniform

pytestmark = pytest.mark.gpu

VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
void main() { gl_Position = vertex_model_to_world * vec4(vertex, 1.0); }
"""
FRAG = """#version 410
uniform vec3 tint;
out vec4 frag_color;
void main() { frag_color = vec4(tint, 1.0); }
"""


def _files(tmp_path: Path, vert: str = VERT, frag: str = FRAG) -> tuple[Path, Path]:
    v, f = tmp_path / "p.vert", tmp_path / "p.frag"
    v.write_text(vert)
    f.write_text(frag)
    return v, f


def test_compile_error_names_file_line_and_column(ctx, tmp_path):
    frag = "#version 410\nout vec4 frag_color;\nvoid main()\n{\n    frag_color = vec4(colour, 1.0);\n}\n"
    v, f = _files(tmp_path, frag=frag)
    with pytest.raises(ShaderError) as info:
        Program(ctx, v, f, "p")
    err = info.value
    first = err.diagnostics[0]
    assert (first.file, first.line, first.severity) == (str(f), 5, "error")
    assert "colour" in first.message
    text = str(err)
    assert f"{f}:5:" in text and "error" in text
    # The source line and a caret under the column follow the message.
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith(f"{f}:5:"))
    assert lines[at + 1].strip() == "frag_color = vec4(colour, 1.0);"
    assert lines[at + 2].strip() == "^"


def test_file_without_version_keeps_line_numbers(ctx, tmp_path):
    frag = "out vec4 frag_color;\n\nvoid main()\n{\n    frag_color = vec4(undefined_name);\n}\n"
    v, f = _files(tmp_path, frag=frag)
    with pytest.raises(ShaderError) as info:
        Program(ctx, v, f)
    assert info.value.diagnostics[0].line == 5


def test_errors_of_both_stages_are_reported(ctx, tmp_path):
    v, f = _files(tmp_path, vert=VERT.replace("vec4(vertex", "vec4(vertx"), frag=FRAG.replace("tint", "tnt", 2)[:-2] + "x }\n")
    with pytest.raises(ShaderError) as info:
        Program(ctx, v, f)
    files = {d.file for d in info.value.diagnostics}
    assert files == {str(v), str(f)}


def test_link_error_is_reported(ctx, tmp_path):
    vert = VERT.replace("uniform mat4", "out float shade;\nuniform mat4").replace("{ gl_Position", "{ shade = 1.0; gl_Position")
    frag = FRAG.replace("uniform vec3 tint;", "uniform vec3 tint;\nin vec3 shade;").replace("vec4(tint", "vec4(tint * shade")
    v, f = _files(tmp_path, vert, frag)
    with pytest.raises(ShaderError) as info:
        Program(ctx, v, f, "mismatch")
    assert "failed to link" in str(info.value)
    assert any("shade" in d.message for d in info.value.diagnostics)


def test_missing_file_names_the_path(ctx, tmp_path):
    v, _ = _files(tmp_path)
    with pytest.raises(ShaderError) as info:
        Program(ctx, v, tmp_path / "nope.frag")
    assert str(tmp_path / "nope.frag") in str(info.value)


def test_reload_keeps_last_good_program(ctx, tmp_path):
    v, f = _files(tmp_path)
    prog = Program(ctx, v, f)
    good = prog.gl
    assert prog.generation == 1
    f.write_text(FRAG.replace("tint, 1.0", "tint, 1.0 +"))
    err = prog.reload()
    assert isinstance(err, ShaderError) and prog.error is err
    assert prog.gl is good and prog.generation == 1
    assert prog.reload(only_if_changed=True) is not None  # still broken: reported again
    f.write_text(FRAG.replace("tint, 1.0", "tint * 0.5, 1.0"))
    assert prog.reload() is None
    assert prog.gl is not good and prog.generation == 2 and prog.error is None
    # Unchanged files are not recompiled when asked only for changes.
    assert prog.reload(only_if_changed=True) is None and prog.generation == 2
    prog.release()


def test_uniform_values_of_every_kind(ctx, tmp_path):
    prog = Program(ctx, *_files(tmp_path))
    tint = prog.uniform("tint")
    model = prog.uniform("vertex_model_to_world")
    assert tint is not None and model is not None
    expected = np.array([0.25, 0.5, 1.0], np.float32).tobytes()
    for value in ((0.25, 0.5, 1.0), [0.25, 0.5, 1.0], np.array([0.25, 0.5, 1.0]), glm.vec3(0.25, 0.5, 1.0)):
        assert pack_uniform(tint, value) == expected
    # numpy and glm matrices are mathematical (m[row][col]); flat lists are column-major.
    m = np.arange(16, dtype=np.float64).reshape(4, 4)
    assert pack_uniform(model, m) == m.T.astype(np.float32).tobytes()
    g = glm.translate(glm.mat4(1.0), glm.vec3(1, 2, 3))
    assert pack_uniform(model, g) == g.to_bytes()
    assert pack_uniform(model, m.T.reshape(-1).tolist()) == m.T.astype(np.float32).tobytes()
    assert np.frombuffer(pack_uniform(model, g), np.float32)[12:15].tolist() == [1, 2, 3]
    assert prog.set("tint", (1.0, 0.0, 0.0)) is True
    assert prog.set("not_in_program", 1.0) is False  # drivers strip unused uniforms: skipped
    with pytest.raises(UniformError, match="tint.*vec3.*3 values.*got 2"):
        prog.set("tint", (1.0, 2.0))
    prog.release()


def test_int_and_bool_uniforms(ctx, tmp_path):
    frag = FRAG.replace("uniform vec3 tint;", "uniform vec3 tint;\nuniform int count;\nuniform bool flag;").replace(
        "vec4(tint, 1.0)", "vec4(tint * float(count) * (flag ? 1.0 : 0.5), 1.0)")
    prog = Program(ctx, *_files(tmp_path, frag=frag))
    assert pack_uniform(prog.uniforms["count"], 3) == np.int32(3).tobytes()
    assert pack_uniform(prog.uniforms["flag"], True) == np.int32(1).tobytes()
    with pytest.raises(UniformError, match="whole numbers"):
        prog.set("count", 1.5)
    prog.release()


def test_attributes_bind_by_location_or_by_name(ctx, tmp_path):
    vert = """#version 410
layout (location = 2) in vec3 my_uv;
in vec3 normal;
in vec3 vertex;
out vec3 c;
void main() { c = my_uv + normal; gl_Position = vec4(vertex, 1.0); }
"""
    frag = "#version 410\nin vec3 c;\nout vec4 o;\nvoid main() { o = vec4(c, 1.0); }\n"
    prog = Program(ctx, *_files(tmp_path, vert, frag))
    assert prog.attribute_slots == {"my_uv": 2, "normal": 1, "vertex": 0}
    prog.release()


def test_samplers_get_their_own_units(ctx, tmp_path):
    frag = """#version 410
uniform sampler2D a_texture;
uniform samplerCube b_cube;
out vec4 o;
void main() { o = texture(a_texture, vec2(0.5)) + texture(b_cube, vec3(1.0)); }
"""
    prog = Program(ctx, *_files(tmp_path, frag=frag))
    units = {name: unit for name, (_, unit) in prog.samplers.items()}
    assert sorted(units.values()) == [0, 1]
    assert prog.samplers["b_cube"][0].is_cube_sampler and prog.samplers["a_texture"][0].is_2d_sampler
    prog.release()


def test_non_strict_program_survives_a_broken_first_compile(ctx, tmp_path):
    v, f = _files(tmp_path, frag=FRAG.replace("tint, 1.0", "tint, 1.0 +"))
    prog = Program(ctx, v, f, "late", strict=False)
    assert not prog.ok and isinstance(prog.error, ShaderError) and prog.generation == 0
    f.write_text(FRAG)
    assert prog.reload(only_if_changed=True) is None
    assert prog.ok and prog.generation == 1 and prog.error is None
    prog.release()
