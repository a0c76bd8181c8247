"""A worker forked from this process, where that is safe: no new interpreter, no imports again.

Starting ``python -m shaderlab.gl._compile_worker`` costs a Python start and its imports, about
50 ms of CPU, a sixth of what ``check`` of one shader pair cost with it. A fork copies the
process as it is (its modules already imported) in about a millisecond. It is safe only where
the copy is whole: on Linux, while this process runs one thread, its own or a library's (a fork
copies only the calling thread, and a lock another thread holds would stay locked in the child
for ever), and has not loaded an OpenGL driver (a driver's threads and state do not survive a
fork). Everywhere else, or when either is not so, :func:`can_fork` says no and the caller starts
a new interpreter.

:class:`ForkedChild` answers what the compile worker asks of a :class:`subprocess.Popen`
(``stdin``, ``stdout``, ``pid``, ``poll``, ``wait``, ``kill``, ``returncode``). The child gets
two pipes, standard error on ``/dev/null`` as a worker started with ``stderr=DEVNULL`` has, no
other file descriptor of this process (as ``close_fds`` gives a new process), the default
signal handlers, and ends with :func:`os._exit`, so it never runs this process's exit handlers
nor flushes its buffers a second time.
"""

from __future__ import annotations

import gc
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from typing import IO, NoReturn

__all__ = ["ForkedChild", "can_fork"]

# Shared objects whose presence in this process means an OpenGL driver is loaded (or may be).
_GL_LIBRARIES = (b"libEGL", b"libGLX", b"libGL.so", b"libOpenGL", b"libgallium", b"_dri.so", b"libnvidia-",
                 b"libglfw")
# Seconds a thread Python has joined may take to leave /proc/self/task.
_THREAD_EXIT_S = 0.05


def can_fork() -> bool:
    """Whether a worker may be forked from this process now (see the module docstring)."""
    if not sys.platform.startswith("linux") or threading.active_count() != 1:
        return False
    try:
        with open("/proc/self/maps", "rb") as maps:
            if any(name in maps.read() for name in _GL_LIBRARIES):
                return False
        # Threads Python does not know of count too (a library's own pool, OpenBLAS's say). One
        # Python has just joined may still be leaving the system's list: it gets a moment.
        deadline = time.monotonic() + _THREAD_EXIT_S
        while len(os.listdir("/proc/self/task")) != 1:
            if time.monotonic() > deadline:
                return False
            time.sleep(0.001)
    except OSError:
        return False
    return True


class ForkedChild:
    """``serve(requests, answers)`` run in a forked child, reading and writing the two binary streams.

    ``environ`` is set in the child's environment first; the child exits with what ``serve``
    returns (1 when it raises)."""

    def __init__(self, serve: Callable[[IO[bytes], IO[bytes]], int], environ: dict[str, str] | None = None) -> None:
        request_read, request_write = os.pipe()
        answer_read, answer_write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: never returns
            _child(serve, request_read, answer_write, environ or {})
        os.close(request_read)
        os.close(answer_write)
        self.pid = pid
        self.returncode: int | None = None
        self.stdin: IO[bytes] = os.fdopen(request_write, "wb")
        self.stdout: IO[bytes] = os.fdopen(answer_read, "rb")

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:  # reaped elsewhere (a SIGCHLD handler): it has ended
                self.returncode = -signal.SIGKILL
                return self.returncode
            if pid == self.pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        """Its exit status, waiting up to ``timeout`` seconds (for ever with None);
        :class:`subprocess.TimeoutExpired` when it is still running then."""
        if timeout is None:
            while (code := self.poll()) is None:
                try:
                    _, status = os.waitpid(self.pid, 0)
                    self.returncode = os.waitstatus_to_exitcode(status)
                except ChildProcessError:
                    self.returncode = -signal.SIGKILL
            return code
        code = self.wait_for(timeout)
        if code is None:
            import subprocess  # only for this error: the compile worker asks wait_for, and never imports it

            raise subprocess.TimeoutExpired(f"forked worker {self.pid}", timeout)
        return code

    def wait_for(self, timeout: float) -> int | None:
        """Its exit status, waiting up to ``timeout`` seconds; None when it is still running then."""
        deadline = time.monotonic() + timeout
        pause = 0.0005
        while (code := self.poll()) is None:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            time.sleep(min(pause, left))  # a child that was just killed ends within a few of these
            pause = min(pause * 2, 0.05)
        return code

    def kill(self) -> None:
        if self.poll() is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def _child(serve: Callable[[IO[bytes], IO[bytes]], int], request_read: int, answer_write: int,
           environ: dict[str, str]) -> NoReturn:
    code = 1
    try:
        # The parent's objects are the child's too, shared until written: a collection would visit
        # (write to) every one of them and copy the whole heap. Collect only what the child makes.
        gc.freeze()
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGPIPE):
            signal.signal(sig, signal.SIG_DFL)
        devnull = os.open(os.devnull, os.O_RDWR)
        os.dup2(devnull, 0)
        os.dup2(devnull, 2)  # a driver's own messages go where a spawned worker's go
        os.dup2(devnull, 1)
        for fd in map(int, os.listdir("/proc/self/fd")):  # every other descriptor of the parent's, as close_fds does
            if fd > 2 and fd not in (request_read, answer_write):
                try:
                    os.close(fd)
                except OSError:  # the listing's own descriptor, closed already
                    pass
        os.environ.update(environ)
        with os.fdopen(request_read, "rb") as requests, os.fdopen(answer_write, "wb") as answers:
            code = serve(requests, answers)
    except BaseException:  # noqa: BLE001 - whatever happens, the child must not return into the parent's code
        code = 1
    finally:
        os._exit(code)
