"""The command line: ``shaderlab render``, ``bench`` and ``list``, and how user errors end.

Exit codes, stderr and the printed path are checked on a real subprocess (``python -m shaderlab``
in a temporary folder); picture comparisons run ``main([...])`` in-process, which is faster. GPU
work uses the headless EGL context and small sizes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.scene import builtin_programs, builtin_scenes

FACES = ("posx", "negx", "posy", "negy", "posz", "negz")


def run_cli(cwd: Path, *args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    env.pop("PYTHONWARNINGS", None)
    return subprocess.run([sys.executable, "-m", "shaderlab", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout, env=env)


def assert_user_error(result: subprocess.CompletedProcess[str], *parts: str) -> str:
    """Non-zero exit, nothing on stdout, no traceback, one ``shaderlab: error:`` message holding
    every one of ``parts``; returns the message."""
    assert result.returncode != 0, result.stdout + result.stderr
    assert "Traceback" not in result.stderr, result.stderr
    assert result.stdout == "", result.stdout
    err = result.stderr
    assert err.startswith("shaderlab: error: "), err
    assert err.count("shaderlab: error:") == 1, err
    for part in parts:
        assert part in err, f"{part!r} not in: {err}"
    return err


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def read_png(path: Path) -> np.ndarray:
    with Image.open(path) as img:
        assert img.format == "PNG"
        return np.asarray(img.convert("RGB")).astype(np.int16)


VERTEX = """
#version 410
layout(location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main()
{
    gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0);
}
"""


# -- render --------------------------------------------------------------------------------------


@pytest.mark.gpu
def test_render_default_writes_shaderlab_out_and_prints_the_path(tmp_path: Path) -> None:
    result = run_cli(tmp_path, "render")
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    printed = result.stdout.strip().splitlines()
    assert len(printed) == 1
    expected = tmp_path / "shaderlab-out" / "default.png"
    assert (tmp_path / printed[0]).resolve() == expected.resolve()
    with Image.open(expected) as img:
        assert img.format == "PNG" and img.size == (1280, 720)


@pytest.mark.gpu
def test_render_output_and_size(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "nested" / "pic.png"
    assert main(["render", "sphere", "-o", str(out), "--size", "64x48"]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    with Image.open(out) as img:
        assert img.format == "PNG" and img.size == (64, 48)
    pixels = read_png(out)
    background = pixels[0, 0]
    assert all(np.array_equal(pixels[y, x], background) for y, x in ((0, 63), (47, 0), (47, 63)))
    assert np.abs(pixels[12:36, 20:44] - background).max() > 50, "no sphere in the middle of the picture"


@pytest.mark.gpu
def test_program_and_set_overrides_change_the_picture(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base, normal, flat = tmp_path / "base.png", tmp_path / "normal.png", tmp_path / "flat.png"
    size = ["--size", "64x48"]
    assert main(["render", "-o", str(base), *size]) == 0
    assert main(["render", "-o", str(normal), *size, "--program", "demo=normal"]) == 0
    assert main(["render", "-o", str(flat), *size, "--set", "demo.use_normal_mapping=false"]) == 0
    capsys.readouterr()
    a, b, c = read_png(base), read_png(normal), read_png(flat)
    assert a.shape == b.shape == c.shape == (48, 64, 3)
    # The demo sphere covers the middle; the sky around it must stay as it was.
    assert np.abs(a - b)[18:30, 26:38].mean() > 10, "--program demo=normal did not change the sphere"
    assert np.abs(a - c)[18:30, 26:38].mean() > 1, "--set demo.use_normal_mapping=false changed nothing"
    assert np.array_equal(a[:4], b[:4]) and np.array_equal(a[:4], c[:4])


@pytest.mark.gpu
def test_shader_dir_finds_a_program(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "glsl" / "flat.vert", VERTEX)
    write(tmp_path / "glsl" / "flat.frag", """
        #version 410
        out vec4 frag_color;
        void main() { frag_color = vec4(0.0, 1.0, 0.0, 1.0); }
    """)
    scene = write(tmp_path / "scenes" / "flat.toml", """
        [render]
        background = [0.0, 0.0, 0.0]
        [programs.flat]
        vertex = "flat.vert"
        fragment = "flat.frag"
        [[nodes]]
        name = "ball"
        shape = { type = "sphere", radius = 1.5 }
        program = "flat"
    """)
    out = tmp_path / "flat.png"
    assert main(["render", str(scene), "--shader-dir", str(tmp_path / "glsl"), "--size", "32x32", "-o", str(out)]) == 0
    capsys.readouterr()
    pixels = read_png(out)
    assert tuple(pixels[16, 16]) == (0, 255, 0) and tuple(pixels[0, 0]) == (0, 0, 0)


# -- list and bench ------------------------------------------------------------------------------


def test_list_prints_programs_scenes_and_assets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in (*builtin_programs(), *builtin_scenes()):
        assert name in out
    assert {"phong", "normal_mapping", "skybox", "diffuse", "normal", "texcoord"} <= set(builtin_programs())
    assert "builtin:cubemaps/sky" in out and "builtin:textures/brick_diffuse.png" in out


@pytest.mark.gpu
def test_bench_prints_json_last(tmp_path: Path) -> None:
    result = run_cli(tmp_path, "bench", "--frames", "3", "--size", "32x32")
    assert result.returncode == 0, result.stderr
    last = result.stdout.strip().splitlines()[-1]
    data = json.loads(last)
    assert set(data) == {"frames", "size", "draw_calls", "ms_per_frame"}
    assert data["frames"] == 3 and data["size"] == [32, 32] and data["draw_calls"] == 2
    assert set(data["ms_per_frame"]) == {"median", "p95"}
    median, p95 = data["ms_per_frame"]["median"], data["ms_per_frame"]["p95"]
    assert 0 < median <= p95
    assert not (tmp_path / "shaderlab-out").exists()  # bench reads nothing back and writes nothing


@pytest.mark.gpu
def test_bench_counts_the_draw_calls_of_another_scene(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "shapes", "--frames", "1", "--size", "16x16"]) == 0
    data = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert data["draw_calls"] == 3 and data["frames"] == 1 and data["size"] == [16, 16]


def test_no_command_prints_help(tmp_path: Path) -> None:
    result = run_cli(tmp_path)
    assert result.returncode != 0
    assert "render" in result.stdout and "bench" in result.stdout and "list" in result.stdout


# -- user errors: one message, non-zero exit, no traceback -----------------------------------------


def test_bad_toml_gives_file_and_line(tmp_path: Path) -> None:
    scene = write(tmp_path / "bad.toml", """
        [camera]
        position = [0.0, 0.0 6.0]
    """)
    assert_user_error(run_cli(tmp_path, "render", "bad.toml"), f"{scene.resolve()}:2:", "invalid TOML")


def test_unknown_key_lists_valid_keys(tmp_path: Path) -> None:
    write(tmp_path / "s.toml", """
        [[nodes]]
        name = "ball"
        shape = { type = "sphere" }
        colour = [1.0, 0.0, 0.0]
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml"), "s.toml:4:", "unknown key 'colour'",
                      "valid keys: name, shape, program")


