"""Helpers for GPU tests: small scenes built in code, and analytic ray casts to compare with."""

from __future__ import annotations

import numpy as np

from shaderlab.scene import Camera, Node, Scene, ShapeSpec


def sphere_shape(radius: float = 1.5, lon: int = 256, lat: int = 128) -> ShapeSpec:
    return ShapeSpec("sphere", (("radius", radius), ("longitude_splits", lon), ("latitude_splits", lat)))


def one_node_scene(node: Node, size: tuple[int, int] = (128, 128), **kwargs) -> Scene:
    scene = Scene(name="test", nodes=[node], **kwargs)
    scene.render.size = size
    scene.render.background = (0.0, 0.0, 0.0)
    return scene


def camera_rays(camera: Camera, size: tuple[int, int]) -> np.ndarray:
    """Unit world-space ray directions through each pixel centre, (H, W, 3), top row first."""
    width, height = size
    view = camera.view_matrix()
    rot = view[:3, :3].T  # view -> world
    t = np.tan(np.radians(camera.fov_y) / 2.0)
    x = ((np.arange(width) + 0.5) / width * 2.0 - 1.0) * t * width / height
    y = (1.0 - (np.arange(height) + 0.5) / height * 2.0) * t
    xx, yy = np.meshgrid(x, y)
    d = np.stack([xx, yy, -np.ones_like(xx)], axis=-1) @ rot.T
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def ray_sphere(origin, dirs: np.ndarray, radius: float):
    """Hit points on a sphere at the origin, (H, W, 3), and a mask of rays that hit well inside
    the silhouette (away from the rim, where a tessellated outline differs from the true one)."""
    o = np.asarray(origin, dtype=np.float64)
    b = dirs @ o
    c = o @ o - radius * radius
    disc = b * b - c
    hit = disc > 0
    tnear = -b - np.sqrt(np.where(hit, disc, 0.0))
    points = o + dirs * tnear[..., None]
    # Closest approach of the ray to the centre, relative to the radius.
    closest = np.sqrt(np.maximum(c + radius * radius - b * b, 0.0)) / radius
    return points, hit & (closest < 0.97)


def to_u8(colour: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(np.clip(colour, 0.0, 1.0) * 255.0), 0, 255).astype(np.uint8)
