"""Compiling in a separate process first, so a driver that crashes or hangs takes nothing down.

A pathological shader can crash the driver (an expression of 50 000 factors segfaults Mesa) or
keep it busy for minutes. So every program is first compiled and linked by a long-lived worker
process with its own headless context (forked where that is safe, :mod:`shaderlab._forked`, else
``python -m shaderlab.gl._compile_worker``), through the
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

Drawing is bounded too. Mesa's llvmpipe compiles a program to machine code at its first draw, not
at link time, and a program the driver links in a second (a local ``float arr[10000000]``) can
then take minutes and gigabytes there. So a request may ask for a trial draw: after a good link
the worker draws one triangle with the program into a 1 x 1 framebuffer, under the same time limit,
and the caller's context draws only a program whose trial draw ended. The inputs are the GL
defaults (uniforms 0, attributes (0, 0, 0, 1)) but for the samplers, one texture unit each (two
kinds on one unit would make the draw an error that generates no code): llvmpipe generates the
shader's code whatever the values, and that is what takes the time. The worker's address space is capped at
:data:`COMPILE_MEMORY_MB` where the platform enforces it (Linux), so a runaway compile ends as a
crash of the worker, not as a machine out of memory.

Protocol: one JSON object per line each way. Request ``{"stages": [[stage, text], ...], "draw":
bool}``; answer ``{"ok": bool, "stages": {stage: log}, "link": log}``, or ``{"unknown": true}``
when the worker's context cannot give logs; with ``"draw"`` and a good link, a second line
``{"drawn": true, "uniforms": {name: GLSL type}, "inputs": [[name, location, size, integer], ...]}``
once the trial draw is done (the drawn program's active uniforms, arrays without ``[0]``, and its
active vertex inputs: all that ``check`` of shader files needs from a GL program,
so it builds none of its own, and the worker's compile is the only one). ``SHADERLAB_COMPILE_TIMEOUT_S`` sets the time
limit of each (default :data:`COMPILE_TIMEOUT_S`; a slow machine may need more). The environment variable ``SHADERLAB_COMPILE_WORKER=0`` turns the
worker off (then a crash in the driver ends the process, as it would without shaderlab); so does
a worker that cannot start (its failure is logged once, and the caller compiles in-process).
"""

from __future__ import annotations

import atexit
import json
import os
import sys
import threading
import time
from collections import OrderedDict
from collections.abc import Sequence
from typing import IO, TYPE_CHECKING, NamedTuple

from shaderlab import _log
from shaderlab._forked import ForkedChild, can_fork
from shaderlab._lines import LineReader
from shaderlab.gl._build_logs import BuildLogs

if TYPE_CHECKING:  # the caller's side never needs moderngl here: only the worker draws
    import subprocess

    import moderngl

__all__ = ["COMPILE_MEMORY_MB", "COMPILE_TIMEOUT_S", "WorkerFailure", "checked_build_logs", "compile_timeout",
           "isolated_build_logs", "prestart", "shutdown_worker"]

log = _log.get(__name__)

#: Seconds the worker may take over one program, and again over its trial draw, before it counts as hung.
COMPILE_TIMEOUT_S = 10.0
#: The worker's address space, in MiB, where the platform enforces a cap (Linux): a normal compile
#: and draw of llvmpipe stays under 1 GiB of it.
COMPILE_MEMORY_MB = 4096
# Seconds a new worker may take to import moderngl and make its context (a busy machine).
_START_TIMEOUT_S = 60.0


class WorkerFailure(NamedTuple):
    """The worker did not answer: ``crashed`` (with the signal, where one killed it) or timed out."""

    crashed: bool
    signal: int | None = None
    seconds: float = 0.0
    drawing: bool = False  # in the trial draw, after a good compile and link

    def describe(self) -> str:
        if not self.crashed:
            return f"took over {self.seconds:g} s"
        return f"crashed (signal {self.signal})" if self.signal else "crashed"


