"""A private X server for viewer tests: Xvfb on a free display, and xdotool to drive windows."""

from __future__ import annotations

import os
import select
import shutil
import subprocess
import time

import pytest

MISSING = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]


def start_xvfb(size: str = "1600x1000x24") -> tuple[subprocess.Popen, str]:
    """Start Xvfb on a display it picks itself (-displayfd: no race with other X servers or test
    sessions); returns the process and the DISPLAY value once the server accepts clients."""
    read_end, write_end = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_end), "-screen", "0", size, "-nolisten", "tcp"],
                            pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    try:
        ready, _, _ = select.select([read_end], [], [], 30.0)
        number = os.read(read_end, 64).decode().strip() if ready else ""
    finally:
        os.close(read_end)
    if not number.isdigit() or proc.poll() is not None:
        proc.kill()
        raise RuntimeError("Xvfb did not start (is the xvfb package installed?)")
    return proc, f":{number}"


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
