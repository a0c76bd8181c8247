"""The ``shaderlab`` command line.

Each command lives in its own module with a ``register(subparsers)`` that adds its parser and sets
``run``; heavy imports (moderngl, the viewer) happen inside the commands, so ``--help`` is quick and
``render`` needs no display. User mistakes end as one message on stderr and exit status 1;
``--debug`` shows the traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import sys
from collections.abc import Sequence
from typing import Any

from shaderlab.cli import _check, _compare, _grade, _init, _render, _report, _view
from shaderlab.cli._common import add_common_flags
from shaderlab.errors import ShaderlabError

__all__ = ["build_parser", "main"]

# The command modules, in the order `shaderlab --help` lists them.
_COMMANDS = (_render, _view, _compare, _report, _init, _check, _grade)


class _VersionAction(argparse.Action):
    """``--version``, reading the installed version only when asked (see shaderlab.__version__)."""

    def __init__(self, option_strings: Sequence[str], dest: str = argparse.SUPPRESS, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS,
                         help="show the version and exit", **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        import shaderlab

        print(f"shaderlab {shaderlab.__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="shaderlab", description="Write GLSL shaders against real 3D scenes.")
    parser.add_argument("--version", action=_VersionAction)
    add_common_flags(parser, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in _COMMANDS:
        module.register(sub)
    return parser


def _native_paths(args: argparse.Namespace) -> None:
    """Scene and shader paths typed with Windows separators work on every system (see
    :func:`shaderlab.scene._paths.command_line_path`); a drive path off Windows is a clear error."""
    from shaderlab.scene._paths import command_line_path

    for attr in ("scene", "targets"):
        values = getattr(args, attr, None)
        if isinstance(values, list):
            try:
                setattr(args, attr, [command_line_path(v) if isinstance(v, str) else v for v in values])
            except ValueError as exc:
                raise ShaderlabError(str(exc)) from None


def main(argv: Sequence[str] | None = None) -> int:
    # numpy's OpenBLAS starts a thread pool per core as it is imported (25-50 ms of CPU on a 2-core
    # machine) for the 4x4 products shaderlab does; a single thread unless the user asks for more.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.DEBUG if args.debug else logging.INFO if args.verbose else logging.WARNING
    logging.basicConfig(level=level, format="%(levelname)s: %(message)s", stream=sys.stderr)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        _native_paths(args)
        return int(args.run(args))
    except ShaderlabError as exc:
        if args.debug:
            raise
        print(f"shaderlab: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # stdout was closed early (`shaderlab check --format json | head -1`): no more to say there,
        # and no traceback when Python flushes it at exit.
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print("shaderlab: error: the output pipe was closed before everything was written", file=sys.stderr)
        return 1
