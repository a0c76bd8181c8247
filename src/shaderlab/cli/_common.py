"""Pieces every command shares: the exit status table, argument types, the scene arguments,
loading a scene."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from enum import IntEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shaderlab import _log
from shaderlab.errors import ShaderlabError, what_is

if TYPE_CHECKING:
    from shaderlab.scene import Scene

__all__ = ["DEFAULT_OUT_DIR", "EXIT_MEANINGS", "ExitStatus", "HelpFormatter", "Parser", "RawDescriptionHelpFormatter",
           "UsageError", "add_common_flags", "add_scene_arguments", "check_png", "define_arg", "exit_status_help",
           "include_dir", "levels", "load_scene_from_args", "positive_int", "shader_dir", "single_file_args", "size",
           "worker_ahead"]

DEFAULT_OUT_DIR = Path("shaderlab-out")

log = _log.get(__name__)


class ExitStatus(IntEnum):
    """The exit status of every command, one table (:data:`EXIT_MEANINGS` says what each means;
    ``shaderlab --help`` and docs/cli.md show it).

    The line between 1 and 2: 2 when shaderlab cannot tell what was asked (argparse's own status
    for a command line it cannot parse, and options that do not go together); 1 when it can, and
    what the command line names is missing, unreadable or wrong, or a check it ran failed.
    """

    OK = 0
    FAILED = 1
    USAGE = 2
    UNCHECKED = 3
    HUNG_UP = 129
    INTERRUPTED = 130
    TERMINATED = 143


#: What each :class:`ExitStatus` means, in the words ``shaderlab --help`` prints.
EXIT_MEANINGS: dict[ExitStatus, str] = {
    ExitStatus.OK: "done, and every check passed (warnings allowed, unless --werror)",
    ExitStatus.FAILED: "the input is wrong (a file missing or unreadable, a scene or shader with an error, an output "
                       "that cannot be written) or a check failed (check found errors, a comparison over its "
                       "tolerance, a grade FAIL, a report row that failed, warnings with --werror)",
    ExitStatus.USAGE: "the command line is wrong: an unknown command or option, a value of the wrong form, a missing "
                      "argument, options that do not go together",
    # A verdict of its own, not a failure: those rows were compared with nothing.
    ExitStatus.UNCHECKED: "report only: nothing failed, but some references are missing, so those rows were not "
                          "checked (--write-missing saves the renders as references)",
    ExitStatus.HUNG_UP: "stopped by SIGHUP, the terminal closed (128 + SIGHUP); cleaned up as for Ctrl+C",
    ExitStatus.INTERRUPTED: "stopped with Ctrl+C (128 + SIGINT, as shells report it)",
    ExitStatus.TERMINATED: "stopped by SIGTERM (kill, a cancelled job; 128 + SIGTERM); cleaned up as for Ctrl+C: no "
                           "temporary file, no worker left",
}


def exit_status_help(width: int = 79) -> str:
    """The exit status table as ``--help`` text: each status with its meaning wrapped beside it."""
    import textwrap

    rows = (textwrap.fill(EXIT_MEANINGS[s], width, initial_indent=f"  {int(s):>3}  ", subsequent_indent=" " * 7)
            for s in ExitStatus)
    return "exit status:\n" + "\n".join(rows)


def _columns() -> int:
    """The terminal's width as :func:`shutil.get_terminal_size` reads it: ``COLUMNS``, else the
    terminal of standard output, else 80."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


class HelpFormatter(argparse.HelpFormatter):
    """argparse's, sized as argparse sizes it, without importing shutil: argparse makes a formatter
    for every argument added (to check its metavar), and shutil's import (with bz2, lzma and zlib)
    cost every command about 2 ms before it did anything."""

    def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24,
                 width: int | None = None) -> None:
        super().__init__(prog, indent_increment, max_help_position, _columns() - 2 if width is None else width)


class RawDescriptionHelpFormatter(HelpFormatter, argparse.RawDescriptionHelpFormatter):
    """:class:`HelpFormatter` keeping the description's and epilog's lines (the exit status table)."""


class Parser(argparse.ArgumentParser):
    """The parser of the command line and of each command (their subparsers are of this class
    too): :class:`HelpFormatter` unless told otherwise."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)


class UsageError(ShaderlabError):
    """Options that do not go together, found after argparse accepted each one: exit status 2."""


def size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT in pixels, like 640x480; got {text!r}") from None
    if not (1 <= width <= 16384 and 1 <= height <= 16384):
        raise argparse.ArgumentTypeError(f"size must be between 1x1 and 16384x16384; got {text!r}")
    return width, height


def levels(text: str) -> int:
    """An argparse type: a whole number of levels of 255 (a pixel difference)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number of levels 0-255, got {text!r}") from None
    if not 0 <= value <= 255:
        raise argparse.ArgumentTypeError(f"must be between 0 and 255 levels, got {value}")
    return value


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
        found = what_is(text)
        what = "is no folder" if found == "nothing" else f"is {found}, not a folder"
        raise argparse.ArgumentTypeError(f"{text!r} {what} (from {Path.cwd()}); give a folder of shaders and textures")
    return text


