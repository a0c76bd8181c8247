"""A model part's vertex arrays beyond the five: its colours and its further named arrays.

trimesh keeps PLY, OBJ and untextured glTF vertex colours as ``visual.vertex_colors`` (RGBA bytes),
a textured glTF's ``COLOR_0`` in ``visual.vertex_attributes["color"]``, glTF attributes named
``_NAME`` in ``vertex_attributes``, and a PLY's vertex properties in ``metadata["_ply_raw"]``. These
read them as float arrays and join several parts' into one mesh's (white colours, zero arrays
where a part has none). No GL.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shaderlab import _log

__all__ = ["joined_arrays", "joined_extra", "part_arrays", "part_colours"]

log = _log.get(__name__)

# PLY vertex properties that are the mesh's own arrays, not further attributes.
_PLY_OWN = frozenset({"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "alpha", "r", "g", "b", "a", "s", "t",
                      "u", "v", "texture_u", "texture_v", "texture_s", "texture_t"})


def part_colours(geom: Any) -> np.ndarray | None:
    """A part's vertex colours as (N, 4) float64 RGBA in [0, 1], or None where it has none."""
    visual = geom.visual
    raw = None
    if getattr(visual, "kind", None) == "vertex":  # PLY, OBJ and untextured glTF colours
        raw = visual.vertex_colors
    else:  # a textured glTF keeps COLOR_0 here
        attrs = getattr(visual, "vertex_attributes", None)
        if isinstance(attrs, dict) and "color" in attrs:
            raw = attrs["color"]
    if raw is None:
        return None
    a = np.asarray(raw)
    if a.ndim != 2 or a.shape[0] != len(geom.vertices) or a.shape[1] not in (3, 4) or not np.issubdtype(a.dtype, np.number):
        return None
    values = a / float(np.iinfo(a.dtype).max) if np.issubdtype(a.dtype, np.integer) else a.astype(np.float64)
    out = np.ones((len(a), 4))
    out[:, :a.shape[1]] = values
    return out


def part_arrays(geom: Any) -> dict[str, np.ndarray]:
    """A part's further per-vertex arrays by the file's names, each (N, K) float64."""
    n = len(geom.vertices)
    found: dict[str, Any] = {}
    attrs = getattr(geom, "vertex_attributes", None)
    if isinstance(attrs, dict):
        found.update(attrs)  # glTF's _NAME attributes
    raw = getattr(geom, "metadata", {}).get("_ply_raw")
    vertex = raw.get("vertex") if isinstance(raw, dict) else None
    data = vertex.get("data") if isinstance(vertex, dict) else None
    if isinstance(data, dict):  # a PLY's vertex properties, as trimesh read them
        for name, values in data.items():
            if str(name).lower() not in _PLY_OWN:
                found.setdefault(str(name), values)
    out: dict[str, np.ndarray] = {}
    for name, values in found.items():
        a = np.asarray(values)
        if a.ndim == 1:
            a = a[:, None]
        if a.ndim == 2 and a.shape[0] == n and 1 <= a.shape[1] <= 16 and np.issubdtype(a.dtype, np.number) \
                and not np.issubdtype(a.dtype, np.complexfloating):
            out[name] = a.astype(np.float64)
    return out


def joined_extra(parts: list[np.ndarray | None], counts: list[int], width: int, fill: float) -> np.ndarray:
    """Per-part (N, width) arrays as one float32 array; parts without one get ``fill``."""
    out = np.full((sum(counts), width), fill, dtype=np.float32)
    start = 0
    for a, count in zip(parts, counts, strict=True):
        if a is not None:
            with np.errstate(over="ignore"):
                out[start:start + count, :a.shape[1]] = a
        start += count
    return out


def joined_arrays(name: str, parts: list[dict[str, np.ndarray]], counts: list[int]) -> dict[str, np.ndarray]:
    """The parts' named arrays joined (zeros where a part lacks one); an array whose numbers per
    vertex differ between parts, or that holds NaN, is left out with a warning."""
    widths: dict[str, set[int]] = {}
    for part in parts:
        for key, a in part.items():
            widths.setdefault(key, set()).add(int(a.shape[1]))
    out: dict[str, np.ndarray] = {}
    for key, seen in widths.items():
        if len(seen) > 1:
            log.warning("%s: vertex array '%s' has %s numbers per vertex in different parts; it is left out", name, key,
                        " and ".join(str(w) for w in sorted(seen)))
            continue
        joined = joined_extra([part.get(key) for part in parts], counts, seen.pop(), 0.0)
        if not np.isfinite(joined).all():
            log.warning("%s: vertex array '%s' holds NaN or infinite values (or values beyond 3.4e38); it is left out",
                        name, key)
            continue
        out[key] = joined
    return out
