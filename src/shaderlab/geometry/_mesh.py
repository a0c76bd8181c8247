"""MeshData: the vertex arrays of one triangle mesh, checked once where they are made."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaderlab.errors import GeometryError

__all__ = ["MeshData"]

_VERTEX_ARRAYS = ("positions", "normals", "texcoords", "tangents", "binormals")


@dataclass(frozen=True, eq=False)
class MeshData:
    """One indexed triangle mesh in model space.

    Every vertex array is (N, 3) float32: ``positions`` (model space), unit ``normals``, ``texcoords``
    (u, v, 0 as in the course framework: vec3 at attribute location 2), unit ``tangents`` (along
    dp/du) and unit ``binormals`` (along dp/dv). ``indices`` is (M, 3) uint32, counter-clockwise
    seen from outside (the side the normals point to).
    """

    positions: np.ndarray
    normals: np.ndarray
    texcoords: np.ndarray
    tangents: np.ndarray
    binormals: np.ndarray
    indices: np.ndarray

    def __post_init__(self) -> None:
        n = None
        for name in _VERTEX_ARRAYS:
            a = getattr(self, name)
            if not isinstance(a, np.ndarray) or a.ndim != 2 or a.shape[1] != 3 or a.dtype != np.float32:
                raise GeometryError(f"{name} must be (N, 3) float32, got {_describe(a)}")
            if n is None:
                n = a.shape[0]
            elif a.shape[0] != n:
                raise GeometryError(f"{name} has {a.shape[0]} rows but positions has {n}")
            if not np.isfinite(a).all():
                raise GeometryError(f"{name} holds NaN or infinite values")
        idx = self.indices
        if not isinstance(idx, np.ndarray) or idx.ndim != 2 or idx.shape[1] != 3 or idx.dtype != np.uint32:
            raise GeometryError(f"indices must be (M, 3) uint32, got {_describe(idx)}")
        if idx.size and int(idx.max()) >= (n or 0):
            raise GeometryError(f"indices refer to vertex {int(idx.max())} but the mesh has {n} vertices")
        for name in (*_VERTEX_ARRAYS, "indices"):
            getattr(self, name).setflags(write=False)

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])


def _describe(a: object) -> str:
    if isinstance(a, np.ndarray):
        return f"{a.shape} {a.dtype}"
    return type(a).__name__
