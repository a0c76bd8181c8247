"""A private X server for viewer tests: Xvfb on a free display, and xdotool to drive windows."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

MISSING = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]


def start_xvfb(size: str = "1600x1000x24") -> tuple[subprocess.Popen, str]:
    """Start Xvfb on the first free display from :90 on; returns the process and DISPLAY."""
    for number in range(90, 140):
        if Path(f"/tmp/.X11-unix/X{number}").exists() or Path(f"/tmp/.X{number}-lock").exists():
            continue
        display = f":{number}"
        proc = subprocess.Popen(["Xvfb", display, "-screen", "0", size, "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if Path(f"/tmp/.X11-unix/X{number}").exists():
                return proc, display
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        proc.kill()
    raise RuntimeError("could not start Xvfb on any display from :90 to :139")


class Display:
    def __init__(self, display: str) -> None:
        self.display = display
        self.env = {**os.environ, "DISPLAY": display}

    def xdotool(self, *args: str, check: bool = True) -> str:
        out = subprocess.run(["xdotool", *args], env=self.env, capture_output=True, text=True, timeout=30)
        if check and out.returncode != 0:
            raise RuntimeError(f"xdotool {' '.join(args)} failed: {out.stderr.strip()}")
        return out.stdout.strip()

    def find_window(self, name: str, timeout: float = 30.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            found = self.xdotool("search", "--name", name, check=False).split()
            if found:
                return found[0]
            time.sleep(0.1)
        raise TimeoutError(f"no window named {name!r} appeared within {timeout} s")

    def key(self, window: str, *keys: str) -> None:
        self.xdotool("key", "--window", window, *keys)


@pytest.fixture(scope="session")
def display():
    if MISSING:
        pytest.skip(f"viewer tests need {', '.join(MISSING)} (apt-get install -y xvfb xdotool)")
    proc, name = start_xvfb()
    yield Display(name)
    proc.terminate()
    proc.wait(timeout=10)
