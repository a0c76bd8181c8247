"""``render``, ``bench`` and ``list``: headless pictures, frame times, what ships."""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from shaderlab.cli._common import (
    DEFAULT_OUT_DIR,
    add_common_flags,
    add_scene_arguments,
    check_png,
    load_scene_from_args,
    positive_int,
)
from shaderlab.errors import ShaderlabError

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    render = sub.add_parser("render", help="render a scene to PNG with no display")
    add_scene_arguments(render)
    add_common_flags(render, top=False)
    render.add_argument("-o", "--output", type=Path, metavar="PNG",
                        help=f"output file (default: {DEFAULT_OUT_DIR}/<scene>.png)")
    render.set_defaults(run=cmd_render)

    bench = sub.add_parser("bench", help="time frames of a scene (render and finish, no read-back)")
    add_scene_arguments(bench)
    add_common_flags(bench, top=False)
    bench.add_argument("--frames", type=positive_int, default=100, metavar="N", help="frames to time (default: 100)")
    bench.set_defaults(run=cmd_bench)

    listing = sub.add_parser("list", help="list the built-in programs, scenes and assets")
    add_common_flags(listing, top=False)
    listing.set_defaults(run=cmd_list)


def cmd_render(args: argparse.Namespace) -> int:
    from shaderlab.render import render_image, save_png

    if args.output is not None:  # checked first: a typo should not cost a render
        check_png(args.output)
    scene = load_scene_from_args(args)
    out = args.output or DEFAULT_OUT_DIR / f"{scene.name}.png"
    check_png(out)
    pixels = render_image(scene)
    try:
        path = save_png(pixels, out)
    except OSError as exc:
        raise ShaderlabError(f"cannot write {out}: {exc.strerror or exc}") from None
    print(path)
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    from shaderlab.gl import create_headless_context, describe_context
    from shaderlab.render import Offscreen, Renderer

    scene = load_scene_from_args(args)
    ctx = create_headless_context()
    renderer = Renderer(ctx, scene)
    target = Offscreen(ctx, scene.render.size)
    stats = renderer.draw(target.framebuffer)
    ctx.finish()
    for _ in range(min(10, args.frames)):  # warm up caches and the driver's shader variants
        renderer.draw(target.framebuffer)
    ctx.finish()
    times = []
    for _ in range(args.frames):
        start = time.perf_counter()
        renderer.draw(target.framebuffer)
        ctx.finish()
        times.append((time.perf_counter() - start) * 1000.0)
    times.sort()
    p95 = times[min(len(times) - 1, int(round(0.95 * (len(times) - 1))))]
    result = {
        "frames": args.frames,
        "size": list(scene.render.size),
        "draw_calls": stats.draw_calls,
        "ms_per_frame": {"median": round(statistics.median(times), 3), "p95": round(p95, 3)},
    }
    print(f"{scene.name}: {stats.draw_calls} draw calls, {stats.triangles} triangles, "
          f"{scene.render.size[0]}x{scene.render.size[1]} on {describe_context(ctx)}")
    print(json.dumps(result))
    target.release()
    renderer.release()
    ctx.release()
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    from shaderlab.assets import list_builtin_assets
    from shaderlab.scene import builtin_programs, builtin_scenes

    print("programs: " + ", ".join(builtin_programs()))
    print("scenes:   " + ", ".join(builtin_scenes()))
    print("assets:")
    for asset in list_builtin_assets():
        print(f"  {asset}")
    return 0


