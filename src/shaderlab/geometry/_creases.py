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
    # at its vertex that lie within the crease angle of its own, in the corners' order. Vertices with
    # the same number k of corners are taken together, a block at a time, as dense (groups, k)
    # arrays: the j-th partner of every corner in one step. Memory stays bounded (not ~6x the
    # corners, as every pair at once was), and each sum adds its terms in the same order as ever
    # (adding 0.0 for a partner across a crease changes no sum: it never holds -0.0).
    order = np.argsort(corner_vertex, kind="stable")
    grouped = corner_vertex[order]
    starts = np.flatnonzero(np.r_[True, grouped[1:] != grouped[:-1]])
    sizes = np.diff(np.r_[starts, len(grouped)])
    del grouped
    face_of = corner_face[order]
    cos_crease = np.cos(np.radians(crease_degrees))
    summed = np.empty((len(corner_vertex), 3))
    for k in np.unique(sizes).tolist():
        group_starts = starts[sizes == k]
        step = max(1, _BLOCK_CORNERS // k)
        for begin in range(0, len(group_starts), step):
            at = group_starts[begin:begin + step, None] + np.arange(k)  # (groups, k) positions in `order`
            faces = face_of[at]
            u, c = unit[faces], cross[faces]  # (groups, k, 3)
            acc = np.zeros_like(c)
            for j in range(k):
                near = (u * u[:, j:j + 1, :]).sum(axis=2) >= cos_crease
                acc += np.where(near[:, :, None], c[:, j:j + 1, :], 0.0)
            summed[at] = acc
    del face_of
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


# Corners per block of the partner sums: a few MiB of temporaries.
_BLOCK_CORNERS = 1 << 15
# Rounded unit-normal components lie in -1e6..1e6: shifted by _OFFSET into 0.._SPAN - 1, three pack
# into one int64 (2000001 ** 3 < 2 ** 63) that sorts as the three columns would.
_OFFSET = 1_000_000
_SPAN = 2 * _OFFSET + 1