class _Worker:
    def __init__(self, *, wait: bool = True) -> None:
        # Forked where that is safe (Linux, one thread, no GL driver loaded yet: shaderlab/_forked.py),
        # which saves a Python start and its imports; else a new interpreter.
        self.proc: subprocess.Popen[bytes] | ForkedChild
        if can_fork():
            self.proc = ForkedChild(_serve_streams, {"SHADERLAB_COMPILE_WORKER": "0"})
        else:
            import subprocess  # only here: a forked worker's caller (check, on every save) skips its import

            from shaderlab._child import no_window_flag

            env = {**os.environ, "SHADERLAB_COMPILE_WORKER": "0"}
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "shaderlab.gl._compile_worker"],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env,
                creationflags=no_window_flag(),
            )
        assert self.proc.stdout is not None
        self.lines = LineReader(self.proc.stdout)  # read with a deadline on every platform; it closes the pipe
        self.ready = False
        if wait:
            self.wait_ready()

    def wait_ready(self) -> None:
        """Wait for its context to be made: from then on a death is the shader's. OSError if it is not."""
        if self.ready:
            return
        ready = self.read(_START_TIMEOUT_S)
        if isinstance(ready, WorkerFailure) or not ready.get("ready"):
            self.kill()
            raise OSError("the worker did not start (no headless context in a new process?)")
        self.ready = True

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

    def _wait(self, timeout: float) -> int | None:
        """Its exit status, waiting up to ``timeout`` seconds; None while it still runs."""
        if isinstance(self.proc, ForkedChild):
            return self.proc.wait_for(timeout)
        import subprocess  # imported already: it started this worker

        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def _died(self) -> WorkerFailure:
        code = self._wait(5)
        if code is None:
            self.kill()  # which waits for the reader too
        else:
            self.lines.join(5)  # its reader ends with the pipe: the next worker may then be forked
        return WorkerFailure(crashed=True, signal=-code if code is not None and code < 0 else None)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self._wait(5)
        if self.proc.stdin is not None:  # standard output is the reader's to close, at its end
            try:
                self.proc.stdin.close()
            except OSError:
                pass
        # The reader thread ends with the pipe, which ended with the worker: wait for it, so no
        # thread of a dead worker keeps the next one from being forked (shaderlab/_forked.py).
        self.lines.join(5)


_lock = threading.Lock()
_worker: _Worker | None = None
_disabled = False


def _enabled() -> bool:
    return not _disabled and os.environ.get("SHADERLAB_COMPILE_WORKER", "1") != "0"


def compile_timeout() -> float:
    """The worker's time limit: ``SHADERLAB_COMPILE_TIMEOUT_S`` when it is a positive number,
    else :data:`COMPILE_TIMEOUT_S` (both read at each call)."""
    try:
        value = float(os.environ.get("SHADERLAB_COMPILE_TIMEOUT_S", ""))
    except ValueError:
        return COMPILE_TIMEOUT_S
    return value if value > 0 and value == value and value != float("inf") else COMPILE_TIMEOUT_S


def isolated_build_logs(stages: Sequence[tuple[str, str]], timeout: float | None = None, *,
                        draw: bool = False) -> BuildLogs | WorkerFailure | None:
    """Compile and link ``(stage, text)`` pairs in the worker: their logs, a failure, or None when
    there is no worker (turned off, or it cannot start) or it cannot tell. With ``draw``, a
    program that links is also drawn once there (see the module docstring); a failure then has
    ``drawing`` set, and the logs of a program drawn carry its ``uniforms`` (None where moderngl
    could not draw it). ``timeout`` (for each) defaults to :func:`compile_timeout`."""
    global _worker, _disabled
    if not _enabled():
        return None
    if timeout is None:
        timeout = compile_timeout()
    with _lock:
        try:
            if _worker is None or not _worker.alive():
                _worker = _Worker()
            _worker.wait_ready()  # one started ahead (prestart) may still be making its context
        except OSError as exc:
            _worker = None
            log.warning("cannot start the shader compile worker (%s); compiling in this process, where a "
                        "driver crash would end it", exc)
            _disabled = True
            return None
        answer = _worker.ask({"stages": [list(s) for s in stages], "draw": draw}, timeout)
        drawn: dict[str, object] | WorkerFailure = {}
        if isinstance(answer, WorkerFailure):
            _worker = None  # killed or dead: the next compile starts a fresh one
            return answer
        if draw and answer.get("ok") and not answer.get("unknown"):
            drawn = _worker.read(timeout)
            if isinstance(drawn, WorkerFailure):
                _worker = None
                return WorkerFailure(crashed=drawn.crashed, signal=drawn.signal, seconds=drawn.seconds, drawing=True)
    if answer.get("unknown"):
        return None
    stage_logs = answer.get("stages")
    if not isinstance(stage_logs, dict):
        return None
    found = drawn.get("uniforms") if isinstance(drawn, dict) else None
    uniforms = {str(k): str(v) for k, v in found.items()} if isinstance(found, dict) else None
    rows = drawn.get("inputs") if isinstance(drawn, dict) else None
    inputs = (tuple((str(r[0]), int(r[1]), int(r[2]), bool(r[3])) for r in rows if isinstance(r, list) and len(r) == 4)
              if isinstance(rows, list) else None)
    return BuildLogs({str(k): str(v) for k, v in stage_logs.items()}, str(answer.get("link", "")),
                     bool(answer.get("ok")), uniforms, inputs)


# The worker's logs by the exact stage texts, newest last; texts past _KEEP_CHARS are asked every time.
_answers: OrderedDict[tuple[tuple[str, str], ...], BuildLogs] = OrderedDict()  # last pair: ("draw", flag)
_KEEP_ANSWERS = 256
_KEEP_CHARS = 64 * 1024  # at most 16 MiB of texts kept


