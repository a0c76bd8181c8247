"""The curve: how loading and drawing grow with the scene and the model, baselines beside them.

    .venv/bin/python bench/scale.py [--quick] [--out FILE] [--plot PNG]     (also part of ``make bench``)

Scenes of 1, 10, 100, 1000, 10000 and 20000 nodes (``bench/loading.py``'s grid, 64 x 64 pixels: the CPU's
share dominates) and models of 10k, 100k and 1M triangles (``bench/models.py``'s torus, OBJ without
normals, one node), each measured three ways against its baseline in the same run:
- load: ``load_scene`` against ``tomllib.loads`` of the same text; ``load_model`` against
  ``trimesh.load`` of the same file (CPU time);
- first frame: ``Renderer(...)`` and one drawn, finished frame, against ``bench/run.py``'s
  ``PlainLoop`` (the same programs compiled, meshes uploaded and uniforms packed by hand with
  moderngl) setting up and drawing the same frame;
- steady frame: the median of later frames, each finished, of both.
Writes JSON (default bench/results/scale.json) and a log-log plot (default docs/scale.png, which
docs/development.md shows), drawn with Pillow.
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

RESULTS = Path(__file__).parent / "results" / "scale.json"
PLOT = Path(__file__).resolve().parent.parent / "docs" / "scale.png"


def _cpu_ms(fn: Callable[[], object], rounds: int) -> float:
    best = float("inf")
    for _ in range(rounds):
        gc.collect()
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return round(best * 1000, 2)


def _frames(ctx, draw: Callable[[], object], count: int) -> float:
    times = []
    for _ in range(count):
        start = time.perf_counter()
        draw()
        ctx.finish()
        times.append(time.perf_counter() - start)
    return round(statistics.median(times) * 1000, 3)


def _first_and_steady(ctx, scene, frames: int) -> dict:
    from run import PlainLoop

    from shaderlab.render import Offscreen, Renderer

    target = Offscreen(ctx, scene.render.size)
    fbo = target.framebuffer
    start = time.perf_counter()
    renderer = Renderer(ctx, scene)
    stats = renderer.draw(fbo)
    ctx.finish()
    ours_first = time.perf_counter() - start
    start = time.perf_counter()
    plain = PlainLoop(ctx, scene, renderer)  # reuses only the renderer's texture objects (none here)
    plain.draw(fbo)
    ctx.finish()
    plain_first = time.perf_counter() - start
    ours = _frames(ctx, lambda: renderer.draw(fbo), frames)
    base = _frames(ctx, lambda: plain.draw(fbo), frames)
    for vao in {id(d[1]): d[1] for d in plain.draws}.values():
        vao.release()
    for prog in plain.programs.values():
        prog.release()
    renderer.release()
    target.release()
    return {"draw_calls": stats.draw_calls,
            "first_frame_ms": round(ours_first * 1000, 1), "plain_first_frame_ms": round(plain_first * 1000, 1),
            "steady_frame_ms": ours, "plain_steady_frame_ms": base}


def scene_rows(counts: tuple[int, ...], frames: int, folder: Path) -> list[dict]:
    from loading import scene_text

    from shaderlab.gl import create_headless_context
    from shaderlab.scene import load_scene

    rows = []
    ctx = create_headless_context()
    for count in counts:
        path = folder / f"grid{count}.toml"
        path.write_text(scene_text(count))
        rounds = 3 if count <= 1000 else 1
        row = {"nodes": count,
               "load_ms": _cpu_ms(lambda path=path: load_scene(path), rounds),  # type: ignore[misc]
               "tomllib_ms": _cpu_ms(lambda path=path: tomllib.loads(path.read_text()), rounds)}  # type: ignore[misc]
        scene = load_scene(path)
        scene.render.size = (64, 64)
        if count == counts[0]:  # compile the programs once (Mesa remembers them) before either side is timed
            _first_and_steady(ctx, scene, 1)
        row.update(_first_and_steady(ctx, scene, frames if count <= 1000 else max(3, frames // 4)))
        rows.append(row)
        print(_row_text(f"{count} nodes", row), flush=True)
    ctx.release()
    return rows


def model_rows(sizes: tuple[int, ...], frames: int, folder: Path) -> list[dict]:
    import trimesh
    from models import torus_grid, write_obj

    from shaderlab.assets import _models, load_model
    from shaderlab.gl import create_headless_context
    from shaderlab.scene import load_scene

    rows = []
    ctx = create_headless_context()
    for size in sizes:
        path = folder / f"torus{size}.obj"
        write_obj(path, *torus_grid(size))

        def fresh(path: Path = path) -> object:
            _models._load.cache_clear()
            return load_model(path)

        rounds = 3 if size < 1_000_000 else 1
        row = {"triangles": int(fresh().mesh.triangle_count),  # type: ignore[attr-defined]
               "load_ms": _cpu_ms(fresh, rounds),
               "trimesh_ms": _cpu_ms(lambda path=path: trimesh.load(str(path), force="scene", process=False),  # type: ignore[misc]
                                     rounds)}
        scene_file = folder / f"torus{size}.toml"
        scene_file.write_text(f'[camera]\nposition = [0.0, 2.0, 4.0]\n[[nodes]]\nname = "torus"\n'
                              f'shape = {{ type = "model", file = "{path.name}" }}\nprogram = "phong"\n')
        scene = load_scene(scene_file)
        scene.render.size = (64, 64)
        if size == sizes[0]:  # compile the program once (Mesa remembers it) before either side is timed
            _first_and_steady(ctx, scene, 1)
        row.update(_first_and_steady(ctx, scene, frames))
        rows.append(row)
        print(_row_text(f"{row['triangles']} triangles", row), flush=True)
        path.unlink()
    ctx.release()
    return rows


def _row_text(name: str, row: dict) -> str:
    base = row.get("tomllib_ms", row.get("trimesh_ms"))
    return (f"{name:>18}: load {row['load_ms']:9.1f} ms (baseline {base:9.1f}), first frame "
            f"{row['first_frame_ms']:8.1f} ms (plain {row['plain_first_frame_ms']:8.1f}), steady frame "
            f"{row['steady_frame_ms']:7.2f} ms (plain {row['plain_steady_frame_ms']:7.2f}), {row['draw_calls']} draws")


# -- the plot ------------------------------------------------------------------------------------

_SERIES = (  # key, label, colour, dashed (baselines dashed, in the colour of what they are beside)
    ("load_ms", "load", (31, 119, 180), False),
    ("baseline_load_ms", "load: tomllib / trimesh", (31, 119, 180), True),
    ("first_frame_ms", "first frame", (214, 39, 40), False),
    ("plain_first_frame_ms", "first frame: plain moderngl", (214, 39, 40), True),
    ("steady_frame_ms", "steady frame", (44, 160, 44), False),
    ("plain_steady_frame_ms", "steady frame: plain moderngl", (44, 160, 44), True),
)


def plot(result: dict, out: Path) -> None:
    """Two log-log panels (scenes by nodes, models by triangles) of every series, into ``out``."""
    from PIL import Image, ImageDraw

    width, height = 1200, 520
    image = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(image)
    panels = (("scene nodes", "nodes", result["scenes"], (70, 40, 570, 420)),
              ("model triangles (OBJ without normals)", "triangles", result["models"], (690, 40, 1190, 420)))
    for title, xkey, rows, (x0, y0, x1, y1) in panels:
        rows = [dict(r, baseline_load_ms=r.get("tomllib_ms", r.get("trimesh_ms"))) for r in rows]
        xs = [max(r[xkey], 1) for r in rows]
        ys = [max(r[k], 1e-3) for r in rows for k, *_ in _SERIES]
        lx0, lx1 = _decades(min(xs), max(xs))
        ly0, ly1 = _decades(min(ys), max(ys))

        def at(x: float, y: float, lx0: float = lx0, lx1: float = lx1, ly0: float = ly0, ly1: float = ly1,
               box: tuple[int, int, int, int] = (x0, y0, x1, y1)) -> tuple[float, float]:
            import math

            bx0, by0, bx1, by1 = box
            fx = (math.log10(x) - lx0) / max(lx1 - lx0, 1e-9)
            fy = (math.log10(y) - ly0) / max(ly1 - ly0, 1e-9)
            return bx0 + fx * (bx1 - bx0), by1 - fy * (by1 - by0)

        draw.rectangle((x0, y0, x1, y1), outline=(0, 0, 0))
        for e in range(int(lx0), int(lx1) + 1):
            px, _ = at(10 ** e, 10 ** ly0)
            draw.line((px, y0, px, y1), fill=(230, 230, 230))
            draw.text((px - 12, y1 + 6), f"1e{e}", fill=(0, 0, 0))
        for e in range(int(ly0), int(ly1) + 1):
            _, py = at(10 ** lx0, 10 ** e)
            draw.line((x0, py, x1, py), fill=(230, 230, 230))
            draw.text((x0 - 48, py - 6), _ms_label(10 ** e), fill=(0, 0, 0))
        draw.text((x0, y0 - 24), f"{title}: milliseconds (log) against {xkey} (log)", fill=(0, 0, 0))
        for key, _, colour, dashed in _SERIES:
            points = [at(max(r[xkey], 1), max(r[key], 1e-3)) for r in rows]
            for a, b in zip(points, points[1:]):
                _line(draw, a, b, colour, dashed)
            for px, py in points:
                draw.ellipse((px - 3, py - 3, px + 3, py + 3), fill=colour)
    lx, ly = 70, 460
    for i, (_, label, colour, dashed) in enumerate(_SERIES):
        x, y = lx + (i % 3) * 380, ly + (i // 3) * 22
        _line(draw, (x, y + 6), (x + 40, y + 6), colour, dashed)
        draw.text((x + 48, y), label, fill=(0, 0, 0))
    out.parent.mkdir(parents=True, exist_ok=True)
    image.save(out, optimize=True)


def _decades(lo: float, hi: float) -> tuple[float, float]:
    import math

    return math.floor(math.log10(lo)), math.ceil(math.log10(hi)) if hi > lo else math.floor(math.log10(lo)) + 1


def _ms_label(ms: float) -> str:
    return f"{ms / 1000:g} s" if ms >= 1000 else f"{ms:g} ms"


def _line(draw, a, b, colour, dashed: bool) -> None:
    if not dashed:
        draw.line((*a, *b), fill=colour, width=3)
        return
    steps = max(1, int(((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5 // 8))
    for i in range(0, steps, 2):
        p = (a[0] + (b[0] - a[0]) * i / steps, a[1] + (b[1] - a[1]) * i / steps)
        q = (a[0] + (b[0] - a[0]) * min(i + 1, steps) / steps, a[1] + (b[1] - a[1]) * min(i + 1, steps) / steps)
        draw.line((*p, *q), fill=colour, width=2)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only (for the test suite)")
    parser.add_argument("--frames", type=int, default=20, help="steady frames timed per case")
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--plot", type=Path, default=PLOT)
    args = parser.parse_args(argv)
    # 20000 nodes: the bound on the first frame (within 2x the plain loop's set-up and frame).
    counts = (1, 10, 100) if args.quick else (1, 10, 100, 1000, 10000, 20000)
    sizes = (2000, 10_000) if args.quick else (10_000, 100_000, 1_000_000)
    with tempfile.TemporaryDirectory() as tmp:
        result = {"scenes": scene_rows(counts, 3 if args.quick else args.frames, Path(tmp)),
                  "models": model_rows(sizes, 3 if args.quick else args.frames, Path(tmp))}
    import os

    result["load_average"] = os.getloadavg()[0]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    plot(result, args.plot)
    print(f"wrote {args.out} and {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
