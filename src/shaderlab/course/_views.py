"""The assignment's scene and the fixed views a submission is graded from. Pure data, no GL.

The scene is the course's: a skybox sphere of radius 20 drawn with culling off (the camera is
inside it), the demo sphere of radius 1.5 with the brick textures, the light at (-2, 4, 2) and the
camera at (0, 0, 6). The student's ``phong``, ``skybox`` and ``normal_mapping`` programs are
registered from ``shaders/NAME.vert`` and ``.frag``; every other built-in program (``fallback``,
``diffuse``, ``normal``, ``texcoord``, ``tangent``, ``binormal``) stays in the viewer's program
switcher.

A *view* draws one technique alone, so that each is graded on its own: ``phong`` with the
material's colours (no textures) on a coarse sphere moved, turned and squashed, ``skybox`` from the
sphere's centre looking at two opposite corners of the cube map (between them every face shows),
and ``normal_mapping`` on the turned brick sphere with ``use_normal_mapping`` on and off. A view
may replace the node's shape and transform and the light's position for its picture only; the
student's scene keeps the smooth sphere at the origin. A technique passes when each of its views
does.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shaderlab.errors import SceneError
from shaderlab.scene import Camera, Scene, ShapeSpec, UniformValue, parse_scene

Vec3 = tuple[float, float, float]

__all__ = ["DEFAULT_RULE", "DEMO", "MAX_OFF_SHARE", "OFF_LEVELS", "SKYBOX", "PassRule", "TECHNIQUES", "VIEWS", "View", "exercise_scene_text",
           "view_scene", "views_of"]

#: The techniques the assignment asks for, in the order they are graded and reported.
TECHNIQUES: tuple[str, ...] = ("phong", "skybox", "normal_mapping")

#: A pixel is off when a channel differs from the reference by more than this many levels (of 255).
OFF_LEVELS = 10
#: A view passes when at most this share of its pixels is off.
MAX_OFF_SHARE = 0.01


@dataclass(frozen=True)
class PassRule:
    """When a view passes: at most ``max_off_share`` (0..1) of its pixels off, a pixel being off
    when a channel differs from the reference by more than ``off_levels`` (0..255)."""

    off_levels: int = OFF_LEVELS
    max_off_share: float = MAX_OFF_SHARE

    def off_share(self, pixels: NDArray[np.uint8], reference: NDArray[np.uint8]) -> float:
        """The share (0..1) of pixels off: any channel more than ``off_levels`` from the reference's.
        Both (H, W, C) uint8 of one size; only the first three channels count."""
        a, b = pixels[..., :3].astype(np.int16), reference[..., :3].astype(np.int16)
        return float(np.mean(np.abs(a - b).max(axis=2) > self.off_levels))

    def passes(self, off_share: float) -> bool:
        """Whether a view with ``off_share`` of its pixels off passes."""
        return off_share <= self.max_off_share

    def to_json(self) -> dict[str, int | float]:
        """The rule as the JSON report's ``"rule"`` object, and as it crosses to the worker."""
        return {"off_levels": self.off_levels, "max_off_share": self.max_off_share}

    @classmethod
    def from_json(cls, raw: object) -> PassRule:
        """The rule of a :meth:`to_json` object; ValueError saying what is wrong with anything else."""
        if not isinstance(raw, dict) or set(raw) != {"off_levels", "max_off_share"}:
            raise ValueError(f"a pass rule is an object with off_levels and max_off_share, got {raw!r}")
        levels, share = raw["off_levels"], raw["max_off_share"]
        if isinstance(levels, bool) or not isinstance(levels, int) or not 0 <= levels <= 255:
            raise ValueError(f"off_levels must be a whole number 0..255, got {levels!r}")
        if isinstance(share, bool) or not isinstance(share, int | float) or not 0.0 <= share <= 1.0:
            raise ValueError(f"max_off_share must be a number 0..1, got {share!r}")
        return cls(levels, float(share))

    def describe(self) -> str:
        return (f"a view passes when at most {self.max_off_share * 100:g}% of its pixels differ from the reference "
                f"by more than {self.off_levels} levels; a technique when all its views do")


#: The rule ``shaderlab grade`` applies unless told otherwise.
DEFAULT_RULE = PassRule()

#: The scene's node names.
SKYBOX = "skybox"
DEMO = "demo"


@dataclass(frozen=True)
class View:
    """One graded picture: ``technique`` drawn on ``node`` (every other node hidden), from
    ``camera``, with the node's textures kept or dropped and ``uniforms`` set on it.

    ``shape``, ``translate``, ``rotate``, ``scale`` and ``light`` (the light's position), where
    given, replace the scene's for this picture only: the student's scene stays the smooth sphere
    at the origin, while a graded view can move, turn and squash a coarse one so that a normal
    taken through the wrong matrix, or not normalized after interpolation, shows.
    """

    name: str
    technique: str
    node: str
    camera: Camera
    textures: bool = True
    uniforms: dict[str, UniformValue] = field(default_factory=dict)
    shape: ShapeSpec | None = None
    translate: Vec3 | None = None
    rotate: Vec3 | None = None
    scale: Vec3 | None = None
    light: Vec3 | None = None

    @property
    def file(self) -> str:
        """The reference picture's file name in ``references/``."""
        return f"{self.name}.png"


_FRONT = Camera(position=(0.0, 0.0, 6.0), target=(0.0, 0.0, 0.0), fov_y=35.0)

