"""Did-you-mean for the command line: a mistyped command or option is named with its nearest real one.

argparse (before Python 3.14) only lists the choices for a bad command and says "unrecognized
arguments" for a bad option. Both checks here read the names from the parsers themselves, so a new
command or option is suggested without being listed twice. Both end in ``parser.error``: the
usage line, one message, exit status 2 (:class:`~shaderlab.cli._common.ExitStatus`).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence

from shaderlab._close import close_matches

__all__ = ["check_command", "check_extras", "closest"]

# difflib's default: close enough that the suggestion is likely what was meant ("rendr" -> "render",
# "sizee" -> "size"), far enough that an unrelated word gets none.
_CUTOFF = 0.6


def closest(word: str, names: Sequence[str]) -> str | None:
    """The name in ``names`` nearest to ``word``, or None when none is close."""
    found = close_matches(word, names, n=1, cutoff=_CUTOFF)
    return found[0] if found else None


def check_command(parser: argparse.ArgumentParser, commands: Mapping[str, argparse.ArgumentParser],
                  argv: Sequence[str]) -> None:
    """Exit 2 with a suggestion when the command word in ``argv`` is no command.

    The command is the first word that is no option: the top-level options (``--debug``, ``-v``,
    ``-q``, ``--version``) take no value, so nothing before it can be an option's value.
    """
    for word in argv:
        if word == "--":
            return
        if word.startswith("-"):
            continue
        if word in commands:
            return
        near = closest(word, list(commands))
        hint = f"did you mean '{near}'? " if near else ""
        parser.error(f"unknown command '{word}'; {hint}commands: {', '.join(commands)}")


def check_extras(parser: argparse.ArgumentParser, extras: Sequence[str]) -> None:
    """Exit 2 when argparse left ``extras`` over, suggesting the nearest option of ``parser`` (the
    command's own) for each unknown option."""
    if not extras:
        return
    options = [s for action in parser._actions for s in action.option_strings if s.startswith("--")]
    problems = []
    for word in extras:
        if not word.startswith("-") or word == "-":
            problems.append(f"unexpected argument '{word}'")
            continue
        name = word.split("=", 1)[0]
        # Compared without the dashes, which every long option shares and which would make
        # "--foo" look close to "--fps".
        near = closest(name.lstrip("-"), [o[2:] for o in options]) if name.startswith("--") else None
        problems.append(f"unknown option {name}" + (f": did you mean --{near}?" if near else ""))
    parser.error("; ".join(problems) + f" (see {parser.prog} --help)")
