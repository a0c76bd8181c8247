"""The ``shaderlab`` command line.

Each command lives in its own module with a ``register(subparsers)`` that adds its parser and sets
``run``; heavy imports (moderngl, the viewer) happen inside the commands, so ``--help`` is quick and
``render`` needs no display. Every command ends with a status of one table
(:class:`~shaderlab.cli._common.ExitStatus`): a user mistake is one message on stderr and status
1, a command line argparse cannot parse is 2 (with a did-you-mean, :mod:`shaderlab.cli._suggest`).
``--debug`` shows the traceback and shaderlab's debug log; ``-v`` its info log; ``-q`` errors only.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import importlib
import os
import sys
import threading
from collections.abc import Sequence
from types import ModuleType
from typing import Any, NoReturn

from shaderlab import _log
from shaderlab.cli._common import (
    ExitStatus,
    Parser,
    RawDescriptionHelpFormatter,
    UsageError,
    add_common_flags,
    exit_status_help,
)
from shaderlab.cli._signals import Terminated, stop_on_signals
from shaderlab.cli._suggest import check_command, check_extras
from shaderlab.errors import ShaderlabError

__all__ = ["build_parser", "commands", "entry", "main"]

log = _log.get(__name__)

# The logger whose hierarchy -v and --debug open up; every other library's stays at WARNING.
_OWN_LOGGER = "shaderlab"

# The command modules, in the order `shaderlab --help` lists them, with the commands each registers.
# A command line that names one imports and registers only its module (the others matter only to
# --help and did-you-mean, which a known command needs neither of): `check` of one shader pair, run
# on every save, skips grade's and render's imports and their parsers.
_COMMANDS = (("_render", ("render", "bench", "list")), ("_view", ("view",)), ("_compare", ("compare",)),
             ("_report", ("report",)), ("_init", ("init",)), ("_check", ("check",)), ("_grade", ("grade",)),
             ("_exercise", ("exercise",)), ("_debug", ("debug",)))


def _module(name: str) -> ModuleType:
    return importlib.import_module(f"shaderlab.cli.{name}")


def _command_word(argv: Sequence[str]) -> str | None:
    """The command ``argv`` names: its first word that is no option (the top-level options take
    no value), or None."""
    for word in argv:
        if word == "--":
            return None
        if not word.startswith("-"):
            return word
    return None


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


class _TopParser(Parser):
    """The command line's own parser, whose help ends with the exit status table: wrapped when
    the help is asked for, not on every command line."""

    def format_help(self) -> str:
        if self.epilog is None:
            self.epilog = exit_status_help()
        return super().format_help()


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser: every command's, or with ``only`` (a command's name) that
    command's module's alone (the commands a module registers: ``render`` comes with ``bench``
    and ``list``). Its subparsers are :class:`~shaderlab.cli._common.Parser` too."""
    # RawDescription: the exit status table keeps its lines.
    parser = _TopParser(prog="shaderlab", description="Write GLSL shaders against real 3D scenes.",
                        formatter_class=RawDescriptionHelpFormatter)
    parser.add_argument("--version", action=_VersionAction)
    add_common_flags(parser, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module, names in _COMMANDS:
        if only is None or only in names:
            _module(module).register(sub)
    return parser


def commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """Every command's parser by name, read from ``parser`` (what :func:`build_parser` made)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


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
    argv = list(sys.argv[1:] if argv is None else argv)
    word = _command_word(argv)
    parser = build_parser(word if any(word in names for _, names in _COMMANDS) else None)
    by_name = commands(parser)
    check_command(parser, by_name, argv)
    args, extras = parser.parse_known_args(argv)
    check_extras(by_name.get(args.command, parser), extras)
    if args.quiet and (args.verbose or args.debug):
        by_name.get(args.command, parser).error("-q/--quiet asks for errors only, -v/--verbose and --debug for more: "
                                                "give one of them")
    if args.command is None:
        parser.print_help()
        return int(ExitStatus.USAGE)
    level_before = _own_level()
    _configure_logging(args)
    if args.debug:
        import shaderlab

        log.debug("shaderlab %s on Python %s: shaderlab %s", shaderlab.__version__, sys.version.split()[0],
                  " ".join(argv))
    try:
        with stop_on_signals():  # SIGTERM and SIGHUP clean up as Ctrl-C does (cli/_signals.py)
            return int(_run(args))
    except Terminated as exc:  # one that came as _run returned
        return int(_stopped(exc))
    finally:
        _restore_own_level(level_before)  # main() called again in one process (tests) starts as a fresh run


def entry() -> NoReturn:
    """The ``shaderlab`` command's process (the console script and ``python -m shaderlab``):
    :func:`main`, then out.

    A finished command has nothing left for the interpreter's tear-down to do but free memory and
    unload the GL driver, which costs a cold ``render`` about 50 ms of CPU (a tenth of it), and
    ``check`` of one pair 20 ms. So once the exit handlers have run (logging flushed, the compile
    worker stopped) and stdout and stderr are flushed, the process ends at once, provided no
    thread but daemons runs: a daemon (the compile worker's reader, until the handlers stop the
    worker) is left behind by an ordinary exit too. ``main()`` called directly (the tests call it
    inside pytest) returns as it always has."""
    status = main()
    if any(thread.is_alive() and not thread.daemon for thread in threading.enumerate()
           if thread is not threading.main_thread()):
        sys.exit(status)  # a thread still working must finish the ordinary way: joined, then the handlers
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # closed, or a pipe whose reader left
            stream.flush()
    os._exit(status)


def _configure_logging(args: argparse.Namespace) -> None:
    """Warnings on stderr; ``-q`` errors only. ``-v`` and ``--debug`` lower the level of shaderlab's
    own loggers only: Pillow's PNG chunk lines, trimesh's and other libraries' debug logs stay out.
    Applied when logging is imported (now, if it is: :func:`shaderlab._log.configure`)."""
    level = _log.ERROR if args.quiet else _log.WARNING
    own = level if args.quiet else _log.DEBUG if args.debug else _log.INFO if args.verbose else _log.WARNING
    debug_format = "%(levelname)s %(name)s: %(message)s"
    form = debug_format if args.debug else "%(levelname)s: %(message)s"

    def apply(logging: ModuleType) -> None:
        logging.basicConfig(level=level, format=form, stream=sys.stderr)
        logging.getLogger(_OWN_LOGGER).setLevel(own)

    _log.configure(apply, own)


def _own_level() -> int | None:
    """The level of shaderlab's own logger, None while logging is not imported (a fresh one's)."""
    logging = sys.modules.get("logging")
    return None if logging is None else int(logging.getLogger(_OWN_LOGGER).level)


def _restore_own_level(level: int | None) -> None:
    logging = sys.modules.get("logging")
    if logging is not None:
        logging.getLogger(_OWN_LOGGER).setLevel(level or 0)  # 0: NOTSET, as it was before any run


def _stopped(exc: Terminated) -> ExitStatus:
    """The status of a command a signal stopped (its clean-up done): 128 + the signal's number."""
    print(f"shaderlab: stopped by {exc.name}", file=sys.stderr)
    try:
        return ExitStatus(128 + exc.signum)
    except ValueError:  # a platform that numbers its signals otherwise
        return ExitStatus.TERMINATED


def _run(args: argparse.Namespace) -> int:
    try:
        _native_paths(args)
        return int(args.run(args))
    except UsageError as exc:
        if args.debug:
            raise
        print(f"shaderlab {args.command}: error: {exc}", file=sys.stderr)
        return ExitStatus.USAGE
    except ShaderlabError as exc:
        if args.debug:
            raise
        print(f"shaderlab: error: {exc}", file=sys.stderr)
        return ExitStatus.FAILED
    except Terminated as exc:
        return _stopped(exc)
    except KeyboardInterrupt:
        return ExitStatus.INTERRUPTED
    except BrokenPipeError:
        # stdout was closed early (`shaderlab check --format json | head -1`): no more to say there,
        # and no traceback when Python flushes it at exit.
        with contextlib.suppress(OSError, ValueError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print("shaderlab: error: the output pipe was closed before everything was written", file=sys.stderr)
        return ExitStatus.FAILED
