"""``shaderlab init DIR``: a folder a student can start from. No GL here.

It holds ``scene.toml`` (a skybox, a normal-mapped brick sphere and a Phong torus, all from the
shipped ``builtin:`` assets), editable copies of the three technique shaders the scene uses
(``shaders/phong.*``, ``shaders/normal_mapping.*``, ``shaders/skybox.*``, registered in the scene
under the built-in programs' names, so they replace them), and a ``README.md`` of the commands.

Library files the technique shaders ``#include`` (``#include "shaderlab/lighting.glsl"``) are copied
too, beside them under ``shaders/``: an include is looked for next to the including file first, so
the copies are what draws, and the folder renders the same whatever shaderlab version is installed
later. Deleting a copied library file makes the include fall back to the built-in one.

Nothing is ever overwritten: a file that exists is skipped and reported.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from shaderlab._atomic import atomic_file
from shaderlab.errors import ShaderlabError, what_is
from shaderlab.scene import glsl_dir

__all__ = ["SCHEMA_FILE", "STARTER_PROGRAMS", "InitResult", "init_folder", "scene_with_schema", "starter_files",
           "write_files"]

#: The technique programs the starter scene draws with, copied into ``shaders/``.
STARTER_PROGRAMS: tuple[str, ...] = ("phong", "normal_mapping", "skybox")

_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*(?:"([^"\n]+)"|<([^>\n]+)>)', re.MULTILINE)

#: The JSON schema written beside a folder's ``scene.toml``, which the scene's first line names.
SCHEMA_FILE = "scene.schema.json"

_SCENE = """\
# A starter scene: a brick sphere with normal mapping, a Phong torus and a cube-map skybox.
# Shaders in shaders/ are yours to edit: they replace the built-in programs of the same name.
# With `shaderlab view scene.toml` running, save a shader and the picture updates.
name = "starter"

