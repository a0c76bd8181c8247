"""Opening a file at a line in the user's editor, from a click on a Log message. Pure but for
``open_in_editor`` starting a process.

Which editor: ``editor`` in the viewer's config file (``config.toml`` in the per-user config
folder), a command with ``{file}`` and ``{line}`` in it (``code -g {file}:{line}``,
``subl {file}:{line}``); else ``$VISUAL``, else ``$EDITOR``, both called in the form every
Unix editor knows: ``EDITOR +LINE FILE``.
"""

from __future__ import annotations

import shlex
import subprocess
import tomllib
from collections.abc import Mapping
from pathlib import Path

__all__ = ["CONFIG_NAME", "editor_command", "open_in_editor", "read_editor_setting"]

CONFIG_NAME = "config.toml"


def read_editor_setting(config: Path) -> tuple[str | None, str | None]:
    """``editor`` from the config file: (the command, None), (None, a problem to report) or
    (None, None) when the file or the key is absent."""
    try:
        data = tomllib.loads(config.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None, None
    except (OSError, UnicodeDecodeError) as exc:
        return None, f"{config}: cannot read: {exc}"
    except tomllib.TOMLDecodeError as exc:
        return None, f"{config}: invalid TOML: {exc}"
    value = data.get("editor")
    if value is None:
        return None, None
    if not isinstance(value, str) or "{file}" not in value:
        return None, (f"{config}: editor must be a command with {{file}} (and {{line}}) in it, "
                      f"e.g. editor = \"code -g {{file}}:{{line}}\"; got {value!r}")
    return value, None


def editor_command(file: str, line: int, env: Mapping[str, str], setting: str | None = None) -> list[str] | None:
    """The command that opens ``file`` at ``line``, None when no editor is configured."""
    if setting:
        return [part.replace("{file}", file).replace("{line}", str(line)) for part in shlex.split(setting)]
    for name in ("VISUAL", "EDITOR"):
        value = env.get(name, "").strip()
        if value:
            return [*shlex.split(value), f"+{line}", file]
    return None


def open_in_editor(command: list[str]) -> str | None:
    """Start ``command`` detached from the viewer; None, or why it could not start."""
    try:
        subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    except OSError as exc:
        return f"could not start the editor ({shlex.join(command)}): {exc.strerror or exc}"
    return None