def include_dir(text: str) -> str:
    """A -I folder for #include: one that exists."""
    if not os.path.isdir(text):
        found = what_is(text)
        what = "is no folder" if found == "nothing" else f"is {found}, not a folder"
        raise argparse.ArgumentTypeError(f"{text!r} {what} (from {Path.cwd()}); give a folder of #include files")
    return text


def define_arg(text: str) -> tuple[str, str]:
    """A -D NAME[=VALUE]: ``#define NAME VALUE`` (NAME alone: 1)."""
    from shaderlab.errors import ShaderError
    from shaderlab.shaders import parse_define

    try:
        return parse_define(text)
    except ShaderError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def texture_arg(text: str) -> tuple[str | None, str]:
    """A --texture [NAME=]FILE."""
    name, sep, file = text.partition("=")
    if not sep:
        return None, text
    name = name.strip()
    if not name.isidentifier():
        raise argparse.ArgumentTypeError(f"write SAMPLER=FILE, like iChannel0=noise.png or u_tex0=photo.jpg; got {text!r}")
    if not file:
        raise argparse.ArgumentTypeError(f"{text!r} names no file; write {name}=FILE")
    return name, file


def buffer_arg(text: str) -> tuple[str, str]:
    """A --buffer A=FILE (Shadertoy's Buffer A to D)."""
    letter, sep, file = text.partition("=")
    letter = letter.strip().upper()
    if not sep or letter not in ("A", "B", "C", "D") or not file:
        raise argparse.ArgumentTypeError(f"write LETTER=FILE with LETTER one of A, B, C, D, like A=bufa.glsl; got {text!r}")
    return letter, file


def channel_arg(text: str) -> tuple[str, int, str]:
    """A --channel PASS:N=SOURCE: iChannelN of PASS (image, A-D) reads SOURCE (a buffer letter or a file)."""
    head, sep, source = text.partition("=")
    target, colon, number = head.partition(":")
    target = target.strip()
    target = target.upper() if target.upper() in ("A", "B", "C", "D") else target.lower()
    if not sep or not colon or target not in ("image", "A", "B", "C", "D") or number.strip() not in ("0", "1", "2", "3") \
            or not source.strip():
        raise argparse.ArgumentTypeError(f"write PASS:N=SOURCE with PASS image or a buffer letter A-D, N a channel 0-3 "
                                         f"and SOURCE a buffer letter or an image file, like image:0=A or A:0=A "
                                         f"(Buffer A reads its previous frame); got {text!r}")
    source = source.strip()
    return target, int(number), source.upper() if source.upper() in ("A", "B", "C", "D") else source


def add_common_flags(parser: argparse.ArgumentParser, *, top: bool) -> None:
    # Also accepted after the command (``shaderlab render x --debug``); there the default is
    # SUPPRESS so an absent flag leaves the value given before the command.
    default = False if top else argparse.SUPPRESS
    parser.add_argument("-q", "--quiet", action="store_true", default=default,
                        help="print only errors on stderr (no warnings, notes or progress bars)")
    parser.add_argument("-v", "--verbose", action="store_true", default=default,
                        help="also log what shaderlab does (scene loaded, programs compiled, files written)")
    parser.add_argument("--debug", action="store_true", default=default,
                        help="show shaderlab's tracebacks and its debug log (other libraries' logs stay quiet)")


def add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", nargs="*", default=["default"], metavar="SCENE | FILE.frag [FILE.vert]",
                        help="a scene .toml file or a built-in scene name (default: default); or one shader with no "
                             "scene: a Shadertoy or Book of Shaders fragment file, or a surface shader (and its vertex "
                             "file), drawn full-screen or on a shape")
    parser.add_argument("--size", type=size, metavar="WxH", help="framebuffer size (default: the scene's)")
    parser.add_argument("--shader-dir", action="append", default=[], type=shader_dir, metavar="DIR",
                        help="also look for shader and texture files here (repeatable)")
    parser.add_argument("--program", action="append", default=[], metavar="NODE=PROGRAM",
                        help="draw NODE with PROGRAM instead (repeatable)")
    parser.add_argument("--set", action="append", default=[], metavar="NODE.UNIFORM=VALUE",
                        help="set a uniform on a node, e.g. demo.use_normal_mapping=false; with one shader and no "
                             "scene, UNIFORM=VALUE (repeatable)")
    parser.add_argument("-D", dest="defines", action="append", default=[], type=define_arg, metavar="NAME[=VALUE]",
                        help="insert #define NAME VALUE after #version in every shader (NAME alone: 1; repeatable)")
    parser.add_argument("-I", dest="include_dirs", action="append", default=[], type=include_dir, metavar="DIR",
                        help="also look for #include files here (repeatable)")
    single = parser.add_argument_group("one shader, no scene")
    single.add_argument("--shape", metavar="sphere|torus|quad|FILE.obj",
                        help="what a surface shader is drawn on (default: sphere)")
    single.add_argument("--texture", action="append", default=[], type=texture_arg, metavar="[SAMPLER=]FILE",
                        help="bind an image (a folder: a cube map) to a sampler, e.g. iChannel0=noise.png or "
                             "u_tex0=photo.jpg; without SAMPLER the next iChannelN or u_texN (repeatable)")
    single.add_argument("--buffer", action="append", default=[], type=buffer_arg, metavar="A=FILE",
                        help="a Shadertoy shader's Buffer A (B, C, D): drawn before the Image each frame into a float "
                             "texture that --channel binds (repeatable)")
    single.add_argument("--channel", action="append", default=[], type=channel_arg, metavar="PASS:N=SOURCE",
                        help="bind iChannelN of PASS (image, A-D) to a buffer (A-D; itself or a later one: its previous "
                             "frame) or an image file, e.g. image:0=A, A:0=A (repeatable)")


