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
    # Group the corners by vertex. Each corner's normal sums the (area-weighted) normals of the faces
    # at its vertex that lie within the crease angle of its own, in the corners' order: the j-th
    # partner of every corner is handled in one step, so memory stays proportional to the corners
    # (not to the ~6x as many corner pairs) and each sum adds its terms in the same order as ever.
    order = np.argsort(corner_vertex, kind="stable")
    grouped = corner_vertex[order]
    starts = np.flatnonzero(np.r_[True, grouped[1:] != grouped[:-1]])
    sizes = np.diff(np.r_[starts, len(grouped)])
    size_of = np.repeat(sizes, sizes)  # for each corner in `order`: how many corners share its vertex
    start_of = np.repeat(starts, sizes)  # ... and where they begin in `order`
    face_of = corner_face[order]
    unit_of, cross_of = unit[face_of], cross[face_of]
    by_size = np.argsort(-size_of, kind="stable")  # corners with at least j + 1 partners come first
    partners_at_least = np.searchsorted(-size_of[by_size], -np.arange(1, int(sizes.max(initial=0)) + 1), side="right")
    cos_crease = np.cos(np.radians(crease_degrees))
    summed = np.zeros((len(corner_vertex), 3))
    for j, count in enumerate(partners_at_least):
        mine = by_size[:count]
        other = start_of[mine] + j
        near = (unit_of[mine] * unit_of[other]).sum(axis=1) >= cos_crease
        summed[mine[near]] += cross_of[other[near]]
    del unit_of, cross_of, face_of, size_of, start_of, by_size, grouped
    normals = np.empty_like(summed)
    normals[order] = summed
    del summed, order
    norm = np.linalg.norm(normals, axis=1)
    own = unit[corner_face]
    fallback = np.where(np.linalg.norm(own, axis=1)[:, None] > 0.0, own, (0.0, 0.0, 1.0))
    del own
    normals = np.where(norm[:, None] > 0.0, normals / np.where(norm > 0.0, norm, 1.0)[:, None], fallback)

    # Weld corners of one vertex whose normals agree (to 1e-6), so smooth regions stay shared: the
    # rows (vertex, rounded normal) in sorted order, the first corner of each distinct row kept.
    rounded = np.round(normals * 1e6).astype(np.int64) + _OFFSET
    packed = (rounded[:, 0] * _SPAN + rounded[:, 1]) * _SPAN + rounded[:, 2]  # orders as the three columns do
    perm = np.lexsort((packed, corner_vertex))
    sorted_vertex, sorted_packed = corner_vertex[perm], packed[perm]
    new = np.r_[True, (sorted_vertex[1:] != sorted_vertex[:-1]) | (sorted_packed[1:] != sorted_packed[:-1])]
    first = perm[new]
    inverse = np.empty(len(perm), dtype=np.intp)
    inverse[perm] = np.cumsum(new) - 1
    return normals[first], inverse.reshape(-1, 3), corner_vertex[first]


# Rounded unit-normal components lie in -1e6..1e6: shifted by _OFFSET into 0.._SPAN - 1, three pack
# into one int64 (2000001 ** 3 < 2 ** 63) that sorts as the three columns would.
_OFFSET = 1_000_000
_SPAN = 2 * _OFFSET + 1
