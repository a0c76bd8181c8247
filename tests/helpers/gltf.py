"""Binary glTF files written by hand (numpy and json), for what trimesh's exporter cannot write:
``TANGENT`` attributes, and broken accessors."""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Glb", "Primitive"]

_COMPONENT = {np.dtype(np.float32): 5126, np.dtype(np.uint32): 5125, np.dtype(np.int8): 5120,
              np.dtype(np.int16): 5122}
_TYPE = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}


@dataclass
class Primitive:
    """One triangle primitive: attribute name -> (N, k) array, and (M, 3) indices."""

    attributes: dict[str, np.ndarray]
    indices: np.ndarray


@dataclass
class Glb:
    """Meshes (each a list of primitives) and nodes (mesh index, 4x4 matrix), written as one GLB.

    ``accessor_overrides`` maps (mesh, primitive, attribute) to keys set on that attribute's
    accessor after it is made (a wrong ``type`` or ``count``), for files a writer got wrong.
    """

    meshes: list[list[Primitive]] = field(default_factory=list)
    nodes: list[tuple[int, np.ndarray | None]] = field(default_factory=list)
    accessor_overrides: dict[tuple[int, int, str], dict[str, Any]] = field(default_factory=dict)
    accessors: dict[tuple[int, int, str], int] = field(default_factory=dict)

    def write(self, path: Path) -> Path:
        """A ``.glb`` (one file), or a ``.gltf`` with its buffer beside it in ``<stem>.bin``."""
        blob = bytearray()
        doc: dict[str, Any] = {"asset": {"version": "2.0"}, "accessors": [], "bufferViews": [], "meshes": [],
                               "nodes": [], "scenes": [{"nodes": []}], "scene": 0}

        def accessor(array: np.ndarray, indices: bool = False) -> int:
            a = np.ascontiguousarray(array)
            while len(blob) % 4:
                blob.append(0)
            doc["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": a.nbytes})
            blob.extend(a.tobytes())
            flat = a.reshape(len(a), -1) if not indices else a.reshape(-1, 1)
            doc["accessors"].append({"bufferView": len(doc["bufferViews"]) - 1, "componentType": _COMPONENT[a.dtype],
                                     "count": len(flat), "type": _TYPE[flat.shape[1]],
                                     **({"normalized": True} if a.dtype.kind == "i" else {})})
            if not indices and a.dtype == np.float32 and np.isfinite(a).all():
                doc["accessors"][-1]["min"] = flat.min(axis=0).tolist()
                doc["accessors"][-1]["max"] = flat.max(axis=0).tolist()
            return len(doc["accessors"]) - 1

        for m, prims in enumerate(self.meshes):
            out = []
            for p, prim in enumerate(prims):
                attrs = {}
                for name, values in prim.attributes.items():
                    attrs[name] = accessor(values)
                    self.accessors[(m, p, name)] = attrs[name]
                    doc["accessors"][-1].update(self.accessor_overrides.get((m, p, name), {}))
                # trimesh reads TEXCOORD_0 only for a primitive with a material.
                material = {"material": 0} if "TEXCOORD_0" in attrs else {}
                out.append({"attributes": attrs, "indices": accessor(prim.indices.astype(np.uint32), indices=True),
                            "mode": 4, **material})
            doc["meshes"].append({"name": f"mesh{m}", "primitives": out})
        for i, (mesh, matrix) in enumerate(self.nodes):
            node: dict[str, Any] = {"mesh": mesh, "name": f"node{i}"}
            if matrix is not None:
                node["matrix"] = np.asarray(matrix, dtype=np.float64).T.reshape(-1).tolist()  # column-major
            doc["nodes"].append(node)
            doc["scenes"][0]["nodes"].append(i)
        while len(blob) % 4:
            blob.append(0)
        doc["buffers"] = [{"byteLength": len(blob)}]
        if path.suffix == ".gltf":
            doc["buffers"][0]["uri"] = f"{path.stem}.bin"
            path.with_suffix(".bin").write_bytes(bytes(blob))
        doc["materials"] = [{"name": "plain", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}]
        text = json.dumps(doc).encode()
        if path.suffix == ".gltf":
            path.write_bytes(text)
            return path
        text += b" " * (-len(text) % 4)
        body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(blob), b"BIN\x00") + bytes(blob)
        path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
        return path
