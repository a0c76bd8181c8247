"""Pieces every command shares: argument types, the scene arguments, loading a scene."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING

from shaderlab.errors import ShaderlabError

if TYPE_CHECKING:
    from shaderlab.scene import Scene

__all__ = ["DEFAULT_OUT_DIR", "add_common_flags", "add_scene_arguments", "check_png", "load_scene_from_args", "positive_int",
           "shader_dir", "size"]

DEFAULT_OUT_DIR = Path("shaderlab-out")


def size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT in pixels, like 640x480; got {text!r}") from None
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise argparse.ArgumentTypeError(f"size must be between 1x1 and 16384x16384; got {text!r}")
    return width, height


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def shader_dir(text: str) -> str:
    """A --shader-dir: a folder that exists (a typo would otherwise be searched silently, in vain)."""
    if not os.path.isdir(text):
        what = "is a file, not a folder" if os.path.isfile(text) else "is no folder"
        raise argparse.ArgumentTypeError(f"{text!r} {what} (from {Path.cwd()}); give a folder of shaders and textures")
    return text


def add_common_flags(parser: argparse.ArgumentParser, *, top: bool) -> None:
    # Also accepted after the command (``shaderlab render x --debug``); there the default is
    # SUPPRESS so an absent flag leaves the value given before the command.
    default = False if top else argparse.SUPPRESS
    parser.add_argument("--debug", action="store_true", default=default, help="show tracebacks and debug logging")
    parser.add_argument("-v", "--verbose", action="store_true", default=default, help="log what happens")


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", nargs="?", default="default",
                        help="a scene .toml file or a built-in scene name (default: default)")
    parser.add_argument("--size", type=size, metavar="WxH", help="framebuffer size (default: the scene's)")
    parser.add_argument("--shader-dir", action="append", default=[], type=shader_dir, metavar="DIR",
                        help="also look for shader and texture files here (repeatable)")
    parser.add_argument("--program", action="append", default=[], metavar="NODE=PROGRAM",
                        help="draw NODE with PROGRAM instead (repeatable)")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.UNIFORM=VALUE",
                        help="set a uniform on a node, e.g. demo.use_normal_mapping=false (repeatable)")


def load_scene_from_args(args: argparse.Namespace) -> Scene:
    """The scene named on the command line, with --program, --set and --size applied."""
    from shaderlab.scene import apply_overrides, load_scene

    scene = load_scene(args.scene, args.shader_dir)
    apply_overrides(scene, args.program, args.set)
    if args.size:
        scene.render.size = args.size
    return scene


def check_png(out: Path) -> None:
    if out.suffix.lower() != ".png":
        raise ShaderlabError(f"output {out}: shaderlab writes PNG images; give a file name ending in .png")
    if os.path.isdir(out):  # os.path: False, not an exception, for a name too long or holding a NUL
        raise ShaderlabError(f"output {out} is a folder; give a file name ending in .png")


