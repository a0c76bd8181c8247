"""Model files (OBJ, glTF/GLB, PLY, STL) read through trimesh into MeshData, with their material.

No GL here. :func:`load_model` gives a :class:`ModelData`: one indexed triangle mesh in model space
with unit normals (the file's, or angle-weighted face normals where it has none),
texcoords as (u, v, 0) with (0, 0) at the bottom-left of the texture (trimesh flips glTF's v), and
tangents and binormals: a glTF file's own ``TANGENT`` attributes where it has them (read from its
accessors, as trimesh drops them: see ``_gltf``), else generated from the texture coordinates when
first read (:class:`shaderlab.geometry.MeshData` does it).
A file holding several meshes (a glTF scene, an OBJ with several materials) is concatenated with
each part's transform applied; parts mirrored by their transform get their winding flipped so the
front faces stay counter-clockwise.

Vertex colours (PLY ``red green blue [alpha]``, OBJ ``v x y z r g b``, glTF ``COLOR_0``) become the
mesh's ``colours`` (RGBA in [0, 1]; parts without them are white), and further per-vertex arrays
(a glTF attribute named ``_NAME``, a PLY vertex property beyond position, normal, colour and
texcoord) its ``attributes`` under the file's names (parts without one get zeros).

Every failure is an :class:`shaderlab.errors.AssetError` naming the file and the fix: a missing
file, an unsupported format, a file trimesh cannot parse, a model with no triangles (empty, a point
cloud, lines, faces with fewer than three corners).
"""

from __future__ import annotations

import functools
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import numpy as np
from numpy.typing import NDArray

from shaderlab import _log
from shaderlab.assets._builtin import BUILTIN_PREFIX, resolve_builtin
from shaderlab.assets._dependencies import check_model_files
from shaderlab.assets._formats import MODEL_FORMATS
from shaderlab.assets._gltf import gltf_json, gltf_node_cycle, gltf_tangents
from shaderlab.assets._materials import (
    ModelMaterial,
    ModelTexture,
    _mtllib_files,
    material_from_pbr,
    read_obj_materials,
)
from shaderlab.assets._scan import marked
from shaderlab.assets._vertex_arrays import joined_arrays, joined_extra, part_arrays, part_colours
from shaderlab.errors import AssetError, GeometryError, what_is
from shaderlab.geometry import MeshData, crease_normals, generate_tangents

__all__ = ["MODEL_FORMATS", "ModelData", "load_model", "mesh_from_trimesh"]

log = _log.get(__name__)

@dataclass(frozen=True, eq=False)
class ModelData:
    """A loaded model: its mesh, and the material and textures the file names.

    ``mesh`` holds every part of the file in one :class:`MeshData` (model space, the file's units).
    ``has_texcoords`` is False when some part has no texture coordinates (those get (0, 0, 0) and an
    arbitrary tangent frame). ``material`` and ``textures`` come from the part with the most
    triangles; ``textures`` is keyed by sampler name (``diffuse_texture``...). ``parts`` counts the
    meshes the file held.
    """

    path: Path
    format: str
    mesh: MeshData
    has_texcoords: bool
    material: ModelMaterial
    textures: tuple[ModelTexture, ...]
    parts: int

    def texture(self, sampler: str) -> ModelTexture | None:
        """The model's texture for ``sampler``, or None."""
        for tex in self.textures:
            if tex.sampler == sampler:
                return tex
        return None


