"""Crease normals and tangents give the very bits the straightforward whole-mesh passes give.

The library computes them in blocks of triangles and one corner partner at a time (bounded
temporary memory on million-triangle models); the references below are the plain versions, every
corner pair and every triangle at once. Equal arrays, not close ones: the pictures of loaded models
must not change by a bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab.geometry import (
    _tangents,
    crease_normals,
    generate_tangents,
    orthonormal_basis,
    sphere,
    torus,
    vertex_normals,
)


def _reference_creases(p, f, crease_degrees=40.0):
    p, f = np.asarray(p, dtype=np.float64), np.asarray(f, dtype=np.intp)
    cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    length = np.linalg.norm(cross, axis=1)
    unit = np.where(length[:, None] > 0.0, cross / np.where(length > 0.0, length, 1.0)[:, None], 0.0)
    corner_vertex, corner_face = f.reshape(-1), np.repeat(np.arange(len(f)), 3)
    order = np.argsort(corner_vertex, kind="stable")
    grouped = corner_vertex[order]
    starts = np.flatnonzero(np.r_[True, grouped[1:] != grouped[:-1]])
    sizes = np.diff(np.r_[starts, len(grouped)])
    size_of, start_of = np.repeat(sizes, sizes), np.repeat(starts, sizes)
    a = np.repeat(np.arange(len(grouped)), size_of)  # every ordered pair of corners at one vertex
    b = start_of[a] + (np.arange(len(a)) - np.repeat(np.cumsum(size_of) - size_of, size_of))
    fa, fb = corner_face[order[a]], corner_face[order[b]]
    near = (unit[fa] * unit[fb]).sum(axis=1) >= np.cos(np.radians(crease_degrees))
    normals = np.zeros((len(corner_vertex), 3))
    np.add.at(normals, order[a[near]], cross[fb[near]])
    norm = np.linalg.norm(normals, axis=1)
    fallback = np.where(np.linalg.norm(unit[corner_face], axis=1)[:, None] > 0.0, unit[corner_face], (0.0, 0.0, 1.0))
    normals = np.where(norm[:, None] > 0.0, normals / np.where(norm > 0.0, norm, 1.0)[:, None], fallback)
    key = np.column_stack([corner_vertex, np.round(normals * 1e6).astype(np.int64)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return normals[first], inverse.reshape(-1, 3).astype(np.intp), corner_vertex[first]


def _dot(a, b):
    """Row-wise dot products of (M, 3) arrays as einsum("ij,ij->i") makes them on x86: from a +0
    start, adding x, z, then y (so a zero product is never -0). Written out, so the reference does
    not depend on how another CPU's SIMD path for einsum orders its additions."""
    return 0.0 + a[:, 0] * b[:, 0] + a[:, 2] * b[:, 2] + a[:, 1] * b[:, 1]


