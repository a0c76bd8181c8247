"""The ``shaderlab`` command line: render, bench, list.

User mistakes end as one message on stderr and exit status 1; ``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import json
import logging
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from shaderlab.errors import ShaderlabError

__all__ = ["main"]

log = logging.getLogger("shaderlab")

DEFAULT_OUT_DIR = Path("shaderlab-out")


def _size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT in pixels, like 640x480; got {text!r}") from None
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise argparse.ArgumentTypeError(f"size must be between 1x1 and 16384x16384; got {text!r}")
    return width, height


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _common_flags(parser: argparse.ArgumentParser, *, top: bool) -> None:
    # Also accepted after the command (``shaderlab render x --debug``); there the default is
    # SUPPRESS so an absent flag leaves the value given before the command.
    default = False if top else argparse.SUPPRESS
    parser.add_argument("--debug", action="store_true", default=default, help="show tracebacks and debug logging")
    parser.add_argument("-v", "--verbose", action="store_true", default=default, help="log what happens")


def _scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", nargs="?", default="default",
                        help="a scene .toml file or a built-in scene name (default: default)")
    parser.add_argument("--size", type=_size, metavar="WxH", help="framebuffer size (default: the scene's)")
    parser.add_argument("--shader-dir", action="append", default=[], metavar="DIR",
                        help="also look for shader and texture files here (repeatable)")
    parser.add_argument("--program", action="append", default=[], metavar="NODE=PROGRAM",
                        help="draw NODE with PROGRAM instead (repeatable)")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.UNIFORM=VALUE",
                        help="set a uniform on a node, e.g. demo.use_normal_mapping=false (repeatable)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="shaderlab", description="Write GLSL shaders against real 3D scenes.",
    )
    _common_flags(parser, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    render = sub.add_parser("render", help="render a scene to PNG with no display")
    _scene_arguments(render)
    _common_flags(render, top=False)
    render.add_argument("-o", "--output", type=Path, metavar="PNG",
                        help=f"output file (default: {DEFAULT_OUT_DIR}/<scene>.png)")

    bench = sub.add_parser("bench", help="time frames of a scene (render and finish, no read-back)")
    _scene_arguments(bench)
    _common_flags(bench, top=False)
    bench.add_argument("--frames", type=_positive, default=100, metavar="N", help="frames to time (default: 100)")

    _common_flags(sub.add_parser("list", help="list the built-in programs, scenes and assets"), top=False)
    return parser


def _load(args: argparse.Namespace):  # -> Scene; imported lazily to keep --help fast
    from shaderlab.scene import apply_overrides, load_scene

    scene = load_scene(args.scene, args.shader_dir)
    apply_overrides(scene, args.program, args.set)
    if args.size:
        scene.render.size = args.size
    return scene


def _check_png(out: Path) -> None:
    if out.suffix.lower() != ".png":
        raise ShaderlabError(f"output {out}: shaderlab writes PNG images; give a file name ending in .png")
    if out.is_dir():
        raise ShaderlabError(f"output {out} is a folder; give a file name ending in .png")


def cmd_render(args: argparse.Namespace) -> int:
    from shaderlab.render import render_image, save_png

    if args.output is not None:  # checked first: a typo should not cost a render
        _check_png(args.output)
    scene = _load(args)
    out = args.output or DEFAULT_OUT_DIR / f"{scene.name}.png"
    _check_png(out)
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

    scene = _load(args)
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


COMMANDS = {"render": cmd_render, "bench": cmd_bench, "list": cmd_list}


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.DEBUG if args.debug else logging.INFO if args.verbose else logging.WARNING
    logging.basicConfig(level=level, format="%(levelname)s: %(message)s", stream=sys.stderr)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return COMMANDS[args.command](args)
    except ShaderlabError as exc:
        if args.debug:
            raise
        print(f"shaderlab: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
