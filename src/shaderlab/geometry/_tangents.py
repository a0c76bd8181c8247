"""Tangent frames for meshes that come without them: from texture-coordinate derivatives.

Normal mapping needs, at every vertex, the model-space directions in which the texture's u and v
grow (the tangent and the binormal), so that a normal-map texel (x, y, z) can be read as
``x * tangent + y * binormal + z * normal``. Model files rarely store them, so they are derived
here from the triangles, as in Lengyel's method:

1. Per triangle, with edges ``e1 = p1 - p0``, ``e2 = p2 - p0`` and texcoord steps ``(du1, dv1)``,
   ``(du2, dv2)``, solve ``e1 = du1 T + dv1 B`` and ``e2 = du2 T + dv2 B`` for ``T = dp/du`` and
   ``B = dp/dv``. Only their directions are kept.
2. Per vertex, sum the unit ``T`` and ``B`` of the triangles around it, each weighted by the
   triangle's angle at that corner. Angle weighting, rather than area weighting, makes the result
   independent of how a surface happens to be split into triangles (a fan of thin triangles does
   not outvote one large one).
3. Gram-Schmidt against the vertex normal: ``t = normalize(T - n (n . T))``.
4. Keep the handedness: ``b = sign * cross(n, t)`` with ``sign = sign(dot(cross(n, t), B))``. For
   ordinary UVs sign is +1 (``n = t x b``, the frame of the parametric shapes); where the texture is
   mirrored it is -1, and the binormal still points where v grows.

A triangle whose texcoords have no area (all (0, 0), or on a line) says nothing about u and v and is
skipped. A vertex with no usable triangle, or whose tangent is parallel to its normal, gets some
orthonormal frame around its normal instead: never NaN.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shaderlab.errors import GeometryError

__all__ = ["generate_tangents", "orthonormal_basis", "vertex_normals"]

_F64 = NDArray[np.float64]
_Vec = tuple[_F64, ...]  # the x, y, z (or u, v) columns of K rows

# A texture-space triangle counts as degenerate when the sine of the angle between its two uv edges
# is below this: scale-free, so tiny triangles of a finely meshed model still count.
_UV_PARALLEL = 1e-7
# A summed direction shorter than this (relative to its unit contributions) has cancelled out.
_CANCELLED = 1e-6
# Triangles per block of the per-triangle steps: a few MiB of temporaries, in cache.
_BLOCK = 1 << 14


def generate_tangents(
    positions: NDArray[np.floating],
    normals: NDArray[np.floating],
    texcoords: NDArray[np.floating],
    indices: NDArray[np.integer],
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """Unit tangents and binormals per vertex, each (N, 3) float32, orthonormal to the normals.

    ``positions`` (N, 3) are in model space, ``normals`` (N, 3) need not be unit length,
    ``texcoords`` (N, 2) or (N, 3) give u, v in their first two columns, and ``indices`` (M, 3)
    lists the triangles. The tangent points where u grows (dp/du) and the binormal where v grows
    (dp/dv), projected onto the plane of the normal; ``binormal = sign * cross(normal, tangent)``
    with the sign taken from the UV orientation, so mirrored texture coordinates keep their
    handedness. Contributions are angle-weighted (see the module docstring). Vertices without a
    usable triangle get an arbitrary orthonormal frame from :func:`orthonormal_basis`.
    """
    # Per vertex, one coordinate column at a time (x, y, z as separate float64 arrays): the very
    # operations of the (N, 3) formulas (einsum, norm, cross), several times faster.
    pc = _input_columns(positions, "positions", 3)
    count = pc[0].shape[0]
    nc = _unit_columns(_input_columns(normals, "normals", 3, count=count))
    wc = _input_columns(texcoords, "texcoords", None, count=count)[:2]
    idx = np.asarray(indices)
    if idx.ndim != 2 or idx.shape[1] != 3 or not np.issubdtype(idx.dtype, np.integer):
        raise GeometryError(f"indices must be (M, 3) integers, got {idx.shape} {idx.dtype}")
    if idx.size and (int(idx.min()) < 0 or int(idx.max()) >= count):
        raise GeometryError(f"indices must lie in 0..{count - 1}, got {int(idx.min())}..{int(idx.max())}")
    idx = idx.astype(np.intp, copy=False)  # the caller's array, when it is one already

    sums = _sums_of_columns(pc, wc, idx)
    del pc, wc  # the per-vertex steps need none of them: less memory held at the peak
    ts, bs, weight_sum = (sums[0], sums[1], sums[2]), (sums[3], sums[4], sums[5]), sums[6]
    t = _sub(ts, _scaled(nc, _dot(nc, ts)))
    t_len = _length(t)
    b_perp = _sub(bs, _scaled(nc, _dot(nc, bs)))
    b_len = _length(b_perp)
    weight_sum = np.maximum(weight_sum, 1e-300)
    good_t = t_len > _CANCELLED * weight_sum
    # Where dp/du cancelled or lies along the normal but dp/dv is usable, t follows from b = n x t.
    from_b = ~good_t & (b_len > _CANCELLED * weight_sum)
    for k in range(3):
        np.divide(t[k], t_len, out=t[k], where=good_t)
    rest = np.flatnonzero(~good_t)
    if rest.size:  # rare: the (N, 3) formulas on those vertices only
        fixed = np.stack([x[rest] for x in t], axis=1)
        fb, fall = from_b[rest], ~from_b[rest]
        bp = np.stack([x[rest[fb]] for x in b_perp], axis=1)
        fixed[fb] = np.cross(bp / b_len[rest[fb], None], np.stack([x[rest[fb]] for x in nc], axis=1))
        if fall.any():
            fixed[fall] = orthonormal_basis(np.stack([x[rest[fall]] for x in nc], axis=1))[0]
        for k in range(3):
            t[k][rest] = fixed[:, k]

    cross = _cross(nc, t)
    sign = np.where(_dot(cross, bs) < 0.0, -1.0, 1.0)
    out_t = np.empty((count, 3), dtype=np.float32)
    out_b = np.empty((count, 3), dtype=np.float32)
    for k in range(3):
        out_t[:, k] = t[k]
        np.multiply(sign, cross[k], out=out_b[:, k], casting="same_kind")
    return out_t, out_b


def vertex_normals(positions: NDArray[np.floating], indices: NDArray[np.integer]) -> NDArray[np.float64]:
    """Unit normals per vertex, (N, 3) float64: the angle-weighted mean of the faces around it.

    Faces are counter-clockwise seen from the side their normal points to. A vertex that no face
    with area touches gets +z.
    """
    pc = _input_columns(positions, "positions", 3)
    idx = np.asarray(indices).astype(np.intp)
    sums = _Sums(pc[0].shape[0], 3)
    for start in range(0, idx.shape[0], _BLOCK):
        i = idx[start:start + _BLOCK]
        c = _gather(pc, i)
        angles, face, length = _corner_angles(c, _sub(c[1], c[0]), _sub(c[2], c[0]))
        keep = np.flatnonzero(length > 0.0)  # a face without area adds zeros: leave it out
        if keep.size < length.size:
            i, angles, face, length = i[keep], angles[keep], tuple(x[keep] for x in face), length[keep]
        sums.add(i, angles, _divided(face, length))
    return _unit_normals(np.stack(sums.columns(), axis=1))


def orthonormal_basis(normals: NDArray[np.floating]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Some unit tangent and binormal perpendicular to each unit normal, (N, 3) float64 each.

    Continuous except where the normal crosses z = 0 from one side of the xy plane to the other
    (Duff et al., "Building an Orthonormal Basis, Revisited", 2017), right-handed:
    ``cross(tangent, binormal) == normal``. Zero normals are taken as +z.
    """
    n = _unit_normals(_as_rows(normals, "normals", 3))
    x, y, z = n[:, 0], n[:, 1], n[:, 2]
    s = np.where(z >= 0.0, 1.0, -1.0)
    a = -1.0 / (s + z)
    c = x * y * a
    t = np.stack([1.0 + s * x * x * a, s * c, -s * x], axis=1)
    b = np.stack([c, s + y * y * a, -y], axis=1)
    return t, b


