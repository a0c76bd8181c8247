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


def _by_definition(p, f, crease_degrees):
    """crease_normals spelled out corner by corner: the oracle the vectorized blocks must match
    bit for bit (same products, same sums in the same order)."""
    cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    length = np.linalg.norm(cross, axis=1)
    unit = np.where(length[:, None] > 0.0, cross / np.where(length > 0.0, length, 1.0)[:, None], 0.0)
    cos_crease = np.cos(np.radians(crease_degrees))
    corners = {}
    for c, v in enumerate(f.reshape(-1).tolist()):
        corners.setdefault(v, []).append(c)
    normal = np.empty((3 * len(f), 3))
    for group in corners.values():
        for c in group:
            own = unit[c // 3]
            acc = np.zeros(3)
            for partner in group:
                other = unit[partner // 3]
                if (own[0] * other[0] + own[1] * other[1]) + own[2] * other[2] >= cos_crease:
                    acc = acc + cross[partner // 3]
            norm = np.sqrt((acc[0] * acc[0] + acc[1] * acc[1]) + acc[2] * acc[2])
            own_len = np.sqrt((own[0] * own[0] + own[1] * own[1]) + own[2] * own[2])
            normal[c] = acc / norm if norm > 0.0 else own if own_len > 0.0 else (0.0, 0.0, 1.0)
    rows = {}  # (vertex, rounded normal) -> its corners, in corner order
    for c, v in enumerate(f.reshape(-1).tolist()):
        rows.setdefault((v, *np.round(normal[c] * 1e6).astype(np.int64).tolist()), []).append(c)
    keys = sorted(rows)
    new = np.empty(3 * len(f), dtype=np.intp)
    for number, key in enumerate(keys):
        new[rows[key]] = number
    return normal[[rows[key][0] for key in keys]], new.reshape(-1, 3), np.array([key[0] for key in keys])


def test_blocks_give_the_per_corner_definition_bit_for_bit():
    rng = np.random.default_rng(7)
    soup_p = rng.normal(size=(40, 3))
    soup_f = rng.integers(0, 40, size=(300, 3))
    soup_f[::9, 1] = soup_f[::9, 0]  # zero-area faces with a repeated corner
    grid_p = np.round(rng.normal(size=(30, 3)))  # coincident positions: faces without area
    grid_f = rng.integers(0, 30, size=(200, 3))
    a = np.linspace(0.0, 2 * np.pi, 70, endpoint=False)  # a vertex of 70 corners, gently waved
    fan_p = np.vstack([[0.0, 0.0, 0.2], np.column_stack([np.cos(a), np.sin(a), 0.1 * np.sin(5 * a)])])
    fan_f = np.array([[0, 1 + i, 1 + (i + 1) % 70] for i in range(70)])
    stl_p, stl_f = soup_p[soup_f.reshape(-1)], np.arange(soup_f.size).reshape(-1, 3)  # no vertex shared, as in STL
    for p, f in ((soup_p, soup_f), (grid_p, grid_f), (fan_p, fan_f), (CUBE_P, CUBE_F), (stl_p, stl_f)):
        for degrees in (0.0, 10.0, 40.0, 120.0, 180.0):
            got = crease_normals(p, f, crease_degrees=degrees)
            want = _by_definition(p, f, degrees)
            for g, w in zip(got, want):
                assert g.shape == w.shape and np.array_equal(g, w), degrees


def test_no_faces_give_empty_arrays():
    normals, faces, source = crease_normals(CUBE_P, np.zeros((0, 3), dtype=np.int64))
    assert normals.shape == (0, 3) and faces.shape == (0, 3) and source.shape == (0,)
