"""``render``, ``bench`` and ``list``: headless pictures, frame times, what ships.

``render`` also compares its picture with a reference (``--compare``, exit status as ``compare``)
and renders frame sequences (``--orbit``, ``--time``, ``--frames``) to a GIF, an MP4 or a folder.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from shaderlab import _log
from shaderlab.cli._common import (
    DEFAULT_OUT_DIR,
    ExitStatus,
    UsageError,
    add_common_flags,
    add_scene_arguments,
    check_png,
    load_scene_from_args,
    positive_int,
    worker_ahead,
)
from shaderlab.cli._compare import add_tolerance_flags, report_comparison
from shaderlab.cli._progress import load_progress
from shaderlab.errors import ShaderlabError, cannot_write

if TYPE_CHECKING:
    from shaderlab.scene import Scene

__all__ = ["DEFAULT_FRAMES", "register"]

#: Frames a sequence has when --orbit or --time is given without --frames: 2 s at 30 fps.
DEFAULT_FRAMES = 60

_T = TypeVar("_T")

log = _log.get(__name__)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    render = sub.add_parser("render", help="render a scene to PNG with no display")
    add_scene_arguments(render)
    add_common_flags(render, top=False)
    render.add_argument("-o", "--output", type=Path, metavar="PNG",
                        help=f"output file (default: {DEFAULT_OUT_DIR}/<scene>.png); for a frame sequence a .gif, "
                             f"an .mp4 or a folder (default: {DEFAULT_OUT_DIR}/<scene>.gif)")
    check = render.add_argument_group("comparing with a reference (exit 0 within tolerance, 1 not or cannot compare)")
    check.add_argument("--compare", type=Path, metavar="REF.png",
                       help="compare the render with this image (rendered at its size unless --size is given)")
    add_tolerance_flags(check)
    render.add_argument("--werror", action="store_true",
                        help="exit 1 when the render warns (a uniform nothing sets, an input nothing feeds, a node "
                             "that drew nothing, a blank picture): for CI")
    render.add_argument("--at", type=_seconds, default=0.0, metavar="SECONDS",
                        help="render the frame at this time of the clock (time, u_time, iTime, iFrame... ; "
                             "default: 0); with --time, where the sequence starts")
    show = render.add_argument_group("a value of the fragment shader as the picture")
    show.add_argument("--show", metavar="EXPR",
                      help="draw this variable or GLSL expression of the fragment shader instead of the colour: "
                           "scalars on a colour scale (range printed), vectors as colours (signed ones from [-1, 1])")
    show.add_argument("--node", metavar="NAME", help="with --show: show it on this node only (default: every node)")
    show.add_argument("--show-line", type=positive_int, metavar="LINE",
                      help="with --show: the value after this line of the fragment file (default: where main ends)")
    frames = render.add_argument_group("frame sequences (turntables, animations)")
    frames.add_argument("--orbit", action="store_true",
                        help="orbit the camera once around its target, about its up axis, over the frames")
    frames.add_argument("--time", action="store_true",
                        help="run the clock: frame i is drawn at i / FPS seconds (every time uniform: time, u_time, "
                             "iTime, iFrame...), the same picture as --at i/FPS")
    frames.add_argument("--frames", type=positive_int, metavar="N",
                        help=f"frames to render (default with --orbit or --time: {DEFAULT_FRAMES})")
    frames.add_argument("--fps", type=_fps, default=30.0, metavar="FPS",
                        help="frames per second of the GIF or MP4, and 1/FPS s of time per frame (default: 30)")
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
    if args.show is not None:
        return _render_show(args)
    if args.node is not None or args.show_line is not None:
        raise UsageError(f"{'--node' if args.node is not None else '--show-line'} goes with --show EXPR")
    if args.orbit or args.time or args.frames is not None:
        return _render_sequence(args)
    from shaderlab.clock import inputs_at
    from shaderlab.render import render_image, save_png

    if args.output is not None:  # checked first: a typo should not cost a render
        check_png(args.output)
    reference = None
    if args.compare is not None:
        from shaderlab.compare import load_rgb

        try:
            reference = load_rgb(args.compare)
        except ShaderlabError as exc:
            raise ShaderlabError(f"--compare: {exc}") from None
    elif args.max_diff is not None or args.min_psnr is not None or args.diff is not None:
        raise UsageError("--max-diff, --min-psnr and --diff go with --compare REF.png")
    if reference is not None and not args.size and max(reference.shape[:2]) > 16384:
        raise ShaderlabError(f"--compare: {args.compare} is {reference.shape[1]}x{reference.shape[0]} pixels; "
                             "shaderlab renders at most 16384x16384: compare with a smaller reference")
    warnings, warn = _warnings(args)
    with load_progress("render", quiet=args.quiet) as progress:  # a bar only for a load over a second, on a terminal
        scene = load_scene_from_args(args, progress)
        worker_ahead(scene)
        _warn_of_scene(scene, args, warn)
        if reference is not None and not args.size:  # compare like with like: the reference's size
            scene.render.size = (reference.shape[1], reference.shape[0])
        out = args.output or DEFAULT_OUT_DIR / f"{scene.name}.png"
        check_png(out)
        progress("compiling, uploading and drawing", 0, 0)
        pixels = render_image(scene, report=warn, inputs=inputs_at(args.at, args.fps))
    try:
        path = save_png(pixels, out)
    except (OSError, ValueError) as exc:
        raise cannot_write(out, exc) from None
    log.info("wrote %s (%dx%d)", path, pixels.shape[1], pixels.shape[0])
    print(path)
    status = ExitStatus.OK
    if reference is not None:
        status = ExitStatus(report_comparison(pixels, reference, args, names=(str(path), str(args.compare))))
    return _werror(args, warnings, status)


def _warnings(args: argparse.Namespace) -> tuple[list[str], Callable[[str], None]]:
    """The warnings of one render, and the function that says each on stderr as it comes."""
    warnings: list[str] = []

    def warn(message: str) -> None:
        warnings.append(message)
        if args.quiet and not args.werror:  # with --werror a warning is an error: it is shown
            return
        print(message if ": warning: " in message or message.startswith("warning: ") else f"warning: {message}",
              file=sys.stderr)

    return warnings, warn


def _warn_of_scene(scene: Scene, args: argparse.Namespace, warn: Callable[[str], None]) -> None:
    """What the scene file itself makes silently wrong: no nodes at all (an empty file)."""
    from shaderlab.scene import no_nodes_problem

    problem = no_nodes_problem(scene)
    if problem is not None:
        warn(f"{scene.path or args.scene[0]}: warning: {problem}")


def _werror(args: argparse.Namespace, warnings: list[str], status: ExitStatus) -> ExitStatus:
    if warnings and args.werror and status == ExitStatus.OK:
        print(f"shaderlab: error: {len(warnings)} warning{'s' if len(warnings) != 1 else ''} and --werror",
              file=sys.stderr)
        return ExitStatus.FAILED
    return status


def _render_show(args: argparse.Namespace) -> int:
    from shaderlab.clock import inputs_at
    from shaderlab.render import save_png
    from shaderlab.render._show import show_picture

    if args.compare is not None or args.orbit or args.time or args.frames is not None:
        raise UsageError("--show draws one picture of a value; leave out --compare, --orbit, --time and --frames")
    if args.output is not None:
        check_png(args.output)
    with load_progress("render", quiet=args.quiet) as progress:
        scene = load_scene_from_args(args, progress)
        worker_ahead(scene)
    out = args.output or DEFAULT_OUT_DIR / f"{scene.name}-show.png"
    check_png(out)
    shown = show_picture(scene, args.show, node=args.node, line=args.show_line, inputs=inputs_at(args.at, args.fps))
    try:
        path = save_png(shown.pixels, out)
    except (OSError, ValueError) as exc:
        raise cannot_write(out, exc) from None
    print(path)
    for line in shown.legend:
        print(line)
    return ExitStatus.OK


def _render_sequence(args: argparse.Namespace) -> int:
    from shaderlab.render._turntable import frame_format, render_frames, write_frames

    if args.compare is not None:
        raise UsageError("--compare checks one picture; leave out --orbit, --time and --frames to use it")
    if not (args.orbit or args.time):
        raise UsageError(f"--frames {args.frames}: say what changes between frames: add --orbit (the camera "
                             "turns around its target) or --time (the clock runs), or both")
    if args.output is not None:
        frame_format(args.output)  # a bad extension should not cost a render
    warnings, warn = _warnings(args)
    with load_progress("render", quiet=args.quiet) as progress:
        scene = load_scene_from_args(args, progress)
        worker_ahead(scene)
    _warn_of_scene(scene, args, warn)
    out = args.output or DEFAULT_OUT_DIR / f"{scene.name}.gif"
    frame_format(out)
    count = args.frames or DEFAULT_FRAMES
    frames = render_frames(scene, count, orbit=args.orbit, time=args.time, fps=args.fps,
                           start=args.at)
    if not args.quiet:
        frames = _with_progress(frames, count, f"rendering {scene.name}")
    written = write_frames(frames, out, count=count, fps=args.fps)
    log.info("wrote %d frame%s to %s", len(written), "" if len(written) == 1 else "s", out)
    print(out if len(written) == 1 else f"{out}{'' if str(out).endswith('/') else '/'} ({len(written)} frames: "
          f"{written[0].name} .. {written[-1].name})")
    return _werror(args, warnings, ExitStatus.OK)


def _with_progress(items: Iterable[_T], total: int, label: str) -> Iterator[_T]:
    """``items`` unchanged; a progress bar on stderr while they are consumed, if it is a terminal."""
    if not sys.stderr.isatty():
        yield from items
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task(label, total=total)
        for item in items:
            yield item
            progress.advance(task)


def _fps(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of frames per second, like 30, got {text!r}") from None
    if not 0.0 < value <= 1000.0:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1000 frames per second, got {text!r}")
    return value


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, like 1.5, got {text!r}") from None
    if not math.isfinite(value) or value < 0.0:
        raise argparse.ArgumentTypeError(f"must be a time of 0 seconds or more, got {text!r}")
    return value


def cmd_bench(args: argparse.Namespace) -> int:
    import statistics  # here: a cold render does not need it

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
    return ExitStatus.OK


def cmd_list(args: argparse.Namespace) -> int:
    from shaderlab.assets import list_builtin_assets
    from shaderlab.scene import builtin_program_names, builtin_scenes

    print("programs: " + ", ".join(builtin_program_names()))
    print("scenes:   " + ", ".join(builtin_scenes()))
    print("assets:")
    for asset in list_builtin_assets():
        print(f"  {asset}")
    return ExitStatus.OK


