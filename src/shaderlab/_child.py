"""Worker processes with a time limit and a memory limit, killed with their whole tree, per platform.

``shaderlab grade`` runs each submission in a worker (:mod:`shaderlab.course._batch`) and every
compile first goes to a compile worker (:mod:`shaderlab.gl._compile_worker`). What the platform
allows is decided here, once, by :func:`policy` from the platform's name (``sys.platform`` unless
given, so that a test on Linux can ask what Windows would get):

============== ============================ ============================ ==============================
               Linux (other Unixes alike)   macOS                        Windows
============== ============================ ============================ ==============================
own group      new session (``setsid``)     new session (``setsid``)     ``CREATE_NEW_PROCESS_GROUP``
                                                                         and ``CREATE_NO_WINDOW``
memory limit   ``RLIMIT_AS`` in the child   none: not enforced there     none: no rlimit there
kill the tree  ``killpg(SIGKILL)``          ``killpg(SIGKILL)``          ``taskkill /T /F /PID``
dies with us   ``PR_SET_PDEATHSIG`` (Linux  no                           no
               only)
============== ============================ ============================ ==============================

The time limit is the parent's on every platform: it reads the child's lines with a deadline
(:class:`LineReader`, in :mod:`shaderlab._lines`: a thread per pipe, since ``select`` works on
pipes only on POSIX) and kills the tree when one passes. Nothing here imports ``resource`` or calls ``os.killpg`` on Windows.
"""

from __future__ import annotations

import ntpath
import os
import signal
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from shaderlab._lines import LineReader

if TYPE_CHECKING:
    import subprocess

__all__ = ["ChildPolicy", "LineReader", "die_with_parent", "exit_text", "kill_command", "kill_tree",
           "limit_memory", "no_window_flag", "platform_name", "policy"]

# subprocess defines these only on Windows; the values are the Win32 API's.
CREATE_NEW_PROCESS_GROUP = 0x00000200
CREATE_NO_WINDOW = 0x08000000


def platform_name(platform: str | None = None) -> str:
    """``"linux"`` (Linux and the other Unixes), ``"macos"`` or ``"windows"``."""
    raw = platform or sys.platform
    if raw.startswith("win"):
        return "windows"
    if raw == "darwin":
        return "macos"
    return "linux"


@dataclass(frozen=True)
class ChildPolicy:
    """How a worker is started, limited and killed on one platform (see the module's table).

    ``start_new_session`` and ``creationflags`` go to :class:`subprocess.Popen` as they are;
    ``memory_limit`` says whether ``RLIMIT_AS`` is set in the child, and ``memory_note`` why not
    where it is not; ``kill`` is ``"killpg"`` or ``"taskkill"``. ``platform`` is the
    ``sys.platform`` value it is for, ``system`` its :func:`platform_name`."""

    platform: str
    system: str
    start_new_session: bool
    creationflags: int
    memory_limit: bool
    memory_note: str
    kill: str
    die_with_parent: bool


def policy(platform: str | None = None) -> ChildPolicy:
    """The :class:`ChildPolicy` of ``platform`` (default ``sys.platform``)."""
    raw = platform or sys.platform
    system = platform_name(raw)
    if system == "windows":
        # Its own group so that a Ctrl-C in the console reaches only the grader, which kills the
        # workers itself (the POSIX new session does the same); no console window for each one.
        return ChildPolicy(platform=raw, system=system, start_new_session=False,
                           creationflags=CREATE_NEW_PROCESS_GROUP | CREATE_NO_WINDOW, memory_limit=False,
                           memory_note="Windows has no address-space rlimit", kill="taskkill",
                           die_with_parent=False)
    if system == "macos":
        return ChildPolicy(platform=raw, system=system, start_new_session=True, creationflags=0, memory_limit=False,
                           memory_note="macOS does not enforce RLIMIT_AS (setrlimit refuses it or the kernel ignores it)",
                           kill="killpg", die_with_parent=False)
    return ChildPolicy(platform=raw, system=system, start_new_session=True, creationflags=0, memory_limit=True,
                       memory_note="", kill="killpg", die_with_parent=raw.startswith("linux"))


