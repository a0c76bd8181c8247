"""The renderer's scene semantics: transforms composed through children, visibility, culling,
texture flags, and errors for values that do not fit the program."""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab.errors import SceneError, UniformError
from shaderlab.render import Offscreen, Renderer, render_image
from shaderlab.scene import Camera, Material, Node, ProgramSpec, TextureSpec

from helpers.images import assert_close
from helpers.scenes import one_node_scene, sphere_shape

pytestmark = pytest.mark.gpu

SIZE = (96, 96)


def _ball(name: str, **kwargs) -> Node:
    return Node(name=name, shape=sphere_shape(0.3, 32, 16), program="fallback",
                material=Material(diffuse=(1.0, 1.0, 1.0)), **kwargs)


def _project(scene, point) -> tuple[float, float]:
    """Pixel (x right, y down) of a world point, by the scene camera's own matrices."""
    w, h = scene.render.size
    clip = scene.camera.world_to_clip(w / h) @ np.array([*point, 1.0])
    ndc = clip[:3] / clip[3]
    return (ndc[0] + 1) / 2 * w, (1 - ndc[1]) / 2 * h


def _centroid(img: np.ndarray) -> tuple[float, float]:
    ys, xs = np.nonzero(img.max(axis=-1) > 128)
    assert len(xs) > 10, "nothing drawn"
    return xs.mean() + 0.5, ys.mean() + 0.5


def test_children_compose_their_parents_transforms(ctx):
    child = _ball("child", translate=(0.0, 0.0, 1.0))
    parent = Node(name="parent", shape=sphere_shape(0.01, 8, 4), program="fallback", visible=True,
                  translate=(1.0, 0.0, 0.0), rotate=(0.0, 90.0, 0.0), scale=(1.0, 1.0, 1.0),
                  material=Material(diffuse=(0.0, 0.0, 0.0)), children=[child])
    scene = one_node_scene(parent, SIZE, camera=Camera(position=(0.0, 0.0, 8.0)))
    renderer = Renderer(ctx, scene)
    target = Offscreen(ctx, SIZE)
    renderer.draw(target.framebuffer)
    # Rotating (0, 0, 1) by 90 degrees about y gives (1, 0, 0); plus the parent's (1, 0, 0).
    x, y = _centroid(target.read())
    ex, ey = _project(scene, (2.0, 0.0, 0.0))
    assert abs(x - ex) < 0.5 and abs(y - ey) < 0.5, ((x, y), (ex, ey))
    # Moving the parent between frames moves the child with it (no stale cached matrix).
    parent.translate = (-1.0, 1.0, 0.0)
    renderer.draw(target.framebuffer)
    x, y = _centroid(target.read())
    ex, ey = _project(scene, (0.0, 1.0, 0.0))
    assert abs(x - ex) < 0.5 and abs(y - ey) < 0.5, ((x, y), (ex, ey))
    target.release()
    renderer.release()


def test_invisible_nodes_and_their_children_are_not_drawn(ctx):
    ball = _ball("ball", children=[_ball("kid", translate=(1.0, 0.0, 0.0))])
    scene = one_node_scene(ball, SIZE)
    assert (render_image(scene, ctx=ctx) > 0).any()
    ball.visible = False
    assert (render_image(scene, ctx=ctx) == 0).all()


@pytest.mark.parametrize("cull, visible_from_inside", [("back", False), ("none", True), ("front", True)])
def test_cull_modes(ctx, cull, visible_from_inside):
    """From inside a sphere only its back faces face the camera."""
    node = Node(name="shell", shape=sphere_shape(5.0, 32, 16), program="fallback", cull=cull,
                material=Material(diffuse=(1.0, 1.0, 1.0)))
    scene = one_node_scene(node, (32, 32), camera=Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0)))
    img = render_image(scene, ctx=ctx)
    assert bool((img == 255).all()) is visible_from_inside
    if not visible_from_inside:
        assert (img == 0).all()