def load_model(path: str | os.PathLike[str]) -> ModelData:
    """Read a model file (``.obj``, ``.gltf``, ``.glb``, ``.ply``, ``.stl``; a ``builtin:`` reference
    works too) into :class:`ModelData`.

    Results are remembered by the file's path, size and modification time, so the scene loader's
    check and the renderer's upload read a file once; editing the model file reloads it (editing
    only its ``.mtl`` does not: touch the model file). Raises :class:`AssetError` naming the file.
    """
    text = os.fspath(path)
    resolved = resolve_builtin(text) if text.startswith(BUILTIN_PREFIX) else Path(text).expanduser().absolute()
    if not resolved.exists():
        raise AssetError(f"model file not found: {resolved} (check the file name and its folder)")
    if not resolved.is_file():  # a FIFO or a device would block trimesh's read
        raise AssetError(f"model path is {what_is(resolved)}, not a file: {resolved}")
    fmt = MODEL_FORMATS.get(resolved.suffix.lower())
    if fmt is None:
        known = ", ".join(f"{ext} ({name})" for ext, name in MODEL_FORMATS.items())
        raise AssetError(
            f"model {resolved}: unsupported format '{resolved.suffix or '(no extension)'}'; shaderlab reads {known} "
            f"(convert it, e.g. export it from Blender as .glb or .obj)"
        )
    stat = resolved.stat()
    return _load(str(resolved), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=16)
def _load(path_text: str, mtime_ns: int, size: int) -> ModelData:
    del mtime_ns, size  # cache key only: a changed file is a new entry
    path = Path(path_text)
    fmt = MODEL_FORMATS[path.suffix.lower()]
    try:
        import trimesh
    except ImportError:
        raise AssetError(f"model {path}: reading models needs trimesh: pip install trimesh") from None
    check_model_files(path)  # a FIFO among its files would block trimesh's reader forever
    doc = gltf_json(path) if fmt.startswith("glTF") else None  # read once: nodes, tangents and images
    cycle = gltf_node_cycle(doc) if doc is not None else None
    if cycle is not None:
        raise AssetError(f"cannot read {fmt} model {path}: its nodes form a cycle, "
                         f"{' -> '.join(f'node {i}' for i in cycle)} (each the parent of the next); glTF nodes "
                         "must form trees (re-export it)")
    try:
        scene: Any = trimesh.load(str(path), force="scene", process=False)
    except Exception as exc:  # trimesh raises many types for a broken file; each means "cannot parse"
        if isinstance(exc, ImportError) and (exc.name or "").split(".")[0] in ("charset_normalizer", "chardet"):
            # trimesh guesses the encoding of text that is not UTF-8 with a package it does not depend on.
            raise AssetError(
                f"cannot read {fmt} model {path}: trimesh cannot read it as {fmt}, and it is not UTF-8 text (a broken "
                f"or truncated file, or text in another encoding); re-export it, or save its text as UTF-8"
            ) from None
        raise AssetError(
            f"cannot read {fmt} model {path}: {type(exc).__name__}: {exc} (is it a valid {fmt} file? re-export it)"
        ) from None

    try:
        parts, skipped, vertices_seen = _scene_parts(scene, trimesh)
    except (ValueError, KeyError, IndexError, TypeError) as exc:  # a node graph trimesh cannot walk
        raise AssetError(f"cannot read {fmt} model {path}: its node graph cannot be walked: {type(exc).__name__}: "
                         f"{exc} (is it a valid {fmt} file? re-export it)") from None
    if not parts:
        raise AssetError(_no_triangles(path, fmt, vertices_seen, skipped))
    if skipped:
        log.warning("%s: skipped %d part(s) without triangles (%s)", path, len(skipped), ", ".join(sorted(set(skipped))))

    libraries: list[Path] = []
    if fmt == "OBJ":
        text = path.read_bytes()  # once for both scans: a million-face OBJ is some 70 MB
        _check_obj_zero_index(path, text)
        libraries = _mtllib_files(path, text)
        del text
    # glTF's tangents, which trimesh drops (see _gltf): per part, or None.
    tangents = gltf_tangents(path, doc, [geom for geom, _ in parts]) if doc is not None else None
    mesh, has_uv = _concatenate(f"model {path}", parts, tangents)
    material, textures = _material(path, fmt, parts, libraries)
    if doc is not None:  # trimesh drops an image it cannot find (or decode the name of) without a word
        have = {t.sampler for t in textures}
        textures += tuple(t for t in _gltf_missing_images(path, doc) if t.sampler not in have)
    return ModelData(path=path, format=fmt, mesh=mesh, has_texcoords=has_uv, material=material,
                     textures=textures, parts=len(parts))


