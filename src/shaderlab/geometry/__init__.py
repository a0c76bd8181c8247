"""Pure-numpy geometry: meshes and the course's parametric shapes. No GL here."""

from __future__ import annotations

from shaderlab.geometry._mesh import MeshData
from shaderlab.geometry._shapes import circle_ring, parametric, quad, sphere, torus

__all__ = ["MeshData", "circle_ring", "parametric", "quad", "sphere", "torus"]