def test_missing_scene_file(tmp_path: Path) -> None:
    assert_user_error(run_cli(tmp_path, "render", "missing.toml"), str(tmp_path / "missing.toml"), "not found")


def test_unknown_builtin_scene_name(tmp_path: Path) -> None:
    assert_user_error(run_cli(tmp_path, "render", "defualt"), "'defualt'", "did you mean 'default'",
                      "built-in scenes: default, shapes, sphere")


def test_dangling_program(tmp_path: Path) -> None:
    write(tmp_path / "s.toml", """
        [[nodes]]
        name = "ball"
        shape = { type = "sphere" }
        program = "phogn"
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml"), "s.toml:4:", "program 'phogn' is not defined",
                      "known programs: ", "phong")


@pytest.mark.gpu
def test_shader_compile_error_shows_file_line_and_error(tmp_path: Path) -> None:
    write(tmp_path / "shaders" / "mine.vert", VERTEX)
    frag = write(tmp_path / "shaders" / "mine.frag", """
        #version 410
        out vec4 frag_color;
        void main()
        {
            frag_color = vec4(1.0) * undefined_colour;
        }
    """)
    bad_line = 5
    assert "undefined_colour" in frag.read_text().splitlines()[bad_line - 1]
    write(tmp_path / "s.toml", """
        [programs.mine]
        vertex = "shaders/mine.vert"
        fragment = "shaders/mine.frag"
        [[nodes]]
        name = "ball"
        shape = { type = "sphere" }
        program = "mine"
    """)
    err = assert_user_error(run_cli(tmp_path, "render", "s.toml", "--size", "16x16"),
                            f"{frag.resolve()}:{bad_line}:", "error", "mine")
    assert "undefined_colour" in err
    assert not (tmp_path / "shaderlab-out").exists()


def test_missing_texture_file(tmp_path: Path) -> None:
    write(tmp_path / "s.toml", """
        [textures.leather]
        file = "textures/leather.png"
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml"), "s.toml:2:", "texture 'leather'",
                      str(tmp_path / "textures" / "leather.png"), "not found")