def mesh_from_trimesh(obj: Any) -> MeshData:
    """A trimesh.Trimesh, or the triangle meshes of a trimesh.Scene each with its node's transform
    applied, as one MeshData: the very arrays :func:`load_model` makes of a file trimesh reads as
    that scene (normals, texcoords, mirrored parts, checks). Raises AssetError naming what is wrong."""
    import trimesh

    name = f"trimesh.{type(obj).__name__}"
    if isinstance(obj, trimesh.Trimesh):
        parts: list[tuple[Any, np.ndarray]] = [(obj, _IDENTITY)] if len(obj.faces) else []
        if not parts:
            raise AssetError(f"{name} has {len(obj.vertices)} vertices but no faces; a mesh needs triangles")
    elif isinstance(obj, trimesh.Scene):
        parts, skipped, vertices = _scene_parts(obj, trimesh)
        if not parts:
            held = f"only {', '.join(sorted(set(skipped)))}" if skipped else "no geometry"
            raise AssetError(f"{name} has no triangle mesh ({vertices} vertices, {held}); a mesh needs triangles")
        if skipped:
            log.warning("%s: skipped %d part(s) without triangles (%s)", name, len(skipped), ", ".join(sorted(set(skipped))))
    else:
        raise AssetError(f"needs a trimesh.Trimesh or trimesh.Scene, got {type(obj).__name__}")
    return _concatenate(name, parts, None)[0]


def _scene_parts(scene: Any, trimesh: Any) -> tuple[list[tuple[Any, np.ndarray]], list[str], int]:
    """A trimesh scene's triangle meshes with their world transforms, in the graph's order; the
    kinds of geometry left out (points, lines, empty meshes); how many vertices all of it has."""
    parts: list[tuple[Any, np.ndarray]] = []
    skipped: list[str] = []
    vertices_seen = 0
    for node in scene.graph.nodes_geometry:
        transform, geom_name = scene.graph[node]
        geom = scene.geometry[geom_name]
        vertices_seen += len(getattr(geom, "vertices", ()))
        if isinstance(geom, trimesh.Trimesh) and len(geom.faces):
            parts.append((geom, np.asarray(transform, dtype=np.float64)))
        else:
            skipped.append(type(geom).__name__)
    return parts, skipped, vertices_seen


