"""Scenes built in code: shape specs checked exactly as scene files check them.

``ShapeSpec.sphere(radius=1.5)`` goes through the scene loader's own shape check (parameter names
with a did-you-mean, whole numbers where the builder wants them, finite 32-bit numbers, and one
build of the mesh for ranges and combinations), so a typo is the same one-line SceneError a scene
file gets, never a TypeError from deep in the geometry code. ``ShapeSpec.mesh(data)`` draws an
in-memory :class:`~shaderlab.geometry.MeshData` (made in code, or loaded and edited).
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from shaderlab.errors import SceneError
from shaderlab.geometry import MeshData

__all__ = ["MeshRef", "check_scene", "mesh_shape", "shape_spec"]

# The type of a shape holding an in-memory mesh (not a scene-file type).
MESH = "mesh"


class MeshRef:
    """An in-memory mesh in a ShapeSpec: equal and hashed by identity (meshes are arrays), so the
    renderer uploads each mesh object once."""

    __slots__ = ("mesh",)

    def __init__(self, mesh: MeshData) -> None:
        self.mesh = mesh

    def __repr__(self) -> str:
        return f"<mesh of {self.mesh.vertex_count} vertices, {self.mesh.triangle_count} triangles>"


def shape_spec(kind: str, params: dict[str, Any]) -> Any:
    """A checked ShapeSpec of built-in ``kind`` (sphere, torus, ...) or ``"model"`` (``file``)."""
    from shaderlab.scene._nodes import _NodeParser

    head = f"ShapeSpec.{kind}()"
    parser = _NodeParser("", Path(head), ())
    if kind == "model" and "file" in params and isinstance(params["file"], os.PathLike):
        params = {**params, "file": os.fspath(params["file"])}
    try:
        return parser.shape({"type": kind, **params}, "", None)
    except SceneError as exc:  # the loader's "<file>: <node> shape (<kind>): ..." as "ShapeSpec.<kind>(): ..."
        raise SceneError(re.sub(rf"^{re.escape(head)}:  shape(?: \({re.escape(kind)}\))?:? ?", f"{head}: ",
                                str(exc))) from None


def mesh_shape(mesh: MeshData) -> Any:
    """A ShapeSpec that draws ``mesh`` as it is."""
    from shaderlab.scene._model import ShapeSpec

    if not isinstance(mesh, MeshData):
        raise SceneError(f"ShapeSpec.mesh(): needs a shaderlab.geometry.MeshData, got {type(mesh).__name__}; "
                         "make one with shaderlab.geometry (sphere(), MeshData(positions=..., ...)) or load_model()")
    return ShapeSpec(MESH, (("data", MeshRef(mesh)),))


def check_scene(scene: Any) -> None:
    """Every check a scene file's text gets, for a Scene made or edited in code: each node goes
    through the loader's own node check (types, ranges, enumerations, shapes), then
    :func:`~shaderlab.scene.validate_scene` (the names nodes refer to). Raises SceneError."""
    from shaderlab.scene._nodes import _NodeParser
    from shaderlab.scene._validate import validate_scene
    from shaderlab.scene._write import _node, _Paths

    parser = _NodeParser("", Path(str(scene.path or scene.name)), ())
    paths = _Paths(Path("."), absolute=True)
    for i, node in enumerate(scene.nodes):
        try:
            table = _node(node, paths, checking=True)
        except ValueError as exc:
            raise SceneError(f"{scene.path or scene.name}: node '{node.name}': {exc}") from None
        parser.node(table, f"nodes[{i}]", None)
    validate_scene(scene)
