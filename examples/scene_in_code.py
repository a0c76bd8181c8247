"""A scene built in code: shapes checked as scene files check them, an in-memory mesh, a shader
of your own, rendered and compared with what it should look like.

    python examples/scene_in_code.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from shaderlab import geometry
from shaderlab.errors import SceneError
from shaderlab.render import Session
from shaderlab.scene import Camera, Material, Node, ProgramSpec, Scene, ShapeSpec

FLAT_VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
FLAT_FRAG = """#version 410
uniform vec3 tint;
out vec4 colour;
void main() { colour = vec4(tint, 1.0); }
"""


def build(shader_dir: Path) -> Scene:
    shader_dir.mkdir(parents=True, exist_ok=True)
    (shader_dir / "flat.vert").write_text(FLAT_VERT)
    (shader_dir / "flat.frag").write_text(FLAT_FRAG)
    ball = Node("ball", ShapeSpec.sphere(radius=1.0, longitude_splits=48, latitude_splits=24),
                program="phong", translate=(-1.3, 0.0, 0.0),
                material=Material(diffuse=(0.8, 0.3, 0.2), shininess=30.0))
    # Any MeshData draws: here a quad made by the geometry package, then moved by hand.
    mesh = geometry.quad(width=1.6, height=1.6)
    card = Node("card", ShapeSpec.mesh(mesh), program="flat", translate=(1.3, 0.0, 0.0),
                uniforms={"tint": (0.2, 0.5, 0.9)})
    scene = Scene(name="in_code", nodes=[ball, card],
                  programs={"flat": ProgramSpec("flat", shader_dir / "flat.vert", shader_dir / "flat.frag")})
    scene.camera = Camera(position=(0.0, 0.0, 6.0))
    scene.render.size = (256, 128)
    return scene


def main(out_dir: Path) -> Path:
    try:
        # A bad value is the error a scene file gets (a misspelt parameter is a TypeError, which
        # mypy finds before the script runs).
        ShapeSpec.sphere(radius=-1.0)
    except SceneError as exc:
        print(f"as expected: {exc}")
    scene = build(out_dir / "shaders")
    with Session() as session:
        result = session.render(scene)
    pixels = result.pixels
    # The card is flat-coloured: the pixel its centre projects to is exactly the tint.
    width, height = scene.render.size
    clip = scene.camera.world_to_clip(width / height) @ np.array([1.3, 0.0, 0.0, 1.0])
    column = int((clip[0] / clip[3] + 1.0) / 2.0 * width)
    assert tuple(pixels[height // 2, column]) == (51, 128, 230), pixels[height // 2, column]
    assert np.any(pixels[:, :128] != pixels[0, 0]), "the ball was drawn"
    return result.save(out_dir / "in_code.png")


if __name__ == "__main__":
    print(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("shaderlab-out")))
