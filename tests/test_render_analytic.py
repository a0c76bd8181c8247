"""Built-in programs against numpy ray casts of the same formulas.

Tolerance: inside the silhouette (rays passing within 97% of the radius from the centre), every
channel within 3 levels of 255 of the analytic value, mean under 0.5. Sources of difference: 8-bit
rounding (0.5 level), and the GPU shading the tessellated sphere (256 x 128 segments) with
interpolated normals and facet positions, which moves n, L and V by about 1e-4.
"""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab.render import render_image
from shaderlab.scene import Camera, Light, Material, Node

from helpers.images import assert_close
from helpers.scenes import camera_rays, one_node_scene, ray_sphere, sphere_shape, to_u8

pytestmark = pytest.mark.gpu

SIZE = (160, 120)
RADIUS = 1.5


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _setup(program: str, material: Material, light=(-2.0, 4.0, 2.0), camera=None):
    camera = camera or Camera(position=(0.0, 0.0, 6.0))
    node = Node(name="ball", shape=sphere_shape(RADIUS), program=program, material=material)
    scene = one_node_scene(node, SIZE, camera=camera, light=Light(light))
    points, inside = ray_sphere(camera.position, camera_rays(camera, SIZE), RADIUS)
    n = _normalize(points)
    L = _normalize(np.asarray(light) - points)
    V = _normalize(np.asarray(camera.position) - points)
    return scene, n, L, V, inside


@pytest.mark.parametrize("light", [(-2.0, 4.0, 2.0), (3.0, -1.0, 4.0)])
def test_diffuse_matches_lambert(ctx, light):
    scene, n, L, _, inside = _setup("diffuse", Material(), light)
    expected = to_u8(np.repeat(np.maximum((n * L).sum(-1), 0.0)[..., None], 3, axis=-1))
    actual = render_image(scene, ctx=ctx)
    assert inside.sum() > 0.15 * inside.size  # the ball covers about a fifth of the frame
    assert_close(f"diffuse_{light[0]}", actual, expected, atol=3, mask=inside, mean_atol=0.5)
    # Outside the sphere only the background shows.
    corners = actual[[0, 0, -1, -1], [0, -1, 0, -1]]
    assert (corners == 0).all()


@pytest.mark.parametrize("shininess", [10.0, 80.0])
def test_phong_matches_formula(ctx, shininess):
    material = Material(ambient=(0.1, 0.1, 0.1), diffuse=(0.7, 0.2, 0.4), specular=(1.0, 1.0, 1.0),
                        shininess=shininess)
    camera = Camera(position=(0.5, 1.0, 6.0))
    scene, n, L, V, inside = _setup("phong", material, camera=camera)
    ndotl = np.maximum((n * L).sum(-1), 0.0)[..., None]
    r = 2.0 * (n * L).sum(-1, keepdims=True) * n - L  # reflect(-L, n)
    spec = np.maximum((r * V).sum(-1), 0.0)[..., None] ** shininess
    colour = np.asarray(material.ambient) + np.asarray(material.diffuse) * ndotl + np.asarray(material.specular) * spec
    expected = to_u8(colour)
    actual = render_image(scene, ctx=ctx)
    assert_close(f"phong_{shininess:g}", actual, expected, atol=3, mask=inside, mean_atol=0.5)
    # The highlight is there: some pixel saturates where the formula says it does.
    assert (expected[inside] == 255).any() and (actual[inside] == 255).any()


def test_phong_uses_material_not_constants(ctx):
    """Changing the material between frames changes the picture: nothing is cached stale."""
    from shaderlab.render import Offscreen, Renderer

    scene, n, L, _, inside = _setup("phong", Material(specular=(0.0, 0.0, 0.0), diffuse=(1.0, 0.0, 0.0)))
    renderer = Renderer(ctx, scene)
    target = Offscreen(ctx, SIZE)
    renderer.draw(target.framebuffer)
    red = target.read()
    scene.nodes[0].material.diffuse = (0.0, 0.0, 1.0)
    renderer.draw(target.framebuffer)
    blue = target.read()
    target.release()
    renderer.release()
    lit = inside & ((n * L).sum(-1) > 0.5)
    assert red[lit][:, 0].min() > 100 and red[lit][:, 2].max() <= 26
    assert blue[lit][:, 2].min() > 100 and blue[lit][:, 0].max() <= 26
