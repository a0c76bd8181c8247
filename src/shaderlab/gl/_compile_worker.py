"""Compiling in a separate process first, so a driver that crashes or hangs takes nothing down.

A pathological shader can crash the driver (an expression of 50 000 factors segfaults Mesa) or
keep it busy for minutes. So every program is first compiled and linked by a long-lived worker
process with its own headless context (``python -m shaderlab.gl._compile_worker``), through the
same GL calls as :func:`~shaderlab.gl._infolog.build_logs`, and the caller's context compiles only
what the worker accepted. The worker answers with the stage and link logs; if it dies, or takes
longer than :data:`COMPILE_TIMEOUT_S`, the caller gets a :class:`WorkerFailure` saying which, the
worker is killed, and the next request starts a fresh one. The viewer, ``render``, ``check`` and
``grade`` all go through it, because they all build through :class:`~shaderlab.gl.Program`.
It runs alike on Linux, macOS and Windows: its answers are read by a thread with a deadline
(:class:`shaderlab._child.LineReader`, as ``select`` on a pipe is POSIX only), and a hung worker
is killed alone, since it starts no process of its own.

A text the worker has already compiled gives the same logs again (the same driver, the same
bytes), and the caller's context went on to compile it without harm: :func:`checked_build_logs`
keeps the worker's answers by text and asks only for new ones. A scene drawn again (every view
``grade`` draws, every Renderer a test makes) then costs no worker round trip per program.
Failures are never kept: a crash or a time-out is asked again each time.

Protocol: one JSON object per line each way. Request ``{"stages": [[stage, text], ...]}``; answer
``{"ok": bool, "stages": {stage: log}, "link": log}``, or ``{"unknown": true}`` when the worker's
context cannot give logs. The environment variable ``SHADERLAB_COMPILE_WORKER=0`` turns the
worker off (then a crash in the driver ends the process, as it would without shaderlab); so does
a worker that cannot start (its failure is logged once, and the caller compiles in-process).
"""

from __future__ import annotations

import atexit
import json
import logging
import os
import subprocess
import sys
import threading
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

from shaderlab._child import LineReader, no_window_flag
from shaderlab.gl._infolog import BuildLogs

__all__ = ["COMPILE_TIMEOUT_S", "WorkerFailure", "checked_build_logs", "isolated_build_logs", "shutdown_worker"]

log = logging.getLogger(__name__)

#: Seconds the worker may take over one program before it counts as hung.
COMPILE_TIMEOUT_S = 10.0
# Seconds a new worker may take to import moderngl and make its context (a busy machine).
_START_TIMEOUT_S = 60.0


@dataclass(frozen=True)
class WorkerFailure:
    """The worker did not answer: ``crashed`` (with the signal, where one killed it) or timed out."""

    crashed: bool
    signal: int | None = None
    seconds: float = 0.0

    def describe(self) -> str:
        if not self.crashed:
            return f"took over {self.seconds:g} s"
        return f"crashed (signal {self.signal})" if self.signal else "crashed"


class _Worker:
    def __init__(self) -> None:
        env = {**os.environ, "SHADERLAB_COMPILE_WORKER": "0"}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "shaderlab.gl._compile_worker"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env,
            creationflags=no_window_flag(),
        )
        assert self.proc.stdout is not None
        self.lines = LineReader(self.proc.stdout)  # read with a deadline on every platform; it closes the pipe
        ready = self.read(_START_TIMEOUT_S)  # its context made: from now on a death is the shader's
        if isinstance(ready, WorkerFailure) or not ready.get("ready"):
            self.kill()
            raise OSError("the worker did not start (no headless context in a new process?)")

    def alive(self) -> bool:
        return self.proc.poll() is None

    def ask(self, request: dict[str, object], timeout: float) -> dict[str, object] | WorkerFailure:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        try:
            self.proc.stdin.write(json.dumps(request).encode("utf-8") + b"\n")
            self.proc.stdin.flush()
        except OSError:
            return self._died()
        return self.read(timeout)

    def read(self, timeout: float) -> dict[str, object] | WorkerFailure:
        line = self.lines.next(time.monotonic() + timeout)
        if line is None:
            self.kill()
            return WorkerFailure(crashed=False, seconds=timeout)
        if not line.endswith("\n"):  # the end of the pipe, or half an answer and then the end
            return self._died()
        try:
            answer = json.loads(line)
        except ValueError:
            self.kill()
            return WorkerFailure(crashed=True)
        return answer if isinstance(answer, dict) else WorkerFailure(crashed=True)

    def _died(self) -> WorkerFailure:
        try:
            code = self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.kill()
            code = None
        return WorkerFailure(crashed=True, signal=-code if code is not None and code < 0 else None)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        if self.proc.stdin is not None:  # standard output is the reader's to close, at its end
            try:
                self.proc.stdin.close()
            except OSError:
                pass