def _angle_weighted_sums(p: _F64, uv: _F64, idx: NDArray[np.intp]) -> tuple[_F64, _F64, _F64]:
    """Per vertex: the sums of the unit dp/du (N, 3) and dp/dv (N, 3) of its usable triangles, each
    weighted by the triangle's angle there, and the sum of those weights (N,).

    A block of triangles at a time, so the temporaries stay small (and in cache) however large the
    mesh: each block's terms are added in triangle order onto the running sums (``np.add.at`` adds
    one term at a time, in order), which gives bit for bit what one ``np.bincount`` over every
    corner of the mesh gives. An unusable triangle's terms are zeros and are left out: adding zero
    to a sum that starts at +0 changes no bit."""
    out = _sums_of_columns(_columns(p), _columns(uv[:, :2]), idx)
    return np.stack(out[0:3], axis=1), np.stack(out[3:6], axis=1), np.ascontiguousarray(out[6])


def _sums_of_columns(pc: _Vec, wc: _Vec, idx: NDArray[np.intp]) -> list[_F64]:
    """:func:`_angle_weighted_sums` from the x, y, z columns of the positions and the u, v columns
    of the texcoords, as seven columns: t x, y, z, b x, y, z, weight."""
    sums = _Sums(pc[0].shape[0], 7)
    for start in range(0, idx.shape[0], _BLOCK):
        i = idx[start:start + _BLOCK]
        c, w = _gather(pc, i), _gather(wc, i)
        e1, e2 = _sub(c[1], c[0]), _sub(c[2], c[0])
        tri_t, tri_b, usable = _triangle_directions(e1, e2, _sub(w[1], w[0]), _sub(w[2], w[0]))
        keep = np.flatnonzero(usable)
        if keep.size < usable.size:
            i, c, e1, e2, tri_t, tri_b = (i[keep], tuple(_pick(x, keep) for x in c), _pick(e1, keep),
                                          _pick(e2, keep), _pick(tri_t, keep), _pick(tri_b, keep))
        sums.add(i, _corner_angles(c, e1, e2)[0], (*tri_t, *tri_b, None))
    return sums.columns()


