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
    p = _as_rows(positions, "positions", 3)
    n = _unit_normals(_as_rows(normals, "normals", 3, count=p.shape[0]))
    uv = _as_rows(texcoords, "texcoords", None, count=p.shape[0])[:, :2]
    idx = np.asarray(indices)
    if idx.ndim != 2 or idx.shape[1] != 3 or not np.issubdtype(idx.dtype, np.integer):
        raise GeometryError(f"indices must be (M, 3) integers, got {idx.shape} {idx.dtype}")
    if idx.size and (int(idx.min()) < 0 or int(idx.max()) >= p.shape[0]):
        raise GeometryError(f"indices must lie in 0..{p.shape[0] - 1}, got {int(idx.min())}..{int(idx.max())}")
    idx = idx.astype(np.intp, copy=False)  # the caller's array, when it is one already

    t_sum, b_sum, weight_sum = _angle_weighted_sums(p, uv, idx)

    t = t_sum - n * np.einsum("ij,ij->i", n, t_sum)[:, None]
    t_len = np.linalg.norm(t, axis=1)
    b_perp = b_sum - n * np.einsum("ij,ij->i", n, b_sum)[:, None]
    b_len = np.linalg.norm(b_perp, axis=1)
    weight_sum = np.maximum(weight_sum, 1e-300)
    good_t = t_len > _CANCELLED * weight_sum
    # Where dp/du cancelled or lies along the normal but dp/dv is usable, t follows from b = n x t.
    from_b = ~good_t & (b_len > _CANCELLED * weight_sum)
    t[good_t] /= t_len[good_t, None]
    t[from_b] = np.cross(b_perp[from_b] / b_len[from_b, None], n[from_b])
    fallback = ~(good_t | from_b)
    if fallback.any():
        t[fallback] = orthonormal_basis(n[fallback])[0]

    cross = np.cross(n, t)
    sign = np.where(np.einsum("ij,ij->i", cross, b_sum) < 0.0, -1.0, 1.0)
    b = sign[:, None] * cross
    return t.astype(np.float32), b.astype(np.float32)


def vertex_normals(positions: NDArray[np.floating], indices: NDArray[np.integer]) -> NDArray[np.float64]:
    """Unit normals per vertex, (N, 3) float64: the angle-weighted mean of the faces around it.

    Faces are counter-clockwise seen from the side their normal points to. A vertex that no face
    with area touches gets +z.
    """
    p = _as_rows(positions, "positions", 3)
    idx = np.asarray(indices).astype(np.intp)
    sums = np.zeros((3, p.shape[0]))
    for start in range(0, idx.shape[0], _BLOCK):
        i = idx[start:start + _BLOCK]
        p0, p1, p2 = p[i[:, 0]], p[i[:, 1]], p[i[:, 2]]
        face = np.cross(p1 - p0, p2 - p0)
        length = np.linalg.norm(face, axis=1)
        face = np.where(length[:, None] > 0.0, face / np.where(length > 0.0, length, 1.0)[:, None], 0.0)
        _add_weighted(sums, i, face, _corner_angles(p0, p1, p2))
    return _unit_normals(np.ascontiguousarray(sums.T))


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
    corner of the mesh gives."""
    sums = np.zeros((7, p.shape[0]))
    for start in range(0, idx.shape[0], _BLOCK):
        i = idx[start:start + _BLOCK]
        p0, p1, p2 = p[i[:, 0]], p[i[:, 1]], p[i[:, 2]]
        tri_t, tri_b, usable = _triangle_directions(p0, p1, p2, uv[i[:, 0]], uv[i[:, 1]], uv[i[:, 2]])
        weights = _corner_angles(p0, p1, p2) * usable[:, None]
        _add_weighted(sums[0:3], i, tri_t, weights)
        _add_weighted(sums[3:6], i, tri_b, weights)
        np.add.at(sums[6], i.ravel(), weights.ravel())
    return np.ascontiguousarray(sums[0:3].T), np.ascontiguousarray(sums[3:6].T), sums[6]


def _add_weighted(sums: _F64, idx: NDArray[np.intp], per_triangle: _F64, weights: _F64) -> None:
    """Add ``weights[f, c] * per_triangle[f]`` to vertex ``idx[f, c]`` of ``sums`` (3, N), in the
    order of the corners (one column at a time)."""
    flat = idx.ravel()
    for k in range(3):
        np.add.at(sums[k], flat, (weights * per_triangle[:, k, None]).ravel())


def _triangle_directions(
    p0: _F64, p1: _F64, p2: _F64, w0: _F64, w1: _F64, w2: _F64
) -> tuple[_F64, _F64, NDArray[np.bool_]]:
    """Unit dp/du and dp/dv per triangle (K, 3) each, and whether the triangle's UVs have area,
    from its corners' positions and texcoords (K, 3) and (K, 2)."""
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = w1 - w0, w2 - w0
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    scale = np.linalg.norm(d1, axis=1) * np.linalg.norm(d2, axis=1)
    usable = np.abs(det) > _UV_PARALLEL * scale
    # Only directions matter, so multiply by sign(det) instead of dividing by det.
    sgn = np.sign(det)[:, None]
    tri_t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * sgn
    tri_b = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * sgn
    t_len = np.linalg.norm(tri_t, axis=1)
    b_len = np.linalg.norm(tri_b, axis=1)
    usable &= (t_len > 0.0) & (b_len > 0.0)  # zero-area geometry with UV area
    tri_t = np.where(usable[:, None], tri_t / np.where(t_len > 0.0, t_len, 1.0)[:, None], 0.0)
    tri_b = np.where(usable[:, None], tri_b / np.where(b_len > 0.0, b_len, 1.0)[:, None], 0.0)
    return tri_t, tri_b, usable


def _corner_angles(p0: _F64, p1: _F64, p2: _F64) -> _F64:
    """The interior angle (radians) of each triangle at each of its corners, (K, 3), from the
    corners' positions (K, 3) each."""
    out = np.empty((p0.shape[0], 3), dtype=np.float64)
    corners = (p0, p1, p2)
    for corner in range(3):
        a = corners[(corner + 1) % 3] - corners[corner]
        b = corners[(corner + 2) % 3] - corners[corner]
        # atan2 of |a x b| and a . b is accurate for angles near 0 and pi, unlike arccos.
        out[:, corner] = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
    return out


def _unit_normals(n: _F64) -> _F64:
    length = np.linalg.norm(n, axis=1)
    ok = length > 1e-12
    out = np.empty_like(n)
    out[ok] = n[ok] / length[ok, None]
    out[~ok] = (0.0, 0.0, 1.0)
    return out


def _as_rows(a: NDArray[np.floating], name: str, columns: int | None, count: int | None = None) -> _F64:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim != 2 or (columns is not None and arr.shape[1] != columns) or (columns is None and arr.shape[1] < 2):
        want = f"(N, {columns})" if columns else "(N, 2) or (N, 3)"
        raise GeometryError(f"{name} must be {want}, got {arr.shape}")
    if count is not None and arr.shape[0] != count:
        raise GeometryError(f"{name} has {arr.shape[0]} rows but positions has {count}")
    if not np.isfinite(arr).all():
        raise GeometryError(f"{name} holds NaN or infinite values")
    return arr
