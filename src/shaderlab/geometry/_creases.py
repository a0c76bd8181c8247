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
    nothing, and a vertex left with no normal gets its face's, else +z. New vertices are numbered
    by old vertex, then by rounded normal; a welded vertex keeps the normal of its first corner.
    """
    p = np.asarray(positions, dtype=np.float64)
    f = np.asarray(indices, dtype=np.intp)
    if not len(f):
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.intp), np.zeros(0, dtype=np.intp)
    cross, unit = _face_normals(p, f)  # (3, M) each, one row per axis: cross's length = 2 * area
    corner_vertex = f.reshape(-1)
    order, group_vertex, starts, sizes = _corners_by_vertex(corner_vertex)
    cos_crease = float(np.cos(np.radians(crease_degrees)))
    finite = bool(np.isfinite(cross).all())

    # Vertices with the same number k of corners are taken together, a block at a time, as dense
    # (k, groups) arrays, row j holding the j-th corner of each: the j-th partner of every corner in
    # one step, memory bounded; the same block then welds each vertex's corners whose rounded normals
    # agree.
    distinct = np.zeros(len(starts), dtype=np.intp)  # new vertices per old one
    rank_of = np.empty(len(order), dtype=np.intp)  # per corner (in `order`): which of its vertex's new ones
    run_groups, run_ranks, run_normals = [], [], []
    for k in np.unique(sizes).tolist():
        rows_k = np.flatnonzero(sizes == k)
        step = max(1, _BLOCK_CORNERS // k)
        for begin in range(0, len(rows_k), step):
            rows = rows_k[begin:begin + step]
            at = starts[rows] + np.arange(k)[:, None]  # (k, groups) positions in `order`
            faces = order[at] // 3
            u = [axis[faces] for axis in unit]
            normals = _unit_or_own(_partner_sums(u, [axis[faces] for axis in cross], cos_crease, finite), u)
            if k == 1:  # one corner (every vertex of an STL): one new vertex, nothing to weld
                rank_of[at] = 0
                distinct[rows] = 1
                run_groups.append(rows)
                run_ranks.append(np.zeros(len(rows), dtype=np.intp))
                run_normals.append(np.stack([n[0] for n in normals], axis=1))
                continue
            rank, first, distinct[rows] = _weld(np.ascontiguousarray(_packed(normals).T))
            rank_of[at] = rank.T
            row, col = np.divmod(first, k)  # in (groups, k), as _weld gives them
            run_groups.append(rows[row])
            run_ranks.append(rank.ravel()[first])
            at_run = col * len(rows) + row
            run_normals.append(np.stack([n.ravel()[at_run] for n in normals], axis=1))

    base = np.cumsum(distinct) - distinct  # number of the first new vertex of each old one
    new_index = np.empty(len(order), dtype=np.intp)
    new_index[order] = np.repeat(base, sizes) + rank_of
    number = base[np.concatenate(run_groups)] + np.concatenate(run_ranks)
    out = np.concatenate(run_normals)
    if not (number[1:] > number[:-1]).all():  # blocks of several sizes came out interleaved
        out[number] = out.copy()
    return out, new_index.reshape(-1, 3), np.repeat(group_vertex, distinct)


def _face_normals(p: NDArray[np.float64], f: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per face, the cross product of its edges (3, M) and that over its length, or 0 without area."""
    by_axis, corners = np.ascontiguousarray(p.T), np.ascontiguousarray(f.T)  # gathers of plain columns
    e1 = [axis[corners[1]] - axis[corners[0]] for axis in by_axis]
    e2 = [axis[corners[2]] - axis[corners[0]] for axis in by_axis]
    cross = np.empty((3, len(f)))
    for a, (b, c) in enumerate(((1, 2), (2, 0), (0, 1))):  # as np.cross: e1[b] * e2[c] - e1[c] * e2[b]
        np.multiply(e1[b], e2[c], out=cross[a])
        cross[a] -= e1[c] * e2[b]
    del e1, e2
    length = np.sqrt(_squared_length(list(cross)))
    has_area = length > 0.0
    unit = np.zeros_like(cross)
    if has_area.all():
        np.divide(cross, length, out=unit)
    else:
        safe = np.where(has_area, length, 1.0)
        for a in range(3):
            np.divide(cross[a], safe, out=unit[a], where=has_area)
    return cross, unit