class _Sums:
    """Running per-vertex sums of ``count`` quantities, added to corner by corner in the order of
    the triangles. Two quantities share one complex array (complex addition adds the real and the
    imaginary parts on their own, so the bits are those of two real sums), which halves the
    scattered adds."""

    def __init__(self, vertices: int, count: int) -> None:
        self.count = count
        self.pairs = np.zeros(((count + 1) // 2, vertices), dtype=np.complex128)
        self._terms = np.zeros((0, 3), dtype=np.complex128)  # reused from block to block

    def add(self, idx: NDArray[np.intp], weights: _F64, per_triangle: tuple[_F64 | None, ...]) -> None:
        """Add ``weights[f, c] * per_triangle[q][f]`` to quantity q of vertex ``idx[f, c]``; a None
        quantity adds the weights themselves."""
        k = idx.shape[0]
        if self._terms.shape[0] < k:
            # With an odd count the last pair's unused half adds leftovers to a sum never read.
            self._terms = np.zeros((k, 3), dtype=np.complex128)
        terms = self._terms[:k]
        parts = terms.view(np.float64).reshape(k, 3, 2)
        flat = idx.ravel()
        for q, value in enumerate(per_triangle):
            if value is None:
                parts[:, :, q % 2] = weights
            else:
                np.multiply(weights, value[:, None], out=parts[:, :, q % 2])
            if q % 2 or q == len(per_triangle) - 1:
                np.add.at(self.pairs[q // 2], flat, terms.ravel())

    def columns(self) -> list[_F64]:
        """The sums, ``count`` arrays (N,) float64 (views: x, y, z of a vector are columns of it)."""
        both = self.pairs.view(np.float64).reshape(self.pairs.shape[0], -1, 2)
        return [both[q // 2, :, q % 2] for q in range(self.count)]


def _triangle_directions(e1: _Vec, e2: _Vec, d1: _Vec, d2: _Vec) -> tuple[_Vec, _Vec, NDArray[np.bool_]]:
    """Unit dp/du and dp/dv per triangle (x, y, z columns of K each), and whether the triangle's
    UVs have area, from its position edges ``e1 = p1 - p0``, ``e2 = p2 - p0`` and texcoord steps
    ``d1 = w1 - w0``, ``d2 = w2 - w0`` (u, v columns). Where not usable the directions are zero."""
    (d1u, d1v), (d2u, d2v) = d1, d2
    det = d1u * d2v - d2u * d1v
    scale = np.sqrt(d1u * d1u + d1v * d1v) * np.sqrt(d2u * d2u + d2v * d2v)
    usable = np.abs(det) > _UV_PARALLEL * scale
    # Only directions matter, so multiply by sign(det) instead of dividing by det.
    sgn = np.sign(det)
    tri_t = tuple((a * d2v - b * d1v) * sgn for a, b in zip(e1, e2))
    tri_b = tuple((b * d1u - a * d2u) * sgn for a, b in zip(e1, e2))
    t_len, b_len = _length(tri_t), _length(tri_b)
    usable &= (t_len > 0.0) & (b_len > 0.0)  # zero-area geometry with UV area
    with np.errstate(divide="ignore", invalid="ignore"):  # the unusable ones are left out
        return _divided(tri_t, t_len), _divided(tri_b, b_len), usable


def _corner_angles(c: tuple[_Vec, ...], e1: _Vec, e2: _Vec) -> tuple[_F64, _Vec, _F64]:
    """The interior angle (radians) of each triangle at each of its corners, (K, 3), from the
    corners' positions ``c`` (three (x, y, z) columns of K) and the edges ``e1 = p1 - p0`` and
    ``e2 = p2 - p0``; also the face's cross product ``e1 x e2`` and its length.

    Corner k's angle is ``atan2(|a x b|, a . b)`` with ``a = p[k+1] - p[k]``, ``b = p[k+2] - p[k]``
    (atan2 is accurate for angles near 0 and pi, unlike arccos). The three corners share edges:
    ``p0 - p1`` is ``-(p1 - p0)`` bit for bit but for the sign of a zero, and a length (a sum of
    squares) or a dot product (but where it is zero) has the same bits either way. Only an angle of
    a zero-length edge (``atan2(0, ±0)``: 0 or pi) sees that sign: those get 0, as atan2(+0, +0)."""
    e3 = _sub(c[2], c[1])
    face = _cross(e1, e2)
    length = _length(face)
    out = np.empty((length.shape[0], 3), dtype=np.float64)
    for corner, (y, x) in enumerate(((length, _dot(e1, e2)),
                                     (_length(_cross(e3, e1)), -_dot(e3, e1)),
                                     (_length(_cross(e2, e3)), _dot(e2, e3)))):
        np.arctan2(y, x, out=out[:, corner])
        # A corner with a zero-length edge has no angle: atan2(+0, +0) = 0, whatever the sign of
        # the zero dot product (a shared, reversed edge may carry -0, which would give pi).
        out[(y == 0.0) & (x == 0.0), corner] = 0.0
    return out, face, length


def _columns(a: _F64) -> _Vec:
    """The columns of ``a`` (N, C) as contiguous 1-D arrays."""
    return tuple(np.ascontiguousarray(a[:, k]) for k in range(a.shape[1]))


def _gather(columns: _Vec, idx: NDArray[np.intp]) -> tuple[_Vec, ...]:
    """Each corner's coordinates, columns[k][idx[:, corner]]."""
    return tuple(tuple(col.take(idx[:, corner]) for col in columns) for corner in range(3))


def _pick(vec: _Vec, keep: NDArray[np.intp]) -> _Vec:
    return (vec[0][keep], vec[1][keep], vec[2][keep])


def _sub(a: _Vec, b: _Vec) -> _Vec:
    return tuple(x - y for x, y in zip(a, b))


def _scaled(vec: _Vec, s: _F64) -> _Vec:
    return (vec[0] * s, vec[1] * s, vec[2] * s)


def _divided(vec: _Vec, s: _F64) -> _Vec:
    return (vec[0] / s, vec[1] / s, vec[2] / s)


def _dot(a: _Vec, b: _Vec) -> _F64:
    # x, z, then y: the order einsum("ij,ij->i") added in when the code used it, so the results kept
    # their bits (tests/test_geometry_exact.py writes the same sum out as its reference).
    out: _F64 = a[0] * b[0] + a[2] * b[2] + a[1] * b[1]
    return out


def _length(a: _Vec) -> _F64:
    # As np.linalg.norm(axis=1): the squares added left to right.
    out: _F64 = np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return out


def _cross(a: _Vec, b: _Vec) -> _Vec:
    # As np.cross: each component one difference of two products.
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit_columns(n: _Vec) -> _Vec:
    """:func:`_unit_normals` of the columns x, y, z."""
    length = _length(n)
    ok = length > 1e-12
    return tuple(np.divide(x, length, out=np.full(x.shape, fill), where=ok) for x, fill in zip(n, (0.0, 0.0, 1.0)))


def _input_columns(a: NDArray[np.floating], name: str, columns: int | None, count: int | None = None) -> _Vec:
    """:func:`_as_rows`, checked the same, as float64 columns: float32 arrays are checked as they
    are and widened a column at a time, not copied whole first."""
    arr = np.asarray(a)
    if arr.dtype not in (np.float32, np.float64):
        arr = np.asarray(arr, dtype=np.float64)
    _check_rows(arr, name, columns, count)
    return tuple(np.ascontiguousarray(arr[:, k], dtype=np.float64) for k in range(arr.shape[1]))


def _unit_normals(n: _F64) -> _F64:
    length = _length(_columns(n))
    ok = length > 1e-12
    out = np.empty_like(n)
    np.divide(n, length[:, None], out=out, where=ok[:, None])
    out[~ok] = (0.0, 0.0, 1.0)
    return out


def _as_rows(a: NDArray[np.floating], name: str, columns: int | None, count: int | None = None) -> _F64:
    arr = np.asarray(a, dtype=np.float64)
    _check_rows(arr, name, columns, count)
    return arr


def _check_rows(arr: np.ndarray, name: str, columns: int | None, count: int | None) -> None:
    if arr.ndim != 2 or (columns is not None and arr.shape[1] != columns) or (columns is None and arr.shape[1] < 2):
        want = f"(N, {columns})" if columns else "(N, 2) or (N, 3)"
        raise GeometryError(f"{name} must be {want}, got {arr.shape}")
    if count is not None and arr.shape[0] != count:
        raise GeometryError(f"{name} has {arr.shape[0]} rows but positions has {count}")
    if not np.isfinite(arr).all():
        raise GeometryError(f"{name} holds NaN or infinite values")