[camera]
position = [0.0, 1.0, 7.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y = 45.0

[light]
position = [-2.0, 4.0, 2.0]

[render]
size = [1280, 720]
background = [0.1, 0.1, 0.1]

[programs.phong]
vertex = "shaders/phong.vert"
fragment = "shaders/phong.frag"

[programs.normal_mapping]
vertex = "shaders/normal_mapping.vert"
fragment = "shaders/normal_mapping.frag"

[programs.skybox]
vertex = "shaders/skybox.vert"
fragment = "shaders/skybox.frag"

[textures.sky]
cube = "builtin:cubemaps/sky"

[textures.brick_diffuse]
file = "builtin:textures/brick_diffuse.png"

[textures.brick_specular]
file = "builtin:textures/brick_specular.png"

[textures.brick_normal]
file = "builtin:textures/brick_normal.png"

[[nodes]]
name = "skybox"
shape = { type = "sphere", radius = 20.0, longitude_splits = 100, latitude_splits = 100 }
program = "skybox"
cull = "none"   # the camera is inside the sphere
textures = { cube_map = "sky" }

[[nodes]]
name = "bricks"
shape = { type = "sphere", radius = 1.2, longitude_splits = 100, latitude_splits = 100 }
program = "normal_mapping"
translate = [-1.5, 0.0, 0.0]
textures = { diffuse_texture = "brick_diffuse", specular_texture = "brick_specular", normals_texture = "brick_normal" }
material = { ambient = [0.1, 0.1, 0.1], diffuse = [0.7, 0.2, 0.4], specular = [1.0, 1.0, 1.0], shininess = 10.0 }
uniforms = { use_normal_mapping = true }

[[nodes]]
name = "ring"
shape = { type = "torus", major_radius = 1.0, minor_radius = 0.35, major_splits = 63, minor_splits = 31 }
program = "phong"
translate = [1.6, 0.0, 0.0]
rotate = [60.0, 0.0, 0.0]
material = { ambient = [0.1, 0.1, 0.1], diffuse = [0.2, 0.45, 0.8], specular = [1.0, 1.0, 1.0], shininess = 40.0 }
"""

_README = """\
# Starter scene

`scene.toml` draws a normal-mapped brick sphere, a Phong torus and a skybox with the shaders in
`shaders/`. Those are copies of shaderlab's built-in `phong`, `normal_mapping` and `skybox`
programs, registered under the same names, so editing them changes the picture.
{library}
## Commands

```sh
shaderlab view scene.toml                     # a window; saving a shader reloads it
shaderlab render scene.toml -o scene.png      # the same picture, headless, to a PNG
shaderlab check scene.toml                    # compile every program and report problems
```

- `view` shows compiler errors at the right file and line, and keeps drawing the last shader
  that compiled while you fix one.
- `render` takes `--size 640x360`, `--program NODE=PROGRAM` (e.g. `--program bricks=phong`) and
  `--set NODE.UNIFORM=VALUE` (e.g. `--set bricks.use_normal_mapping=false`).
- `shaderlab list` shows the built-in programs, scenes and assets (`builtin:...`) you can use.

Vertex attributes: location 0 `vertex`, 1 `normal`, 2 `texcoord` (vec3), 3 `tangent`, 4
`binormal`. Uniforms the renderer sets: `vertex_model_to_world`, `normal_model_to_world`,
`vertex_world_to_clip`, `light_position`, `camera_position`, `ambient_colour`, `diffuse_colour`,
`specular_colour`, `emissive_colour`, `shininess_value`, `has_<sampler>` and `use_normal_mapping`.
"""

_LIBRARY_NOTE = """
The files under `shaders/` that the technique shaders `#include` ({names}) are copies of
shaderlab's shader library: the copies are used because an include is looked for beside the file
that includes it first. Delete one to use the built-in version again.
"""


@dataclass
class InitResult:
    """What :func:`init_folder` did: files written and files left alone because they existed."""

    folder: Path
    written: list[Path] = field(default_factory=list)
    skipped: list[Path] = field(default_factory=list)


def starter_files() -> dict[str, str]:
    """Every file of the starter folder, by path relative to it (``/``-separated), with its text."""
    root = glsl_dir()
    files: dict[str, str] = {}
    library: list[str] = []
    for program in STARTER_PROGRAMS:
        for stage in ("vert", "frag"):
            source = root / f"{program}.{stage}"
            if not source.is_file():
                raise ShaderlabError(f"the built-in shader {source} is missing: reinstall shaderlab")
            files[f"shaders/{program}.{stage}"] = source.read_text(encoding="utf-8")
            _copy_includes(source, "shaders/", root, files, library)
    note = _LIBRARY_NOTE.format(names=", ".join(f"`{n}`" for n in library)) if library else ""
    return {**scene_with_schema(_SCENE), **files, "README.md": _README.format(library=note)}


def scene_with_schema(scene: str) -> dict[str, str]:
    """``scene.toml`` holding ``scene`` under a ``#:schema`` first line, and the schema it names
    beside it: editors that read the line (Taplo, Even Better TOML) complete and check the keys.
    Both ``init`` and ``init --exercise`` write their scene through this."""
    from shaderlab.scene._schema import schema_text

    return {"scene.toml": f"#:schema ./{SCHEMA_FILE}\n{scene}", SCHEMA_FILE: schema_text()}


def init_folder(folder: str | os.PathLike[str]) -> InitResult:
    """Write the starter folder into ``folder`` (made if needed), never overwriting a file."""
    return write_files(folder, starter_files())


def write_files(folder: str | os.PathLike[str], files: dict[str, str]) -> InitResult:
    """Write ``files`` (relative path -> text) into ``folder`` (made if needed), never overwriting."""
    dest = Path(folder)
    if os.path.exists(dest) and not os.path.isdir(dest):  # os.path: no exception for a name too long
        raise ShaderlabError(f"{dest} is {what_is(dest)}, not a folder; give a folder for the starter scene "
                             "(it may exist already)")
    result = InitResult(dest)
    for rel, text in files.items():
        path = dest / rel
        if os.path.exists(path):
            result.skipped.append(path)
            continue
        try:
            # Whole or not at all, and never over a file that appeared meanwhile (exclusive).
            with atomic_file(path, "w", encoding="utf-8", newline="\n", exclusive=True) as fh:
                fh.write(text)
        except FileExistsError:
            result.skipped.append(path)
            continue
        result.written.append(path)
    return result


def _copy_includes(source: Path, base: str, root: Path, files: dict[str, str], library: list[str]) -> None:
    """Add the built-in library files ``source`` includes (and those they include) to ``files``.

    Each keeps its place relative to the built-in folder, under ``base`` (``shaders/``, where the
    copy of ``source`` is), so the same ``#include "shaderlab/lighting.glsl"`` finds the copy
    beside the copied technique shader. ``#include <...>`` skips the including file's folder and
    searches the scene's folder, so those copies go to the folder's top instead.
    """
    text = source.read_text(encoding="utf-8")
    for match in _INCLUDE.finditer(text):
        name = match.group(1) or match.group(2)
        candidates = ([source.parent / name] if match.group(1) else []) + [root / name]
        found = next((c for c in candidates if c.is_file()), None)
        if found is None:
            continue  # not a built-in library file: the include resolves as the user arranges
        try:
            rel = found.resolve().relative_to(root.resolve()).as_posix()
        except ValueError:
            continue
        where = base if match.group(1) else ""
        key = f"{where}{rel}"
        if key in files:
            continue
        files[key] = found.read_text(encoding="utf-8")
        library.append(key)
        _copy_includes(found, where, root, files, library)
