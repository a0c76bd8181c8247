"""Vertex normals for meshes that come without them, keeping sharp edges sharp.

A model file without normals (STL always, often PLY and OBJ) shares each position between faces
that meet at any angle. Averaging their normals turns a cube into a blob; flat normals would facet
a sphere. So, as modelling tools do, faces meeting at less than a crease angle are smoothed
together and the rest split: each corner's normal averages only the faces around its vertex that
are within the angle of its own face, and corners with the same vertex and normal are welded back.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["CREASE_DEGREES", "crease_normals"]

CREASE_DEGREES = 40.0


def crease_normals(
    positions: NDArray[np.floating], indices: NDArray[np.integer], crease_degrees: float = CREASE_DEGREES
) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.intp]]:
    """Split vertices along edges sharper than ``crease_degrees``.

    ``positions`` (N, 3), ``indices`` (M, 3) counter-clockwise. Returns ``(normals, indices,
    source)``: unit normals of the new vertices (K, 3), the faces re-indexed into them (M, 3), and
    for each new vertex the old vertex it copies (K,), so any per-vertex array ``a`` becomes
    ``a[source]``. Each face's contribution is weighted by its area; a face without area adds
    nothing, and a vertex left with no normal gets its face's, else +z.
    """
    p = np.asarray(positions, dtype=np.float64)
    f = np.asarray(indices, dtype=np.intp)
    cross = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])  # length = 2 * area
    length = np.linalg.norm(cross, axis=1)
    unit = np.where(length[:, None] > 0.0, cross / np.where(length > 0.0, length, 1.0)[:, None], 0.0)

    corner_vertex = f.reshape(-1)
    corner_face = np.repeat(np.arange(len(f)), 3)
    # Every ordered pair of corners at the same vertex, by grouping the corners by vertex.
    order = np.argsort(corner_vertex, kind="stable")
    grouped = corner_vertex[order]
    starts = np.flatnonzero(np.r_[True, grouped[1:] != grouped[:-1]])
    sizes = np.diff(np.r_[starts, len(grouped)])
    size_of = np.repeat(sizes, sizes)
    start_of = np.repeat(starts, sizes)
    a = np.repeat(np.arange(len(grouped)), size_of)  # position in `order` of the corner
    b = start_of[a] + (np.arange(len(a)) - np.repeat(np.cumsum(size_of) - size_of, size_of))
    fa, fb = corner_face[order[a]], corner_face[order[b]]
    near = (unit[fa] * unit[fb]).sum(axis=1) >= np.cos(np.radians(crease_degrees))
    normals = np.zeros((len(corner_vertex), 3))
    np.add.at(normals, order[a[near]], cross[fb[near]])
    norm = np.linalg.norm(normals, axis=1)
    fallback = np.where(np.linalg.norm(unit[corner_face], axis=1)[:, None] > 0.0, unit[corner_face], (0.0, 0.0, 1.0))
    normals = np.where(norm[:, None] > 0.0, normals / np.where(norm > 0.0, norm, 1.0)[:, None], fallback)

    # Weld corners of one vertex whose normals agree (to 1e-6), so smooth regions stay shared.
    key = np.column_stack([corner_vertex, np.round(normals * 1e6).astype(np.int64)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return normals[first], inverse.reshape(-1, 3).astype(np.intp), corner_vertex[first]
