"""Tangent generation from texture coordinates: known answers on planes, a cube, mirrored UVs,
the analytic frames of the parametric shapes, and degenerate input that must never give NaN."""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab import geometry
from shaderlab.errors import GeometryError


def plane(u_dir=(1.0, 0.0, 0.0), v_dir=(0.0, 1.0, 0.0), *, mirror_u: bool = False, splits: int = 3):
    """A unit grid in the plane spanned by u_dir, v_dir, normal u_dir x v_dir, texcoords (i/n, j/n)."""
    n = splits + 1
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    u, v = (i / n).ravel(), (j / n).ravel()
    a, b = np.asarray(u_dir, dtype=np.float64), np.asarray(v_dir, dtype=np.float64)
    positions = u[:, None] * a + v[:, None] * b
    normals = np.tile(np.cross(a, b), (len(u), 1))
    tex_u = 1.0 - u if mirror_u else u
    texcoords = np.stack([tex_u, v, np.zeros_like(u)], axis=1)
    quads = [(r * (n + 1) + c, r * (n + 1) + c + 1, (r + 1) * (n + 1) + c + 1, (r + 1) * (n + 1) + c)
             for r in range(n) for c in range(n)]
    indices = np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))], dtype=np.uint32)
    return positions, normals, texcoords, indices


