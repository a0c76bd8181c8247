"""Crease normals and tangents give the very bits the straightforward whole-mesh passes give.

The library computes them in blocks of triangles and one corner partner at a time (bounded
temporary memory on million-triangle models); the references below are the plain versions, every
corner pair and every triangle at once. Equal arrays, not close ones: the pictures of loaded models
must not change by a bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from shaderlab.geometry import _tangents, crease_normals, generate_tangents, sphere, torus, vertex_normals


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


def _reference_sums(p, uv, idx):
    """What generate_tangents sums per vertex, every triangle at once (its code before blocks)."""
    p0, p1, p2 = p[idx[:, 0]], p[idx[:, 1]], p[idx[:, 2]]
    t, b, usable = _tangents._triangle_directions(p0, p1, p2, uv[idx[:, 0]], uv[idx[:, 1]], uv[idx[:, 2]])
    angles = np.empty(idx.shape)
    for corner in range(3):
        e = p[idx[:, (corner + 1) % 3]] - p[idx[:, corner]]
        g = p[idx[:, (corner + 2) % 3]] - p[idx[:, corner]]
        angles[:, corner] = np.arctan2(np.linalg.norm(np.cross(e, g), axis=1), np.einsum("ij,ij->i", e, g))
    weights = angles * usable[:, None]

    def accumulate(per_triangle):
        contrib = (per_triangle[:, None, :] * weights[:, :, None]).reshape(-1, 3)
        return np.stack([np.bincount(idx.ravel(), contrib[:, k], minlength=len(p)) for k in range(3)], axis=1)

    return accumulate(t), accumulate(b), np.bincount(idx.ravel(), weights.ravel(), minlength=len(p))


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
