"""Runs of nodes that share mesh, program, textures, material and uniforms are drawn as one
instanced call (built-in programs), and the picture is bit-identical to one draw per node."""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab.render import Offscreen, Renderer
from shaderlab.scene import Material, Node, Scene, ShapeSpec

pytestmark = pytest.mark.gpu

BALL = ShapeSpec("sphere", (("radius", 0.2), ("longitude_splits", 12), ("latitude_splits", 6)))


def grid(program: str, count: int = 64, **node) -> Scene:
    side = int(np.ceil(np.sqrt(count)))
    nodes = [Node(name=f"n{i}", shape=BALL, program=program, material=Material(diffuse=(0.6, 0.3, 0.2)),
                  translate=((i % side - side / 2) * 0.45, (i // side - side / 2) * 0.45, 0.1 * (i % 3)),
                  rotate=(10.0 * i, 5.0 * i, 0.0), scale=(1.0, 1.0 + 0.05 * (i % 4), 1.0), **node)
             for i in range(count)]
    scene = Scene(name="grid", nodes=nodes)
    scene.camera.position = (0.0, 0.0, side * 0.7)
    scene.render.size = (96, 96)
    return scene


def draw(ctx, scene: Scene, *, batching: bool) -> tuple[np.ndarray, int]:
    renderer = Renderer(ctx, scene, batching=batching)
    target = Offscreen(ctx, scene.render.size)
    try:
        stats = renderer.draw(target.framebuffer)
        return target.read(), stats.draw_calls
    finally:
        target.release()
        renderer.release()


@pytest.mark.parametrize("program", ["diffuse", "phong", "normal", "texcoord", "fallback", "skybox"])
def test_a_batch_draws_the_same_picture_in_one_call(ctx, program: str) -> None:
    scene = grid(program)
    one_each, calls = draw(ctx, scene, batching=False)
    batched, batched_calls = draw(ctx, scene, batching=True)
    assert calls == 64 and batched_calls == 1
    assert one_each.max() > 0
    np.testing.assert_array_equal(batched, one_each)


def test_only_consecutive_alike_nodes_batch(ctx) -> None:
    scene = grid("diffuse", 12)
    scene.nodes[4].material = Material(diffuse=(0.1, 0.9, 0.1))  # splits the run: 0-3, 4, 5-11
    scene.nodes.append(Node(name="mine", shape=BALL, program="phong", instances=2))  # instances of its own
    one_each, _ = draw(ctx, scene, batching=False)
    batched, calls = draw(ctx, scene, batching=True)
    assert calls == 4
    np.testing.assert_array_equal(batched, one_each)


def test_programs_that_read_the_matrices_per_fragment_are_not_batched(ctx) -> None:
    """normal_mapping's fragment stage reads normal_model_to_world: one draw per node."""
    scene = grid("normal_mapping", 9)
    _, calls = draw(ctx, scene, batching=True)
    assert calls == 9


def test_user_programs_keep_one_draw_per_node(ctx, tmp_path) -> None:
    from shaderlab.scene import builtin_programs

    phong = builtin_programs()["phong"]
    scene = grid("mine", 9)
    scene.programs["mine"] = type(phong)("mine", phong.vertex, phong.fragment)
    _, calls = draw(ctx, scene, batching=True)
    assert calls == 9


def test_moving_a_node_moves_it_in_the_batch(ctx) -> None:
    scene = grid("diffuse", 16)
    renderer = Renderer(ctx, scene)
    target = Offscreen(ctx, scene.render.size)
    try:
        renderer.draw(target.framebuffer)
        scene.nodes[5].translate = (5.0, 5.0, 0.0)  # off screen
        renderer.draw(target.framebuffer)
        moved = target.read()
    finally:
        target.release()
        renderer.release()
    expected, _ = draw(ctx, scene, batching=False)
    np.testing.assert_array_equal(moved, expected)


def test_textured_nodes_batch_with_their_textures(ctx) -> None:
    """phong with a diffuse and a specular map: the batch binds the run's textures once."""
    from shaderlab.assets import BUILTIN_PREFIX, resolve_builtin
    from shaderlab.scene import TextureSpec

    scene = grid("phong", 25, textures={"diffuse_texture": "bricks", "specular_texture": "shine"})
    scene.textures["bricks"] = TextureSpec("bricks", "2d", file=resolve_builtin(BUILTIN_PREFIX + "textures/brick_diffuse.png"))
    scene.textures["shine"] = TextureSpec("shine", "2d", file=resolve_builtin(BUILTIN_PREFIX + "textures/brick_specular.png"))
    one_each, calls = draw(ctx, scene, batching=False)
    batched, batched_calls = draw(ctx, scene, batching=True)
    assert (calls, batched_calls) == (25, 1)
    assert len(np.unique(one_each.reshape(-1, 3), axis=0)) > 50  # textured, not flat
    np.testing.assert_array_equal(batched, one_each)
