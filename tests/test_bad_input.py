"""Bad input a user really writes ends as one clear message, never a traceback or a wrong picture.

Each test is a mistake found by feeding every command odd input: the message must name the file,
the line or key, the value and the fix. Most run ``main([...])`` in-process (fast); two run the
real command line to show that nothing escapes as a traceback. Running as root (CI containers)
makes permission errors untestable, so the write failures use a file where a folder should be.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.errors import AssetError, GeometryError, SceneError, ShaderError, ShaderlabError, UniformError

SPHERE_NODE = '[[nodes]]\nname = "ball"\nshape = { type = "sphere" }\n'


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def run(capsys: pytest.CaptureFixture[str], *args: str, status: int = 1) -> str:
    """``shaderlab ARGS`` in-process: its exit status must be ``status``; returns its stderr."""
    assert main(list(args)) == status
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return err


def run_cli(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONWARNINGS"}
    return subprocess.run([sys.executable, "-m", "shaderlab", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=120, env=env)


def scene_error(path: Path) -> str:
    from shaderlab.scene import load_scene

    with pytest.raises(SceneError) as info:
        load_scene(path)
    return str(info.value)


# -- scene files --------------------------------------------------------------------------------


def test_deeply_nested_children_are_a_message_not_a_recursion_error(tmp_path: Path) -> None:
    inner = ""
    for i in range(300, 0, -1):
        inner = f'{{ name = "n{i}", shape = {{ type = "sphere" }}, children = [{inner}] }}'
    scene = write(tmp_path / "deep.toml", f"{SPHERE_NODE}children = [{inner}]\n")
    result = run_cli(tmp_path, "render", str(scene), "-o", "out.png")
    assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
    assert f"{scene}: nested too deeply" in result.stderr and "flatten" in result.stderr


def test_a_byte_order_mark_is_read_past(tmp_path: Path) -> None:
    from shaderlab.scene import load_scene

    path = tmp_path / "bom.toml"
    path.write_bytes(b'\xef\xbb\xbfname = "bom"\n' + SPHERE_NODE.encode())
    assert load_scene(path).name == "bom"


@pytest.mark.parametrize(("text", "key", "line"), [
    ('[camera]\nposition = [1e308, 0.0, 1.0]\n', "[camera] position", 2),
    (SPHERE_NODE + "translate = [1e39, 0.0, 0.0]\n", "node 'ball' translate", 4),
    (SPHERE_NODE + "scale = [1.0, -1e300, 1.0]\n", "node 'ball' scale", 4),
    ('[[nodes]]\nname = "ball"\nshape = { type = "sphere", radius = 1e39 }\n', "node 'ball' shape radius", 3),
    ('[camera]\nfar = 1e300\n', "[camera] far", 2),
    (f'[camera]\nfov_y = {"9" * 400}\n', "[camera] fov_y", 2),  # was an OverflowError in math.isfinite
    (f'[camera]\nposition = [{"9" * 400}, 0, 1]\n', "[camera] position", 2),
])
def test_numbers_beyond_32_bit_floats(tmp_path: Path, text: str, key: str, line: int) -> None:
    # They became infinity on the GPU (a RuntimeWarning, then nothing drawn, or a misleading message).
    path = write(tmp_path / "big.toml", text)
    message = scene_error(path)
    assert message.startswith(f"{path}:{line}: {key}:"), message
    assert "3.4e38" in message and "32-bit float" in message


def test_far_over_near_beyond_the_depth_buffer(tmp_path: Path) -> None:
    # near = 1e-7, far = 100 drew an empty picture: every depth rounded to the far plane.
    path = write(tmp_path / "near.toml", "[camera]\nnear = 1e-7\nfar = 100.0\n")
    message = scene_error(path)
    assert message.startswith(f"{path}:2: [camera] near: far / near is 1e+09"), message
    assert "at most 1e7" in message and "raise near to 1e-05" in message


def test_a_zero_up_vector_reads_as_one_sentence(tmp_path: Path) -> None:
    message = scene_error(write(tmp_path / "up.toml", "[camera]\nup = [0.0, 0.0, 0.0]\n"))
    assert "[camera] up: up [0, 0, 0] is zero; set up to a direction across the view" in message


def test_a_date_is_shown_as_toml_writes_it(tmp_path: Path) -> None:
    message = scene_error(write(tmp_path / "date.toml", "name = 1979-05-27\n"))
    assert "got a date 1979-05-27" in message and "datetime" not in message


def test_a_scene_name_that_cannot_name_a_file(tmp_path: Path) -> None:
    # name = "a/b" wrote shaderlab-out/a/b.png, into a folder of its own.
    path = write(tmp_path / "slash.toml", 'name = "a/b"\n')
    message = scene_error(path)
    assert message.startswith(f"{path}:1: name:") and "'a/b'" in message and "'/'" in message


def test_a_folder_where_a_file_is_wanted_and_the_reverse(tmp_path: Path) -> None:
    (tmp_path / "img.png").mkdir()
    Image.new("RGB", (4, 4)).save(tmp_path / "one.png")
    path = write(tmp_path / "t.toml", '[textures.t]\nfile = "img.png"\n')
    message = scene_error(path)
    assert message.startswith(f"{path}:2: texture 't' file: 'img.png' is a folder"), message
    path = write(tmp_path / "c.toml", '[textures.sky]\ncube = "one.png"\n')
    message = scene_error(path)
    assert message.startswith(f"{path}:2: texture 'sky' cube: 'one.png' is a file"), message
    assert "posx" in message


def test_a_program_name_with_a_space(tmp_path: Path) -> None:
    path = write(tmp_path / "p.toml", SPHERE_NODE + 'program = "my prog"\n')
    assert '[programs."my prog"]' in scene_error(path)  # a table header TOML reads
    path = write(tmp_path / "q.toml", '[programs."my prog"]\nvertex = "builtin:phong.vert"\n')
    assert scene_error(path).startswith(f"{path}:1: program 'my prog': needs a 'fragment' file")


def test_a_shader_file_of_another_stage(tmp_path: Path) -> None:
    # Compiled as the stage of its key anyway, it failed with messages about missing mains and inputs.
    path = write(tmp_path / "swap.toml", '[programs.p]\nvertex = "builtin:phong.frag"\nfragment = "builtin:phong.vert"\n')
    message = scene_error(path)
    assert message.startswith(f"{path}:2: program 'p' vertex: 'builtin:phong.frag' is a fragment shader by its "
                              "extension, not a vertex shader; give a .vert file here (are vertex and fragment swapped?)")
    write(tmp_path / "x.geom", "#version 410\n")
    path = write(tmp_path / "geom.toml", '[programs.p]\nvertex = "builtin:phong.vert"\nfragment = "x.geom"\n')
    assert "'x.geom' is a geometry shader by its extension, not a fragment shader" in scene_error(path)


def test_set_takes_one_value_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    err = run(capsys, "render", "sphere", "-o", str(tmp_path / "s.png"), "--set", "sphere.k=1\nb = 2")
    assert "--set sphere.k=1" in err and "cannot read uniform value" in err


def test_shader_dir_must_exist(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for command in ("render", "check"):
        with pytest.raises(SystemExit) as info:
            main([command, "sphere", "--shader-dir", str(tmp_path / "nosuch")])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert "--shader-dir" in err and "nosuch" in err and "is no folder" in err


# -- values the GPU would take wrongly ----------------------------------------------------------


@pytest.mark.parametrize(("gl_type", "fmt", "value", "problem"), [
    (0x1404, "1i", 3_000_000_000, "3000000000 does not fit a 32-bit int"),
    (0x1404, "1i", 10**20, "1e+20 does not fit a 32-bit int"),
    (0x1405, "1I", -1, "-1 does not fit a 32-bit unsigned int"),
    (0x1406, "1f", 1e39, "1e+39 does not fit a 32-bit float"),
])
def test_uniform_values_that_do_not_fit_their_type(gl_type: int, fmt: str, value: object, problem: str) -> None:
    from shaderlab.gl._uniforms import _DTYPES, UniformInfo, pack_uniform

    info = UniformInfo("k", None, gl_type, 1, 1, _DTYPES[fmt[-1]])  # type: ignore[arg-type]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "invalid value encountered in cast" on the way
        with pytest.raises(UniformError, match=re.escape(problem)):
            pack_uniform(info, value)


def test_an_int_of_hundreds_of_digits_as_a_uniform() -> None:
    from shaderlab.gl._uniforms import UniformInfo, pack_uniform
    from shaderlab.scene._text import parse_uniform_value

    value = parse_uniform_value(f"[{'9' * 400}, 1]")  # was an OverflowError in math.isfinite
    info = UniformInfo("k", None, 0x8B53, 2, 1, np.int32)  # type: ignore[arg-type]
    with pytest.raises(UniformError, match="is too large for any GLSL type"):
        pack_uniform(info, value)


def test_a_large_bool_is_true() -> None:
    from shaderlab.gl._uniforms import UniformInfo, pack_uniform

    info = UniformInfo("b", None, 0x8B56, 1, 1, np.int32)  # type: ignore[arg-type]
    assert np.frombuffer(pack_uniform(info, 2**32), dtype=np.int32)[0] == 1  # int32 wrapped it to 0: false


def test_shapes_too_large_to_build() -> None:
    from shaderlab.geometry import sphere

    with pytest.raises(GeometryError, match=r"radius must be at most 1e\+38"):
        sphere(radius=1e39)
    # 20000 x 20000 splits: 400 million vertices, tens of gigabytes, then numpy's MemoryError.
    with pytest.raises(GeometryError, match="vertices is more than shaderlab builds"):
        sphere(longitude_splits=20000, latitude_splits=20000)


# -- files that are not what they say -----------------------------------------------------------


def test_a_binary_model_file(tmp_path: Path) -> None:
    from shaderlab.assets import load_model

    path = tmp_path / "garbage.obj"
    path.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(AssetError) as info:
        load_model(path)
    message = str(info.value)
    assert str(path) in message and "ModuleNotFoundError" not in message and "re-export" in message


def test_a_model_beyond_32_bit_floats(tmp_path: Path) -> None:
    from shaderlab.assets import load_model

    path = write(tmp_path / "huge.obj", "v 0 0 0\nv 1 0 0\nv 1e39 1 0\nf 1 2 3\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "overflow encountered in cast" before the message
        with pytest.raises(AssetError, match=r"huge\.obj: vertex positions .* beyond 3\.4e38"):
            load_model(path)


def test_an_empty_shader_file(tmp_path: Path) -> None:
    from shaderlab.shaders import load_source

    path = write(tmp_path / "empty.frag", "// nothing yet\n")
    with pytest.raises(ShaderError) as info:
        load_source(path)
    assert str(info.value).startswith(f"{path}: the fragment shader file is empty; write a #version line")


def test_a_cube_face_that_is_a_folder(tmp_path: Path) -> None:
    from shaderlab.assets import load_cube_faces

    (tmp_path / "posx.png").mkdir()
    with pytest.raises(AssetError, match=r"the folder has posx\.png/"):
        load_cube_faces(tmp_path)


def test_a_reference_larger_than_any_render(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from shaderlab.compare import compare_images

    Image.new("RGB", (20000, 1)).save(tmp_path / "wide.png")
    err = run(capsys, "render", "sphere", "--compare", str(tmp_path / "wide.png"))
    assert "wide.png is 20000x1 pixels" in err and "at most 16384x16384" in err
    with pytest.raises(AssetError) as info:
        compare_images(np.zeros((1, 8, 3), np.uint8), np.zeros((1, 20000, 3), np.uint8))
    assert "--size" not in str(info.value) and "at most 16384x16384" in str(info.value)


# -- outputs that cannot be written -------------------------------------------------------------


def test_init_and_compare_into_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "afile").write_text("x")
    err = run(capsys, "init", str(tmp_path / "afile" / "sub"))
    assert f"{tmp_path / 'afile'} is a file, not a folder" in err
    Image.new("RGB", (4, 4)).save(tmp_path / "a.png")
    err = run(capsys, "compare", str(tmp_path / "a.png"), str(tmp_path / "a.png"), "--diff",
              str(tmp_path / "afile" / "d.png"))
    assert f"cannot write {tmp_path / 'afile' / 'd.png'}: {tmp_path / 'afile'} is a file" in err


@pytest.mark.gpu
def test_render_outputs_into_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "afile").write_text("x")
    small = ("--size", "8x8")
    err = run(capsys, "render", "sphere", *small, "-o", str(tmp_path / "afile" / "out.png"))
    assert f"{tmp_path / 'afile'} is a file, not a folder" in err  # was: "File exists"
    err = run(capsys, "render", "sphere", *small, "-o", "a\0b.png")
    assert "cannot hold a NUL character" in err
    err = run(capsys, "render", "sphere", *small, "-o", str(tmp_path / ("a" * 300 + ".png")))
    assert "the name is too long" in err
    (tmp_path / "refs").mkdir()
    err = run(capsys, "report", "sphere", *small, "--references", str(tmp_path / "refs"), "-o",
              str(tmp_path / "afile" / "r.html"))
    assert f"cannot write {tmp_path / 'afile' / 'r.html'}: {tmp_path / 'afile'} is a file" in err


@pytest.mark.gpu
def test_frame_sequences_into_a_file(tmp_path: Path) -> None:
    (tmp_path / "afile").write_text("x")
    for out in ("afile/x.gif", "afile/frames"):  # both were a FileExistsError traceback
        result = run_cli(tmp_path, "render", "sphere", "--orbit", "--frames", "1", "--size", "8x8", "-o", out)
        assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
        assert "afile is a file, not a folder" in result.stderr


# -- the GL layer -------------------------------------------------------------------------------


@pytest.mark.gpu
@pytest.mark.parametrize(("size", "problem"), [
    ((0, 0), "at least 1x1"),
    ((99999, 1), "larger than this OpenGL driver draws"),
    ((1.5, 2), "whole pixels"),
    ("64x64", "whole pixels"),
])
def test_render_image_size(ctx, size: object, problem: str) -> None:
    from shaderlab.render import render_image
    from shaderlab.scene import load_scene

    with pytest.raises(ShaderlabError, match=problem):
        render_image(load_scene("sphere"), size=size, ctx=ctx)  # type: ignore[arg-type]


@pytest.mark.gpu
def test_a_texture_larger_than_the_driver_takes(ctx) -> None:
    # It uploaded without an exception and sampled black: a silently wrong picture.
    from shaderlab.assets import ImageData
    from shaderlab.gl import texture_2d

    limit = int(ctx.info["GL_MAX_TEXTURE_SIZE"])
    image = ImageData(np.zeros((1, limit + 1, 3), np.uint8), "/textures/wide.png")
    with pytest.raises(AssetError, match=rf"image /textures/wide.png is {limit + 1}x1 pixels; .* up to {limit}x{limit}"):
        texture_2d(ctx, image)


@pytest.mark.gpu
def test_uniform_out_of_range_names_the_scene(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "k.frag", """
        #version 410
        uniform int k;
        out vec4 colour;
        void main() { colour = vec4(float(k)); }
    """)
    scene = write(tmp_path / "k.toml", f"""
        [programs.k]
        vertex = "builtin:fallback.vert"
        fragment = "k.frag"
        {SPHERE_NODE}program = "k"
        uniforms = {{ k = 3000000000 }}
    """)
    err = run(capsys, "render", str(scene), "--size", "8x8", "-o", str(tmp_path / "k.png"))
    assert f"{scene}: node 'ball', program 'k': uniform 'k' is int: 3000000000 does not fit a 32-bit int" in err


@pytest.mark.gpu
def test_check_names_the_file_of_link_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "es.vert", "#version 300 es\nvoid main() { gl_Position = vec4(0.0); }\n")
    write(tmp_path / "es.frag", "#version 310 es\nprecision mediump float;\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    write(tmp_path / "nomain.frag", "#version 410\nout vec4 c;\nvoid mian() { c = vec4(1.0); }\n")
    (tmp_path / "binary.frag").write_bytes(b"\xb1\xff\x00\x01garbage")
    for name, parts in [
        ("es.frag", [f"{tmp_path / 'es.frag'}:1: error: this fragment shader is #version 310 es but its vertex "
                     f"shader {tmp_path / 'es.vert'} is #version 300 es", "give both files the same #version"]),
        ("nomain.frag", [f"{tmp_path / 'nomain.frag'}: error: fragment shader lacks `main'"]),
    ]:
        assert main(["check", str(tmp_path / name)]) == 1
        text = capsys.readouterr().out
        for part in parts:
            assert part in text, text
    assert main(["check", str(tmp_path / "binary.frag")]) == 1
    text = capsys.readouterr().out
    assert "not valid UTF-8" in text and "garbage" not in text  # the bytes are not printed as a line


@pytest.mark.gpu
def test_report_into_a_missing_references_folder_says_how_to_start(tmp_path, capsys):
    from shaderlab.cli import main

    code = main(["report", "sphere", "--size", "16x16", "--references", str(tmp_path / "nosuch"),
                 "-o", str(tmp_path / "r.html")])
    assert code == 3
    err = capsys.readouterr().err
    assert "does not exist yet" in err and "--write-missing" in err
