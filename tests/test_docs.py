"""The documentation's examples run as written: README.md and every page under docs/.

Each page's blocks run in order in one fresh temporary folder, so a later block may use what an
earlier one wrote, and nothing else may be assumed (the repository's ``tests/references`` and
``examples`` are linked in, read-only in spirit, because pages name them as shipped files).

What a page may hold:

- A ```` ```console ```` block: each line starting ``$ `` is a command, run by bash with the venv's
  ``shaderlab`` first on PATH; following lines starting ``> `` continue it (a heredoc, say); other
  lines are output shown to the reader and are not checked. A command must exit 0, unless it ends
  with the comment ``# exit N``: then it must exit N (an example that shows an error).
- A ```` ```python ```` block: run as a script with this interpreter; it must exit 0.
- ``<!-- file: NAME -->`` on the line before a fenced block of any language: the block's text is
  written to NAME first (the GLSL or TOML a page shows is the file its commands use).
- Blocks fenced ``text``, ``toml``, ``glsl``, ``json`` or ``ini`` are shown, never run.

``shaderlab view`` opens a window, which a test run cannot look at: a console block that runs it
fails here; pages show it in ``text`` blocks.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
SHOWN = {"text", "toml", "glsl", "json", "ini"}
RUN = {"console", "python"}
_FENCE = re.compile(r"^(`{3,})\s*([\w+-]*)\s*$")
_FILE = re.compile(r"^<!--\s*file:\s*(\S+)\s*-->\s*$")
_EXIT = re.compile(r"\s+#\s*exit\s+(\d+)\s*$")
# What a page may name as shipped, linked into its folder.
SHIPPED = ("tests/references", "examples")


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    language: str
    text: str
    file: str | None = None  # <!-- file: NAME --> before it


@dataclass
class Command:
    line: int
    text: str
    status: int = 0
    output: list[str] = field(default_factory=list)


def blocks(page: Path) -> list[Block]:
    lines = page.read_text(encoding="utf-8").splitlines()
    found: list[Block] = []
    i = 0
    while i < len(lines):
        match = _FENCE.match(lines[i])
        if not match:
            i += 1
            continue
        fence, language = match.groups()
        start = i
        i += 1
        body: list[str] = []
        while i < len(lines) and lines[i].strip() != fence:
            body.append(lines[i])
            i += 1
        if i == len(lines):
            raise AssertionError(f"{page.name}:{start + 1}: a {fence} block that is never closed")
        name = _FILE.match(lines[start - 1]) if start > 0 else None
        found.append(Block(page, start + 1, language, "\n".join(body) + "\n", name.group(1) if name else None))
        i += 1
    return found


def commands(block: Block) -> list[Command]:
    found: list[Command] = []
    for offset, raw in enumerate(block.text.splitlines(), start=1):
        if raw.startswith("$ "):
            found.append(Command(block.line + offset, raw[2:]))
        elif raw.startswith("> ") or raw == ">":
            if not found:
                raise AssertionError(f"{block.page.name}:{block.line + offset}: a '>' line before any '$ ' command")
            found[-1].text += "\n" + raw[2:]
        elif found:
            found[-1].output.append(raw)
    for command in found:
        first, _, rest = command.text.partition("\n")
        match = _EXIT.search(first)
        if match:
            command.status = int(match.group(1))
            command.text = first[:match.start()] + ("\n" + rest if rest else "")
    return found


def _environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    # As in CI, and as `make run` tells: no display, so nothing a page runs can open a window.
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    env["COLUMNS"] = "100"  # rich wraps at the terminal width: one width, as the pages show the output
    return env


def _where(block: Block, line: int) -> str:
    return f"{block.page.relative_to(ROOT)}:{line}"


def _run_page(page: Path, folder: Path) -> None:
    for shipped in SHIPPED:
        link = folder / shipped
        link.parent.mkdir(parents=True, exist_ok=True)
        link.symlink_to(ROOT / shipped, target_is_directory=True)
    env = _environment()
    for n, block in enumerate(blocks(page)):
        if block.file is not None:
            target = folder / block.file
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(block.text, encoding="utf-8")
        if block.language == "python":
            script = folder / f".block_{n}.py"
            script.write_text(block.text, encoding="utf-8")
            done = subprocess.run([sys.executable, str(script)], cwd=folder, env=env, capture_output=True,
                                  text=True, timeout=240)
            assert done.returncode == 0, (f"{_where(block, block.line)}: the python block exits "
                                          f"{done.returncode}:\n{done.stdout}{done.stderr}")
        elif block.language == "console":
            for command in commands(block):
                words = shlex.split(command.text.partition("\n")[0], comments=True)
                assert words[:2] != ["shaderlab", "view"], (
                    f"{_where(block, command.line)}: `shaderlab view` opens a window, which this test cannot "
                    "look at; show it in a ```text block")
                done = subprocess.run(["bash", "-euo", "pipefail", "-c", command.text], cwd=folder, env=env,
                                      capture_output=True, text=True, timeout=240)
                assert done.returncode == command.status, (
                    f"{_where(block, command.line)}: `{command.text}` exits {done.returncode}, the page expects "
                    f"{command.status}:\n{done.stdout}{done.stderr}")


def test_every_page_is_found_and_its_fences_are_known():
    assert (ROOT / "docs" / "index.md") in PAGES
    runnable = 0
    for page in PAGES:
        for block in blocks(page):
            assert block.language in SHOWN | RUN, (
                f"{_where(block, block.line)}: a block fenced '{block.language or '(none)'}' is neither run "
                f"({', '.join(sorted(RUN))}) nor marked as shown ({', '.join(sorted(SHOWN))})")
            runnable += block.language in RUN
    assert runnable >= 20, f"only {runnable} runnable blocks in the docs"


def test_console_blocks_are_read_as_commands_and_statuses(tmp_path: Path):
    page = tmp_path / "page.md"
    page.write_text("text\n<!-- file: a.txt -->\n```text\nhello\n```\n```console\n$ cat a.txt\nhello\n"
                    "$ false  # exit 1\n$ cat <<'EOF'\n> two\n> EOF\n```\n")
    shown, console = blocks(page)
    assert (shown.file, shown.line, shown.text) == ("a.txt", 3, "hello\n")
    found = commands(console)
    assert [(c.line, c.text, c.status, c.output) for c in found] == [
        (7, "cat a.txt", 0, ["hello"]), (9, "false", 1, []), (10, "cat <<'EOF'\ntwo\nEOF", 0, [])]


@pytest.mark.gpu
@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_page_examples_run_as_written(page: Path, tmp_path: Path):
    _run_page(page, tmp_path)