def _concatenate(name: str, parts: list[tuple[Any, np.ndarray]],
                 file_tangents: list[np.ndarray | None] | None) -> tuple[MeshData, bool]:
    """``parts`` as one mesh; ``name`` starts each error (``model /path/x.glb``). ``file_tangents``:
    per part, the file's (N, 4) tangents with handedness, or None."""
    positions, normals, texcoords, indices = [], [], [], []
    colours: list[np.ndarray | None] = []
    extras: list[dict[str, np.ndarray]] = []
    file_uv: list[np.ndarray] = []  # as the file gave them, for telling NaN from too large
    frames: list[tuple[np.ndarray, np.ndarray] | None] = []  # per part, the file's tangents and binormals
    has_uv = True
    offset = 0
    for k, (geom, transform) in enumerate(parts):
        p = np.asarray(geom.vertices, dtype=np.float64)
        f = np.asarray(geom.faces, dtype=np.int64)
        if f.size and (int(f.min()) < 0 or int(f.max()) >= len(p)):
            bad = int(f.min()) if int(f.min()) < 0 else int(f.max())
            raise AssetError(f"{name}: a face refers to vertex {bad}, but its mesh has {len(p)} vertices "
                             f"(numbered 0 to {len(p) - 1}); the file is broken: re-export it")
        n = _file_normals(geom)
        source = None
        if n is None:
            # No normals in the file: smooth where faces meet gently, split along sharp edges.
            n, f, source = crease_normals(p, f)
            p = p[source]
        frame = None
        given = file_tangents[k] if file_tangents is not None else None
        if given is not None and source is None and len(given) == len(p):  # glTF: no NORMAL, no tangents
            # glTF's bitangent: w * cross(normal, tangent), in the file's space.
            frame = (given[:, :3], given[:, 3:] * np.cross(n, given[:, :3]))
        m3 = transform[:3, :3]
        if not np.array_equal(transform, _IDENTITY):  # most parts sit where the file put them: no copies
            p = p @ m3.T + transform[:3, 3]
            if frame is not None:  # directions along the surface: through the matrix itself
                frame = (frame[0] @ m3.T, frame[1] @ m3.T)
            # Normals go through the inverse transpose, as normal_model_to_world does on the GPU.
            try:
                n = n @ np.linalg.inv(m3)
            except np.linalg.LinAlgError:
                raise AssetError(f"{name}: a part's transform squashes it flat (its matrix is singular)") from None
            if np.linalg.det(m3) < 0.0:
                f = f[:, ::-1]  # a mirroring transform turns counter-clockwise into clockwise
        # Texcoords (u, v, 0), as the course framework passes them, made float32 at once (the very
        # rounding of a float64 copy cast later); beyond 32-bit floats they become inf, refused below.
        t = np.zeros((len(p), 3), dtype=np.float32)
        uv = getattr(geom.visual, "uv", None)
        if uv is not None and source is not None and len(uv) == len(geom.vertices):
            uv = np.asarray(uv)[source]
        if uv is not None and len(uv) == len(p):
            uv = np.asarray(uv, dtype=np.float64)[:, :2]
            with np.errstate(over="ignore"):
                t[:, :2] = uv
            file_uv.append(uv)
        else:
            has_uv = False
        frames.append(frame)
        rgba, named = part_colours(geom), part_arrays(geom)
        if source is not None:  # vertices split along creases: each copy takes its original's values
            rgba = rgba[source] if rgba is not None else None
            named = {key: a[source] for key, a in named.items()}
        colours.append(rgba)
        extras.append(named)
        positions.append(p)
        normals.append(n)
        texcoords.append(t)
        indices.append(f + offset)
        offset += len(p)

    # One part (most files): its arrays as they are, not copies of them.
    pos, nrm, tex, idx = (_joined(positions), _joined(normals), _joined(texcoords), _joined(indices))
    with np.errstate(over="ignore"):
        pos32 = pos.astype(np.float32)  # beyond 3.4e38 becomes inf: one finiteness check finds both
    if not (np.isfinite(pos32).all() and np.isfinite(tex).all()):
        if not (np.isfinite(pos).all() and all(np.isfinite(uv).all() for uv in file_uv)):
            raise AssetError(f"{name}: vertex positions or texture coordinates hold NaN or infinite values")
        raise AssetError(f"{name}: vertex positions or texture coordinates beyond 3.4e38, which 32-bit floats "
                         f"cannot hold; scale the model down in a modeller and re-export it")
    if not _some_area(pos, idx):
        raise AssetError(f"{name}: all of its {len(idx)} triangle(s) have zero area (their corners lie on one "
                         "line or point), so nothing of it would be drawn; re-export it with real faces")
    # Unit normals, divided in float64 and rounded once to float32, as a float64 copy cast later.
    length = _row_lengths(nrm)
    bad = ~np.isfinite(length) | (length < 1e-12)
    nrm32 = np.zeros(nrm.shape, dtype=np.float32)
    np.divide(nrm, length[:, None], out=nrm32, where=~bad[:, None])
    if bad.any():
        nrm32[bad] = _face_normal_fallback(pos, idx, bad)
    # Tangents the file has not are left to MeshData, which generates them when something first
    # reads them. Parts without texture coordinates have all-zero UVs: their triangles have no UV
    # area, so they get an arbitrary orthonormal frame, which keeps normal mapping finite.
    idx32 = idx.astype(np.uint32)
    tangents = _file_frame(positions, frames, pos32, nrm32, tex, idx32)
    colour32 = joined_extra(colours, [len(p) for p in positions], 4, 1.0) if any(c is not None for c in colours) \
        else None
    attributes = joined_arrays(name, extras, [len(p) for p in positions])
    try:
        # Every array was checked above (finite, in range, indices within the vertices): not again.
        mesh = MeshData._checked_by_caller(positions=pos32, normals=nrm32, texcoords=tex, indices=idx32,
                                           tangents=tangents[0] if tangents else None,
                                           binormals=tangents[1] if tangents else None,
                                           colours=colour32, attributes=attributes)
    except GeometryError as exc:
        raise AssetError(f"{name}: {exc}") from None
    return mesh, has_uv