@pytest.mark.gpu
def test_cube_faces_of_different_sizes_name_the_sizes(tmp_path: Path) -> None:
    for i, face in enumerate(FACES):
        size = (16, 16) if face == "negy" else (8, 8)
        path = tmp_path / "sky" / f"{face}.png"
        path.parent.mkdir(exist_ok=True)
        Image.new("RGB", size, (40 * i, 100, 200)).save(path)
    write(tmp_path / "s.toml", """
        [textures.sky]
        cube = "sky"
        [[nodes]]
        name = "skybox"
        shape = { type = "sphere", radius = 5.0 }
        program = "skybox"
        cull = "none"
        textures = { cube_map = "sky" }
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml", "--size", "16x16"),
                      str(tmp_path / "sky"), "negy.png is 16x16", "posx.png is 8x8", "same size")


@pytest.mark.gpu
def test_non_square_cube_faces(tmp_path: Path) -> None:
    for face in FACES:
        path = tmp_path / "sky" / f"{face}.png"
        path.parent.mkdir(exist_ok=True)
        Image.new("RGB", (8, 4), (10, 20, 30)).save(path)
    write(tmp_path / "s.toml", """
        [textures.sky]
        cube = "sky"
        [[nodes]]
        name = "skybox"
        shape = { type = "sphere" }
        program = "skybox"
        textures = { cube_map = "sky" }
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml", "--size", "16x16"), "square", "8x4")


def test_bad_shape_parameter_value(tmp_path: Path) -> None:
    write(tmp_path / "s.toml", """
        [[nodes]]
        name = "ball"
        shape = { type = "sphere", radius = -1.0 }
    """)
    assert_user_error(run_cli(tmp_path, "render", "s.toml", "--size", "16x16"), "node 'ball'", "radius", "-1.0")


@pytest.mark.parametrize("size", ["abc", "64", "0x10", "64x48x2"])
def test_bad_size_argument(tmp_path: Path, size: str) -> None:
    result = run_cli(tmp_path, "render", "--size", size)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines()[-1].startswith("shaderlab render: error: argument --size:")
    assert repr(size) in result.stderr and "WxH" in result.stderr


def test_bad_frames_argument(tmp_path: Path) -> None:
    result = run_cli(tmp_path, "bench", "--frames", "0")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "argument --frames: must be at least 1" in result.stderr


def test_output_must_be_png(tmp_path: Path) -> None:
    assert_user_error(run_cli(tmp_path, "render", "-o", "out.jpg"), "out.jpg", ".png")
    assert not (tmp_path / "out.jpg").exists()


def test_output_may_not_be_a_folder(tmp_path: Path) -> None:
    (tmp_path / "pics.png").mkdir()
    assert_user_error(run_cli(tmp_path, "render", "-o", "pics.png", "--size", "8x8"), "pics.png", "folder")


@pytest.mark.parametrize(
    ("args", "parts"),
    [
        (["--set", "demo.use_normal_mapping"], ["--set demo.use_normal_mapping", "NODE.UNIFORM=VALUE"]),
        (["--set", "demo.strength=abc"], ["--set demo.strength=abc", "'abc'", "a number (0.5)"]),
        (["--set", "dem.strength=1"], ["no node named 'dem'", "did you mean 'demo'"]),
        (["--program", "dmo=phong"], ["--program dmo=phong", "no node named 'dmo'", "did you mean 'demo'",
                                      "nodes: skybox, demo"]),
        (["--program", "demo"], ["--program demo", "NODE=PROGRAM"]),
        (["--program", "demo=phongg"], ["no program named 'phongg'", "did you mean 'phong'", "known programs:"]),
    ],
)
def test_bad_overrides(tmp_path: Path, args: list[str], parts: list[str]) -> None:
    assert_user_error(run_cli(tmp_path, "render", *args), *parts)
    assert not (tmp_path / "shaderlab-out").exists()


def test_bench_reports_user_errors_the_same_way(tmp_path: Path) -> None:
    assert_user_error(run_cli(tmp_path, "bench", "nope", "--frames", "1"), "'nope'", "built-in scenes")


def test_user_errors_in_process_return_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["render", str(tmp_path / "none.toml")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("shaderlab: error: ") and "none.toml" in err


# -- --debug -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("args", [["--debug", "render", "nope"], ["render", "nope", "--debug"]])
def test_debug_shows_the_traceback(tmp_path: Path, args: list[str]) -> None:
    result = run_cli(tmp_path, *args)
    assert result.returncode != 0
    assert "Traceback" in result.stderr and "SceneError" in result.stderr
    assert "no built-in scene" in result.stderr
