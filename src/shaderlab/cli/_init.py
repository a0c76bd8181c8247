"""``init``: write a starter folder (scene, editable technique shaders, README); never overwrites."""

from __future__ import annotations

import argparse
from pathlib import Path

from shaderlab.cli._common import add_common_flags

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "init", help="write a starter folder: scene.toml, editable phong/normal_mapping/skybox shaders, README",
        description="Write a folder to start from: scene.toml using the shipped assets, copies of the technique "
                    "shaders it uses, and a README of the commands. Existing files are never overwritten.",
    )
    parser.add_argument("folder", type=Path, metavar="DIR", help="the folder to write (made if it does not exist)")
    add_common_flags(parser, top=False)
    parser.set_defaults(run=cmd_init)


def cmd_init(args: argparse.Namespace) -> int:
    from shaderlab.starter import init_folder

    result = init_folder(args.folder)
    for path in result.written:
        print(f"wrote   {path}")
    for path in result.skipped:
        print(f"skipped {path} (it exists; shaderlab init never overwrites)")
    scene = result.folder / "scene.toml"
    if result.written:
        print(f"next: shaderlab view {scene}   (or: shaderlab render {scene})")
    else:
        print(f"nothing written: every starter file is already in {result.folder}")
    return 0
