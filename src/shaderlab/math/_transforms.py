"""4x4 transforms as numpy float32 arrays, in the OpenGL conventions.

Matrices are mathematical (row-major in numpy: ``m @ column_vector``); the gl layer uploads them
transposed, which is the column-major order GLSL expects. Angles are in degrees at this API,
because scene files and the course speak degrees.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "compose",
    "look_at",
    "normal_matrix",
    "perspective",
    "rotation",
    "scaling",
    "translation",
]

Vec3 = Sequence[float]


def translation(t: Vec3) -> np.ndarray:
    m = np.eye(4, dtype=np.float64)
    m[:3, 3] = t
    return m


def scaling(s: Vec3) -> np.ndarray:
    return np.diag([float(s[0]), float(s[1]), float(s[2]), 1.0])


def rotation(degrees: Vec3) -> np.ndarray:
    """Rotation about x, then y, then z (each in degrees, right-handed): ``Rz @ Ry @ Rx``."""
    ax, ay, az = np.radians(np.asarray(degrees, dtype=np.float64))
    cx, sx, cy, sy, cz, sz = np.cos(ax), np.sin(ax), np.cos(ay), np.sin(ay), np.cos(az), np.sin(az)
    rx = np.array([[1, 0, 0, 0], [0, cx, -sx, 0], [0, sx, cx, 0], [0, 0, 0, 1]])
    ry = np.array([[cy, 0, sy, 0], [0, 1, 0, 0], [-sy, 0, cy, 0], [0, 0, 0, 1]])
    rz = np.array([[cz, -sz, 0, 0], [sz, cz, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    out: np.ndarray = rz @ ry @ rx
    return out


def compose(translate: Vec3, rotate: Vec3, scale: Vec3) -> np.ndarray:
    """Model matrix ``T @ R @ S``: scale first, then rotate, then translate."""
    out: np.ndarray = translation(translate) @ rotation(rotate) @ scaling(scale)
    return out


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """Inverse transpose of ``model``; maps model-space normals to world space (use w = 0)."""
    try:
        return np.linalg.inv(model).T
    except np.linalg.LinAlgError:
        # A zero scale collapses the node; its normals are meaningless, so keep them finite.
        return np.eye(4)


def perspective(fov_y_degrees: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL projection: view space (camera looks down -z) to clip space, depth in [-1, 1]."""
    f = 1.0 / np.tan(np.radians(fov_y_degrees) / 2.0)
    m = np.zeros((4, 4), dtype=np.float64)
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def look_at(eye: Vec3, target: Vec3, up: Vec3) -> np.ndarray:
    """World-to-view matrix of a camera at ``eye`` looking at ``target``, ``up`` roughly up.

    Raises ValueError when the view direction is zero or parallel to ``up``.
    """
    e = np.asarray(eye, dtype=np.float64)
    f = np.asarray(target, dtype=np.float64) - e
    n = np.linalg.norm(f)
    if n == 0.0:
        raise ValueError("camera position and target are the same point")
    f /= n
    s = np.cross(f, np.asarray(up, dtype=np.float64))
    ns = np.linalg.norm(s)
    if ns < 1e-9:
        raise ValueError("camera up is parallel to the view direction; pick another up vector")
    s /= ns
    u = np.cross(s, f)
    m = np.eye(4, dtype=np.float64)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ e
    return m