def single_file_args(args: argparse.Namespace) -> bool:
    """Whether the command line names shader files rather than a scene: two files, or one that is
    not a scene file (an existing file, or a name with a shader's extension)."""
    from shaderlab.errors import ShaderError
    from shaderlab.shaders import stage_for_path

    targets = list(args.scene)
    if len(targets) != 1:
        return True
    target = targets[0]
    if target.lower().endswith(".toml"):
        return False
    if os.path.isfile(target):
        return True
    try:
        stage_for_path(target)
    except ShaderError:
        return False
    return True


def load_scene_from_args(args: argparse.Namespace, progress: Callable[[str, int, int], None] | None = None) -> Scene:
    """The scene named on the command line (or one built around a lone shader file), with
    --program, --set, -D, -I and --size applied; ``progress`` is told how the load goes."""
    from dataclasses import replace

    from shaderlab.scene import apply_overrides, builtin_programs, load_scene
    from shaderlab.scene._single import NODE, single_file_scene

    defines = list(getattr(args, "defines", []))
    include_dirs = [Path(d) for d in getattr(args, "include_dirs", [])]
    if single_file_args(args):
        if len(args.scene) > 2:
            raise UsageError(f"{' '.join(args.scene)}: give one scene, or one fragment shader and at most one "
                             "vertex shader")
        if args.program:
            raise UsageError(f"--program {args.program[0]}: with one shader and no scene there is one program, the "
                             "shader itself; leave --program out")
        scene, found = single_file_scene(args.scene, shape=args.shape, textures=args.texture, defines=defines,
                                         include_dirs=[*include_dirs, *(Path(d) for d in args.shader_dir)],
                                         buffers=args.buffer, channels=args.channel)
        log.info("%s", found.describe())
        for note in found.notes:
            log.warning("%s: %s", found.fragment, note)
        apply_overrides(scene, (), [f"{NODE}.{text}" for text in args.set])
    else:
        if args.shape is not None or args.texture or args.buffer or args.channel:
            flag = ("--shape" if args.shape is not None else "--texture" if args.texture else
                    "--buffer" if args.buffer else "--channel")
            instead = ("write [[passes]] tables (see docs/scenes.md, Render passes)" if flag in ("--buffer", "--channel")
                       else "give nodes their shape and textures")
            raise UsageError(f"{flag} is for one shader with no scene (shaderlab render FILE.frag {flag} ...); in a "
                             f"scene file, {instead}")
        scene = load_scene(args.scene[0], args.shader_dir, progress=progress)
        nodes, textures = len(scene.all_nodes()), len(scene.textures)
        log.info("loaded scene '%s' from %s: %d node%s, %d texture%s", scene.name, scene.path or args.scene[0],
                 nodes, "" if nodes == 1 else "s", textures, "" if textures == 1 else "s")
        apply_overrides(scene, args.program, args.set)
        if defines or include_dirs:
            specs = {**builtin_programs(), **scene.programs}
            for name in {*scene.programs, *(n.program for n in scene.all_nodes())}:
                if name in specs:
                    spec = specs[name]
                    scene.programs[name] = replace(spec, defines=(*spec.defines, *defines),
                                                   include_dirs=(*spec.include_dirs, *include_dirs))
    if args.size:
        scene.render.size = args.size
    return scene


def check_png(out: Path) -> None:
    if out.suffix.lower() != ".png":
        raise ShaderlabError(f"output {out}: shaderlab writes PNG images; give a file name ending in .png")
    if os.path.isdir(out):  # os.path: False, not an exception, for a name too long or holding a NUL
        raise ShaderlabError(f"output {out} is a folder; give a file name ending in .png")


def worker_ahead(scene: Scene) -> None:
    """Start the compile worker now when the scene has programs of its own (shaderlab's built-in
    ones go to none): before this process makes its context it can be forked, not started as a
    new Python (shaderlab/_forked.py), and it makes its own context while this one makes its."""
    if any(not spec.builtin for spec in scene.programs.values()):
        from shaderlab.gl._compile_worker import prestart

        prestart()