_lock = threading.Lock()
_worker: _Worker | None = None
_disabled = False


def _enabled() -> bool:
    return not _disabled and os.environ.get("SHADERLAB_COMPILE_WORKER", "1") != "0"


def isolated_build_logs(stages: Sequence[tuple[str, str]],
                        timeout: float | None = None) -> BuildLogs | WorkerFailure | None:
    """Compile and link ``(stage, text)`` pairs in the worker: their logs, a failure, or None when
    there is no worker (turned off, or it cannot start) or it cannot tell. ``timeout`` defaults to
    :data:`COMPILE_TIMEOUT_S` (read at each call)."""
    global _worker, _disabled
    if not _enabled():
        return None
    if timeout is None:
        timeout = COMPILE_TIMEOUT_S
    with _lock:
        if _worker is None or not _worker.alive():
            try:
                _worker = _Worker()
            except OSError as exc:
                log.warning("cannot start the shader compile worker (%s); compiling in this process, where a "
                            "driver crash would end it", exc)
                _disabled = True
                return None
        answer = _worker.ask({"stages": [list(s) for s in stages]}, timeout)
        if isinstance(answer, WorkerFailure):
            _worker = None  # killed or dead: the next compile starts a fresh one
            return answer
    if answer.get("unknown"):
        return None
    stage_logs = answer.get("stages")
    if not isinstance(stage_logs, dict):
        return None
    return BuildLogs({str(k): str(v) for k, v in stage_logs.items()}, str(answer.get("link", "")),
                     bool(answer.get("ok")))


# The worker's logs by the exact stage texts, newest last; texts past _KEEP_CHARS are asked every time.
_answers: OrderedDict[tuple[tuple[str, str], ...], BuildLogs] = OrderedDict()
_KEEP_ANSWERS = 256
_KEEP_CHARS = 64 * 1024  # at most 16 MiB of texts kept


def checked_build_logs(stages: Sequence[tuple[str, str]]) -> BuildLogs | WorkerFailure | None:
    """:func:`isolated_build_logs`, answered from memory for stage texts the worker already
    compiled in this process (its logs, kept; a failure or no answer is never kept)."""
    key = tuple((str(stage), str(text)) for stage, text in stages)
    keep = sum(len(text) for _, text in key) <= _KEEP_CHARS
    if keep:
        with _lock:
            known = _answers.get(key)
            if known is not None:
                _answers.move_to_end(key)
                return known
    answer = isolated_build_logs(stages)
    if keep and isinstance(answer, BuildLogs):
        with _lock:
            _answers[key] = answer
            while len(_answers) > _KEEP_ANSWERS:
                _answers.popitem(last=False)
    return answer


def shutdown_worker() -> None:
    """Stop the worker (it is started again by the next compile)."""
    global _worker
    with _lock:
        if _worker is not None:
            _worker.kill()
            _worker = None


atexit.register(shutdown_worker)


def _serve() -> int:
    """The worker's side: answer requests on stdin until it closes."""
    from shaderlab.gl._context import create_headless_context
    from shaderlab.gl._infolog import build_logs

    ctx = create_headless_context()
    out = sys.stdout.buffer
    out.write(b'{"ready": true}\n')
    out.flush()
    for line in sys.stdin.buffer:
        request = json.loads(line)
        stages = [(str(stage), str(text)) for stage, text in request["stages"]]
        logs = build_logs(ctx, stages)
        answer = {"unknown": True} if logs is None else {"ok": logs.ok, "stages": logs.stages, "link": logs.link}
        out.write(json.dumps(answer).encode("utf-8") + b"\n")
        out.flush()
    return 0


if __name__ == "__main__":
    sys.exit(_serve())