def assert_frames_orthonormal(t, b, n):
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    assert np.isfinite(t).all() and np.isfinite(b).all()
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(b, axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(np.einsum("ij,ij->i", t, n), 0.0, atol=1e-6)
    np.testing.assert_allclose(np.einsum("ij,ij->i", b, n), 0.0, atol=1e-6)
    np.testing.assert_allclose(np.einsum("ij,ij->i", t, b), 0.0, atol=1e-6)


def test_plane_with_u_along_x_gives_tangent_x_binormal_y():
    p, n, uv, idx = plane()
    t, b = geometry.generate_tangents(p, n, uv, idx)
    assert t.dtype == np.float32 and t.shape == p.shape
    np.testing.assert_allclose(t, np.tile([1.0, 0.0, 0.0], (len(p), 1)), atol=1e-6)
    np.testing.assert_allclose(b, np.tile([0.0, 1.0, 0.0], (len(p), 1)), atol=1e-6)
    # Right-handed, as the parametric shapes: normal = tangent x binormal.
    np.testing.assert_allclose(np.cross(t, b), n, atol=1e-6)


def test_plane_in_another_orientation_follows_its_uv_directions():
    u_dir, v_dir = (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)  # a wall facing +x
    p, n, uv, idx = plane(u_dir, v_dir)
    t, b = geometry.generate_tangents(p, n, uv, idx)
    np.testing.assert_allclose(t, np.tile(u_dir, (len(p), 1)), atol=1e-6)
    np.testing.assert_allclose(b, np.tile(v_dir, (len(p), 1)), atol=1e-6)


def test_mirrored_uvs_keep_their_handedness():
    # u grows towards -x: dp/du is -x, dp/dv still +y. The frame is left-handed here, and the
    # binormal must still point where v grows (not flipped to make cross(t, b) = n).
    p, n, uv, idx = plane(mirror_u=True)
    t, b = geometry.generate_tangents(p, n, uv, idx)
    np.testing.assert_allclose(t, np.tile([-1.0, 0.0, 0.0], (len(p), 1)), atol=1e-6)
    np.testing.assert_allclose(b, np.tile([0.0, 1.0, 0.0], (len(p), 1)), atol=1e-6)
    np.testing.assert_allclose(np.cross(t, b), -n, atol=1e-6)


def test_mirrored_half_beside_normal_half_each_keep_their_own_sign():
    # A seam as a modeller makes one: the two halves have their own vertices.
    left = plane()
    right = plane(mirror_u=True)
    p = np.concatenate([left[0], right[0] + [1.0, 0.0, 0.0]])
    n = np.concatenate([left[1], right[1]])
    uv = np.concatenate([left[2], right[2]])
    idx = np.concatenate([left[3], right[3] + len(left[0])]).astype(np.uint32)
    t, b = geometry.generate_tangents(p, n, uv, idx)
    half = len(left[0])
    np.testing.assert_allclose(t[:half], np.tile([1.0, 0.0, 0.0], (half, 1)), atol=1e-6)
    np.testing.assert_allclose(t[half:], np.tile([-1.0, 0.0, 0.0], (half, 1)), atol=1e-6)
    np.testing.assert_allclose(b, np.tile([0.0, 1.0, 0.0], (len(p), 1)), atol=1e-6)


def cube():
    """Six faces with their own vertices; on each, u and v run along known edges."""
    faces = [  # normal, u direction, v direction
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    p, n, uv, idx, expect_t, expect_b = [], [], [], [], [], []
    for normal, u, v in faces:
        normal, u, v = (np.asarray(x, dtype=np.float64) for x in (normal, u, v))
        base = len(p)
        for a, c in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p.append(normal + (2 * a - 1) * u + (2 * c - 1) * v)
            n.append(normal)
            uv.append((a, c, 0.0))
            expect_t.append(u)
            expect_b.append(v)
        idx += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return tuple(np.asarray(x) for x in (p, n, uv, idx, expect_t, expect_b))


def test_cube_faces_get_the_directions_their_uvs_run_in():
    p, n, uv, idx, expect_t, expect_b = cube()
    t, b = geometry.generate_tangents(p, n, uv, idx.astype(np.uint32))
    np.testing.assert_allclose(t, expect_t, atol=1e-6)
    np.testing.assert_allclose(b, expect_b, atol=1e-6)
    assert_frames_orthonormal(t, b, n)


def test_shared_cube_corners_with_smooth_normals_are_orthonormalised():
    # Eight shared corners with averaged normals: T is projected off the normal (Gram-Schmidt).
    p, n, uv, idx, _, _ = cube()
    corners, inverse = np.unique(np.rint(p).astype(int), axis=0, return_inverse=True)
    smooth = corners / np.linalg.norm(corners, axis=1, keepdims=True)
    uv_corner = np.zeros((len(corners), 3))
    uv_corner[inverse.ravel(), :2] = uv[:, :2]  # whatever UV the last face gave: still a valid test mesh
    t, b = geometry.generate_tangents(corners.astype(float), smooth, uv_corner, inverse.ravel()[idx])
    assert_frames_orthonormal(t, b, smooth)


@pytest.mark.parametrize("shape", ["sphere", "torus"])
def test_matches_the_analytic_frames_of_the_parametric_shapes(shape):
    mesh = geometry.sphere(1.0, 63, 31) if shape == "sphere" else geometry.torus(1.0, 0.3, 63, 31)
    t, b = geometry.generate_tangents(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    u, v = mesh.texcoords[:, 0], mesh.texcoords[:, 1]
    # Away from seams (one-sided there) and poles, the discrete derivative matches dp/du, dp/dv.
    inner = (u > 1e-3) & (u < 1 - 1e-3) & (v > 0.05) & (v < 0.95)
    np.testing.assert_allclose(t[inner], mesh.tangents[inner], atol=1e-5)
    np.testing.assert_allclose(b[inner], mesh.binormals[inner], atol=1e-5)
    # On a seam the one-sided estimate is off by at most half a segment's angle.
    assert np.abs(t - mesh.tangents).max() < np.pi / 64 + 1e-3
    assert_frames_orthonormal(t, b, mesh.normals)


def test_contributions_are_weighted_by_corner_angle_not_area():
    # Vertex 0 has a right-angled triangle with u along +x, and a long sliver (50 times the area,
    # a 0.6 degree corner at vertex 0) whose UVs are rotated so its u runs along +y. Angle
    # weighting lets the right angle win; area weighting would let the sliver win.
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [100, 0, 0], [100, 1, 0]], dtype=float)
    uv = np.array([[0, 0], [1, 0], [0, 1], [0, -100], [1, -100]], dtype=float)
    n = np.tile([0.0, 0.0, 1.0], (len(p), 1))
    t, _ = geometry.generate_tangents(p, n, uv, np.array([[0, 1, 2], [0, 3, 4]]))
    assert t[0] @ np.array([1.0, 0.0, 0.0]) > 0.99


def test_degenerate_uvs_give_a_valid_frame_never_nan():
    p, n, uv, idx = plane()
    for bad_uv in (np.zeros_like(uv), np.stack([uv[:, 0], uv[:, 0], uv[:, 2]], axis=1)):  # a point, a line
        t, b = geometry.generate_tangents(p, n, bad_uv, idx)
        assert_frames_orthonormal(t, b, n)


def test_degenerate_geometry_and_unused_vertices_stay_finite():
    p = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [5, 5, 5]], dtype=float)  # collinear + unused
    n = np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1], [0, 0, 0]], dtype=float)  # one zero normal
    uv = np.array([[0, 0], [1, 0], [0, 1], [0, 0]], dtype=float)
    t, b = geometry.generate_tangents(p, n, uv, np.array([[0, 1, 2]]))
    assert np.isfinite(t).all() and np.isfinite(b).all()
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-6)


