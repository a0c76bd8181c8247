"""Materials and textures named inside model files, mapped onto the course's Phong names.

Two sources:

- OBJ: the ``.mtl`` files its ``mtllib`` lines name, read here (not through trimesh, which keeps
  only ``map_Kd``). ``Ka``, ``Kd``, ``Ks``, ``Ke`` -> ambient, diffuse, specular, emissive colours;
  ``Ns`` -> shininess; ``map_Kd`` -> ``diffuse_texture``, ``map_Ks`` -> ``specular_texture``,
  ``map_Bump`` / ``bump`` / ``norm`` -> ``normals_texture`` (exporters write tangent-space normal maps
  there), ``map_d`` -> ``opacity_texture``. Texture paths are taken relative to the ``.mtl`` file,
  then the model's folder; options such as ``-bm 1.0`` before the file name are skipped.
- glTF: trimesh's PBR material. ``baseColorFactor`` -> diffuse, ``emissiveFactor`` -> emissive,
  ``baseColorTexture`` -> ``diffuse_texture``, ``normalTexture`` -> ``normals_texture``. Metallic,
  roughness and occlusion have no Phong counterpart and are left out.

A texture whose file cannot be found is kept with an ``error``: it only becomes a failure when a
scene actually binds it, so a scene that overrides that sampler still loads.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from shaderlab import _log
from shaderlab.assets._images import ImageData, _to_array
from shaderlab.assets._scan import marked
from shaderlab.errors import AssetError

__all__ = ["ModelMaterial", "ModelTexture", "material_from_pbr", "mtl_texture_files", "read_obj_materials"]

log = _log.get(__name__)

Vec3 = tuple[float, float, float]

# MTL statement -> sampler name. Keys are lower case: MTL keywords are case-insensitive in practice.
_MTL_MAPS = {
    "map_kd": "diffuse_texture",
    "map_ks": "specular_texture",
    "map_bump": "normals_texture",
    "bump": "normals_texture",
    "norm": "normals_texture",
    "map_d": "opacity_texture",
}
_MTL_COLOURS = {"ka": "ambient", "kd": "diffuse", "ks": "specular", "ke": "emissive"}
# Texture-map options and how many values follow each (-o, -s, -t take one to three).
_MTL_OPTIONS = {
    "-blendu": 1, "-blendv": 1, "-bm": 1, "-boost": 1, "-cc": 1, "-clamp": 1, "-imfchan": 1,
    "-mm": 2, "-o": 3, "-s": 3, "-t": 3, "-texres": 1, "-type": 1,
}


@dataclass(frozen=True)
class ModelMaterial:
    """The Phong values a model file gives; None where it says nothing (the scene's default stays).

    Colours are linear RGB in [0, 1]; ``shininess`` is the Phong exponent (> 0).
    """

    name: str = ""
    ambient: Vec3 | None = None
    diffuse: Vec3 | None = None
    specular: Vec3 | None = None
    emissive: Vec3 | None = None
    shininess: float | None = None


@dataclass(frozen=True, eq=False)
class ModelTexture:
    """One texture a model names, for the sampler ``sampler`` (``diffuse_texture``...).

    Exactly one of ``file`` (an image on disk, loaded like any scene texture) and ``image``
    (decoded from the model file itself, flipped so texcoord (0, 0) is its bottom-left) is set.
    ``source`` says where the model names it (``"cube.mtl:7 map_Kd"``). ``error`` is set when the
    file could not be found: the text to show if a scene binds this texture.
    """

    sampler: str
    source: str
    file: Path | None = None
    image: ImageData | None = None
    error: str | None = None


def read_obj_materials(
    obj_path: Path, libraries: list[Path] | None = None
) -> dict[str, tuple[ModelMaterial, tuple[ModelTexture, ...]]]:
    """Every material of the ``.mtl`` files an OBJ names, by material name (first definition wins).

    ``libraries``: those files, when the caller has found them already (else the OBJ is read for
    its ``mtllib`` lines). A missing ``.mtl`` is logged and skipped: the model then draws with the
    scene's material.
    """
    out: dict[str, tuple[ModelMaterial, tuple[ModelTexture, ...]]] = {}
    for mtl in _mtllib_files(obj_path) if libraries is None else libraries:
        if not mtl.is_file():
            log.warning("%s: material library %s not found; drawing with the scene's material", obj_path, mtl)
            continue
        for name, value in _parse_mtl(mtl, obj_path.parent).items():
            out.setdefault(name, value)
    return out


def material_from_pbr(material: Any, label: str) -> tuple[ModelMaterial, tuple[ModelTexture, ...]]:
    """Map a trimesh ``PBRMaterial`` (from glTF) onto Phong names; ``label`` names the model file."""
    name = str(getattr(material, "name", "") or "")
    diffuse = _factor(getattr(material, "baseColorFactor", None))
    emissive = _factor(getattr(material, "emissiveFactor", None))
    textures: list[ModelTexture] = []
    for attr, sampler in (("baseColorTexture", "diffuse_texture"), ("normalTexture", "normals_texture")):
        img = getattr(material, attr, None)
        if img is None:
            continue
        where = f"{label} material '{name}' {attr}"
        try:
            pixels = _to_array(img)
        except (OSError, ValueError) as exc:
            raise AssetError(f"{where}: cannot decode the image: {exc}") from None
        textures.append(ModelTexture(sampler, where, image=ImageData(np.ascontiguousarray(pixels[::-1]), where)))
    return ModelMaterial(name=name, diffuse=diffuse, emissive=emissive), tuple(textures)


def _factor(value: Any) -> Vec3 | None:
    if value is None:
        return None
    a = np.asarray(value)
    if a.size < 3:
        return None
    rgb = a.ravel()[:3].astype(np.float64)
    if np.issubdtype(a.dtype, np.integer):  # trimesh stores colour factors as uint8 RGBA
        rgb = rgb / 255.0
    r, g, b = (float(np.clip(v, 0.0, 1.0)) for v in rgb)
    return (r, g, b)


# A line starting "mtllib" (any case): the rest of the line names the material files.
_MTLLIB = re.compile(rb"^[mM][tT][lL][lL][iI][bB]([^\n]*)", re.MULTILINE)


def _line_starting_m(w: NDArray[np.uint8]) -> NDArray[np.bool_]:
    after_newline: NDArray[np.bool_] = w[:-2] == 10
    m: NDArray[np.bool_] = (w[1:-1] | 32) == 109  # "m" or "M"
    return after_newline & m


def _mtllib_files(obj_path: Path, text: bytes | None = None) -> list[Path]:
    """The material files the ``mtllib`` lines of an OBJ name; ``text``: its bytes, if read already."""
    data = obj_path.read_bytes() if text is None else text
    files: list[Path] = []
    # Lines that begin with "m" are found by a numpy scan (a regex over every line of a million-face
    # OBJ took a third of a second); only those are matched.
    for hits in marked(data, _line_starting_m):
        for start in hits.tolist():
            found = _MTLLIB.match(data, start)
            if found is None:
                continue
            rest = found.group(1).decode("utf-8", "replace").strip()
            if not rest:
                continue
            whole = obj_path.parent / rest
            # One name with spaces, or several names separated by spaces.
            names = [rest] if whole.is_file() else rest.split()
            files.extend(obj_path.parent / n.replace("\\", "/") for n in names)
    return files


def _parse_mtl(mtl: Path, model_dir: Path) -> dict[str, tuple[ModelMaterial, tuple[ModelTexture, ...]]]:
    out: dict[str, tuple[ModelMaterial, tuple[ModelTexture, ...]]] = {}
    current: dict[str, Any] | None = None
    textures: dict[str, ModelTexture] = {}

    def finish() -> None:
        if current is not None:
            out.setdefault(current["name"], (ModelMaterial(**current), tuple(textures.values())))

    text = mtl.read_bytes().decode("utf-8", "replace")
    for number, line in enumerate(text.splitlines(), start=1):
        parts = line.split("#", 1)[0].split()
        if len(parts) < 2:
            continue
        key = parts[0].lower()
        if key == "newmtl":
            finish()
            current, textures = {"name": " ".join(parts[1:])}, {}
        elif current is None:
            continue
        elif key in _MTL_COLOURS:
            values = _floats(parts[1:4])
            if values is not None:
                rgb = values * 3 if len(values) == 1 else values
                if len(rgb) == 3:
                    current[_MTL_COLOURS[key]] = tuple(min(max(v, 0.0), 1.0) for v in rgb)
        elif key == "ns":
            values = _floats(parts[1:2])
            if values and values[0] > 0.0:
                current["shininess"] = values[0]
        elif key in _MTL_MAPS:
            sampler = _MTL_MAPS[key]
            if sampler in textures:
                continue  # map_Bump and norm both given: the first one wins
            name = _map_file_name(parts[1:])
            source = f"{mtl}:{number} {parts[0]}"
            if name is None:
                log.warning("%s: no file name after the options; ignored", source)
                continue
            textures[sampler] = _map_texture(sampler, name, source, mtl.parent, model_dir)
    finish()
    return out


def mtl_texture_files(mtl: Path, model_dir: Path) -> list[tuple[str, Path]]:
    """Every path a texture map of ``mtl`` may be read from (the candidates :func:`_map_texture`
    tries, and so trimesh's OBJ reader), each with where the ``.mtl`` names it (``"x.mtl:7 map_Kd"``):
    so a FIFO among them is refused before any reader opens it."""
    out: list[tuple[str, Path]] = []
    text = mtl.read_bytes().decode("utf-8", "replace")
    for number, line in enumerate(text.splitlines(), start=1):
        parts = line.split("#", 1)[0].split()
        if len(parts) < 2 or parts[0].lower() not in _MTL_MAPS:
            continue
        name = _map_file_name(parts[1:])
        if name is not None:
            out += [(f"{mtl}:{number} {parts[0]}", cand) for cand in _map_candidates(name, mtl.parent, model_dir)]
    return out


def _map_candidates(name: str, mtl_dir: Path, model_dir: Path) -> list[Path]:
    rel = Path(name)
    candidates = [rel] if rel.is_absolute() else [mtl_dir / rel, model_dir / rel]
    # Exporters often write the absolute path of the author's machine: try the bare file name too.
    candidates += [mtl_dir / rel.name, model_dir / rel.name]
    return list(dict.fromkeys(candidates))


def _map_file_name(tokens: list[str]) -> str | None:
    i = 0
    while i < len(tokens) and tokens[i].startswith("-") and _floats(tokens[i:i + 1]) is None:
        count = _MTL_OPTIONS.get(tokens[i].lower(), 3)
        i += 1
        taken = 0
        # Option values are numbers (or on/off, or a channel letter for -imfchan); stop at the file.
        while taken < count and i < len(tokens) - 1 and (
            _floats(tokens[i:i + 1]) is not None or tokens[i].lower() in ("on", "off", "r", "g", "b", "m", "l", "z")
        ):
            i += 1
            taken += 1
    rest = " ".join(tokens[i:]).strip()
    return rest.replace("\\", "/") if rest else None


def _map_texture(sampler: str, name: str, source: str, mtl_dir: Path, model_dir: Path) -> ModelTexture:
    seen = _map_candidates(name, mtl_dir, model_dir)
    for cand in seen:
        if cand.is_file():
            return ModelTexture(sampler, source, file=cand.resolve())
    looked = ", ".join(str(c) for c in seen)
    error = (f"{source}: texture file '{name}' not found; looked in: {looked} (put the image next to the .mtl "
             f"file, fix the path in it, or bind your own {sampler} in the scene)")
    return ModelTexture(sampler, source, file=seen[0], error=error)


def _floats(tokens: list[str]) -> list[float] | None:
    try:
        values = [float(t) for t in tokens]
    except ValueError:
        return None
    return values if values and all(np.isfinite(values)) else None
