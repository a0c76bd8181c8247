"""The default scene drawn by a plain moderngl script: the baseline of ``bench/cold_start.py``.

    python bench/plain_default.py SHADER_DIR OUT.png [--level N]

What a careful hand-written script does for the same picture, in one process: an EGL context, the
three brick textures and the six sky faces decoded with Pillow and uploaded with mipmaps, both
spheres (shaderlab's pure-numpy ``geometry.sphere``, the same vertices), both programs compiled from
the text in SHADER_DIR (``bench/cold_start.py`` writes it there from the built-in files, includes
expanded), one frame drawn, read back and written as a PNG at Pillow's default compression level
(``--level`` to change it). It reads none of shaderlab's scene, shader or renderer code.
"""

from __future__ import annotations

import sys
from pathlib import Path

import moderngl
import numpy as np
from PIL import Image

from shaderlab.geometry import sphere
from shaderlab.math import look_at, normal_matrix, perspective

DATA = Path(__file__).resolve().parent.parent / "src" / "shaderlab" / "assets" / "data"
FACES = ("posx", "negx", "posy", "negy", "posz", "negz")


def f32(a) -> bytes:
    return np.asarray(a, dtype=np.float32).tobytes()


def main(argv: list[str]) -> int:
    shader_dir, out = Path(argv[0]), Path(argv[1])
    level = int(argv[argv.index("--level") + 1]) if "--level" in argv else None
    ctx = moderngl.create_context(standalone=True, backend="egl", require=410)
    ctx.enable_direct(0x884F)  # GL_TEXTURE_CUBE_MAP_SEAMLESS
    textures = {}
    for name in ("brick_diffuse", "brick_specular", "brick_normal"):
        with Image.open(DATA / "textures" / f"{name}.png") as img:
            pixels = np.asarray(img.convert("RGB"))[::-1]
        tex = ctx.texture((pixels.shape[1], pixels.shape[0]), 3, np.ascontiguousarray(pixels).tobytes(), alignment=1)
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        tex.anisotropy = min(16.0, float(ctx.max_anisotropy))
        tex.repeat_x = tex.repeat_y = True
        textures[name] = tex
    faces = []
    for face in FACES:
        path = next((DATA / "cubemaps" / "sky").glob(f"{face}.*"))
        with Image.open(path) as img:
            faces.append(np.asarray(img.convert("RGB")).tobytes())
    size = Image.open(path).size[0]
    sky = ctx.texture_cube((size, size), 3, b"".join(faces), alignment=1)
    sky.build_mipmaps()
    sky.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)

    programs = {name: ctx.program(vertex_shader=(shader_dir / f"{name}.vert").read_text(),
                                  fragment_shader=(shader_dir / f"{name}.frag").read_text())
                for name in ("skybox", "normal_mapping")}
    vaos = {}
    for name, radius in (("skybox", 20.0), ("normal_mapping", 1.5)):
        mesh, prog = sphere(radius, 100, 100), programs[name]
        arrays = [("vertex", mesh.positions), ("normal", mesh.normals), ("texcoord", mesh.texcoords),
                  ("tangent", mesh.tangents), ("binormal", mesh.binormals)]
        content = [(ctx.buffer(a.tobytes()), "3f", n) for n, a in arrays if n in prog]
        vaos[name] = ctx.vertex_array(prog, content, index_buffer=ctx.buffer(mesh.indices.tobytes()), index_element_size=4)

    width, height = 1280, 720
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((width, height), 4)],
                          depth_attachment=ctx.depth_renderbuffer((width, height)))
    fbo.use()
    ctx.viewport = (0, 0, width, height)
    fbo.clear(0.1, 0.1, 0.1, 1.0, depth=1.0)
    ctx.enable(moderngl.DEPTH_TEST)
    clip = perspective(45.0, width / height, 0.01, 1000.0) @ look_at((0.0, 0.0, 6.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    world = np.eye(4)

    sky_prog = programs["skybox"]
    sky_prog["vertex_world_to_clip"].write(f32(clip.T))
    sky_prog["vertex_model_to_world"].write(f32(world.T))
    sky_prog["cube_map"].value = 0
    ctx.disable(moderngl.CULL_FACE)
    sky.use(0)
    vaos["skybox"].render()

    prog = programs["normal_mapping"]
    values = {"vertex_world_to_clip": f32(clip.T), "vertex_model_to_world": f32(world.T),
              "normal_model_to_world": f32(normal_matrix(world).T), "camera_position": f32((0.0, 0.0, 6.0)),
              "light_position": f32((-2.0, 4.0, 2.0)), "ambient_colour": f32((0.1, 0.1, 0.1)),
              "diffuse_colour": f32((0.7, 0.2, 0.4)), "specular_colour": f32((1.0, 1.0, 1.0)),
              "emissive_colour": f32((0.0, 0.0, 0.0)), "shininess_value": f32(10.0)}
    for name, data in values.items():
        if name in prog:
            prog[name].write(data)
    for unit, (sampler, tex) in enumerate((("diffuse_texture", "brick_diffuse"), ("specular_texture", "brick_specular"),
                                           ("normals_texture", "brick_normal"))):
        if sampler in prog:
            prog[sampler].value = unit
        if f"has_{sampler}" in prog:
            prog[f"has_{sampler}"].value = 1
        textures[tex].use(unit)
    if "use_normal_mapping" in prog:
        prog["use_normal_mapping"].value = 1
    ctx.enable(moderngl.CULL_FACE)
    ctx.cull_face = "back"
    vaos["normal_mapping"].render()

    data = fbo.read(components=3, alignment=1)
    pixels = np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3)[::-1]
    image = Image.fromarray(np.ascontiguousarray(pixels))
    if level is None:
        image.save(out, format="PNG")
    else:
        image.save(out, format="PNG", compress_level=level)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
