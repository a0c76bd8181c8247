"""A private X server for viewer tests: Xvfb on a free display, and xdotool to drive windows.

Everything here waits on a condition (a byte on a pipe, an X client that connects, a window that is
mapped), never on a fixed sleep, and every wait that runs out says what did not answer. Waits are
long (a busy two-core machine can take tens of seconds to start a viewer); they only cost time
when something is broken.
"""

from __future__ import annotations

import os
import select
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from typing import TypeVar

import pytest

__all__ = ["MISSING", "Display", "WindowGone", "XvfbServer", "display", "start_xvfb", "wait_for"]

MISSING = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]

# How long Xvfb may take to say which display it took, and then to accept a client.
START_TIMEOUT = 60.0
T = TypeVar("T")


def wait_for(what: str, probe: Callable[[], T | None], timeout: float, interval: float = 0.05) -> T:
    """Call ``probe`` until it returns something other than None (or False); raise TimeoutError
    naming ``what`` when ``timeout`` seconds pass first."""
    deadline = time.monotonic() + timeout
    while True:
        got = probe()
        if got is not None and got is not False:
            return got
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what} within {timeout:.0f} s")
        time.sleep(interval)


def _read_line(fd: int, timeout: float, alive: Callable[[], bool]) -> str:
    """Everything written to ``fd`` up to the first newline. Xvfb writes the display number and a
    newline to -displayfd; a single read can return part of it (``"1"`` of ``"12\\n"``), so read on
    until the newline (or end of file, or the deadline)."""
    data = b""
    deadline = time.monotonic() + timeout
    while b"\n" not in data:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        ready, _, _ = select.select([fd], [], [], min(left, 0.5))
        if not ready:
            if not alive():
                break
            continue
        chunk = os.read(fd, 64)
        if not chunk:  # end of file: the server closed it (or died)
            break
        data += chunk
    return data.decode(errors="replace").strip()


class XvfbServer:
    """One Xvfb process. The -displayfd pipe stays open for the server's life: a server that
    writes to it late never meets a closed pipe (SIGPIPE would kill it)."""

    def __init__(self, size: str = "1600x1000x24") -> None:
        self._log = tempfile.TemporaryFile()
        read_end, write_end = os.pipe()
        self._read_end: int | None = read_end
        try:
            self.proc = subprocess.Popen(
                ["Xvfb", "-displayfd", str(write_end), "-screen", "0", size, "-nolisten", "tcp"],
                pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=self._log)
        finally:
            os.close(write_end)
        number = _read_line(read_end, START_TIMEOUT, lambda: self.proc.poll() is None)
        if not number.isdigit():
            self.stop()
            raise RuntimeError(f"Xvfb did not say which display it took within {START_TIMEOUT:.0f} s "
                               f"(got {number!r}, exit {self.proc.returncode}); its stderr:\n{self.stderr()}")
        self.display = f":{number}"
        self.env = {**os.environ, "DISPLAY": self.display}
        self.env.pop("WAYLAND_DISPLAY", None)

    def stderr(self) -> str:
        self._log.seek(0)
        return self._log.read().decode(errors="replace")[-4000:]

    def answers(self) -> bool:
        """Whether an X client can connect and talk to the server now."""
        if self.proc.poll() is not None:
            return False
        try:
            out = subprocess.run(["xdotool", "getdisplaygeometry"], env=self.env, capture_output=True,
                                 text=True, timeout=30)
        except subprocess.TimeoutExpired:
            return False
        return out.returncode == 0

    def wait_until_it_answers(self, timeout: float = START_TIMEOUT) -> None:
        try:
            wait_for(f"Xvfb on {self.display} accepted no X client", self.answers, timeout, interval=0.1)
        except TimeoutError as exc:
            state = "running" if self.proc.poll() is None else f"exited {self.proc.returncode}"
            raise RuntimeError(f"{exc} (the server is {state}); its stderr:\n{self.stderr()}") from None

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        if self._read_end is not None:
            os.close(self._read_end)
            self._read_end = None
        self._log.close()