def _file_frame(positions: list[np.ndarray], frames: list[tuple[np.ndarray, np.ndarray] | None], pos32: np.ndarray,
                nrm32: np.ndarray, tex: np.ndarray, idx32: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The file's tangents and binormals as unit float32 (N, 3), or None where no part has them.

    Parts without them (and vertices whose frame a transform or a zero normal left without length)
    get generated ones, as MeshData would generate them: the one case that costs a generation.
    """
    if all(frame is None for frame in frames):
        return None
    count = len(pos32)
    t64, b64 = np.zeros((count, 3)), np.zeros((count, 3))
    have = np.zeros(count, dtype=bool)
    start = 0
    for p, frame in zip(positions, frames, strict=True):
        if frame is not None:
            t64[start:start + len(p)], b64[start:start + len(p)] = frame
            have[start:start + len(p)] = True
        start += len(p)
    t_len, b_len = _row_lengths(t64), _row_lengths(b64)
    ok = have & np.isfinite(t_len) & np.isfinite(b_len) & (t_len > 1e-12) & (b_len > 1e-12)
    t32, b32 = np.zeros((count, 3), dtype=np.float32), np.zeros((count, 3), dtype=np.float32)
    np.divide(t64, t_len[:, None], out=t32, where=ok[:, None])
    np.divide(b64, b_len[:, None], out=b32, where=ok[:, None])
    if not ok.all():
        made_t, made_b = generate_tangents(pos32, nrm32, tex, idx32)
        t32[~ok], b32[~ok] = made_t[~ok], made_b[~ok]
    return t32, b32


def _row_lengths(a: np.ndarray) -> np.ndarray:
    """np.linalg.norm(a, axis=1), the same bits (the squares added left to right), without its
    (N, 3) temporaries."""
    x, y, z = a[:, 0], a[:, 1], a[:, 2]
    out: np.ndarray = np.sqrt(x * x + y * y + z * z)
    return out


def _some_area(pos: np.ndarray, idx: np.ndarray, block: int = 1 << 16) -> bool:
    """Whether any triangle has a non-zero area: block by block, stopping at the first (in a real
    model, the first block), so a million triangles cost neither the time nor the 72 MB of corners."""
    for start in range(0, len(idx), block):
        corners = pos[idx[start:start + block]]
        cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        if (np.linalg.norm(cross, axis=1) > 0.0).any():
            return True
    return False


_OBJ_ZERO_INDEX = re.compile(rb"^[ \t]*f[ \t][^\n#]*?(?<![^ \t/])0(?![^/ \t\r\n])", re.MULTILINE)


def _check_obj_zero_index(path: Path, text: bytes | None = None) -> None:
    """OBJ numbers vertices from 1 (negative numbers count back from the last); 0 means nothing,
    and trimesh would read it as "the last vertex", drawing a wrong triangle without a word.
    ``text``: the file's bytes, when the caller has read them."""
    data = path.read_bytes() if text is None else text
    start = _first_zero_index_line(data)
    if start is not None:
        line = data.count(b"\n", 0, start) + 1
        raise AssetError(f"model {path}:{line}: a face uses index 0, but OBJ numbers vertices, texture coordinates "
                         "and normals from 1; the file is broken or 0-based: re-export it (or add 1 to each index)")


def _lone_zero(w: NDArray[np.uint8]) -> NDArray[np.bool_]:
    """A "0" between separators: more than _OBJ_ZERO_INDEX's (any control byte counts), never fewer."""
    sep: NDArray[np.bool_] = (w <= 32) | (w == 47)  # controls (tab, CR, LF...), space, "/"
    zero: NDArray[np.bool_] = w[1:-1] == 48
    return zero & sep[:-2] & sep[2:]


def _first_zero_index_line(data: bytes) -> int | None:
    """Where the first line that _OBJ_ZERO_INDEX matches begins, or None.

    Only a line with a lone "0" can match, and only one that begins as a face line does ("f" and a
    blank, or blanks first): in a real file few lines or none, found by a numpy scan (the regex
    over the whole file took a second for a million faces). Those few are matched exactly.
    """
    a = np.frombuffer(data, dtype=np.uint8)
    known, known_start = 0, 0  # a position seen, and where its line begins: bounds the search back
    for hits in marked(data, _lone_zero):
        first, last = int(hits[0]), int(hits[-1])
        before = data.rfind(b"\n", known, first)
        newlines = np.flatnonzero(a[first:last] == 10) + first
        line_starts = np.concatenate([[before + 1 if before >= 0 else known_start], newlines + 1])
        starts = line_starts[np.searchsorted(newlines, hits)]
        known, known_start = last, int(starts[-1])
        lead, second = a[starts], a[np.minimum(starts + 1, len(a) - 1)]
        face_like = ((lead == 102) & ((second == 32) | (second == 9))) | (lead == 32) | (lead == 9)
        for start in np.unique(starts[face_like]).tolist():
            if _OBJ_ZERO_INDEX.match(data, start):
                return int(start)
    return None


def _gltf_missing_images(path: Path, doc: dict[str, Any]) -> list[ModelTexture]:
    """The material images of a glTF file that trimesh did not load (the caller keeps those it did):
    a texture with an error for a file that is not there, the file itself for one trimesh missed."""
    out: list[ModelTexture] = []
    try:
        for material in doc.get("materials", []):
            name = str(material.get("name", ""))
            pbr = material.get("pbrMetallicRoughness", {})
            for attr, ref, sampler in (("baseColorTexture", pbr.get("baseColorTexture"), "diffuse_texture"),
                                       ("normalTexture", material.get("normalTexture"), "normals_texture")):
                if not isinstance(ref, dict):
                    continue
                image = doc["images"][doc["textures"][ref["index"]]["source"]]
                uri = image.get("uri")
                if not isinstance(uri, str) or uri.startswith("data:"):
                    continue
                file = path.parent / unquote(uri)
                where = f"{path} material '{name}' {attr}"
                if file.is_file():  # there, under a name trimesh did not decode: loaded as a scene texture is
                    out.append(ModelTexture(sampler, where, file=file))
                else:
                    out.append(ModelTexture(sampler, where, error=(
                        f"{where} names the image '{uri}', which is not there ({file}); put the image there, or "
                        f"bind your own {sampler} to the node in the scene")))
    except (KeyError, IndexError, TypeError, AttributeError, OSError, ValueError):
        return out  # a malformed reference: trimesh read what it could, and so do we
    return out


_IDENTITY = np.eye(4)


def _joined(arrays: list[np.ndarray]) -> np.ndarray:
    return arrays[0] if len(arrays) == 1 else np.concatenate(arrays)


def _file_normals(geom: Any) -> np.ndarray | None:
    """The vertex normals the file gave, or None when it gave none.

    trimesh keeps normals read from a file in its cache and computes them on first access
    otherwise; asking only when they are cached avoids that computation (and the warning it logs
    without scipy), and lets shaderlab weight its own normals as it documents.
    """
    cache = getattr(geom, "_cache", None)
    try:
        present = cache is not None and "vertex_normals" in cache
    except TypeError:
        present = False
    if not present:
        return None
    n = np.asarray(geom.vertex_normals, dtype=np.float64)
    return n if n.shape == (len(geom.vertices), 3) else None


def _face_normal_fallback(pos: np.ndarray, idx: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """Unit normals for the vertices ``bad`` marks: the area-weighted normal of their faces, else +z."""
    face = np.cross(pos[idx[:, 1]] - pos[idx[:, 0]], pos[idx[:, 2]] - pos[idx[:, 0]])
    acc = np.zeros_like(pos)
    for corner in range(3):
        np.add.at(acc, idx[:, corner], face)
    out: np.ndarray = acc[bad]
    length = np.linalg.norm(out, axis=1)
    ok = length > 1e-300
    out[ok] /= length[ok, None]
    out[~ok] = (0.0, 0.0, 1.0)
    return out


def _material(path: Path, fmt: str, parts: list[tuple[Any, np.ndarray]],
              libraries: list[Path]) -> tuple[ModelMaterial, tuple[ModelTexture, ...]]:
    """The material of the part with the most triangles, mapped onto Phong names and samplers."""
    obj_materials = read_obj_materials(path, libraries) if fmt == "OBJ" else {}
    mapped: list[tuple[int, str, tuple[ModelMaterial, tuple[ModelTexture, ...]]]] = []
    for order, (geom, _) in enumerate(parts):
        source = getattr(geom.visual, "material", None)
        if source is None:
            continue
        name = str(getattr(source, "name", "") or "")
        if fmt == "OBJ":
            found = obj_materials.get(name)
            if found is None:
                continue
        elif type(source).__name__ == "PBRMaterial":
            found = material_from_pbr(source, str(path))
        else:
            continue
        mapped.append((-len(geom.faces) * 1_000_000 + order, name, found))  # most triangles, then trimesh's order
    if not mapped:
        return ModelMaterial(), ()
    mapped.sort(key=lambda item: item[0])
    names = {name for _, name, _ in mapped}
    if len(names) > 1:
        log.warning("%s: parts use %d materials (%s); one node draws with one, so it uses '%s'",
                    path, len(names), ", ".join(sorted(names)), mapped[0][1])
    return mapped[0][2]


def _no_triangles(path: Path, fmt: str, vertices: int, skipped: list[str]) -> str:
    if vertices == 0:
        return f"model {path} is empty: it has no vertices (is it a valid {fmt} file? re-export it with its mesh)"
    kinds = set(skipped)
    if kinds and kinds <= {"PointCloud", "Path3D", "Path2D"}:
        what = "points" if kinds == {"PointCloud"} else "lines"
        detail = _short_faces(path) if fmt == "OBJ" else None
        if detail is None and fmt == "PLY":
            detail = _ply_faces(path)
        return (f"model {path} has {vertices} vertices but no triangles: {detail or f'it holds only {what}'}; "
                "shaderlab draws triangle meshes (faces of 3 or more corners), so export it with faces")
    detail = (_short_faces(path) if fmt == "OBJ" else _ply_faces(path) if fmt == "PLY" else None)
    return (f"model {path} has {vertices} vertices but no triangles"
            f"{': ' + detail if detail else ''}; a face needs at least 3 corners (export it with its faces)")


def _short_faces(path: Path) -> str | None:
    """``line N: face with K corners`` for the first OBJ face, line or point of fewer than 3 corners."""
    with path.open("rb") as fh:
        for number, raw in enumerate(fh, start=1):
            parts = raw.split(b"#", 1)[0].split()
            if parts and parts[0] in (b"f", b"l", b"p") and (parts[0] != b"f" or len(parts) - 1 < 3):
                kind = {b"f": "a face", b"l": "a line", b"p": "a point"}[parts[0]]
                return f"line {number}: {kind} with {len(parts) - 1} corner(s)"
    return None


def _ply_faces(path: Path) -> str | None:
    """How many faces a PLY header declares, when they all had fewer than 3 corners."""
    with path.open("rb") as fh:
        for raw in fh:
            words = raw.split()
            if words[:2] == [b"element", b"face"] and len(words) > 2 and words[2].isdigit() and int(words[2]) > 0:
                return f"its {int(words[2])} face(s) have fewer than 3 corners"
            if words[:1] == [b"end_header"]:
                break
    return None
