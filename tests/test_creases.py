"""Crease-angle normals for meshes without normals (pure)."""

from __future__ import annotations

import numpy as np

from shaderlab.geometry import crease_normals

# A unit cube's 8 corners and 12 counter-clockwise faces, sharing the corners.
CUBE_P = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_F = np.array([
    [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
    [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
])


def test_cube_corners_split_per_face_with_flat_normals():
    normals, faces, source = crease_normals(CUBE_P, CUBE_F)
    assert len(normals) == 24 and faces.shape == (12, 3)
    p = CUBE_P[source]
    for tri in faces:  # every face's three corners carry its own outward normal
        face = np.cross(p[tri[1]] - p[tri[0]], p[tri[2]] - p[tri[0]])
        face /= np.linalg.norm(face)
        np.testing.assert_allclose(normals[tri], np.repeat(face[None], 3, axis=0), atol=1e-12)


def test_gentle_angles_stay_shared_and_smooth():
    # A fan of 8 triangles bent by 10 degrees at each edge: under the 40 degree crease angle.
    angles = np.radians(np.arange(9) * 10.0)
    rim = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(9)])
    p = np.vstack([rim, rim + (0, 0, 1)])
    f = np.array([[i, i + 1, i + 10] for i in range(8)] + [[i, i + 10, i + 9] for i in range(8)])
    normals, faces, source = crease_normals(p, f)
    assert len(normals) == len(p)  # no splits
    radial = p[source] * (1, 1, 0)
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    assert (normals * radial).sum(axis=1).min() > 0.99


def test_crease_angle_is_a_parameter_and_degenerate_faces_are_harmless():
    normals, _, _ = crease_normals(CUBE_P, CUBE_F, crease_degrees=91.0)
    assert len(normals) == 8  # everything smoothed together: the blob a plain average gives
    p = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], float)  # zero area
    normals, faces, _ = crease_normals(p, np.array([[0, 1, 2]]))
    assert np.isfinite(normals).all() and np.allclose(np.linalg.norm(normals, axis=1), 1.0)
