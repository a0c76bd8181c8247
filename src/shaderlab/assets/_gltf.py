"""What trimesh drops from a glTF file, read from the file itself: its JSON, and its tangents.

A glTF primitive may carry a ``TANGENT`` attribute: VEC4 floats, xyz the unit tangent and w the
handedness (+1 or -1), the bitangent being ``w * cross(normal, tangent)``. Normal maps baked against
those tangents (MikkTSpace, as Blender and Substance write them) look right only with them, and
reading them costs less than generating others; trimesh keeps none, so :func:`gltf_tangents` reads
them from the accessors. glTF says a primitive without ``NORMAL`` ignores its tangents, and so do we.

Which of trimesh's meshes a primitive became is found by its positions: with ``process=False``
trimesh keeps a triangle primitive's ``POSITION`` accessor as the mesh's vertices, in order and
count, so a mesh whose vertices equal an accessor's values bit for bit is that primitive. A
primitive whose positions match no mesh (trimesh changed them) has its tangents left, with a
warning, and gets generated ones. Bad tangent data (not VEC4 floats, a count other than its
positions', NaN, a zero tangent or w) is an :class:`AssetError` naming the file and the accessor.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import numpy as np

from shaderlab import _log
from shaderlab.errors import AssetError

__all__ = ["gltf_json", "gltf_node_cycle", "gltf_tangents"]

log = _log.get(__name__)

_FLOAT, _BYTE, _SHORT = 5126, 5120, 5122
# componentType: (numpy dtype, divisor). KHR_mesh_quantization lets a TANGENT be normalized bytes or
# shorts: value = max(c / divisor, -1). Indices are read as they are (divisor None).
_TANGENT_TYPES: dict[int, tuple[str, float | None]] = {_FLOAT: ("<f4", 1.0), _SHORT: ("<i2", 32767.0),
                                                       _BYTE: ("i1", 127.0)}
_POSITION_TYPES: dict[int, tuple[str, float | None]] = {_FLOAT: ("<f4", 1.0)}
_INDEX_TYPES: dict[int, tuple[str, float | None]] = {5125: ("<u4", None), 5123: ("<u2", None), 5121: ("u1", None)}
_NAMES = {_FLOAT: "float", _BYTE: "normalized byte", _SHORT: "normalized short", 5121: "unsigned byte",
          5123: "unsigned short", 5125: "unsigned int"}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_FIX = "re-export the model with its tangents, or without them (shaderlab then generates them from the texture coordinates)"


def gltf_json(path: Path) -> dict[str, Any] | None:
    """The JSON part of a .gltf or .glb file; None when it cannot be read (trimesh has read it already)."""
    try:
        with path.open("rb") as fh:
            data = fh.read(20)
            if data[:4] == b"glTF":  # GLB: 12-byte header, then the JSON chunk (length, type, bytes)
                data = fh.read(int.from_bytes(data[12:16], "little"))  # not the binary buffers after it
            else:
                data += fh.read()
        found = json.loads(data)
    except (OSError, ValueError):
        return None
    return found if isinstance(found, dict) else None


def gltf_node_cycle(doc: dict[str, Any]) -> list[int] | None:
    """A cycle among the file's nodes (``[0, 1, 0]``: node 0 is a child of node 1, which is a child
    of node 0), or None. glTF's nodes must form trees; trimesh, given a cycle, walks it until its
    iteration limit and raises a bare ValueError, so the loader asks this first."""
    nodes = _list(doc.get("nodes"))
    children = [[c for c in _list(n.get("children")) if isinstance(c, int) and not isinstance(c, bool)
                 and 0 <= c < len(nodes)] if isinstance(n, dict) else [] for n in nodes]
    state = [0] * len(nodes)  # 0 not seen, 1 on the path being walked, 2 done
    for root in range(len(nodes)):
        if state[root]:
            continue
        path = [root]
        todo = [iter(children[root])]
        state[root] = 1
        while todo:  # depth first, without recursion: a chain of 100 000 nodes is no stack overflow
            child = next(todo[-1], None)
            if child is None:
                state[path.pop()] = 2
                todo.pop()
            elif state[child] == 1:
                return path[path.index(child):] + [child]
            elif state[child] == 0:
                state[child] = 1
                path.append(child)
                todo.append(iter(children[child]))
    return None


def gltf_tangents(path: Path, doc: dict[str, Any], geometries: list[Any]) -> list[np.ndarray | None]:
    """For each of trimesh's ``geometries`` (the parts of ``path``, whose JSON is ``doc``), the file's
    tangents as (N, 4) float64 (xyz unit, w +1 or -1), or None where its primitive has none."""
    found: list[np.ndarray | None] = [None] * len(geometries)
    reader = _Accessors(path, doc)  # reads a buffer only for a primitive with tangents
    taken: set[int] = set()
    for where, positions, faces, tangents in reader.tangent_primitives():
        for i, geom in enumerate(geometries):
            vertices = np.asarray(geom.vertices)
            if (i not in taken and vertices.shape == positions.shape and np.array_equal(vertices, positions)
                    and (faces is None or np.array_equal(np.asarray(geom.faces), faces))):
                taken.add(i)
                found[i] = tangents
                # One geometry drawn by several nodes is one trimesh object: every part of it.
                for j in range(i + 1, len(geometries)):
                    if geometries[j] is geom:
                        taken.add(j)
                        found[j] = tangents
                break
        else:
            log.warning("%s: the tangents of %s match none of the meshes trimesh read from it; generating tangents "
                        "for that part instead", path, where)
    return found


class _Accessors:
    """A glTF file's accessors, read on demand from its buffers (a GLB's binary chunk, files, data URIs)."""

    def __init__(self, path: Path, doc: dict[str, Any]) -> None:
        self.path = path
        self.doc = doc
        self.buffers: dict[int, bytes] = {}

    def tangent_primitives(self) -> list[tuple[str, np.ndarray, np.ndarray | None, np.ndarray]]:
        """(where, POSITION as float64, its faces or None, TANGENT checked) for each triangle primitive
        with TANGENT and NORMAL. The faces (a triangle list's indices) tell apart primitives that
        share their positions; None where they cannot be read as such (trimesh has read them)."""
        out = []
        for m, mesh in enumerate(_list(self.doc.get("meshes"))):
            name = mesh.get("name") if isinstance(mesh, dict) else None
            label = f"mesh {m}" + (f" '{name}'" if isinstance(name, str) and name else "")
            for p, prim in enumerate(_list(mesh.get("primitives") if isinstance(mesh, dict) else None)):
                attrs = prim.get("attributes") if isinstance(prim, dict) else None
                if not isinstance(attrs, dict) or "TANGENT" not in attrs or "NORMAL" not in attrs or "POSITION" not in attrs:
                    continue
                if prim.get("mode", 4) not in (4, 5) or "extensions" in prim:  # not triangles, or compressed
                    continue
                where = f"{label} primitive {p}"
                tangents = self.read(attrs["TANGENT"], f"{where}: TANGENT", "VEC4", _TANGENT_TYPES)
                if not self.is_kind(attrs["POSITION"], "VEC3", _FLOAT):  # quantized: not what trimesh's vertices hold
                    log.warning("%s: %s has positions that are not floats; generating its tangents instead", self.path, where)
                    continue
                positions = self.read(attrs["POSITION"], f"{where}: POSITION", "VEC3", _POSITION_TYPES)
                faces = None
                if prim.get("mode", 4) == 4 and "indices" in prim:
                    try:
                        flat = self.read(prim["indices"], f"{where}: indices", "SCALAR", _INDEX_TYPES)
                        faces = flat.reshape(-1, 3) if len(flat) % 3 == 0 else None
                    except AssetError:
                        faces = None
                out.append((where, positions, faces, _checked_tangents(self.path, where, attrs, tangents, len(positions))))
        return out

    def fail(self, where: str, index: Any, problem: str) -> AssetError:
        return AssetError(f"model {self.path}: {where} accessor {index} {problem}; {_FIX}")

    def read(self, index: Any, where: str, kind: str, components: dict[int, tuple[str, float | None]]) -> np.ndarray:
        """Accessor ``index`` as (count, width) float64 (its integers as they are, or normalized), checked
        to be ``kind`` of one of ``components``."""
        accessors = _list(self.doc.get("accessors"))
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(accessors):
            raise self.fail(where, index, f"does not exist (the file has {len(accessors)} accessors)")
        acc = accessors[index]
        if not isinstance(acc, dict):
            raise self.fail(where, index, "is not a JSON object")
        ctype, count = acc.get("componentType"), acc.get("count")
        if acc.get("type") != kind or ctype not in components:
            allowed = " or ".join(f"{c} ({_NAMES[c]})" for c in components)
            raise self.fail(where, index, f"is {acc.get('type')!r} of componentType {ctype!r}, but glTF needs {kind} of "
                                          f"componentType {allowed}")
        dtype, scale = components[ctype]
        if scale is not None and scale != 1.0 and not acc.get("normalized", False):
            raise self.fail(where, index, f"holds integers of componentType {ctype} without normalized = true")
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise self.fail(where, index, f"has count {count!r}, not a whole number")
        if "sparse" in acc:
            raise self.fail(where, index, "is sparse, which shaderlab does not read for tangents")
        width = _WIDTH[kind]
        if "bufferView" not in acc:  # glTF: all zeros
            return np.zeros((count, width))
        view = self._view(acc["bufferView"], where, index)
        data = self._buffer(view.get("buffer"), where, index)
        item = np.dtype(dtype).itemsize
        stride = view.get("byteStride") or item * width
        view_start, view_end = _int(view.get("byteOffset", 0)), _int(view.get("byteOffset", 0)) + _int(view.get("byteLength"))
        start = view_start + _int(acc.get("byteOffset", 0))
        end = start + stride * (count - 1) + item * width if count else start
        if not isinstance(stride, int) or stride < item * width or start < 0 or end > min(view_end, len(data)):
            raise self.fail(where, index, f"runs past the end of its buffer view (bytes {start} to {end}; the view ends "
                                          f"at {view_end}, the buffer at {len(data)})")
        values = np.ndarray((count, width), dtype=dtype, buffer=data, offset=start, strides=(stride, item)).astype(np.float64)
        return values if scale is None or scale == 1.0 else np.maximum(values / scale, -1.0)

    def is_kind(self, index: Any, kind: str, component: int) -> bool:
        accessors = _list(self.doc.get("accessors"))
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(accessors):
            return True  # read() says what is wrong
        acc = accessors[index]
        return not isinstance(acc, dict) or (acc.get("type") == kind and acc.get("componentType") == component)

    def _view(self, index: Any, where: str, accessor: Any) -> dict[str, Any]:
        views = _list(self.doc.get("bufferViews"))
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(views) or not isinstance(views[index], dict):
            raise self.fail(where, accessor, f"names bufferView {index!r}, which the file does not have")
        view: dict[str, Any] = views[index]
        return view

    def _buffer(self, index: Any, where: str, accessor: Any) -> bytes:
        if isinstance(index, int) and index in self.buffers:
            return self.buffers[index]
        buffers = _list(self.doc.get("buffers"))
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(buffers):
            raise self.fail(where, accessor, f"reads buffer {index!r}, which the file does not have")
        uri = buffers[index].get("uri") if isinstance(buffers[index], dict) else None
        try:
            if uri is None:
                data = _glb_binary(self.path)
            elif not isinstance(uri, str):
                raise ValueError(f"its uri is {uri!r}")
            elif uri.startswith("data:"):
                data = base64.b64decode(uri.split(",", 1)[1])
            else:
                data = (self.path.parent / unquote(uri)).read_bytes()
        except (OSError, ValueError, IndexError, struct.error) as exc:
            raise self.fail(where, accessor, f"reads buffer {index}, which cannot be read ({exc})") from None
        self.buffers[index] = data
        return data


def _checked_tangents(path: Path, where: str, attrs: dict[str, Any], t: np.ndarray, count: int) -> np.ndarray:
    def fail(problem: str) -> AssetError:
        return AssetError(f"model {path}: {where}: TANGENT accessor {attrs['TANGENT']} {problem}; {_FIX}")

    if len(t) != count:
        raise fail(f"has {len(t)} elements, but its POSITION accessor {attrs['POSITION']} has {count}: one tangent "
                   "per vertex is needed")
    bad = ~np.isfinite(t).all(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise fail(f"holds NaN or infinite values (element {k}: {_shown(t[k])})")
    length = np.sqrt(np.einsum("ij,ij->i", t[:, :3], t[:, :3]))
    zero = (length < 1e-12) | (t[:, 3] == 0.0)
    if zero.any():
        k = int(np.argmax(zero))
        raise fail(f"element {k} is {_shown(t[k])}: a tangent needs a non-zero xyz and w = 1 or -1 (its handedness)")
    out = np.empty_like(t)
    out[:, :3] = t[:, :3] / length[:, None]
    out[:, 3] = np.sign(t[:, 3])  # exporters write +-1; rounding noise keeps its sign
    return out


def _shown(row: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:g}" for v in row.tolist()) + "]"


def _glb_binary(path: Path) -> bytes:
    """The BIN chunk of a GLB file (its buffer 0 when that names no uri)."""
    data = path.read_bytes()
    offset = 12
    while offset + 8 <= len(data):
        length, kind = struct.unpack_from("<I4s", data, offset)
        if kind == b"BIN\x00":
            return data[offset + 8:offset + 8 + length]
        offset += 8 + length
    raise ValueError("the file has no binary chunk")


def _list(value: Any) -> list[Any]:
    return value if isinstance(value, list) else []


def _int(value: Any) -> int:
    return value if isinstance(value, int) and not isinstance(value, bool) else 0
