"""One shader, no scene: Shadertoy, The Book of Shaders / glslViewer and surface shaders rendered
and checked from a lone file, against analytic pictures; messages at the user's own lines through
the wrapping; textures, -D, -I and --set in single-file mode; the style detection (pure)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.scene import Camera
from shaderlab.scene._single import NODE, single_file_scene
from shaderlab.shaders import declarations, load_source
from shaderlab.shaders._styles import default_vertex, detect_style, is_fullscreen

from helpers.images import assert_close
from helpers.scenes import camera_rays, ray_sphere, to_u8

gpu = pytest.mark.gpu

SHADERTOY = """\
// A Shadertoy gradient: red across, green up, blue the clock.
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = fragCoord / iResolution.xy;
    fragColor = vec4(uv, fract(iTime), 0.25);
}
"""

BOOK = """\
// The Book of Shaders, chapter 5 style.
#ifdef GL_ES
precision mediump float;
#endif

uniform vec2 u_resolution;
uniform float u_time;
varying vec2 v_texcoord;

void main() {
    vec2 st = gl_FragCoord.xy / u_resolution;
    gl_FragColor = vec4(st.x, v_texcoord.y, abs(sin(u_time)), 1.0);
}
"""


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


def _render(args: list[str], out: Path) -> np.ndarray:
    assert main(["render", *args, "-o", str(out)]) == 0
    return np.asarray(Image.open(out).convert("RGB"))


def _gradient(size: tuple[int, int], blue: float) -> np.ndarray:
    """fragCoord / resolution in red and green (top row first), ``blue`` constant."""
    w, h = size
    x = (np.arange(w) + 0.5) / w
    y = ((np.arange(h) + 0.5) / h)[::-1]
    xx, yy = np.meshgrid(x, y)
    return to_u8(np.stack([xx, yy, np.full_like(xx, blue)], axis=-1))


# -- pure -------------------------------------------------------------------------------------------


def test_styles_are_told_apart_by_what_the_file_does():
    assert detect_style(SHADERTOY) == "shadertoy"
    assert detect_style(BOOK) == "legacy"
    assert detect_style("#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n") == ""
    # mainImage beside a main of its own: a plain shader that happens to have that function.
    assert detect_style("void mainImage(out vec4 c, in vec2 p) {}\nvoid main() {}\n") == ""
    # Words in comments say nothing.
    assert detect_style("#version 410\n// gl_FragColor = texture2D(...)\nout vec4 c;\nvoid main() {}\n") == ""


def test_the_wrapping_keeps_the_users_lines_as_source_0(tmp_path: Path):
    toy = _write(tmp_path, "toy.frag", SHADERTOY)
    source = load_source(toy, "fragment", style="shadertoy")
    assert source.files[0] == str(toy) and source.files[1:] == ("shaderlab/shadertoy_prelude.glsl",
                                                                 "shaderlab/shadertoy_main.glsl")
    lines = source.text.split("\n")
    start = lines.index("#line 1 0") + 1
    assert lines[start:start + 6] == SHADERTOY.split("\n")[:6]
    book = load_source(_write(tmp_path, "book.frag", BOOK), "fragment", style="legacy")
    rewritten = [line for line in book.text.split("\n") if "FragColor =" in line]
    assert rewritten == ["    sl_FragColor = vec4(st.x, v_texcoord.y, abs(sin(u_time)), 1.0);"]
    assert len(rewritten[0]) == len(BOOK.split("\n")[11])  # same length: columns hold


def test_a_lone_fragment_is_2d_or_a_surface_by_its_inputs(tmp_path: Path):
    def decls(text: str, style: str = ""):
        return declarations(load_source(_write(tmp_path, "x.frag", text), "fragment", style=style))

    assert is_fullscreen("legacy", decls(BOOK, "legacy"))
    assert not is_fullscreen("", decls("#version 410\nin vec3 v_normal;\nout vec4 c;\nvoid main() { c = vec4(v_normal, 1.0); }\n"))
    surface = decls("#version 410\nin vec3 FragPos;\nin VS_OUT { vec3 world_normal; vec2 texcoord; } fs_in;\n"
                    "out vec4 c;\nvoid main() { c = vec4(fs_in.world_normal + FragPos, 1.0); }\n")
    text = default_vertex(surface, "surface")
    assert "out vec3 FragPos;" in text and "FragPos = vec3(sl_world);" in text
    assert "sl_out0.world_normal = vec3(vec4(sl_normal, 0.0));" in text and "sl_out0.texcoord = vec2(" in text
    with pytest.raises(Exception, match=r"x\.frag:2:\d+: cannot tell what input 'mystery' holds"):
        default_vertex(decls("#version 410\nin vec3 mystery;\nout vec4 c;\nvoid main() { c = vec4(mystery, 1.0); }\n"),
                       "surface")


def test_a_surface_shader_gets_the_default_scene_and_its_sky(tmp_path: Path):
    frag = _write(tmp_path, "env.frag", """\
        #version 410
        in vec3 v_normal;
        uniform samplerCube environment;
        out vec4 colour;
        void main() { colour = texture(environment, normalize(v_normal)); }
    """)
    scene, found = single_file_scene([frag])
    assert not found.fullscreen and found.style == ""
    node = scene.find_node(NODE)
    assert node.textures == {"environment": "sky"} and node.shape.type == "sphere"
    assert [n.name for n in scene.nodes] == ["skybox", NODE]
    _, torus = single_file_scene([frag], shape="torus")
    assert torus.fullscreen is False
    assert single_file_scene([frag], shape="torus")[0].find_node(NODE).shape.type == "torus"


# -- pictures ---------------------------------------------------------------------------------------


@gpu
def test_shadertoy_gradient_and_clock_at_a_time(tmp_path: Path):
    toy = _write(tmp_path, "toy.frag", SHADERTOY)
    size = (64, 32)
    pixels = _render([str(toy), "--size", "64x32", "--at", "2.25"], tmp_path / "toy.png")
    assert_close("shadertoy_gradient", pixels, _gradient(size, 0.25), atol=1)


@gpu
def test_shadertoy_channel_times_follow_the_clock(tmp_path: Path):
    toy = _write(tmp_path, "ct.frag", "void mainImage(out vec4 o, in vec2 p) { o = vec4(iChannelTime[2] / 4.0, 0.0, 0.0, 1.0); }\n")
    assert tuple(_render([str(toy), "--size", "2x2", "--at", "3"], tmp_path / "ct.png")[0, 0]) == (191, 0, 0)


@gpu
def test_book_of_shaders_file_is_translated_and_drawn_full_screen(tmp_path: Path):
    book = _write(tmp_path, "book.frag", BOOK)
    pixels = _render([str(book), "--size", "48x40", "--at", "0.5"], tmp_path / "book.png")
    # Red from gl_FragCoord / u_resolution, green from glslViewer's v_texcoord: the same gradient.
    assert_close("book_gradient", pixels, _gradient((48, 40), abs(np.sin(0.5))), atol=1)


@gpu
def test_modern_2d_fragment_with_no_inputs_is_full_screen(tmp_path: Path):
    frag = _write(tmp_path, "plain.frag", """\
        #version 410
        uniform vec3 iResolution;
        uniform float time;
        out vec4 c;
        void main() { c = vec4(gl_FragCoord.xy / iResolution.xy, time / 4.0, 1.0); }
    """)
    pixels = _render([str(frag), "--size", "20x10", "--at", "3"], tmp_path / "plain.png")
    assert_close("plain_gradient", pixels, _gradient((20, 10), 0.75), atol=1)


@gpu
def test_book_of_shaders_error_is_reported_at_its_own_line(tmp_path: Path, capsys):
    bad = _write(tmp_path, "bad.frag", BOOK.replace("gl_FragColor = vec4(st.x,", "gl_FragColor = vec4(st.x, nope,"))
    assert main(["render", str(bad), "-o", str(tmp_path / "bad.png")]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:12:31: error: `nope' undeclared" in err
    assert "    gl_FragColor = vec4(st.x, nope," in err  # the user's line, as written
    assert "shaderlab/legacy_fragment.glsl" not in err and not (tmp_path / "bad.png").exists()
    assert main(["check", str(bad)]) == 1
    assert f"{bad}:12:31: error: `nope' undeclared" in capsys.readouterr().out


@gpu
def test_shadertoy_errors_and_warnings_point_at_the_users_lines(tmp_path: Path, capsys):
    toy = _write(tmp_path, "toy.frag", SHADERTOY.replace("fract(iTime)", "fract(iTimee)"))
    assert main(["check", str(toy)]) == 1
    out = capsys.readouterr().out
    assert f"{toy}:5:32: error: `iTimee' undeclared" in out
    assert main(["check", str(_write(tmp_path, "good.frag", SHADERTOY))]) == 0


@gpu
def test_surface_shader_on_the_default_sphere_matches_its_normals(tmp_path: Path):
    frag = _write(tmp_path, "normals.frag", """\
        #version 410
        in vec3 v_normal;
        out vec4 colour;
        void main() { colour = vec4(normalize(v_normal) * 0.5 + 0.5, 1.0); }
    """)
    size = (96, 64)
    pixels = _render([str(frag), "--size", "96x64"], tmp_path / "normals.png")
    camera = Camera()  # the default scene's camera: (0, 0, 6) looking at the origin
    points, inside = ray_sphere(camera.position, camera_rays(camera, size), 1.5)
    expected = to_u8(points / 1.5 * 0.5 + 0.5)
    # A 100 x 100 tessellation: interpolated normals are within about 1% of the true sphere's.
    assert_close("surface_sphere_normals", pixels, expected, atol=4, mask=inside, mean_atol=1.0)
    assert (pixels[~inside] != expected[~inside]).any()  # around it: the default sky


@gpu
def test_a_vertex_and_fragment_pair_is_drawn_on_the_shape(tmp_path: Path):
    vert = _write(tmp_path, "flat.vert", """\
        #version 410
        layout(location = 0) in vec3 vertex;
        uniform mat4 vertex_model_to_world;
        uniform mat4 vertex_world_to_clip;
        void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
    """)
    frag = _write(tmp_path, "flat.frag", "#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0, 0.0, 1.0, 1.0); }\n")
    pixels = _render([str(frag), str(vert), "--size", "64x64", "--shape", "quad"], tmp_path / "pair.png")
    assert tuple(pixels[32, 32]) == (255, 0, 255)  # the 3 x 3 quad at the centre
    assert tuple(pixels[1, 1]) != (255, 0, 255)  # the sky beyond it


# -- textures, defines, includes, --set ---------------------------------------------------------------


def _texels(path: Path) -> np.ndarray:
    """A 4 x 4 RGB image of distinct colours (top row first), written to ``path``."""
    i = np.arange(16, dtype=np.uint8).reshape(4, 4)
    image = np.stack([i * 16, 255 - i * 16, (i % 4) * 80], axis=-1).astype(np.uint8)
    Image.fromarray(image).save(path)
    return image


@gpu
def test_texture_flag_binds_ichannel0_with_its_resolution(tmp_path: Path):
    image = _texels(tmp_path / "tex.png")
    toy = _write(tmp_path, "tex.frag", """\
        void mainImage(out vec4 fragColor, in vec2 fragCoord)
        {
            fragColor = texelFetch(iChannel0, ivec2(fragCoord), 0);
        }
    """)
    # Texel (x, y) at pixel (x, y), bottom row 0: the image comes back upright, exactly (texelFetch:
    # llvmpipe's anisotropic filter blends neighbours even at texel centres).
    pixels = _render([str(toy), "--size", "4x4", "--texture", f"iChannel0={tmp_path / 'tex.png'}"], tmp_path / "t.png")
    assert_close("ichannel0", pixels, image, atol=0)
    size = _write(tmp_path, "size.frag", """\
        void mainImage(out vec4 o, in vec2 p) { o = vec4(iChannelResolution[0].xy / 255.0, iChannelResolution[1].x, 1.0); }
    """)
    pixels = _render([str(size), "--size", "2x2", "--texture", str(tmp_path / "tex.png")], tmp_path / "s.png")
    assert tuple(pixels[0, 0]) == (4, 4, 0)  # iChannel0 is 4 x 4; iChannel1 has nothing


@gpu
def test_texture_flag_binds_glslviewer_u_tex0(tmp_path: Path, capsys):
    image = _texels(tmp_path / "tex.png")
    book = _write(tmp_path, "tex.frag", """\
        uniform sampler2D u_tex0;
        uniform vec2 u_resolution;
        void main() { gl_FragColor = texelFetch(u_tex0, ivec2(gl_FragCoord.xy * 4.0 / u_resolution), 0); }
    """)
    pixels = _render([str(book), "--size", "4x4", "--texture", f"u_tex0={tmp_path / 'tex.png'}"], tmp_path / "u.png")
    assert_close("u_tex0", pixels, image, atol=0)
    assert main(["render", str(book), "--texture", f"u_tex9={tmp_path / 'tex.png'}", "-o", str(tmp_path / "x.png")]) == 1
    assert f"--texture u_tex9={tmp_path / 'tex.png'}: {book} has no sampler 'u_tex9'; its samplers: u_tex0" in \
        capsys.readouterr().err


@gpu
def test_defines_includes_and_set_in_single_file_mode(tmp_path: Path):
    lib = tmp_path / "lib"
    lib.mkdir()
    _write(lib, "tint.glsl", "vec3 tint() { return vec3(0.0, 1.0, 0.0); }\n")
    toy = _write(tmp_path, "d.frag", """\
        #include "tint.glsl"
        uniform float level;
        void mainImage(out vec4 o, in vec2 p)
        {
        #ifdef RED
            o = vec4(RED, level, 0.0, 1.0);
        #else
            o = vec4(tint(), 1.0);
        #endif
        }
    """)
    plain = _render([str(toy), "--size", "2x2", "-I", str(lib)], tmp_path / "a.png")
    assert tuple(plain[0, 0]) == (0, 255, 0)
    red = _render([str(toy), "--size", "2x2", "-I", str(lib), "-D", "RED=0.5", "--set", "level=1.0"], tmp_path / "b.png")
    assert tuple(red[0, 0]) == (128, 255, 0)


def test_single_file_flags_are_refused_with_a_scene(capsys):
    assert main(["render", "default", "--shape", "torus"]) == 2  # options that do not go together
    assert "--shape is for one shader with no scene" in capsys.readouterr().err


@gpu
def test_a_shadertoy_file_saved_as_glsl_renders_and_checks(tmp_path: Path, capsys):
    toy = _write(tmp_path, "toy.glsl", SHADERTOY)
    pixels = _render([str(toy), "--size", "8x4", "--at", "0.25"], tmp_path / "g.png")
    assert_close("shadertoy_glsl", pixels, _gradient((8, 4), 0.25), atol=1)
    assert main(["check", str(toy)]) == 0
    assert "checked 1 program: 0 errors, 0 warnings" in capsys.readouterr().out


@gpu
def test_the_documented_examples_of_each_style_check_clean_and_draw(tmp_path: Path, capsys):
    import re

    page = (Path(__file__).parents[1] / "docs" / "single-file.md").read_text()
    section = page[page.index("## Shadertoy"):page.index("## Textures, defines")]
    blocks = re.findall(r"```glsl\n(.*?)```", section, re.DOTALL)
    assert len(blocks) == 3, "one example of each style: Shadertoy, The Book of Shaders, a surface shader"
    files = [tmp_path / name for name in ("toy.frag", "book.frag", "rim.frag")]
    for path, text in zip(files, blocks):
        path.write_text(text)
    assert main(["check", *map(str, files)]) == 0
    assert "checked 3 programs: 0 errors, 0 warnings" in capsys.readouterr().out
    styles = [single_file_scene([f])[1] for f in files]
    assert [(s.style, s.fullscreen) for s in styles] == [("shadertoy", True), ("legacy", True), ("", False)]
    for path in files:
        pixels = _render([str(path), "--size", "32x18", "--at", "1"], tmp_path / f"{path.stem}.png")
        assert pixels.std() > 5.0, path.name  # a picture, not one flat colour


@gpu
def test_defines_and_include_dirs_apply_to_a_scenes_programs_too(tmp_path: Path):
    lib = tmp_path / "lib"
    lib.mkdir()
    _write(lib, "c.glsl", "vec3 picked() { return vec3(COLOUR); }\n")
    _write(tmp_path, "p.vert", """\
        #version 410
        layout(location = 0) in vec3 vertex;
        void main() { gl_Position = vec4(vertex.xy * 4.0, 0.0, 1.0); }
    """)
    _write(tmp_path, "p.frag", '#version 410\n#include "c.glsl"\nout vec4 c;\nvoid main() { c = vec4(picked(), 1.0); }\n')
    scene = _write(tmp_path, "s.toml", """\
        [programs.p]
        vertex = "p.vert"
        fragment = "p.frag"
        [[nodes]]
        name = "screen"
        shape = { type = "quad" }
        program = "p"
    """)
    pixels = _render([str(scene), "--size", "4x4", "-I", str(lib), "-D", "COLOUR=0.0, 0.0, 1.0"], tmp_path / "s.png")
    assert tuple(pixels[2, 2]) == (0, 0, 255)


@gpu
def test_a_glslviewer_vertex_and_fragment_pair_is_translated(tmp_path: Path, capsys):
    vert = _write(tmp_path, "gv.vert", """\
        attribute vec4 a_position;
        attribute vec3 a_normal;
        uniform mat4 u_modelViewProjectionMatrix;
        varying vec3 v_normal;
        void main() {
            v_normal = a_normal;
            gl_Position = u_modelViewProjectionMatrix * a_position;
        }
    """)
    frag = _write(tmp_path, "gv.frag", """\
        #ifdef GL_ES
        precision mediump float;
        #endif
        uniform sampler2D u_tex0;
        uniform vec2 u_tex0Resolution;
        varying vec3 v_normal;
        void main() { gl_FragColor = vec4(u_tex0Resolution / 255.0, normalize(v_normal).z > 0.5 ? 1.0 : 0.0, 1.0); }
    """)
    _texels(tmp_path / "tex.png")
    if main(["check", str(frag)]) != 0:  # the pair beside each other, both translated
        pytest.fail(capsys.readouterr().out)
    pixels = _render([str(frag), str(vert), "--size", "64x64", "--texture", str(tmp_path / "tex.png")],
                     tmp_path / "gv.png")
    assert tuple(pixels[32, 32]) == (4, 4, 255)  # the sphere's front faces the camera: normal z > 0.5


@gpu
def test_a_folder_of_faces_is_a_cube_map_channel(tmp_path: Path):
    from shaderlab.assets import load_cube_faces
    from shaderlab.scene import load_scene

    sky = load_scene("default").textures["sky"].cube_folder
    faces = load_cube_faces(sky)
    toy = _write(tmp_path, "cube.frag", """\
        void mainImage(out vec4 o, in vec2 p)
        {
            // Left half: the +X face's centre, right half: iChannelResolution[0].x / 1024.
            o = p.x < 1.0 ? textureLod(iChannel0, vec3(1.0, 0.0, 0.0), 0.0)
                          : vec4(iChannelResolution[0].x / 1024.0, 0.0, 0.0, 1.0);
        }
    """)
    pixels = _render([str(toy), "--size", "2x1", "--texture", f"iChannel0={sky}"], tmp_path / "c.png")
    face = faces.faces[0].pixels  # +X, first row at t = 0
    h, w = face.shape[:2]
    centre = face[h // 2 - 1:h // 2 + 1, w // 2 - 1:w // 2 + 1, :3].astype(float).mean(axis=(0, 1))
    assert np.abs(pixels[0, 0].astype(float) - centre).max() <= 3, (pixels[0, 0], centre)
    assert abs(int(pixels[0, 1, 0]) - round(faces.size / 1024 * 255)) <= 1


@gpu
@pytest.mark.skipif(__import__("shaderlab.shaders", fromlist=["find_glslang"]).find_glslang() is None,
                    reason="glslangValidator is not installed (pip install 'shaderlab[strict]')")
def test_wrapped_and_translated_files_pass_the_reference_compiler_at_their_lines(tmp_path: Path, capsys):
    toy = _write(tmp_path, "toy.frag", SHADERTOY)
    book = _write(tmp_path, "book.frag", BOOK)
    assert main(["check", "--strict", str(toy), str(book)]) == 0
    assert "checked 2 programs: 0 errors, 0 warnings" in capsys.readouterr().out
    bad = _write(tmp_path, "bad.frag", BOOK.replace("gl_FragColor = vec4(st.x,", "gl_FragColor = vec4(st.x, nope,"))
    assert main(["check", "--strict", str(bad)]) == 1
    assert f"{bad}:12: error: glslang: 'nope' : undeclared identifier" in capsys.readouterr().out