def start_xvfb(size: str = "1600x1000x24", attempts: int = 3) -> XvfbServer:
    """An Xvfb that answers X clients, on a display it picked itself (-displayfd: no race with other
    X servers or test sessions). A server that fails to come up is replaced, up to ``attempts`` times."""
    errors: list[str] = []
    for _ in range(attempts):
        try:
            server = XvfbServer(size)
        except RuntimeError as exc:
            errors.append(str(exc))
            continue
        try:
            server.wait_until_it_answers()
        except RuntimeError as exc:
            server.stop()
            errors.append(str(exc))
            continue
        return server
    raise RuntimeError(f"Xvfb did not start in {attempts} attempts (is the xvfb package installed?):\n"
                       + "\n".join(errors))


# xdotool's messages for a window that is not (or no longer, or not yet) there to talk to.
_TRANSIENT = ("BadWindow", "BadMatch", "Can't open display", "XGetWindowProperty failed")


class Display:
    """DISPLAY for child processes, and xdotool calls that wait out a window not mapped yet."""

    def __init__(self, display: str, env: dict[str, str] | None = None) -> None:
        self.display = display
        self.env = env if env is not None else {**os.environ, "DISPLAY": display}

    def xdotool(self, *args: str, check: bool = True, retry_for: float = 0.0) -> str:
        """Run xdotool; with ``retry_for`` seconds, a transient X error (BadWindow while a window
        is being mapped, say) is retried until that time has passed."""
        deadline = time.monotonic() + retry_for
        while True:
            try:
                out = subprocess.run(["xdotool", *args], env=self.env, capture_output=True, text=True, timeout=30)
            except subprocess.TimeoutExpired:
                if time.monotonic() < deadline:
                    continue
                raise RuntimeError(f"xdotool {' '.join(args)}: the X server {self.display} did not answer in 30 s") from None
            err = out.stderr.strip()
            if out.returncode == 0 or not check:
                return out.stdout.strip()
            if any(t in err for t in _TRANSIENT) and time.monotonic() < deadline:
                time.sleep(0.1)
                continue
            raise RuntimeError(f"xdotool {' '.join(args)} failed on {self.display} (exit {out.returncode}): {err}")

    def find_window(self, name: str, timeout: float = 90.0, pid: int | None = None,
                    alive: Callable[[], bool] | None = None) -> str:
        """The id of a mapped window whose title matches ``name`` (of process ``pid``, if given,
        so a window of an earlier test still closing is never picked). ``alive`` returning False
        (the process exited) ends the wait early."""
        query = ["search", "--onlyvisible", "--name", name]
        if pid is not None:
            query[1:1] = ["--pid", str(pid)]

        def probe() -> str | None:
            if alive is not None and not alive():
                raise TimeoutError(f"the process that should open a window named {name!r} exited first")
            found = self.xdotool(*query, check=False).split()
            return found[0] if found else None

        return wait_for(f"no window named {name!r} was mapped on {self.display}", probe, timeout, interval=0.1)

    def window_exists(self, window: str) -> bool:
        return subprocess.run(["xdotool", "getwindowname", window], env=self.env, capture_output=True,
                              timeout=30).returncode == 0

    def key(self, window: str, *keys: str, retry_for: float = 20.0) -> None:
        """Send keys to ``window``. A BadWindow while the window exists (not mapped yet) is retried;
        once the window is gone (a key that closes it: its key-up finds no window) it is an error
        naming the window, which a caller that closes the window expects."""
        deadline = time.monotonic() + retry_for
        while True:
            try:
                self.xdotool("key", "--window", window, *keys)
                return
            except RuntimeError as exc:
                if not self.window_exists(window):
                    raise WindowGone(f"window {window} on {self.display} is gone ({exc})") from None
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.1)


class WindowGone(RuntimeError):
    """The window a key was sent to no longer exists."""


@pytest.fixture(scope="session")
def display(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Display]:
    if MISSING:
        pytest.skip(f"viewer tests need {', '.join(MISSING)} (apt-get install -y xvfb xdotool)")
    server = start_xvfb()
    # The viewer keeps its panel layout in the user's config folder: a viewer a test starts writes
    # into a folder of the test session's, never the real user's.
    env = {**server.env, "XDG_CONFIG_HOME": str(tmp_path_factory.mktemp("user-config"))}
    try:
        yield Display(server.display, env)
    finally:
        server.stop()

