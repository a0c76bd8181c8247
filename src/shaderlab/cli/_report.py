"""``report``: render scenes (or every built-in program on a scene), compare each with its reference
image, and write one self-contained HTML page.

Reference names: ``DIR/<scene name>.png`` per scene; with ``--programs``, ``DIR/<scene
name>_<program>.png`` per built-in program (the names ``tests/references`` uses). Exit status
(:class:`~shaderlab.cli._common.ExitStatus`): 0 when every row passed, 1 when any failed or could
not render, 3 (UNCHECKED, this command's own) when none failed but some references are missing, so
those rows were checked against nothing; 2 on a wrong command line.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from shaderlab.cli._common import ExitStatus, UsageError, add_common_flags, shader_dir, size
from shaderlab.cli._compare import add_tolerance_flags, tolerance
from shaderlab.errors import ShaderlabError, cannot_write, what_is

if TYPE_CHECKING:
    import moderngl

    from shaderlab.compare import Tolerance
    from shaderlab.report import ReportRow
    from shaderlab.scene import Scene

__all__ = ["register"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = sub.add_parser(
        "report", help="render scenes, compare them with reference images, write one HTML page",
        description="Render each scene (or, with --programs, each built-in program on a scene), compare it "
                    "with DIR/<name>.png and write a self-contained HTML page. Exit status 0 all passed, "
                    "1 some failed or could not render, 3 none failed but some references are missing, 2 a wrong "
                    "command line.",
    )
    parser.add_argument("scenes", nargs="+", metavar="SCENE", help="scene .toml files or built-in scene names")
    parser.add_argument("--references", type=Path, required=True, metavar="DIR",
                        help="folder of reference PNGs named <scene>.png (or <scene>_<program>.png)")
    parser.add_argument("-o", "--output", type=Path, default=Path("shaderlab-out/report.html"), metavar="HTML",
                        help="the page to write (default: shaderlab-out/report.html)")
    parser.add_argument("--programs", action="store_true",
                        help="one row per built-in program drawing the scene's nodes, instead of one per scene")
    parser.add_argument("--node", action="append", default=[], metavar="NAME",
                        help="with --programs: the node(s) to redraw (default: every node not drawn by 'skybox')")
    parser.add_argument("--size", type=size, metavar="WxH",
                        help="render size (default: each reference's, or the scene's where it has none)")
    parser.add_argument("--shader-dir", action="append", default=[], type=shader_dir, metavar="DIR",
                        help="also look for shader and texture files here (repeatable)")
    parser.add_argument("--title", default="shaderlab report", help="the page's title")
    parser.add_argument("--write-missing", action="store_true",
                        help="save renders that have no reference as the reference (then look at them)")
    add_tolerance_flags(parser)
    add_common_flags(parser, top=False)
    parser.set_defaults(run=cmd_report)


def cmd_report(args: argparse.Namespace) -> int:
    from shaderlab.gl import create_headless_context
    from shaderlab.render import save_png
    from shaderlab.report import write_report

    if args.output.suffix.lower() not in (".html", ".htm"):
        raise ShaderlabError(f"--output {args.output}: the report is an HTML page; give a name ending in .html")
    if os.path.exists(args.references) and not os.path.isdir(args.references):
        raise ShaderlabError(f"--references {args.references} is {what_is(args.references)}, not a folder; give the "
                             "folder of reference PNGs")
    if args.diff is not None:
        raise UsageError("--diff writes one heat map; the report shows a heat map in every row instead")
    if args.node and not args.programs:
        raise UsageError("--node picks the nodes --programs redraws; add --programs, or leave --node out")
    tol = tolerance(args)
    ctx = create_headless_context()
    try:
        rows = []
        for source in args.scenes:
            rows.extend(_scene_rows(ctx, source, args, tol))
    finally:
        ctx.release()
    notes = []
    if args.write_missing:
        for row in rows:
            if row.status == "missing" and row.render is not None:
                path = args.references / f"{row.name}.png"
                try:
                    save_png(row.render, path)
                except (OSError, ValueError) as exc:
                    raise cannot_write(path, exc) from None
                notes.append(f"wrote missing reference {path}")
    try:
        out = write_report(rows, args.output, title=args.title, tolerance=tol, notes=notes)
    except (OSError, ValueError) as exc:
        raise cannot_write(args.output, exc) from None
    counts = {s: sum(1 for r in rows if r.status == s) for s in ("pass", "fail", "missing", "error")}
    for row in rows:
        if row.status != "pass":
            detail = row.comparison.summary() if row.comparison else row.message
            print(f"{row.status}: {row.name}: {detail}", file=sys.stderr)
    print(out)
    print(f"{len(rows)} rows: {counts['pass']} passed, {counts['fail']} failed, {counts['missing']} missing, "
          f"{counts['error']} could not render")
    if counts["missing"] and not args.write_missing and not os.path.isdir(args.references) and not args.quiet:
        print(f"note: the references folder {args.references} does not exist yet; add --write-missing to "
              "save these renders there as the references (look at them first)", file=sys.stderr)
    if counts["fail"] or counts["error"]:
        return ExitStatus.FAILED
    return ExitStatus.UNCHECKED if counts["missing"] else ExitStatus.OK


def _scene_rows(ctx: moderngl.Context, source: str, args: argparse.Namespace, tol: Tolerance) -> list[ReportRow]:
    from shaderlab.report import error_row
    from shaderlab.scene import builtin_programs

    try:
        scene = _load(source, args)
    except ShaderlabError as exc:
        return [error_row(Path(source).stem, source, str(exc))]
    if not args.programs:
        return [_render_row(ctx, scene, scene.name, source, args, tol)]
    names = args.node or [n.name for n in scene.all_nodes() if n.program != "skybox"]
    missing = [n for n in names if scene.find_node(n) is None]
    if missing:
        known = ", ".join(n.name for n in scene.all_nodes())
        return [error_row(scene.name, source, f"--node: no node named {', '.join(missing)}; nodes: {known}")]
    rows = []
    for program in sorted(builtin_programs()):
        label = f"{source}: {', '.join(names)} drawn with {program}"
        try:
            variant = _load(source, args)
            _redraw(variant, names, program)
        except ShaderlabError as exc:
            rows.append(error_row(f"{scene.name}_{program}", label, str(exc)))
            continue
        rows.append(_render_row(ctx, variant, f"{scene.name}_{program}", label, args, tol))
    return rows


def _redraw(scene: Scene, names: list[str], program: str) -> None:
    """Draw the nodes ``names`` with ``program``, each also bound to the cube maps the scene's other nodes
    bind under sampler names it leaves free. A cube map is the scene's surroundings, not one node's
    material: the ``skybox`` program on the demo sphere samples ``cube_map``, which only the sky node
    binds, and would draw black without it (``tests/references/default_skybox.png`` shows the sky).
    2D textures are a node's own material and are not shared."""
    cubes = {sampler: texture for node in scene.all_nodes() if node.name not in names
             for sampler, texture in node.textures.items()
             if texture in scene.textures and scene.textures[texture].kind == "cube"}
    for node in scene.all_nodes():
        if node.name in names:
            node.program = program
            for sampler, texture in cubes.items():
                node.textures.setdefault(sampler, texture)


def _render_row(ctx: moderngl.Context, scene: Scene, name: str, label: str, args: argparse.Namespace,
                tol: Tolerance) -> ReportRow:
    from shaderlab.assets import MAX_IMAGE_SIDE, image_size
    from shaderlab.render import render_image
    from shaderlab.report import compare_row, error_row

    reference = args.references / f"{name}.png"
    if not args.size and reference.is_file():  # compare like with like: render at the reference's size
        size = image_size(reference)  # None: unreadable, which compare_row reports
        if size is not None and max(size) <= MAX_IMAGE_SIDE:  # else compare_row reports the size
            scene.render.size = size
    try:
        pixels = render_image(scene, ctx=ctx)
    except ShaderlabError as exc:
        return error_row(name, label, str(exc))
    return compare_row(name, label, pixels, reference, tol)


def _load(source: str, args: argparse.Namespace) -> Scene:
    from shaderlab.scene import load_scene

    scene = load_scene(source, args.shader_dir)
    if args.size:
        scene.render.size = args.size
    return scene