# Phong's view draws a coarse sphere (16 x 8: mid-triangle, the interpolated normal is well short of
# unit length), moved, turned and squashed (a normal through the model matrix, or as a point,
# tilts), lit from above left: a highlight reflected the wrong way shows on the lower rim. Normal
# mapping's turn the sphere (a normal left in model space, or a TBN the wrong way round, points
# elsewhere) and light it from beside the camera, where a map used without TBN would light the
# sphere evenly rather than show its bumps.
_COARSE = ShapeSpec.sphere(radius=1.5, longitude_splits=16, latitude_splits=8)
_TURN = (25.0, 50.0, 0.0)
_BESIDE_CAMERA = (4.0, -1.0, 5.0)

VIEWS: tuple[View, ...] = (
    View("phong", "phong", DEMO, _FRONT, textures=False, shape=_COARSE, translate=(0.3, -0.1, -0.5),
         rotate=(20.0, 30.0, 0.0), scale=(1.2, 0.7, 1.0)),
    View("skybox_positive", "skybox", SKYBOX, Camera(position=(0.0, 0.0, 0.0), target=(1.0, 1.0, 1.0), fov_y=100.0)),
    View("skybox_negative", "skybox", SKYBOX, Camera(position=(0.0, 0.0, 0.0), target=(-1.0, -1.0, -1.0), fov_y=100.0)),
    View("normal_mapping_on", "normal_mapping", DEMO, _FRONT, uniforms={"use_normal_mapping": True}, rotate=_TURN,
         light=_BESIDE_CAMERA),
    View("normal_mapping_off", "normal_mapping", DEMO, _FRONT, uniforms={"use_normal_mapping": False}, rotate=_TURN,
         light=_BESIDE_CAMERA),
)


def views_of(technique: str) -> list[View]:
    """The views that grade ``technique``."""
    return [v for v in VIEWS if v.technique == technique]


def exercise_scene_text(programs: Sequence[str] = TECHNIQUES) -> str:
    """The assignment's ``scene.toml``, registering ``programs`` from ``shaders/``."""
    tables = "".join(f'[programs.{p}]\nvertex = "shaders/{p}.vert"\nfragment = "shaders/{p}.frag"\n\n' for p in programs)
    return _SCENE.format(programs=tables)


_SCENE = """\
# The assignment: Phong shading, a cube-map skybox and normal mapping on the course's scene.
# Write the three techniques in shaders/ (they replace the built-in programs of the same name);
# `shaderlab view scene.toml` shows them, `shaderlab grade .` checks them against references/.
name = "assignment"

[camera]
position = [0.0, 0.0, 6.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y = 45.0

[light]
position = [-2.0, 4.0, 2.0]

[render]
size = [1280, 720]
background = [0.1, 0.1, 0.1]

{programs}[textures.sky]
cube = "builtin:cubemaps/sky"

[textures.brick_diffuse]
file = "builtin:textures/brick_diffuse.png"

[textures.brick_specular]
file = "builtin:textures/brick_specular.png"

[textures.brick_normal]
file = "builtin:textures/brick_normal.png"

[[nodes]]
name = "skybox"
shape = {{ type = "sphere", radius = 20.0, longitude_splits = 100, latitude_splits = 100 }}
program = "skybox"
cull = "none"   # the camera is inside the sphere: its front faces point away from it
textures = {{ cube_map = "sky" }}

[[nodes]]
name = "demo"
shape = {{ type = "sphere", radius = 1.5, longitude_splits = 100, latitude_splits = 100 }}
program = "phong"   # the first technique to write; the viewer's Scene panel switches it to another
cull = "back"
textures = {{ diffuse_texture = "brick_diffuse", specular_texture = "brick_specular", normals_texture = "brick_normal" }}
material = {{ ambient = [0.1, 0.1, 0.1], diffuse = [0.7, 0.2, 0.4], specular = [1.0, 1.0, 1.0], shininess = 10.0 }}
uniforms = {{ use_normal_mapping = true }}
"""


def view_scene(folder: Path, view: View, size: tuple[int, int]) -> Scene:
    """The scene that draws ``view`` with the technique's shaders from ``folder``'s ``shaders/``.

    Loaded confined to ``folder``: the shaders and everything they include must lie inside it (or
    be shaderlab's library). Only ``view.technique``'s program is registered, so a missing or
    broken file of another technique does not stop this one. Raises SceneError (a missing file,
    a path that leaves the folder).
    """
    for stage in ("vert", "frag"):
        rel = f"shaders/{view.technique}.{stage}"
        if not (folder / rel).is_file():
            what = "is a folder, not a file" if (folder / rel).is_dir() else "is missing"
            raise SceneError(f"{folder / rel} {what}: the grader draws {view.technique} with shaders/{view.technique}.vert "
                             f"and shaders/{view.technique}.frag (shaderlab init DIR --exercise writes the starter ones)")
    label = folder / f"<grading scene: {view.name}>"
    scene = parse_scene(exercise_scene_text([view.technique]), label, root=folder, base=folder)
    for node in scene.all_nodes():
        node_visible = node.name == view.node
        node.visible = node_visible
        if node_visible:
            node.program = view.technique
            if not view.textures:
                node.textures.clear()
            node.uniforms.update(view.uniforms)
            node.shape = view.shape or node.shape
            node.translate = view.translate or node.translate
            node.rotate = view.rotate or node.rotate
            node.scale = view.scale or node.scale
    if view.light is not None:
        scene.light = replace(scene.light, position=view.light)
    scene.camera = view.camera
    scene.render.size = size
    return scene
