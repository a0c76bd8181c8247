"""Scene files: TOML in, validated dataclasses out.

Every mistake raises SceneError with the file, the line where it can be found, the key, the value
and what would be valid. TOML's parser gives no line numbers for values, so ``_Locator`` finds them
in the text; a line is a pointer for the reader, the key path is what identifies the value.

Confined loading (``root``, as ``shaderlab grade`` reads a student's submission): every file the
scene names (shaders, textures, cube maps, models) must lie inside ``root``, symbolic links
followed, or be a ``builtin:`` asset; relative paths are looked for in the scene's folder only (no
``--shader-dir``, no fall-back to the built-in files), and every program's ``#include`` is confined
the same way. A path that leaves the folder is a SceneError naming the key and the path.
"""

from __future__ import annotations

import functools
import inspect
import math
import os
import re
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from shaderlab import geometry
from shaderlab.assets import BUILTIN_PREFIX, CUBE_FACES, ModelData, load_model, model_files, resolve_builtin
from shaderlab.errors import AssetError, GeometryError, SceneError, ShaderError
from shaderlab.scene._builtins import builtin_scene_path, builtin_scenes, glsl_dir
from shaderlab.scene._model import (
    Camera,
    Light,
    Material,
    Node,
    ProgramSpec,
    RenderSettings,
    Scene,
    ShapeSpec,
    TextureSpec,
)
from shaderlab.scene._paths import scene_path
from shaderlab.scene._text import _did_you_mean, _Locator, _show, _toml_key, _vec, uniform_entries
from shaderlab.scene._validate import validate_scene
from shaderlab.shaders import define_text, stage_for_path
from shaderlab.shaders._include import is_inside

__all__ = ["SHAPES", "load_scene", "parse_scene", "resolve_scene_source"]

SHAPES: dict[str, Callable[..., geometry.MeshData]] = {
    "sphere": geometry.sphere,
    "torus": geometry.torus,
    "quad": geometry.quad,
    "circle_ring": geometry.circle_ring,
    "fullscreen_triangle": geometry.fullscreen_triangle,
}

_TOP_KEYS = ("name", "camera", "light", "render", "programs", "textures", "nodes")
_CAMERA_KEYS = ("position", "target", "up", "fov_y", "near", "far")
_NODE_KEYS = (
    "name", "shape", "program", "textures", "material", "uniforms",
    "translate", "rotate", "scale", "cull", "instances", "blend", "depth_write", "view_translation",
    "visible", "children",
)
_MATERIAL_KEYS = ("ambient", "diffuse", "specular", "emissive", "shininess")
# shape = { type = "model", file = "x.obj" }: a model file instead of a built-in shape.
_MODEL = "model"
_CULL_MODES = ("none", "back", "front")
_BLEND_MODES = ("none", "alpha", "additive")
_LIGHT_VECTORS = ("position", "colour", "ambient", "diffuse", "specular", "direction")
_LIGHT_NUMBERS = ("constant", "linear", "quadratic")
# The most instances one node draws: past this a typo (a million) would stall the frame.
_MAX_INSTANCES = 1_000_000


def resolve_scene_source(source: str | os.PathLike[str]) -> Path:
    """A scene file path, or the file of a built-in scene name (``default``, ``shapes``...)."""
    path = Path(source)
    if path.is_file():
        return path.resolve()
    if path.is_dir():
        raise SceneError(f"{path.resolve()}: is a folder; give a scene .toml file")
    if isinstance(source, str) and "/" not in source and not source.endswith(".toml"):
        builtin = builtin_scene_path(source)
        if builtin is not None:
            return builtin
        names = builtin_scenes()
        raise SceneError(
            f"no scene file '{source}' and no built-in scene of that name{_did_you_mean(source, names)}; "
            f"built-in scenes: {', '.join(names)} (or give the path of a .toml file)"
        )
    raise SceneError(f"scene file not found: {path.resolve()}")