def test_tangent_along_the_normal_falls_back_to_the_binormal():
    p, n, uv, idx = plane()
    tilted = np.tile([1.0, 0.0, 0.0], (len(p), 1))  # the normal lies along dp/du
    t, b = geometry.generate_tangents(p, tilted, uv, idx)
    assert_frames_orthonormal(t, b, tilted)
    np.testing.assert_allclose(b, np.tile([0.0, 1.0, 0.0], (len(p), 1)), atol=1e-6)


def test_orthonormal_basis_is_right_handed_for_any_normal():
    rng = np.random.default_rng(5)
    n = rng.normal(size=(500, 3))
    n = np.concatenate([n, [[0, 0, 1], [0, 0, -1], [1, 0, 0], [0, -1, 0]]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t, b = geometry.orthonormal_basis(n)
    assert_frames_orthonormal(t, b, n)
    np.testing.assert_allclose(np.cross(t, b), n, atol=1e-9)


def test_vertex_normals_of_a_flat_grid_and_a_closed_cube():
    p, n, _, idx = plane()
    np.testing.assert_allclose(geometry.vertex_normals(p, idx), n, atol=1e-12)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    import itertools  # the 12 outward triangles of the cube through its convex hull faces

    tris = []
    for axis, sign in itertools.product(range(3), (-1, 1)):
        face = [i for i, c in enumerate(corners) if c[axis] == sign]
        a, b, c, d = sorted(face, key=lambda i: np.arctan2(*np.delete(corners[i], axis)[::-1]))
        tri = [(a, b, c), (a, c, d)]
        normal = np.cross(corners[b] - corners[a], corners[c] - corners[a])
        if normal[axis] * sign < 0:
            tri = [t[::-1] for t in tri]
        tris += tri
    normals = geometry.vertex_normals(corners, np.array(tris))
    np.testing.assert_allclose(normals, corners / np.sqrt(3.0), atol=1e-9)  # by symmetry: the diagonal


def test_bad_arrays_are_refused_with_their_shapes():
    p, n, uv, idx = plane()
    with pytest.raises(GeometryError, match=r"normals has 3 rows but positions has 25"):
        geometry.generate_tangents(p, n[:3], uv, idx)
    with pytest.raises(GeometryError, match=r"indices must lie in 0\.\.24"):
        geometry.generate_tangents(p, n, uv, idx + 100)
    with pytest.raises(GeometryError, match=r"NaN"):
        geometry.generate_tangents(p * np.nan, n, uv, idx)