def no_window_flag(platform: str | None = None) -> int:
    """``creationflags`` for a helper process that needs no group of its own (the compile worker):
    on Windows no console window for it (a viewer started by pythonw has none to share)."""
    return CREATE_NO_WINDOW if platform_name(platform) == "windows" else 0


def limit_memory(megabytes: int, platform: str | None = None) -> str | None:
    """In the child: cap its address space at ``megabytes`` MiB where the platform enforces it.

    Returns what to tell the user when the cap is not set (the platform, or a hard limit below it
    already, which stays), None when it is."""
    rules = policy(platform)
    if not rules.memory_limit:
        return f"memory not limited to {megabytes} MiB: {rules.memory_note}"
    import resource  # POSIX only: imported where the policy says it is there

    limit = megabytes * 1024 * 1024
    try:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ValueError, OSError) as exc:
        return f"cannot limit memory to {megabytes} MiB: {exc}"
    return None


def die_with_parent(parent: int, platform: str | None = None) -> None:
    """In the child: on Linux, be killed when ``parent`` dies, however it dies (SIGKILL included).
    Elsewhere nothing: the parent kills its workers when it stops, but not when it is killed."""
    if not policy(platform).die_with_parent:
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # it died before the line above: nobody is waiting for us
        os._exit(1)


def kill_command(pid: int, platform: str | None = None, environ: Mapping[str, str] | None = None) -> list[str] | None:
    """The command that kills ``pid`` and every process it started, or None where
    :func:`os.killpg` does it (POSIX). On Windows, ``taskkill`` by its full path, so that no
    ``taskkill`` earlier on PATH is run instead."""
    if policy(platform).kill != "taskkill":
        return None
    env = os.environ if environ is None else environ
    root = env.get("SystemRoot") or env.get("SYSTEMROOT") or "C:\\Windows"
    return [ntpath.join(root, "System32", "taskkill.exe"), "/T", "/F", "/PID", str(pid)]


Runner = Callable[..., Any]


def kill_tree(proc: subprocess.Popen[bytes], platform: str | None = None, *, run: Runner | None = None) -> None:
    """Kill ``proc`` and what it started, then reap it. ``proc`` must have been started with its
    policy's ``start_new_session``/``creationflags`` (its own group); ``run`` runs the kill command
    on Windows (:func:`subprocess.run`, looked up at the call, unless given)."""
    command = kill_command(proc.pid, platform)
    if command is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):  # gone (macOS says EPERM for a group of zombies)
            if proc.poll() is None:
                proc.kill()
    elif proc.poll() is None:  # taskkill finds the tree through the live parent: only while it runs
        import subprocess  # here: a forked compile worker imports this module for limit_memory alone

        try:
            (run or subprocess.run)(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                check=False, creationflags=CREATE_NO_WINDOW)
        except OSError:  # no taskkill (a stripped-down Windows): at least the worker itself goes
            pass
        if proc.poll() is None:
            proc.kill()
    proc.wait()


_WINDOWS_CRASHES = {0xC0000005: "an access violation", 0xC00000FD: "a stack overflow",
                    0xC0000017: "out of memory", 0xC0000409: "a failed security check (abort)"}


def exit_text(code: int | None, platform: str | None = None) -> str:
    """How a child ended, in words: ``killed by SIGABRT``, ``exit status 1``, and on Windows the
    crash codes by name (``exit status 0xC0000005: an access violation``)."""
    if code is None:
        return "did not exit"
    if platform_name(platform) == "windows":
        unsigned = code & 0xFFFFFFFF
        if unsigned in _WINDOWS_CRASHES:
            return f"exit status 0x{unsigned:08X}: {_WINDOWS_CRASHES[unsigned]}"
        return f"exit status {code}"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"killed by {name}" + (" (out of memory?)" if name == "SIGKILL" else "")
    return f"exit status {code}"

