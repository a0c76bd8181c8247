"""``shaderlab init DIR --exercise``: the assignment's folder, the techniques left to write. No GL.

It holds the course's scene (:func:`~shaderlab.course.exercise_scene_text`, with the ``#:schema``
line and ``scene.schema.json`` beside it, as plain ``init`` writes them), the ``phong``,
``skybox`` and ``normal_mapping`` shaders with TODO bodies that compile and draw a placeholder, at
the paths plain ``shaderlab init`` writes the finished ones (``shaders/NAME.vert`` and ``.frag``),
and a README of the steps. The reference pictures in ``references/`` are rendered by
:func:`~shaderlab.course.write_references` (GL); :func:`init_exercise` calls it.

Nothing is ever overwritten: a file that exists is skipped and reported.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from shaderlab.course._views import TECHNIQUES, VIEWS, exercise_scene_text
from shaderlab.errors import ShaderlabError
from shaderlab.starter import InitResult, scene_with_schema, write_files

__all__ = ["REFERENCES", "exercise_files", "starter_shader_files"]

#: The folder of reference pictures inside an exercise folder.
REFERENCES = "references"


def starter_shader_files() -> dict[str, str]:
    """The TODO shaders by file name (``phong.vert``...), as the exercise writes them."""
    root = Path(str(resources.files("shaderlab") / "course" / "starter"))
    files: dict[str, str] = {}
    for technique in TECHNIQUES:
        for stage in ("vert", "frag"):
            path = root / f"{technique}.{stage}"
            if not path.is_file():
                raise ShaderlabError(f"the starter shader {path} is missing: reinstall shaderlab")
            files[f"{technique}.{stage}"] = path.read_text(encoding="utf-8")
    return files


def exercise_files() -> dict[str, str]:
    """Every text file of the exercise folder by relative path (``/``-separated)."""
    shaders = {f"shaders/{name}": text for name, text in starter_shader_files().items()}
    views = "\n".join(f"| `{REFERENCES}/{v.file}` | {v.technique} |" for v in VIEWS)
    return {**scene_with_schema(exercise_scene_text()), **shaders, "README.md": _README.format(views=views)}


def write_exercise_files(folder: str | os.PathLike[str]) -> InitResult:
    """Write :func:`exercise_files` into ``folder``, never overwriting a file."""
    return write_files(folder, exercise_files())


_README = """\
# The assignment: Phong shading, a skybox and normal mapping

`scene.toml` is the course's scene: the demo sphere inside a skybox sphere, one point light. Its
programs `phong`, `skybox` and `normal_mapping` are the shaders in `shaders/`, and their bodies
are yours to write: each `TODO` says what to compute. As written they compile and draw a
placeholder (a flat sphere, a flat sky), so you can start from a picture.

## Steps

1. `shaderlab view scene.toml` opens the scene. Keep it open: each save of a shader reloads it,
   and a compile error shows at its file and line while the last good shader keeps drawing. The
   demo sphere starts on your `phong`; the Scene panel switches its program (your `phong` and
   `normal_mapping`, and the built-in `normal`, `texcoord`, `tangent`, `binormal` views that help
   to debug). Every shader is compiled on each save, drawn or not: a mistake in one that no node
   draws is reported too, marked "not drawn now".
2. Phong: `shaders/phong.vert` hands the world-space position and normal on; `shaders/phong.frag`
   computes ambient + diffuse + specular.
3. The skybox: `shaders/skybox.vert` hands the direction on; `shaders/skybox.frag` looks it up in
   the cube map.
4. Normal mapping: `shaders/normal_mapping.vert` hands the tangent frame on;
   `shaders/normal_mapping.frag` reads the normal map through the TBN matrix and shades with Phong.
   `shaderlab render scene.toml --set demo.use_normal_mapping=false -o off.png` shows it off.
5. `shaderlab grade .` checks your work: it renders each technique from the views below and
   compares with the pictures in `{references}/`, printing PASS or FAIL per technique, the PSNR,
   the share of pixels off and, for a FAIL it recognizes, the likely cause. `shaderlab grade .
   --diff diffs/` writes heat maps of where your pictures differ. It exits 0 when all pass.

| reference | technique |
|---|---|
{views}

The grader draws each technique alone, with the scene's materials but not always its sphere:
Phong is graded on a coarse sphere moved, turned and squashed, normal mapping on the sphere turned
and lit from beside the camera, so that a normal taken through the wrong matrix or not normalized
shows. The pictures in `{references}/` show each view; in the viewer, G draws your technique the
grader's way and V steps through its views. What it reads must be inside this folder (an `#include` of a file elsewhere is an
error); shaderlab's own library (`#include "shaderlab/lighting.glsl"`) is allowed. `{references}/mistakes/`
holds pictures of known mistakes, which the grader compares a failing picture with.

Vertex attributes: location 0 `vertex`, 1 `normal`, 2 `texcoord` (vec3), 3 `tangent`, 4
`binormal`. Uniforms the renderer sets: `vertex_model_to_world`, `normal_model_to_world`,
`vertex_world_to_clip`, `light_position`, `camera_position`, `ambient_colour`, `diffuse_colour`,
`specular_colour`, `shininess_value`, the samplers with `has_<sampler>`, and `use_normal_mapping`.
""".replace("{references}", REFERENCES)