def test_has_flags_follow_bound_textures(ctx, tmp_path):
    from PIL import Image

    Image.new("RGB", (4, 4), (255, 128, 0)).save(tmp_path / "orange.png")
    material = Material(ambient=(0.0, 0.0, 0.0), diffuse=(0.0, 0.0, 1.0), specular=(0.0, 0.0, 0.0))
    node = Node(name="ball", shape=sphere_shape(1.5, 64, 32), program="phong", material=material)
    scene = one_node_scene(node, SIZE, textures={"o": TextureSpec("o", "2d", file=tmp_path / "orange.png")})
    scene.camera.position = (0.0, 0.0, 6.0)
    scene.light.position = (0.0, 0.0, 6.0)
    plain = render_image(scene, ctx=ctx)
    node.textures["diffuse_texture"] = "o"
    textured = render_image(scene, ctx=ctx)
    centre = (SIZE[1] // 2, SIZE[0] // 2)
    assert plain[centre][2] > 200 and plain[centre][0] == 0        # has_diffuse_texture = 0: material
    assert textured[centre][0] > 200 and textured[centre][2] < 10  # = 1: the texture's orange


def test_sampler_of_the_wrong_kind_is_a_clear_error(ctx, tmp_path):
    from PIL import Image

    Image.new("RGB", (4, 4)).save(tmp_path / "flat.png")
    node = Node(name="sky", shape=sphere_shape(), program="skybox", textures={"cube_map": "flat"})
    scene = one_node_scene(node, (16, 16), textures={"flat": TextureSpec("flat", "2d", file=tmp_path / "flat.png")})
    with pytest.raises(SceneError, match=r"node 'sky': sampler 'cube_map' is a samplerCube .* texture 'flat' is a 2D texture"):
        render_image(scene, ctx=ctx)


def test_uniform_of_the_wrong_type_names_node_and_program(ctx):
    node = _ball("ball", uniforms={"diffuse_colour": 0.5})
    scene = one_node_scene(node, (16, 16))
    with pytest.raises(UniformError, match=r"node 'ball', program 'fallback': uniform 'diffuse_colour' is vec3"):
        render_image(scene, ctx=ctx)


def test_extra_uniforms_override_the_material(ctx):
    node = _ball("ball", uniforms={"diffuse_colour": (0.0, 1.0, 0.0)})
    img = render_image(one_node_scene(node, SIZE), ctx=ctx)
    drawn = img.max(axis=-1) > 0
    assert (img[drawn][:, 1] == 255).all() and (img[drawn][:, [0, 2]] == 0).all()


def test_shared_shapes_upload_one_mesh(ctx):
    nodes = [_ball(f"b{i}", translate=(i * 0.7 - 1.0, 0.0, 0.0)) for i in range(4)]
    scene = one_node_scene(nodes[0], SIZE)
    scene.nodes = nodes
    for batching, calls in ((False, 4), (True, 1)):  # batched, the four alike nodes are one instanced call
        renderer = Renderer(ctx, scene, batching=batching)
        assert len(renderer.meshes) == 1
        target = Offscreen(ctx, SIZE)
        stats = renderer.draw(target.framebuffer)
        assert stats.draw_calls == calls and stats.triangles == 4 * renderer.meshes[nodes[0].shape].triangle_count
        target.release()
        renderer.release()


def test_zero_size_framebuffer_is_not_an_error(ctx):
    scene = one_node_scene(_ball("ball"), SIZE)
    renderer = Renderer(ctx, scene)
    fbo = ctx.simple_framebuffer((1, 1))
    stats = renderer.draw(fbo)
    assert stats.draw_calls == 1
    renderer.release()


def test_scene_program_files_are_used(ctx, tmp_path):
    (tmp_path / "red.vert").write_text(
        "layout (location = 0) in vec3 vertex;\nuniform mat4 vertex_model_to_world;\nuniform mat4 vertex_world_to_clip;\n"
        "void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }\n")
    (tmp_path / "red.frag").write_text("out vec4 c;\nvoid main() { c = vec4(1.0, 0.0, 0.0, 1.0); }\n")
    node = _ball("ball")
    node.program = "red"
    scene = one_node_scene(node, SIZE, programs={"red": ProgramSpec("red", tmp_path / "red.vert", tmp_path / "red.frag")})
    img = render_image(scene, ctx=ctx)
    drawn = img.max(axis=-1) > 0
    assert drawn.sum() > 50 and (img[drawn] == (255, 0, 0)).all()


def test_failed_image_comparison_saves_actual_expected_and_diff(tmp_path, monkeypatch):
    from helpers import images

    monkeypatch.setattr(images, "OUTPUT", tmp_path)
    a = np.zeros((4, 4, 3), np.uint8)
    b = a.copy()
    b[1, 2] = 9
    with pytest.raises(pytest.fail.Exception, match="max difference 9"):
        assert_close("sample", a, b, atol=2)
    assert {p.name for p in tmp_path.iterdir()} == {"sample.actual.png", "sample.expected.png", "sample.diff.png"}


def test_unbound_samplers_read_black_in_any_draw_order(ctx, tmp_path):
    """A sampler the node binds nothing to must not read the texture an earlier node left bound."""
    from PIL import Image

    Image.new("RGB", (2, 2), (255, 0, 0)).save(tmp_path / "red.png")
    (tmp_path / "tex.vert").write_text(
        "layout (location = 0) in vec3 vertex;\nuniform mat4 vertex_model_to_world;\nuniform mat4 vertex_world_to_clip;\n"
        "void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }\n")
    (tmp_path / "tex.frag").write_text(  # samples whether bound or not: no has_ check
        "uniform sampler2D diffuse_texture;\nout vec4 c;\n"
        "void main() { c = vec4(texture(diffuse_texture, vec2(0.5)).rgb + vec3(0.0, 0.0, 0.5), 1.0); }\n")
    red = Node(name="red", shape=sphere_shape(0.5, 16, 8), program="tex", translate=(-1.0, 0.0, 0.0),
               textures={"diffuse_texture": "red"})
    bare = Node(name="bare", shape=sphere_shape(0.5, 16, 8), program="tex", translate=(1.0, 0.0, 0.0))
    scene = one_node_scene(red, SIZE, programs={"tex": ProgramSpec("tex", tmp_path / "tex.vert", tmp_path / "tex.frag")},
                           textures={"red": TextureSpec("red", "2d", file=tmp_path / "red.png")})
    pictures = []
    for order in ([red, bare], [bare, red]):
        scene.nodes = order
        pictures.append(render_image(scene, ctx=ctx))
    assert (pictures[0] == pictures[1]).all()
    right = pictures[0][:, SIZE[0] // 2 + 5:]
    drawn = right.max(axis=-1) > 0
    assert drawn.sum() > 20 and (right[drawn][:, 0] == 0).all()  # the bare node reads black, not red