def _corners_by_vertex(
    corner_vertex: NDArray[np.intp],
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """The corners grouped by vertex, in corner order within each: ``order`` (positions of the
    corners, grouped), each group's vertex, its start in ``order`` and its size."""
    n = len(corner_vertex)
    bits = max(1, (n - 1).bit_length())
    low, high = int(corner_vertex.min()), int(corner_vertex.max())
    if -(1 << (62 - bits)) <= low and high < (1 << (62 - bits)):
        # A stable sort by vertex as one plain sort of (vertex, corner) keys: several times quicker.
        key = (corner_vertex << bits) | np.arange(n)
        key.sort()
        order = key & ((1 << bits) - 1)
        grouped = key >> bits
        del key
    else:
        order = np.argsort(corner_vertex, kind="stable")
        grouped = corner_vertex[order]
    starts = np.flatnonzero(np.r_[True, grouped[1:] != grouped[:-1]])
    sizes = np.diff(np.r_[starts, n])
    return order, grouped[starts], starts, sizes


def _partner_sums(
    u: list[NDArray[np.float64]], c: list[NDArray[np.float64]], cos_crease: float, finite: bool
) -> list[NDArray[np.float64]]:
    """Per corner (column: a vertex, row j: its j-th corner; per axis), the sum of the cross products
    ``c`` of the faces in its column whose unit normals ``u`` lie within the crease angle of its own,
    in row order. Dot products and sums add as ``(u * v).sum(axis=-1)`` does, so the bits are the
    same; a partner across the crease adds 0.0, which changes no sum (none holds -0.0)."""
    acc = [np.zeros_like(c[0]) for _ in range(3)]
    dot, near, term = np.empty_like(acc[0]), np.empty_like(acc[0]), np.empty_like(acc[0])
    for j in range(len(c[0])):  # row j broadcast down the rows: contiguous, quick loops
        np.multiply(u[0], u[0][j], out=dot)
        dot += np.multiply(u[1], u[1][j], out=term)
        dot += np.multiply(u[2], u[2][j], out=term)
        np.greater_equal(dot, cos_crease, out=near)  # 1.0 or 0.0
        for a in range(3):
            # A finite term times 0.0 is +-0.0, which adds nothing, as the 0.0 of np.where does (at half
            # its cost); an infinite or NaN one would give NaN, so those take the where.
            acc[a] += np.multiply(near, c[a][j], out=term) if finite else np.where(near > 0.0, c[a][j], 0.0)
    return acc


def _weld(packed: NDArray[np.int64]) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
    """For (groups, k) packed normals: each corner's rank among its row's distinct values (the
    number of its new vertex within the row); the flat positions of the first corner of each
    distinct value, in (row, value) order (that corner's normal is the new vertex's); and the
    number of distinct values in each row."""
    g, k = packed.shape
    by_value = np.argsort(packed, axis=1, kind="stable")  # equal values keep the corners' order
    by_value += (np.arange(g) * k)[:, None]
    value = packed.ravel()[by_value]
    starts_run = np.ones((g, k), dtype=bool)
    np.not_equal(value[:, 1:], value[:, :-1], out=starts_run[:, 1:])
    sorted_rank = np.zeros((g, k), dtype=np.intp)
    for j in range(1, k):
        np.add(sorted_rank[:, j - 1], starts_run[:, j], out=sorted_rank[:, j])
    rank = np.empty(g * k, dtype=np.intp)
    rank[by_value.ravel()] = sorted_rank.ravel()
    return rank.reshape(g, k), by_value.ravel()[np.flatnonzero(starts_run)], sorted_rank[:, -1] + 1


def _squared_length(v: list[NDArray[np.float64]]) -> NDArray[np.float64]:
    out = v[0] * v[0]
    out += v[1] * v[1]
    out += v[2] * v[2]
    return out


def _unit_or_own(acc: list[NDArray[np.float64]], own: list[NDArray[np.float64]]) -> list[NDArray[np.float64]]:
    """``acc`` over its length; where it has none, the corner's own face normal, else +z."""
    norm = np.sqrt(_squared_length(acc))
    some = norm > 0.0
    if some.all():  # nearly always: only a corner whose faces all lack area has no normal
        for axis in acc:
            axis /= norm
        return acc
    safe = np.where(some, norm, 1.0)
    own_ok = _squared_length(own) > 0.0  # the length of a unit (or zero) vector is > 0 when its square is
    out = []
    for a, z in enumerate((0.0, 0.0, 1.0)):
        fallback = np.where(own_ok, own[a], z)
        out.append(np.where(some, acc[a] / safe, fallback))
    return out


def _packed(normals: list[NDArray[np.float64]]) -> NDArray[np.int64]:
    """Unit normals rounded to 1e-6, packed into one int64 per normal that orders as the three
    rounded components would."""
    r = [np.round(n * 1e6).astype(np.int64) + _OFFSET for n in normals]
    return (r[0] * _SPAN + r[1]) * _SPAN + r[2]


# Corners per block of the partner sums: temporaries that stay in the CPU's caches.
_BLOCK_CORNERS = 1 << 14
# Rounded unit-normal components lie in -1e6..1e6: shifted by _OFFSET into 0.._SPAN - 1, three pack
# into one int64 (2000001 ** 3 < 2 ** 63) that sorts as the three columns would.
_OFFSET = 1_000_000
_SPAN = 2 * _OFFSET + 1
