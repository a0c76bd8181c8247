"""``init``: write a starter folder (scene, editable technique shaders, README); never overwrites.

``--exercise`` writes the course assignment instead: the techniques as TODOs, and ``references/``,
pictures of the reference solution rendered here and now (:mod:`shaderlab.course`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from shaderlab.cli._common import ExitStatus, UsageError, add_common_flags, size

__all__ = ["register"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = sub.add_parser(
        "init", help="write a starter folder: scene.toml, editable phong/normal_mapping/skybox shaders, README",
        description="Write a folder to start from: scene.toml using the shipped assets, copies of the technique "
                    "shaders it uses, and a README of the commands. With --exercise, the course assignment: the "
                    "techniques as TODOs to write, and references/ to check them with `shaderlab grade`. "
                    "Existing files are never overwritten.",
    )
    parser.add_argument("folder", type=Path, metavar="DIR", help="the folder to write (made if it does not exist)")
    parser.add_argument("--exercise", action="store_true",
                        help="the assignment: phong, skybox and normal_mapping shaders with TODO bodies, the course's "
                             "scene, and reference pictures for `shaderlab grade`")
    parser.add_argument("--reference-size", type=size, metavar="WxH",
                        help="with --exercise: the size of the reference pictures (default 240x180)")
    add_common_flags(parser, top=False)
    parser.set_defaults(run=cmd_init)


def cmd_init(args: argparse.Namespace) -> int:
    from shaderlab.starter import InitResult, init_folder

    if args.reference_size and not args.exercise:
        raise UsageError("--reference-size is the size of the exercise's reference pictures; add --exercise")
    result: InitResult
    if args.exercise:
        from shaderlab.course import write_exercise_files
        from shaderlab.course._render import DEFAULT_REFERENCE_SIZE, write_references
        from shaderlab.gl import create_headless_context

        result = write_exercise_files(args.folder)
        ctx = create_headless_context()
        try:
            pictures = write_references(args.folder, ctx, args.reference_size or DEFAULT_REFERENCE_SIZE)
        finally:
            ctx.release()
        result.written += pictures.written
        result.skipped += pictures.skipped
    else:
        result = init_folder(args.folder)
    for path in result.written:
        print(f"wrote   {path}")
    for path in result.skipped:
        print(f"skipped {path} (it exists; shaderlab init never overwrites)")
    scene = result.folder / "scene.toml"
    if result.written:
        print(f"next: shaderlab view {scene}   (or: shaderlab render {scene})")
        if args.exercise:
            print(f"then: shaderlab grade {result.folder}   (checks your shaders against the reference pictures)")
    else:
        print(f"nothing written: every starter file is already in {result.folder}")
    return ExitStatus.OK