def _reference_sums(p, uv, idx):
    """What generate_tangents sums per vertex, every triangle at once, in the plain (M, 3) formulas
    (np.cross, np.linalg.norm, a row-wise dot) rather than the library's columns and blocks."""
    p0, p1, p2 = p[idx[:, 0]], p[idx[:, 1]], p[idx[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = uv[idx[:, 1]] - uv[idx[:, 0]], uv[idx[:, 2]] - uv[idx[:, 0]]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    usable = np.abs(det) > 1e-7 * (np.linalg.norm(d1, axis=1) * np.linalg.norm(d2, axis=1))
    sgn = np.sign(det)[:, None]
    t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * sgn
    b = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * sgn
    t_len, b_len = np.linalg.norm(t, axis=1), np.linalg.norm(b, axis=1)
    usable &= (t_len > 0.0) & (b_len > 0.0)
    t = np.where(usable[:, None], t / np.where(t_len > 0.0, t_len, 1.0)[:, None], 0.0)
    b = np.where(usable[:, None], b / np.where(b_len > 0.0, b_len, 1.0)[:, None], 0.0)
    weights = _reference_angles(p, idx) * usable[:, None]
    return _accumulate(idx, t, weights, len(p)), _accumulate(idx, b, weights, len(p)), \
        np.bincount(idx.ravel(), weights.ravel(), minlength=len(p))


def _reference_angles(p, idx):
    angles = np.empty(idx.shape)
    for corner in range(3):
        e = p[idx[:, (corner + 1) % 3]] - p[idx[:, corner]]
        g = p[idx[:, (corner + 2) % 3]] - p[idx[:, corner]]
        angles[:, corner] = np.arctan2(np.linalg.norm(np.cross(e, g), axis=1), _dot(e, g))
    return angles


def _accumulate(idx, per_triangle, weights, count):
    contrib = (per_triangle[:, None, :] * weights[:, :, None]).reshape(-1, 3)
    return np.stack([np.bincount(idx.ravel(), contrib[:, k], minlength=count) for k in range(3)], axis=1)


def _unit(n):
    length = np.linalg.norm(n, axis=1)
    return np.where(length[:, None] > 1e-12, n / np.where(length > 1e-12, length, 1.0)[:, None], (0.0, 0.0, 1.0))


def _reference_vertex_normals(p, idx):
    face = np.cross(p[idx[:, 1]] - p[idx[:, 0]], p[idx[:, 2]] - p[idx[:, 0]])
    length = np.linalg.norm(face, axis=1)
    face = np.where(length[:, None] > 0.0, face / np.where(length > 0.0, length, 1.0)[:, None], 0.0)
    return _unit(_accumulate(idx, face, _reference_angles(p, idx), len(p)))


def _reference_tangents(p, n, uv, idx):
    """generate_tangents over the whole mesh at once, in (N, 3) formulas."""
    n = _unit(n)
    t_sum, b_sum, w_sum = _reference_sums(p, uv, idx)
    t = t_sum - n * _dot(n, t_sum)[:, None]
    b_perp = b_sum - n * _dot(n, b_sum)[:, None]
    t_len, b_len = np.linalg.norm(t, axis=1), np.linalg.norm(b_perp, axis=1)
    w_sum = np.maximum(w_sum, 1e-300)
    good_t = t_len > 1e-6 * w_sum
    from_b = ~good_t & (b_len > 1e-6 * w_sum)
    t[good_t] /= t_len[good_t, None]
    t[from_b] = np.cross(b_perp[from_b] / b_len[from_b, None], n[from_b])
    rest = ~(good_t | from_b)
    t[rest] = orthonormal_basis(n[rest])[0]
    cross = np.cross(n, t)
    sign = np.where(_dot(cross, b_sum) < 0.0, -1.0, 1.0)
    return t.astype(np.float32), (sign[:, None] * cross).astype(np.float32)


def _meshes():
    rng = np.random.default_rng(12)
    out = []
    for trial in range(6):
        nv, nf = int(rng.integers(3, 400)), int(rng.integers(1, 3000))
        p = rng.normal(size=(nv, 3))
        out.append((np.round(p) if trial % 2 else p, rng.integers(0, nv, size=(nf, 3)),
                    np.round(rng.normal(size=(nv, 2))) if trial % 3 == 0 else rng.normal(size=(nv, 2))))
    for mesh in (sphere(1.0, 40, 20), torus()):
        out.append((mesh.positions, mesh.indices.astype(np.int64), mesh.texcoords[:, :2]))
    return out


@pytest.mark.parametrize("case", range(len(_meshes())))
def test_crease_normals_equal_the_all_pairs_pass(case):
    p, f, _ = _meshes()[case]
    for got, want in zip(crease_normals(p, f), _reference_creases(p, f)):
        assert got.dtype == want.dtype and np.array_equal(got, want)


@pytest.mark.parametrize("case", range(len(_meshes())))
def test_tangent_sums_equal_the_whole_mesh_pass(case, monkeypatch):
    p, f, uv = _meshes()[case]
    p, idx, uv = np.asarray(p, dtype=np.float64), f.astype(np.intp), np.asarray(uv, dtype=np.float64)
    monkeypatch.setattr(_tangents, "_BLOCK", 97)  # many blocks, the last one short
    for got, want in zip(_tangents._angle_weighted_sums(p, uv, idx), _reference_sums(p, uv, idx)):
        assert np.array_equal(got, want)
    # And the whole of it does not depend on the block size.
    n = vertex_normals(p, f)
    small = generate_tangents(p, n, uv, f)
    monkeypatch.setattr(_tangents, "_BLOCK", 1 << 14)
    assert all(np.array_equal(a, b) for a, b in zip(small, generate_tangents(p, n, uv, f)))
    assert np.array_equal(n, vertex_normals(p, f))


def _bits(a):
    return a.dtype.str, a.shape, a.tobytes()  # equal bits: -0.0 is not 0.0 here


def _tricky_meshes():
    """Meshes that reach every branch: coincident corners and zero-length edges (on a grid of
    whole numbers), flat and collinear triangles, zero normals, UVs that are mirrored, collinear
    or all zero, normals along dp/du."""
    rng = np.random.default_rng(31)
    out = []
    for trial in range(16):
        nv, nf = int(rng.integers(3, 80)), int(rng.integers(1, 600))
        p = rng.normal(size=(nv, 3))
        p = (np.round(p), np.round(p * 2) / 2, p * [1, 1, 0], np.where(rng.random(p.shape) < 0.3, -0.0, p))[trial % 4]
        uv = rng.normal(size=(nv, 2))
        if trial % 3 == 0:
            uv = np.round(uv)
        if trial % 5 == 1:
            uv[:, 0] = -uv[:, 1]  # all collinear
        if trial % 7 == 2:
            uv[:] = 0.0
        uv[: nv // 2, 0] *= -1.0  # mirrored half
        idx = rng.integers(0, nv, size=(nf, 3))
        n = rng.normal(size=(nv, 3)) if trial % 2 else _reference_vertex_normals(p, idx)
        n[rng.random(nv) < 0.2] = 0.0
        if trial % 8 == 3:
            n[:] = (1.0, 0.0, 0.0)
        out.append((p, n, uv, idx))
    return out


@pytest.mark.parametrize("case", range(len(_tricky_meshes())))
def test_tangents_and_vertex_normals_have_the_bits_of_the_plain_formulas(case, monkeypatch):
    p, n, uv, idx = _tricky_meshes()[case]
    monkeypatch.setattr(_tangents, "_BLOCK", 1 + 37 * case)
    assert _bits(vertex_normals(p, idx)) == _bits(_reference_vertex_normals(p, idx))
    for got, want in zip(_tangents._angle_weighted_sums(p, uv, idx), _reference_sums(p, uv, idx)):
        assert _bits(got) == _bits(want)
    for got, want in zip(generate_tangents(p, n, uv, idx), _reference_tangents(p, n, uv, idx)):
        assert _bits(got) == _bits(want)