def checked_build_logs(stages: Sequence[tuple[str, str]], *, draw: bool = False,
                       timeout: float | None = None) -> BuildLogs | WorkerFailure | None:
    """:func:`isolated_build_logs`, answered from memory for stage texts the worker already
    compiled (and, with ``draw``, drew) in this process (its logs, kept; a failure or no answer
    is never kept)."""
    key = (*((str(stage), str(text)) for stage, text in stages), ("draw", str(draw)))
    keep = sum(len(text) for _, text in key) <= _KEEP_CHARS
    if keep:
        with _lock:
            known = _answers.get(key)
            if known is not None:
                _answers.move_to_end(key)
                return known
    answer = isolated_build_logs(stages, timeout, draw=draw)
    if keep and isinstance(answer, BuildLogs):
        with _lock:
            _answers[key] = answer
            while len(_answers) > _KEEP_ANSWERS:
                _answers.popitem(last=False)
    return answer


def prestart() -> None:
    """Start the worker now without waiting for it, so that its start-up (a Python, moderngl and a
    context) runs beside the caller's own (``check``, whose every program goes through it)."""
    global _worker
    if not _enabled():
        return
    with _lock:
        if _worker is None or not _worker.alive():
            try:
                _worker = _Worker(wait=False)
            except OSError:
                _worker = None  # the first compile tries again, and says why it cannot


def shutdown_worker() -> None:
    """Stop the worker (it is started again by the next compile)."""
    global _worker
    with _lock:
        if _worker is not None:
            _worker.kill()
            _worker = None


atexit.register(shutdown_worker)


def _serve() -> int:
    """The worker's side, started as its own interpreter: answer requests on stdin until it closes."""
    return _serve_streams(sys.stdin.buffer, sys.stdout.buffer)


def _serve_streams(requests: IO[bytes], out: IO[bytes]) -> int:
    """The worker's side: answer ``requests`` on ``out`` until they end."""
    from shaderlab._child import limit_memory
    from shaderlab.gl._context import create_headless_context
    from shaderlab.gl._infolog import build_logs

    limit_memory(COMPILE_MEMORY_MB)  # where it cannot be set, the time limit still holds
    ctx = create_headless_context()
    out.write(b'{"ready": true}\n')
    out.flush()
    for line in requests:
        request = json.loads(line)
        stages = [(str(stage), str(text)) for stage, text in request["stages"]]
        logs = build_logs(ctx, stages)
        answer = {"unknown": True} if logs is None else {"ok": logs.ok, "stages": logs.stages, "link": logs.link}
        out.write(json.dumps(answer).encode("utf-8") + b"\n")
        out.flush()
        if request.get("draw") and logs is not None and logs.ok:
            reflected = _trial_draw(ctx, stages)
            drawn: dict[str, object] = {"drawn": True}
            if reflected is not None:
                drawn["uniforms"], drawn["inputs"] = reflected
            out.write(json.dumps(drawn).encode("utf-8") + b"\n")
            out.flush()
    return 0


def _trial_draw(ctx: moderngl.Context, stages: Sequence[tuple[str, str]]
                ) -> tuple[dict[str, str], list[tuple[str, int, int, bool]]] | None:
    """Draw one triangle with the program into a 1 x 1 framebuffer, so the driver generates its
    code now (llvmpipe does it at the first draw); the program's active uniforms by name and GLSL
    type, and its active vertex inputs (:func:`~shaderlab.gl._types.active_attributes`). What
    cannot be drawn here (a moderngl error, then None) is the caller's to report: its own context
    builds the same program next."""
    import array

    import moderngl

    from shaderlab.gl._types import SAMPLER_TYPES, active_attributes, uniform_type_name

    objects: list[moderngl.Program | moderngl.Framebuffer | moderngl.VertexArray] = []
    try:
        texts = dict(stages)
        prog = ctx.program(vertex_shader=texts["vertex"], fragment_shader=texts.get("fragment"),
                           geometry_shader=texts.get("geometry"))
        objects.append(prog)
        uniforms = {}
        unit = 0
        for name in prog:
            member = prog[name]
            if isinstance(member, moderngl.Uniform):
                # gl_type exists since moderngl 5.8; its type stubs lag behind (as in UniformInfo.of).
                gl_type: int = getattr(member, "gl_type", 0)
                uniforms[name.removesuffix("[0]")] = uniform_type_name(gl_type, member.array_length)
                if gl_type in SAMPLER_TYPES:
                    # All samplers start on unit 0, and two kinds on one unit make the draw an error
                    # that draws nothing and generates no code: a unit each, as a Program gives them.
                    count = max(1, member.array_length)
                    member.write(array.array("i", range(unit, unit + count)).tobytes())
                    unit += count
        fbo = ctx.simple_framebuffer((1, 1))
        objects.append(fbo)
        fbo.use()
        vao = ctx.vertex_array(prog, [])
        objects.append(vao)
        vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.finish()
        inputs = active_attributes(prog)
    except moderngl.Error:
        return None
    finally:
        for obj in reversed(objects):
            obj.release()
    return uniforms, inputs


if __name__ == "__main__":
    sys.exit(_serve())
