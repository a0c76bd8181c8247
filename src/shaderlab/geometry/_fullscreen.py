"""The full-screen triangle: one triangle whose positions are clip coordinates covering the frame.

Drawn with a vertex shader that passes ``vertex.xy`` through as ``gl_Position`` (what single-file
mode writes for a 2D fragment shader), it covers every pixel of the viewport once, with no
diagonal seam as two triangles of a quad would have. Texture coordinates run 0..1 across the
visible frame (they reach 2 at the triangle's far corners, off screen).
"""

from __future__ import annotations

import numpy as np

from shaderlab.geometry._mesh import MeshData

__all__ = ["fullscreen_triangle"]


def fullscreen_triangle() -> MeshData:
    """Positions (-1, -1, 0), (3, -1, 0), (-1, 3, 0) in clip space, counter-clockwise, facing +z;
    texcoords ``(x, y) * 0.5 + 0.5``; normal +z, tangent +x, binormal +y."""
    positions = np.array([[-1.0, -1.0, 0.0], [3.0, -1.0, 0.0], [-1.0, 3.0, 0.0]], dtype=np.float32)
    texcoords = np.concatenate([positions[:, :2] * 0.5 + 0.5, np.zeros((3, 1), np.float32)], axis=1)
    return MeshData(
        positions=positions,
        normals=np.tile(np.array([0.0, 0.0, 1.0], np.float32), (3, 1)),
        texcoords=texcoords.astype(np.float32),
        tangents=np.tile(np.array([1.0, 0.0, 0.0], np.float32), (3, 1)),
        binormals=np.tile(np.array([0.0, 1.0, 0.0], np.float32), (3, 1)),
        indices=np.array([[0, 1, 2]], dtype=np.uint32),
    )