def load_scene(source: str | os.PathLike[str], shader_dirs: Sequence[str | os.PathLike[str]] = (), *, root: str | os.PathLike[str] | None = None,
               progress: Progress | None = None) -> Scene:
    """Read and validate a scene file (or built-in scene name); paths resolve relative to the
    file, then each of ``shader_dirs``, then the built-ins. ``root`` confines every path to that
    folder (see the module docstring). ``progress(stage, done, total)``, where given, is told how
    the load goes (each node read, each model file)."""
    path = resolve_scene_source(source)
    try:
        raw = path.read_bytes().decode("utf-8-sig")  # -sig: a byte-order mark (Notepad writes one) is dropped
    except UnicodeDecodeError as exc:
        raise SceneError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise SceneError(f"{path}: cannot read: {exc.strerror}") from None
    return parse_scene(raw, path, shader_dirs, root=root, progress=progress)


def parse_scene(text: str, path: Path, shader_dirs: Sequence[str | os.PathLike[str]] = (), *, root: str | os.PathLike[str] | None = None,
                base: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> Scene:
    """Validate TOML ``text`` as a scene; ``path`` names it in errors and anchors relative paths
    (``base``, where given, anchors them instead); ``root`` confines them (module docstring)."""
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise SceneError(_TOO_DEEP.format(path=path)) from None
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        if m:
            where = f"{path}:{m.group(1)}:{m.group(2)}"
        elif "(at end of document)" in msg:
            # Something left open (an array, a string, a table) runs to the end of the file.
            lines = text.splitlines() or [""]
            where = f"{path}:{len(lines)}:{len(lines[-1]) + 1}"
        else:
            where = str(path)
        detail = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", msg)
        if "(at end of document)" in msg:
            detail += " at the end of the file (is a bracket or a quote left open?)"
        raise SceneError(f"{where}: invalid TOML: {detail}") from None
    try:
        return _Parser(text, path, shader_dirs, root=root, base=base, progress=progress).scene(data)
    except RecursionError:
        raise SceneError(_TOO_DEEP.format(path=path)) from None


#: ``progress(stage, done, total)``: told how a load goes (``total`` 0 when a stage has no count).
Progress = Callable[[str, int, int], None]

_TOO_DEEP = ("{path}: nested too deeply to read (about 150 levels of children, tables or arrays inside one "
             "another is the most); flatten the hierarchy")
# Vertex data, uniforms and matrices are 32-bit floats: a larger value would become infinity.
_FLOAT32_MAX = 3.4028234663852886e38
# The depth buffer has 24 bits: beyond about 1.6e7 x near every depth rounds to the far plane's, and
# the geometry there is not drawn. far / near up to 1e7 keeps everything up to far visible.
_MAX_FAR_NEAR = 1e7


class _Parser:
    def __init__(self, text: str, path: Path, shader_dirs: Sequence[str | os.PathLike[str]], *, root: str | os.PathLike[str] | None = None,
                 base: str | os.PathLike[str] | None = None, progress: Progress | None = None) -> None:
        self.path = path
        self.progress = progress
        self.base = Path(base) if base is not None else path.parent
        self.root = Path(root).resolve() if root is not None else None
        # Confined, only the scene's own folder is searched: no shader folders, no built-in fall-back.
        self.shader_dirs = [Path(d) for d in shader_dirs] if self.root is None else []
        self.loc = _Locator(text.splitlines())
        self.checked_shapes: set[ShapeSpec] = set()
        # Model files read while parsing, and the textures they bring (added to the scene's).
        self.models: dict[ShapeSpec, ModelData] = {}
        self.model_textures: dict[str, TextureSpec] = {}
        # id(node) -> (line of its name or table, line to search its keys from), for validate_scene.
        self.node_lines: dict[int, tuple[int | None, int | None]] = {}

    # -- errors -----------------------------------------------------------------------------

    def fail(self, line: int | None, where: str, problem: str) -> SceneError:
        head = f"{self.path}:{line}" if line else str(self.path)
        return SceneError(f"{head}: {where}: {problem}")

    def check_keys(self, table: dict[str, Any], valid: Sequence[str], where: str, line: int | None,
                   *, top: bool = False) -> None:
        for key in table:
            if key not in valid:
                hint = _did_you_mean(key, valid)
                found = self.loc.section(key) if top else self.loc.key(key, line)
                raise self.fail(
                    found or line, where,
                    f"unknown key '{key}'{hint}; valid keys: {', '.join(valid)}",
                )

    def table(self, value: Any, where: str, line: int | None) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(line, where, f"must be a table, got {_show(value)}")
        return value

    def number(self, value: Any, where: str, line: int | None, *, positive: bool = False) -> float:
        # An int is never NaN; math.isfinite would overflow on a 400-digit one (the range check takes it).
        if isinstance(value, bool) or not isinstance(value, int | float) or (isinstance(value, float) and not math.isfinite(value)):
            raise self.fail(line, where, f"must be a number, got {_show(value)}")
        if abs(value) > _FLOAT32_MAX:
            raise self.fail(line, where, f"must be between -3.4e38 and 3.4e38 (a 32-bit float), got {_show(value)}")
        if positive and value <= 0:
            raise self.fail(line, where, f"must be > 0, got {value}")
        return float(value)

    def vec3(self, value: Any, where: str, line: int | None) -> tuple[float, float, float]:
        if not isinstance(value, list) or len(value) != 3 or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and (isinstance(v, int) or math.isfinite(v)) for v in value
        ):
            raise self.fail(line, where, f"must be a list of 3 numbers like [0.0, 1.0, 0.0], got {_show(value)}")
        if any(abs(v) > _FLOAT32_MAX for v in value):
            raise self.fail(line, where, f"numbers must be between -3.4e38 and 3.4e38 (32-bit floats), got {_show(value)}")
        x, y, z = (float(v) for v in value)
        return (x, y, z)

    # -- sections ---------------------------------------------------------------------------

    def scene(self, data: dict[str, Any]) -> Scene:
        self.check_keys(data, _TOP_KEYS, "top level", 1, top=True)
        name = data.get("name", self.path.stem)
        if not isinstance(name, str) or not name:
            raise self.fail(self.loc.key("name", 1), "name", f"must be a non-empty string, got {_show(name)}")
        if re.search(r"[/\\\x00-\x1f\x7f]", name):
            raise self.fail(self.loc.key("name", 1), "name",
                            f"names output files (shaderlab-out/<name>.png, references <name>.png), so it cannot hold "
                            f"'/', '\\' or control characters; got {name!r}")
        scene = Scene(name=name, path=self.path)
        if "camera" in data:
            scene.camera = self.camera(data["camera"])
        if "light" in data:
            line = self.loc.section("light")
            light = self.table(data["light"], "[light]", line)
            self.check_keys(light, (*_LIGHT_VECTORS, *_LIGHT_NUMBERS), "[light]", line)
            values: dict[str, Any] = {}
            for key in _LIGHT_VECTORS:
                if key in light:
                    values[key] = self.vec3(light[key], f"[light] {key}", self.loc.key(key, line))
            for key in _LIGHT_NUMBERS:
                if key in light:
                    values[key] = self.number(light[key], f"[light] {key}", self.loc.key(key, line))
            scene.light = Light(**values)
        if "render" in data:
            scene.render = self.render(data["render"])
        line = self.loc.section("programs")
        for name, spec in self.table(data.get("programs", {}), "[programs]", line).items():
            scene.programs[name] = self.program(name, spec)
        line = self.loc.section("textures")
        for name, spec in self.table(data.get("textures", {}), "[textures]", line).items():
            scene.textures[name] = self.texture(name, spec)
        nodes = data.get("nodes", [])
        if not isinstance(nodes, list):
            raise self.fail(self.loc.section("nodes"), "nodes", "must be an array of tables: write [[nodes]] before each node")
        for i, raw in enumerate(nodes):
            if self.progress is not None:
                self.progress("reading nodes", i, len(nodes))
            header = self.loc.table("nodes", i)
            if header is None:  # nodes = [ { ... }, ... ] written inline: find each by its name
                scene.nodes.append(self.node(raw, f"nodes[{i}]", self.loc.section("nodes"), child=True))
            else:
                scene.nodes.append(self.node(raw, f"nodes[{i}]", header))
        for name, spec in self.model_textures.items():
            scene.textures.setdefault(name, spec)
        validate_scene(scene, self)
        return scene

    def camera(self, value: Any) -> Camera:
        line = self.loc.section("camera")
        cam = self.table(value, "[camera]", line)
        self.check_keys(cam, _CAMERA_KEYS, "[camera]", line)
        c = Camera()
        for key in ("position", "target", "up"):
            if key in cam:
                setattr(c, key, self.vec3(cam[key], f"[camera] {key}", self.loc.key(key, line)))
        for key in ("fov_y", "near", "far"):
            if key in cam:
                setattr(c, key, self.number(cam[key], f"[camera] {key}", self.loc.key(key, line),
                                            positive=key != "fov_y"))
        if not 0.0 < c.fov_y < 180.0:
            raise self.fail(self.loc.key("fov_y", line), "[camera] fov_y",
                            f"must be between 0 and 180 degrees (exclusive), got {c.fov_y}; 45.0 is usual")
        if c.far <= c.near:
            raise self.fail(self.loc.key("far", line), "[camera] far", f"must be greater than near ({c.near}), got {c.far}")
        if c.far / c.near > _MAX_FAR_NEAR:
            key = "near" if "near" in cam else "far"
            raise self.fail(self.loc.key(key, line), f"[camera] {key}",
                            f"far / near is {c.far / c.near:.3g} (near = {c.near:g}, far = {c.far:g}): the 24-bit depth "
                            f"buffer would round every depth beyond about {1.6e7 * c.near:.3g} to the far plane and draw "
                            f"nothing there; keep far / near at most 1e7: raise near to {c.far / _MAX_FAR_NEAR:g} or "
                            f"more, or lower far")
        direction = [t - p for t, p in zip(c.target, c.position)]
        if math.hypot(*direction) == 0.0:
            raise self.fail(self.loc.key("target" if "target" in cam else "position", line), "[camera]",
                            f"position and target are the same point {_vec(c.position)}; "
                            "move the camera away from what it looks at")
        cross = (direction[1] * c.up[2] - direction[2] * c.up[1],
                 direction[2] * c.up[0] - direction[0] * c.up[2],
                 direction[0] * c.up[1] - direction[1] * c.up[0])
        if math.hypot(*cross) <= 1e-9 * math.hypot(*direction) * max(math.hypot(*c.up), 1e-300):
            hint = "[0.0, 0.0, -1.0]" if abs(direction[1]) > 0 else "[0.0, 1.0, 0.0]"
            problem = ("is zero" if math.hypot(*c.up) == 0.0 else
                       f"is parallel to the view direction {_vec(direction)} (from position {_vec(c.position)} "
                       f"to target {_vec(c.target)})")
            raise self.fail(self.loc.key("up" if "up" in cam else "position", line), "[camera] up",
                            f"up {_vec(c.up)} {problem}; set up to a direction across the view, e.g. up = {hint}")
        try:
            c.view_matrix()
        except ValueError as exc:  # what the checks above missed (an up vector of length 1e-12...)
            raise self.fail(self.loc.key("up" if "up" in cam else "position", line), "[camera]", str(exc)) from None
        return c

    def render(self, value: Any) -> RenderSettings:
        line = self.loc.section("render")
        r = self.table(value, "[render]", line)
        self.check_keys(r, ("size", "background"), "[render]", line)
        s = RenderSettings()
        if "size" in r:
            size = r["size"]
            ok = isinstance(size, list) and len(size) == 2 and all(
                isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 16384 for v in size
            )
            if not ok:
                raise self.fail(self.loc.key("size", line), "[render] size",
                                f"must be [width, height] in whole pixels from 1 to 16384, got {_show(size)}")
            s.size = (size[0], size[1])
        if "background" in r:
            s.background = self.vec3(r["background"], "[render] background", self.loc.key("background", line))
        return s

    def program(self, name: str, value: Any) -> ProgramSpec:
        line = self.loc.table(f"programs.{_toml_key(name)}") or self.loc.key(name, self.loc.table("programs"))
        where = f"program '{name}'"
        spec = self.table(value, where, line)
        self.check_keys(spec, ("vertex", "fragment", "defines"), where, line)
        files = {}
        for stage in ("vertex", "fragment"):
            if stage not in spec:
                raise self.fail(line, where, f"needs a '{stage}' file, e.g. {stage} = \"shaders/{name}.{stage[:4]}\"")
            files[stage] = self.file(spec[stage], f"{where} {stage}", self.loc.key(stage, line), shaders=True)
            try:
                named = stage_for_path(files[stage])
            except ShaderError:  # .glsl, .txt...: the extension says nothing, the key decides
                named = stage
            if named != stage:  # compiled as `stage` anyway, it fails with messages about something else
                other = "fragment" if stage == "vertex" else "vertex"
                hint = f" (are {stage} and {other} swapped?)" if named == other else ""
                raise self.fail(self.loc.key(stage, line), f"{where} {stage}",
                                f"'{spec[stage]}' is a {named} shader by its extension, not a {stage} shader; "
                                f"give a .{stage[:4]} file here{hint}")
        defines = self.defines(spec.get("defines", {}), where, self.loc.key("defines", line) if "defines" in spec else line)
        return ProgramSpec(name, files["vertex"], files["fragment"], defines=defines,
                           include_dirs=(self.base, *self.shader_dirs), root=self.root)

    def defines(self, value: Any, where: str, line: int | None) -> tuple[tuple[str, str], ...]:
        """``defines = { NAME = value }``: each a string, a number or a bool, as GLSL text."""
        table = self.table(value, f"{where} defines", line)
        out: list[tuple[str, str]] = []
        for key, raw in table.items():
            label = f"{where} defines.{key}"
            if isinstance(raw, float) and not math.isfinite(raw):
                raise self.fail(line, label, f"must be a finite number, got {raw}")
            if not isinstance(raw, str | int | float | bool):
                raise self.fail(line, label, f"must be a string, a number or a bool (a GLSL macro value), got {_show(raw)}")
            try:
                out.append((key, define_text(key, raw, label)))
            except ShaderError as exc:
                problem = str(exc).removeprefix(f"{label}: ")
                raise self.fail(line, label, problem) from None
        return tuple(out)

    def texture(self, name: str, value: Any) -> TextureSpec:
        line = self.loc.table(f"textures.{_toml_key(name)}") or self.loc.key(name, self.loc.table("textures"))
        where = f"texture '{name}'"
        spec = self.table(value, where, line)
        self.check_keys(spec, ("file", "cube"), where, line)
        if ("file" in spec) == ("cube" in spec):
            raise self.fail(line, where, "give exactly one of file = \"image.png\" (2D) or cube = \"folder\" (cube map)")
        if "file" in spec:
            return TextureSpec(name, "2d", file=self.file(spec["file"], f"{where} file", self.loc.key("file", line)))
        cube = spec["cube"]
        cline = self.loc.key("cube", line)
        if isinstance(cube, str):
            return TextureSpec(name, "cube", cube_folder=self.file(cube, f"{where} cube", cline, folder=True))
        faces = self.table(cube, f"{where} cube", cline)
        self.check_keys(faces, CUBE_FACES, f"{where} cube", cline)
        missing = [f for f in CUBE_FACES if f not in faces]
        if missing:
            raise self.fail(cline, f"{where} cube", f"missing faces {', '.join(missing)}; a cube map needs all of {', '.join(CUBE_FACES)}")
        return TextureSpec(name, "cube", cube_faces=tuple(
            (f, self.file(faces[f], f"{where} cube.{f}", cline)) for f in CUBE_FACES
        ))

    def file(self, value: Any, where: str, line: int | None, *, shaders: bool = False, folder: bool = False) -> Path:
        if not isinstance(value, str) or not value:
            raise self.fail(line, where, f"must be a path string, got {_show(value)}")
        if value.startswith(BUILTIN_PREFIX):
            if shaders:
                candidate = glsl_dir() / value[len(BUILTIN_PREFIX):]
                if candidate.is_file():
                    return candidate
                raise self.fail(line, where, f"no built-in shader file '{value}'; built-in files are in {glsl_dir()}")
            try:
                return resolve_builtin(value)
            except AssetError as exc:
                raise self.fail(line, where, str(exc)) from None
        try:
            rel = scene_path(value)  # "\\" separates folders on every system; C:\... only on Windows
        except ValueError as exc:
            raise self.fail(line, where, str(exc)) from None
        candidates = [rel] if rel.is_absolute() else [self.base / rel, *(d / rel for d in self.shader_dirs)]
        if not rel.is_absolute() and self.root is None:
            candidates.append(glsl_dir() / rel if shaders else _builtin_data_path(rel))
        for cand in candidates:
            if (cand.is_dir() if folder else cand.is_file()):
                if self.root is not None and not is_inside(cand, self.root):
                    raise self.fail(line, where, f"'{value}' is {cand.resolve()}, outside the folder {self.root}; a "
                                                 "submission may read only its own files (and builtin: assets): copy "
                                                 "the file into the folder and name it relative to the scene")
                return cand.resolve()
        other = next((c for c in candidates if c.exists()), None)  # a folder where a file is wanted, or the reverse
        if other is not None and folder:
            raise self.fail(line, where, f"'{value}' is a file ({other.resolve()}), not a folder; give the folder that "
                                         f"holds {', '.join(CUBE_FACES)} images, or a table of the six face files")
        if other is not None:
            raise self.fail(line, where, f"'{value}' is a folder ({other.resolve()}), not a file; name a file in it")
        kind = "folder" if folder else "file"
        searched = ", ".join(str(c) for c in candidates)
        raise self.fail(line, where, f"{kind} '{value}' not found; looked in: {searched}")

    def node(self, value: Any, where: str, line: int | None, *, child: bool = False) -> Node:
        """``line`` is the node's ``[[nodes]]`` header, or for a child its parent's line."""
        raw = self.table(value, where, line)
        name = raw.get("name", f"{where}")
        if not isinstance(name, str) or not name:
            raise self.fail(self.loc.key("name", line), f"{where} name", f"must be a non-empty string, got {_show(name)}")
        anchor = line  # keys are searched from here: the node's table header or its name
        if "name" in raw and line is not None:
            if child:
                anchor = line = self.loc.name(name, line) or line
            else:
                line = self.loc.key("name", line) or line
        label = f"node '{name}'"
        self.check_keys(raw, _NODE_KEYS, label, anchor)
        if "shape" not in raw:
            raise self.fail(line, label, "needs a shape, e.g. shape = { type = \"sphere\", radius = 1.0 }")
        shape_line = self.loc.key("shape", anchor)
        node = Node(name=name, shape=self.shape(raw["shape"], label, shape_line))
        model = self.models.get(node.shape)
        if model is not None:
            node.material = _model_material(model)
        if "program" in raw:
            prog = raw["program"]
            if not isinstance(prog, str) or not prog:
                raise self.fail(self.loc.key("program", anchor), f"{label} program", f"must be a program name, got {_show(prog)}")
            node.program = prog
        if "textures" in raw:
            tline = self.loc.key("textures", anchor)
            for sampler, tex in self.table(raw["textures"], f"{label} textures", tline).items():
                if not isinstance(tex, str):
                    raise self.fail(tline, f"{label} textures.{sampler}", f"must be a texture name, got {_show(tex)}")
                node.textures[sampler] = tex
        if "material" in raw:  # keys it gives override the model's own material
            node.material = self.material(raw["material"], label, self.loc.key("material", anchor), base=node.material)
        if model is not None:
            self.bind_model_textures(node, model, raw["shape"]["file"], label, shape_line)
        if "uniforms" in raw:
            uline = self.loc.key("uniforms", anchor)
            for key, uval in self.table(raw["uniforms"], f"{label} uniforms", uline).items():
                for uname, parsed, shown in uniform_entries(key, uval):
                    if parsed is None:
                        raise self.fail(uline, f"{label} uniforms.{uname}",
                                        "must be a number, a bool, a list of numbers, a list of equal lists of numbers "
                                        "(an array of vectors, a matrix by rows) or a table of such (a struct), "
                                        f"got {_show(shown)}")
                    node.uniforms[uname] = parsed
        for key in ("translate", "rotate", "scale"):
            if key in raw:
                setattr(node, key, self.vec3(raw[key], f"{label} {key}", self.loc.key(key, anchor)))
        if "cull" in raw:
            if raw["cull"] not in _CULL_MODES:
                raise self.fail(self.loc.key("cull", anchor), f"{label} cull",
                                f"must be one of {', '.join(_CULL_MODES)}, got {_show(raw['cull'])}")
            node.cull = raw["cull"]
        if "instances" in raw:
            count = raw["instances"]
            if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= _MAX_INSTANCES:
                raise self.fail(self.loc.key("instances", anchor), f"{label} instances",
                                f"must be a whole number from 1 to {_MAX_INSTANCES} (how many times to draw the mesh, "
                                f"gl_InstanceID 0 to N-1), got {_show(count)}")
            node.instances = count
        if "blend" in raw:
            if raw["blend"] not in _BLEND_MODES:
                raise self.fail(self.loc.key("blend", anchor), f"{label} blend",
                                f"must be one of {', '.join(_BLEND_MODES)} (\"alpha\": colour x alpha over what is "
                                f"behind), got {_show(raw['blend'])}")
            node.blend = raw["blend"]
        if "depth_write" in raw:
            if not isinstance(raw["depth_write"], bool):
                raise self.fail(self.loc.key("depth_write", anchor), f"{label} depth_write",
                                f"must be true or false, got {_show(raw['depth_write'])}")
            node.depth_write = raw["depth_write"]
        if "view_translation" in raw:
            if not isinstance(raw["view_translation"], bool):
                raise self.fail(self.loc.key("view_translation", anchor), f"{label} view_translation",
                                f"must be true or false (false: a view matrix without translation, for a skybox "
                                f"that stays centred on the camera), got {_show(raw['view_translation'])}")
            node.view_translation = raw["view_translation"]
        if "visible" in raw:
            if not isinstance(raw["visible"], bool):
                raise self.fail(self.loc.key("visible", anchor), f"{label} visible", f"must be true or false, got {_show(raw['visible'])}")
            node.visible = raw["visible"]
        children = raw.get("children", [])
        if not isinstance(children, list):
            raise self.fail(self.loc.key("children", anchor), f"{label} children", "must be a list of nodes")
        for i, child in enumerate(children):
            node.children.append(self.node(child, f"{name}.children[{i}]", self.loc.key("children", anchor) or line,
                                           child=True))
        self.node_lines[id(node)] = (line, anchor)
        return node

    def shape(self, value: Any, label: str, line: int | None) -> ShapeSpec:
        where = f"{label} shape"
        spec = self.table(value, where, line)
        kind = spec.get("type")
        if "type" not in spec:
            raise self.fail(line, where, f"needs a type, one of {', '.join([*SHAPES, _MODEL])}, "
                                         "e.g. shape = { type = \"sphere\", radius = 1.0 }")
        if not isinstance(kind, str):
            raise self.fail(line, where, f"type must be a string, one of {', '.join([*SHAPES, _MODEL])}; got "
                                         f"{_show(kind)} (write type = \"sphere\", not a list or table)")
        if kind == _MODEL:
            return self.model_shape(spec, where, line)
        if kind not in SHAPES:
            raise self.fail(line, f"{where} type", f"must be one of {', '.join([*SHAPES, _MODEL])}, got {_show(kind)}")
        params = _shape_parameters(kind)
        valid = ["type", *params]
        self.check_keys(spec, valid, f"{where} ({kind})", line)
        out: list[tuple[str, Any]] = []
        for key, val in spec.items():
            if key == "type":
                continue
            default = params[key].default
            if isinstance(default, int) and not isinstance(default, bool):
                if isinstance(val, bool) or not isinstance(val, int):
                    raise self.fail(line, f"{where} {key}", f"must be a whole number, got {_show(val)}")
            else:
                val = self.number(val, f"{where} {key}", line)
            out.append((key, val))
        shape = ShapeSpec(kind, tuple(out))
        if shape not in self.checked_shapes:
            # Building the mesh is the one complete check of its parameters (ranges, and how they
            # combine, like minor_radius < major_radius); done once per distinct shape, so the error
            # can point at this line instead of surfacing at render time.
            try:
                SHAPES[kind](**shape.kwargs())
            except GeometryError as exc:
                raise self.fail(line, where, f"{exc}") from None
            self.checked_shapes.add(shape)
        return shape

    def model_shape(self, spec: dict[str, Any], where: str, line: int | None) -> ShapeSpec:
        """``{ type = "model", file = "x.obj" }``: the file is read now, so its errors name this line."""
        self.check_keys(spec, ("type", "file"), f"{where} ({_MODEL})", line)
        if "file" not in spec:
            raise self.fail(line, where, 'a model needs a file, e.g. shape = { type = "model", file = "models/bunny.obj" }')
        path = self.file(spec["file"], f"{where} file", line)
        if self.root is not None:  # what the model file names (.mtl, glTF buffers, images) too, before it is read
            for other in model_files(path):
                if not is_inside(other, self.root):
                    raise self.fail(line, f"{where} file", f"the model '{spec['file']}' names {other.resolve()}, outside "
                                                           f"the folder {self.root}; a submission may read only its own "
                                                           "files: copy it into the folder")
        shape = ShapeSpec(_MODEL, (("file", str(path)),))
        if shape not in self.models:
            try:
                if self.progress is not None:
                    self.progress(f"reading model {path.name}", 0, 0)
                self.models[shape] = load_model(path)
            except AssetError as exc:
                raise self.fail(line, where, str(exc)) from None
        return shape

    def bind_model_textures(self, node: Node, model: ModelData, file: str, label: str, line: int | None) -> None:
        """Bind the model's textures to the samplers the node leaves free (the scene's own win)."""
        for tex in model.textures:
            if tex.sampler in node.textures:
                continue
            if tex.error is not None:
                raise self.fail(line, f"{label} shape", tex.error)
            if self.root is not None and tex.file is not None and not is_inside(tex.file, self.root):
                raise self.fail(line, f"{label} shape", f"the model '{file}' names the texture {tex.file}, outside the "
                                                        f"folder {self.root}; a submission may read only its own files: "
                                                        "copy the texture into the folder")
            name = f"{file}#{tex.sampler}"
            self.model_textures[name] = TextureSpec(name, "2d", file=tex.file, image=tex.image)
            node.textures[tex.sampler] = name

    def material(self, value: Any, label: str, line: int | None, base: Material | None = None) -> Material:
        where = f"{label} material"
        raw = self.table(value, where, line)
        self.check_keys(raw, _MATERIAL_KEYS, where, line)
        m = replace(base) if base is not None else Material()
        for key in ("ambient", "diffuse", "specular", "emissive"):
            if key in raw:
                setattr(m, key, self.vec3(raw[key], f"{where} {key}", line))
        if "shininess" in raw:
            m.shininess = self.number(raw["shininess"], f"{where} shininess", line, positive=True)
        return m


@functools.cache
def _shape_parameters(kind: str) -> Mapping[str, inspect.Parameter]:
    """A shape builder's parameters, read once (``inspect.signature`` costs more than the node)."""
    return inspect.signature(SHAPES[kind]).parameters


def _model_material(model: ModelData) -> Material:
    """The scene's default material with the values the model file gives put in."""
    given = {k: getattr(model.material, k) for k in _MATERIAL_KEYS if getattr(model.material, k) is not None}
    return replace(Material(), **given)


def _builtin_data_path(rel: Path) -> Path:
    try:
        return resolve_builtin(BUILTIN_PREFIX + rel.as_posix())
    except AssetError:
        return Path("<built-in assets>") / rel


