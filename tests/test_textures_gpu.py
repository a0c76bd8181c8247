"""Texture orientation on the GPU: 2D images, cube-map faces, and normal maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.render import render_image
from shaderlab.scene import Camera, Light, Material, Node, ProgramSpec, ShapeSpec, TextureSpec

from helpers.images import assert_close, save_failure
from helpers.scenes import one_node_scene, sphere_shape

pytestmark = pytest.mark.gpu

SHOW_TEXTURE_VERT = """#version 410
layout (location = 0) in vec3 vertex;
layout (location = 2) in vec3 texcoord;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
out vec2 uv;
void main() { uv = texcoord.xy; gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
SHOW_TEXTURE_FRAG = """#version 410
uniform sampler2D diffuse_texture;
in vec2 uv;
out vec4 frag_color;
void main() { frag_color = vec4(texture(diffuse_texture, uv).rgb, 1.0); }
"""


def _write_program(folder: Path, name: str, vert: str, frag: str) -> ProgramSpec:
    (folder / f"{name}.vert").write_text(vert)
    (folder / f"{name}.frag").write_text(frag)
    return ProgramSpec(name, folder / f"{name}.vert", folder / f"{name}.frag")


def test_2d_texture_bottom_left_is_texcoord_origin(ctx, tmp_path):
    # 8x8 image: blue, with a red 2x2 block in the image's bottom-left corner (last rows).
    img = np.zeros((8, 8, 3), np.uint8)
    img[...] = (0, 0, 255)
    img[-2:, :2] = (255, 0, 0)
    Image.fromarray(img).save(tmp_path / "marker.png")
    program = _write_program(tmp_path, "show", SHOW_TEXTURE_VERT, SHOW_TEXTURE_FRAG)
    # A 2x2 quad at z = 0 seen by a camera at distance 1/tan(22.5 deg) fills a 45 degree view exactly.
    dist = 1.0 / np.tan(np.radians(22.5))
    node = Node(name="q", shape=ShapeSpec("quad", (("width", 2.0), ("height", 2.0))), program="show",
                textures={"diffuse_texture": "marker"})
    scene = one_node_scene(node, (64, 64), camera=Camera(position=(0.0, 0.0, dist), fov_y=45.0),
                           programs={"show": program},
                           textures={"marker": TextureSpec("marker", "2d", file=tmp_path / "marker.png")})
    out = render_image(scene, ctx=ctx)
    red, blue = np.array([255, 0, 0]), np.array([0, 0, 255])
    # The marker covers the screen's bottom-left quarter-by-quarter: texel centres well inside it.
    try:
        assert (np.abs(out[-5, 4].astype(int) - red) <= 2).all(), out[-5, 4]
        assert (np.abs(out[4, 4].astype(int) - blue) <= 2).all(), out[4, 4]
        assert (np.abs(out[-5, -5].astype(int) - blue) <= 2).all(), out[-5, -5]
    except AssertionError:
        save_failure("texture_2d_orientation", out, None)
        raise


# -- cube maps -------------------------------------------------------------------------------

FACE_COLOURS = {
    "posx": (200, 40, 40), "negx": (40, 200, 200), "posy": (40, 200, 40),
    "negy": (200, 40, 200), "posz": (40, 40, 200), "negz": (200, 200, 40),
}
MARKER = (255, 255, 255)
FACE = 32


def _spec_lookup(d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The OpenGL specification's cube-map selection table (section 8.13): direction -> face
    index (+X, -X, +Y, -Y, +Z, -Z), s, t in [0, 1]."""
    rx, ry, rz = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(rx), np.abs(ry), np.abs(rz)
    face = np.where((ax >= ay) & (ax >= az), np.where(rx > 0, 0, 1),
                    np.where(ay >= az, np.where(ry > 0, 2, 3), np.where(rz > 0, 4, 5)))
    sc = np.choose(face, [-rz, rz, rx, rx, rx, -rx])
    tc = np.choose(face, [-ry, -ry, rz, -rz, -ry, -ry])
    ma = np.choose(face, [ax, ax, ay, ay, az, az])
    return face, (sc / ma + 1) / 2, (tc / ma + 1) / 2


def _write_marked_faces(folder: Path) -> None:
    """Each face a flat colour with a white block at its first rows and first columns (s, t < 1/4)."""
    folder.mkdir()
    for name, colour in FACE_COLOURS.items():
        img = np.empty((FACE, FACE, 3), np.uint8)
        img[...] = colour
        img[: FACE // 4, : FACE // 4] = MARKER
        Image.fromarray(img).save(folder / f"{name}.png")


VIEWS = {  # look along each axis; up vectors chosen arbitrarily (the expectation uses the same camera)
    "posx": ((1, 0, 0), (0, 1, 0)), "negx": ((-1, 0, 0), (0, 1, 0)),
    "posy": ((0, 1, 0), (0, 0, -1)), "negy": ((0, -1, 0), (0, 0, 1)),
    "posz": ((0, 0, 1), (0, 1, 0)), "negz": ((0, 0, -1), (0, 1, 0)),
}


@pytest.mark.parametrize("face", list(VIEWS))
def test_cube_map_faces_follow_the_specification(ctx, tmp_path, face):
    from helpers.scenes import camera_rays

    _write_marked_faces(tmp_path / "cube")
    forward, up = VIEWS[face]
    camera = Camera(position=(0.0, 0.0, 0.0), target=forward, up=up, fov_y=90.0, near=0.1, far=100.0)
    node = Node(name="sky", shape=sphere_shape(20.0, 64, 32), program="skybox", cull="none",
                textures={"cube_map": "cube"})
    size = (48, 48)
    scene = one_node_scene(node, size, camera=camera,
                           textures={"cube": TextureSpec("cube", "cube", cube_folder=tmp_path / "cube")})
    out = render_image(scene, ctx=ctx)

    index, s, t = _spec_lookup(camera_rays(camera, size))
    colours = np.array([FACE_COLOURS[f] for f in VIEWS], np.uint8)
    expected = colours[index]
    marked = (s < 0.25) & (t < 0.25)
    expected[marked] = MARKER
    # Linear filtering blends across one texel (1.5 pixels here) at each colour edge, and seamless
    # filtering blends the frame's rim (the face's edge) with the next face: compare only pixels
    # whose 5x5 neighbourhood, beyond the frame counting as "other", has one expected colour.
    key = index * 2 + marked
    pad = np.pad(key, 2, mode="constant", constant_values=-1)
    uniform = np.ones_like(key, bool)
    for dy in range(5):
        for dx in range(5):
            uniform &= pad[dy:dy + size[1], dx:dx + size[0]] == key
    assert (index == list(VIEWS).index(face))[uniform].mean() > 0.9  # we see mostly this face
    assert marked[uniform].sum() >= 9  # and its marker, in the corner the specification says
    assert_close(f"cube_{face}", out, expected, atol=2, mask=uniform)


# -- normal maps -----------------------------------------------------------------------------

def _normal_map_scene(tmp_path: Path, rgb: tuple[int, int, int], use: bool, material: Material):
    img = np.empty((16, 16, 3), np.uint8)
    img[...] = rgb
    Image.fromarray(img).save(tmp_path / "normals.png")
    node = Node(name="ball", shape=sphere_shape(1.5), program="normal_mapping", material=material,
                textures={"normals_texture": "n"}, uniforms={"use_normal_mapping": use})
    return one_node_scene(node, (128, 128), light=Light((-2.0, 4.0, 2.0)),
                          textures={"n": TextureSpec("n", "2d", file=tmp_path / "normals.png")})


def test_flat_normal_map_equals_no_normal_mapping(ctx, tmp_path):
    """(128, 128, 255) decodes to (1/255, 1/255, 1): a tilt of 0.0055 rad, which moves a diffuse
    term by at most 0.0055 (1.4 levels); so 2 levels. Specular off: its highlight would amplify
    the tilt by the shininess."""
    material = Material(specular=(0.0, 0.0, 0.0))
    flat = render_image(_normal_map_scene(tmp_path, (128, 128, 255), True, material), ctx=ctx)
    off = render_image(_normal_map_scene(tmp_path, (128, 128, 255), False, material), ctx=ctx)
    assert (off > 0).any()
    assert_close("flat_normal_map", flat, off, atol=2)


def test_normal_map_tilts_the_normal_towards_the_tangent(ctx, tmp_path):
    """A map encoding a normal tilted 45 degrees towards +u: lit from +x (the sphere's tangent
    direction at the front), the front of the ball brightens, compared with no normal mapping."""
    material = Material(ambient=(0.0, 0.0, 0.0), diffuse=(1.0, 1.0, 1.0), specular=(0.0, 0.0, 0.0))
    tilted = (round((0.7071 * 0.5 + 0.5) * 255), 128, round((0.7071 * 0.5 + 0.5) * 255))
    on = _normal_map_scene(tmp_path, tilted, True, material)
    on.light.position = (6.0, 0.0, 0.5)
    lit = render_image(on, ctx=ctx)
    off = _normal_map_scene(tmp_path, tilted, False, material)
    off.light.position = (6.0, 0.0, 0.5)
    plain = render_image(off, ctx=ctx)
    centre = (slice(60, 68), slice(60, 68))
    assert lit[centre].mean() > plain[centre].mean() + 60, (lit[centre].mean(), plain[centre].mean())


@pytest.mark.parametrize("mode, value, expected", [("L", 100, (100, 100, 100)), ("LA", (100, 255), (100, 100, 100)),
                                                   ("RGB", (10, 120, 230), (10, 120, 230)),
                                                   ("RGBA", (10, 120, 230, 255), (10, 120, 230))])
def test_texture_channels_sample_as_rgb(ctx, tmp_path, mode, value, expected):
    """Grey images sample as grey in every channel, not as red only."""
    Image.new(mode, (4, 4), value).save(tmp_path / "t.png")
    program = _write_program(tmp_path, "show", SHOW_TEXTURE_VERT, SHOW_TEXTURE_FRAG)
    node = Node(name="q", shape=ShapeSpec("quad", (("width", 6.0), ("height", 6.0))), program="show",
                textures={"diffuse_texture": "t"})
    scene = one_node_scene(node, (8, 8), programs={"show": program},
                           textures={"t": TextureSpec("t", "2d", file=tmp_path / "t.png")})
    out = render_image(scene, ctx=ctx)
    assert (np.abs(out.reshape(-1, 3).astype(int) - expected) <= 1).all(), out[4, 4]
