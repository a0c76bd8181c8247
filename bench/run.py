"""Benchmarks: shaderlab's renderer against a plain moderngl loop drawing the same thing.

    make bench                # or: .venv/bin/python bench/run.py [--frames N] [--quick] [--out FILE]

Cases, measured in one run on the same headless context:
- the default scene at 1280 x 720 (fill-bound: the GPU's share dominates);
- a 1000-node scene at 64 x 64, each node its own material (Python's per-draw cost dominates);
- the same grid with one material and the built-in ``diffuse`` program: the renderer batches it
  into one instanced draw, against the plain loop's one draw per node ("draws" shows before->after);
- sphere generation at 1000 x 1000 (pure numpy).

The plain loop compiles the same shader text with ``ctx.program``, uploads the same meshes, and
per frame sets the same uniforms by name (``prog[name].write(bytes)``, values packed once) before
each ``vao.render()``: what a careful hand-written moderngl program does. Both loops end each
frame with ``ctx.finish()`` and read nothing back. Rounds alternate between the two so drift on a
shared machine hits both alike (20 rounds each way by default). Prints a table and writes JSON
(default bench/results/bench.json). ``--quick`` (the test suite's) draws every case as usual but
times only 2 rounds of one frame each way: it shows the benchmark runs, not how fast.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import moderngl
import numpy as np

from shaderlab import geometry
from shaderlab.assets import load_model
from shaderlab.conventions import DEFAULT_UNIFORMS, MATERIAL_UNIFORMS
from shaderlab.gl import ATTRIBUTE_SLOTS, create_headless_context, describe_context
from shaderlab.math import compose, normal_matrix
from shaderlab.render import Offscreen, Renderer
from shaderlab.scene import SHAPES, Material, Node, Scene, ShapeSpec, load_scene
from shaderlab.shaders import load_source

RESULTS = Path(__file__).parent / "results" / "bench.json"


def f32(value) -> bytes:
    return np.asarray(value, dtype=np.float32).tobytes()


class PlainLoop:
    """The same scene drawn by hand with moderngl: no shaderlab on the per-frame path."""

    def __init__(self, ctx: moderngl.Context, scene: Scene, renderer: Renderer) -> None:
        self.ctx = ctx
        self.scene = scene
        self.programs: dict[str, moderngl.Program] = {}
        self.draws = []
        specs = renderer.program_specs()
        vaos: dict[tuple, moderngl.VertexArray] = {}
        for node in scene.all_nodes():
            if node.program not in self.programs:
                spec = specs[node.program]
                self.programs[node.program] = ctx.program(
                    vertex_shader=load_source(spec.vertex, "vertex").text,
                    fragment_shader=load_source(spec.fragment, "fragment").text,
                )
            prog = self.programs[node.program]
            key = (node.program, node.shape)
            if key not in vaos:
                if node.shape.type == "model":  # read by the scene loader already (load_model remembers it)
                    mesh = load_model(node.shape.kwargs()["file"]).mesh
                else:
                    mesh = SHAPES[node.shape.type](**node.shape.kwargs())
                buffers = [ctx.buffer(getattr(mesh, slot).tobytes()) for slot in ATTRIBUTE_SLOTS]
                names = ["vertex", "normal", "texcoord", "tangent", "binormal"]
                content = [(buffers[i], "3f", n) for i, n in enumerate(names) if n in prog]
                vaos[key] = ctx.vertex_array(prog, content, index_buffer=ctx.buffer(mesh.indices.tobytes()),
                                             index_element_size=4)
            world = compose(node.translate, node.rotate, node.scale)  # the bench scenes are flat
            uniforms = {
                "vertex_model_to_world": f32(world.T),
                "normal_model_to_world": f32(normal_matrix(world).T),
            }
            for field, names in MATERIAL_UNIFORMS.items():
                for name in names:
                    uniforms[name] = f32(getattr(node.material, field))
            for name in prog:
                if name.startswith("has_"):
                    uniforms[name] = np.int32(name[4:] in node.textures).tobytes()
            for name, value in {**DEFAULT_UNIFORMS, **node.uniforms}.items():
                uniforms[name] = np.int32(value).tobytes()
            uniforms = {k: v for k, v in uniforms.items() if k in prog}
            units = []
            samplers = sorted(n for n in prog if isinstance(prog[n], moderngl.Uniform) and prog[n].gl_type in (0x8B5E, 0x8B60))
            for unit, name in enumerate(samplers):
                prog[name].value = unit
                if name in node.textures:
                    units.append((renderer.textures[node.textures[name]], unit))
            self.draws.append((prog, vaos[key], uniforms, units, node.cull))

    def draw(self, fbo: moderngl.Framebuffer) -> None:
        ctx, scene = self.ctx, self.scene
        fbo.use()
        w, h = fbo.size
        ctx.viewport = (0, 0, w, h)
        fbo.clear(*scene.render.background, 1.0, depth=1.0)
        ctx.enable(moderngl.DEPTH_TEST)
        clip = f32(scene.camera.world_to_clip(w / h).T)
        eye, light = f32(scene.camera.position), f32(scene.light.position)
        for prog in self.programs.values():
            for name, data in (("vertex_world_to_clip", clip), ("camera_position", eye), ("light_position", light)):
                if name in prog:
                    prog[name].write(data)
        for prog, vao, uniforms, units, cull in self.draws:
            if cull == "none":
                ctx.disable(moderngl.CULL_FACE)
            else:
                ctx.enable(moderngl.CULL_FACE)
                ctx.cull_face = cull
            for tex, unit in units:
                tex.use(unit)
            for name, data in uniforms.items():
                prog[name].write(data)
            vao.render()


def grid_scene(count: int = 1000, program: str = "phong", shared_material: bool = False,
               shape: ShapeSpec | None = None) -> Scene:
    """``count`` small spheres (or ``shape``) on a grid facing the camera, each its own material (or
    one for all, so that the renderer batches them)."""
    side = int(np.ceil(np.sqrt(count)))
    nodes = []
    rng = np.random.default_rng(7)
    for i in range(count):
        x, y = i % side - (side - 1) / 2, i // side - (side - 1) / 2
        colour = (0.6, 0.3, 0.2) if shared_material else tuple(float(c) for c in rng.uniform(0.2, 0.9, 3))
        nodes.append(Node(name=f"n{i}", program=program, translate=(x * 0.5, y * 0.5, 0.0),
                          shape=shape or ShapeSpec("sphere", (("radius", 0.2), ("longitude_splits", 12),
                                                              ("latitude_splits", 6))),
                          material=Material(diffuse=colour)))
    scene = Scene(name=f"grid{count}", nodes=nodes)
    scene.camera.position = (0.0, 0.0, side * 0.6)
    scene.render.size = (64, 64)
    return scene


def time_frames(draw, ctx: moderngl.Context, frames: int) -> list[float]:
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        draw()
        ctx.finish()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def compare(ctx: moderngl.Context, scene: Scene, frames: int, rounds: int = 20, warmup: int | None = None) -> dict:
    renderer = Renderer(ctx, scene)
    plain = PlainLoop(ctx, scene, renderer)
    target = Offscreen(ctx, scene.render.size)
    fbo = target.framebuffer
    ours_draw = lambda: renderer.draw(fbo)
    plain_draw = lambda: plain.draw(fbo)
    # Same picture first: the comparison is only fair if both draw the same thing.
    ours_draw()
    a = target.read()
    plain_draw()
    b = target.read()
    same = int(np.abs(a.astype(int) - b.astype(int)).max())
    for draw in (ours_draw, plain_draw):
        time_frames(draw, ctx, max(3, frames // 10) if warmup is None else warmup)
    ours, base = [], []
    per_round = max(1, frames // rounds)
    for _ in range(rounds):
        ours += time_frames(ours_draw, ctx, per_round)
        base += time_frames(plain_draw, ctx, per_round)
    stats = renderer.draw(fbo)
    unbatched = Renderer(ctx, scene, batching=False)
    calls_one_each = unbatched.draw(fbo).draw_calls
    unbatched.release()
    target.release()
    renderer.release()
    med_ours, med_base = statistics.median(ours), statistics.median(base)
    return {
        "size": list(scene.render.size),
        "draw_calls": stats.draw_calls,
        "draw_calls_unbatched": calls_one_each,
        "frames": len(ours),
        "shaderlab_ms": {"median": round(med_ours, 3), "p95": round(float(np.percentile(ours, 95)), 3)},
        "moderngl_ms": {"median": round(med_base, 3), "p95": round(float(np.percentile(base, 95)), 3)},
        "ratio": round(med_ours / med_base, 3),
        "max_pixel_difference": same,
    }


def sphere_generation(repeats: int = 5) -> dict:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        mesh = geometry.sphere(1.0, 1000, 1000)
        times.append((time.perf_counter() - start) * 1000.0)
    return {"vertices": mesh.vertex_count, "triangles": mesh.triangle_count,
            "ms": {"median": round(statistics.median(times), 1), "min": round(min(times), 1)}}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=200, help="timed frames per loop and case")
    parser.add_argument("--quick", action="store_true", help="2 timed rounds of one frame per case (for the test suite)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    ctx = create_headless_context()
    results = {"device": describe_context(ctx), "cases": {}}
    # Quick: every case drawn and compared as usual, timed over 2 rounds of one frame each way.
    timing = {"frames": 2, "rounds": 2, "warmup": 1} if args.quick else {"frames": args.frames}
    default_timing = timing if args.quick else {"frames": max(20, args.frames // 4)}
    results["cases"]["default_1280x720"] = compare(ctx, load_scene("default"), **default_timing)
    results["cases"]["grid1000_64x64"] = compare(ctx, grid_scene(1000), **timing)
    # Batching saves per-draw cost, not vertex work: llvmpipe's vertex and raster work for 1000
    # spheres (156 triangles each) is the same in one call or a thousand, so the case where draws
    # dominate is a grid of tiles (2 triangles each); the spheres are shown too.
    tile = ShapeSpec("quad", (("width", 0.4), ("height", 0.4)))
    results["cases"]["diffuse_tiles1000_64x64"] = compare(
        ctx, grid_scene(1000, "diffuse", shared_material=True, shape=tile), **timing)
    results["cases"]["diffuse_grid1000_64x64"] = compare(ctx, grid_scene(1000, "diffuse", shared_material=True),
                                                         **timing)
    results["sphere_1000x1000"] = sphere_generation(1 if args.quick else 5)
    targets = {"default_1280x720": 1.05, "grid1000_64x64": 1.3, "diffuse_tiles1000_64x64": 0.8,
               "diffuse_grid1000_64x64": 1.0}

    print(f"device: {results['device']}")
    print(f"{'case':<24} {'draws':>11} {'shaderlab ms':>13} {'moderngl ms':>12} {'ratio':>6} {'target':>7}")
    for name, case in results["cases"].items():
        draws = f"{case['draw_calls_unbatched']}->{case['draw_calls']}"  # one per node -> batched
        print(f"{name:<24} {draws:>11} {case['shaderlab_ms']['median']:>13.3f} "
              f"{case['moderngl_ms']['median']:>12.3f} {case['ratio']:>6.3f} {'<= ' + str(targets[name]):>7}"
              + ("" if case["max_pixel_difference"] <= 1 else f"  (pictures differ by {case['max_pixel_difference']})"))
    sg = results["sphere_1000x1000"]
    print(f"sphere(1.0, 1000, 1000): {sg['vertices']} vertices, median {sg['ms']['median']} ms")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
