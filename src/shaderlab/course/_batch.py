"""Grading a class: submissions graded by kept worker processes, with time and memory limits.

A worker (:mod:`shaderlab.course._worker`) is started once and grades one submission after another,
each sent as a job on its standard input, so a class pays for Python, numpy and a GL context once
per worker rather than per submission. Each technique gets ``timeout`` seconds of wall-clock time
from its start (a new worker's start-up, its imports and GL context, gets :data:`STARTUP_SECONDS` of
its own); one that runs longer, as a shader with an endless loop does on a software rasterizer, has
its process tree killed and is graded ``timed out`` (how each platform groups, limits and kills a
worker is :mod:`shaderlab._child`'s). A worker that dies (a crash in the driver, the memory limit)
grades the technique it was on ``error`` with the end of what it printed in that job. Either way
the worker is gone and the techniques left are graded by a fresh one, so one bad shader costs
only its own technique; a worker that ran out of memory in a job says so and is replaced too. The
memory limit (``RLIMIT_AS``) is per worker, the time limit per technique. Workers run ``jobs`` at
a time; nothing one submission does stops the batch, and what a worker keeps between jobs cannot
change a later submission's result (see :mod:`shaderlab.course._worker`). Stopping the batch
itself (Ctrl-C, an exception) kills every worker, busy or idle, and on Linux a worker dies with
the grading process however that ends (``PR_SET_PDEATHSIG``): none outlives the command. On macOS
and Windows a grader killed outright (not stopped) leaves its workers to finish or to be killed by
hand.
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from shaderlab import _log
from shaderlab._child import ChildPolicy, LineReader, exit_text, kill_tree, policy
from shaderlab.course._builtin import ASSIGNMENT3
from shaderlab.course._definition import Exercise
from shaderlab.course._handin import open_handin
from shaderlab.course._results import SubmissionResult, TechniqueResult
from shaderlab.course._similarity import fingerprint_folder
from shaderlab.course._views import PassRule
from shaderlab.errors import ShaderlabError

__all__ = ["STARTUP_SECONDS", "Limits", "default_jobs", "grade_batch", "grade_submission"]

log = _log.get(__name__)

#: Seconds a worker may take to start (import, make its GL context) before it is killed.
STARTUP_SECONDS = 120.0


@dataclass(frozen=True)
class Limits:
    """``timeout``: seconds of wall-clock time per technique; ``memory_mb``: the worker's address
    space in MiB (``RLIMIT_AS``, where the platform enforces it: see :mod:`shaderlab._child`; 0
    for none)."""

    timeout: float = 60.0
    memory_mb: int = 4096


def default_jobs() -> int:
    """One worker per core this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


class _Live:
    """The workers running now, so that stopping the batch can kill them all."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.procs: set[subprocess.Popen[bytes]] = set()
        self.cancelled = False

    def cancel(self) -> None:
        with self.lock:
            self.cancelled = True
            procs = list(self.procs)
        for proc in procs:
            kill_tree(proc)


def _tail(path: Path, start: int = 0, limit: int = 600) -> str:
    """The last lines ``path`` holds from byte ``start`` on (what a worker said in its last job)."""
    try:
        with path.open("rb") as fh:
            fh.seek(start)
            text = fh.read().decode("utf-8", errors="replace").strip()
    except OSError:
        return ""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    tail = " | ".join(lines[-4:])
    return tail[-limit:]


def _memory_note(limits: Limits, rules: ChildPolicy) -> str:
    """What a crash's message says of the memory limit: only one that was set."""
    return f"; its memory limit is {limits.memory_mb} MiB (--memory)" if limits.memory_mb and rules.memory_limit else ""


def _note_unlimited_memory(limits: Limits, rules: ChildPolicy, level: int) -> None:
    if limits.memory_mb and not rules.memory_limit:
        log.log(level, "the workers' memory is not limited to %d MiB (--memory) here: %s; a submission that "
                "allocates without end is stopped only by the time limit", limits.memory_mb, rules.memory_note)


def _worker_command(references: Path, limits: Limits, rule: PassRule | None, rules: ChildPolicy,
                    exercise: Exercise = ASSIGNMENT3) -> list[str]:
    """A kept worker's command line (``--memory-mb`` only where the platform enforces it; ``--rule``
    where the grader overrides the exercise's rule). Its jobs come on its standard input."""
    cmd = [sys.executable, "-m", "shaderlab.course._worker", "--references", str(references)]
    if exercise is not ASSIGNMENT3:
        cmd += ["--exercise", str(exercise.path.resolve())]
    if limits.memory_mb and rules.memory_limit:
        cmd += ["--memory-mb", str(limits.memory_mb)]
    cmd += ["--parent", str(os.getpid())]
    return cmd + (["--rule", json.dumps(rule.to_json())] if rule is not None else [])


class _Worker:
    """One worker process, kept for job after job until it fails (see :mod:`shaderlab.course._worker`)."""

    def __init__(self, proc: subprocess.Popen[bytes], err_path: Path, rules: ChildPolicy) -> None:
        assert proc.stdout is not None
        self.proc = proc
        self.err_path = err_path
        self.rules = rules
        self.lines = LineReader(proc.stdout)  # it closes the pipe at its end
        self.ready = False  # its GL context is up (its first event came)
        self.jobs = 0

    def send(self, folder: Path, techniques: list[str], diff_dir: Path | None) -> None:
        job = {"folder": str(folder), "techniques": techniques, "diff": None if diff_dir is None else str(diff_dir)}
        self.jobs += 1
        try:
            assert self.proc.stdin is not None
            self.proc.stdin.write((json.dumps(job) + "\n").encode("utf-8"))
            self.proc.stdin.flush()
        except OSError:  # it is gone: reading its events finds the end of its output
            pass

    def err_size(self) -> int:
        try:
            return self.err_path.stat().st_size
        except OSError:
            return 0

    def close(self) -> None:
        """End it: its input closed, it leaves its loop; killed if it does not go at once."""
        if self.proc.stdin is not None:
            try:
                self.proc.stdin.close()
            except OSError:
                pass
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        kill_tree(self.proc, self.rules.platform)


def _events(worker: _Worker, techniques: list[str], limits: Limits, results: dict[str, TechniqueResult],
            err_from: int = 0) -> tuple[list[str], bool]:
    """Read one job's events from ``worker`` until it is done, ends, or a technique runs out of
    time (the module docstring says what each costs). Returns the techniques a fresh worker must
    grade and whether ``worker`` may take another job (else it was killed or is dead)."""
    rules = worker.rules
    proc = worker.proc
    reused = worker.ready  # a worker that was already up: dying before its first start is not this job's doing
    current: str | None = None
    started = False
    deadline = time.monotonic() + (limits.timeout if worker.ready else STARTUP_SECONDS)
    while True:
        line = worker.lines.next(deadline)
        if line is None:  # past the deadline: kill the worker and all it started
            kill_tree(proc, rules.platform)
            if not started and not reused:
                why = f"the grader did not start within {STARTUP_SECONDS:g} s"
                for t in techniques:
                    results[t] = TechniqueResult(t, "error", error=why)
                return [], False
            if current is None:  # stuck between techniques (or on its way out): a fresh one goes on
                return [t for t in techniques if t not in results], False
            results[current] = TechniqueResult(current, "timed out",
                                               error=f"timed out: still drawing after {limits.timeout:g} s "
                                                     "(an endless loop in a shader?); the process was killed")
            return [t for t in techniques if t not in results], False
        if line == "":
            break
        try:
            event = json.loads(line)
        except json.JSONDecodeError:
            continue
        kind = event.get("event") if isinstance(event, dict) else None
        if kind == "fatal":  # it cannot render at all: no point in another worker
            why = str(event.get("error")) + _memory_note(limits, rules)
            for t in techniques:
                results.setdefault(t, TechniqueResult(t, "error", error=why))
            proc.wait()
            return [], False
        if kind == "ready":
            worker.ready = True
            deadline = time.monotonic() + limits.timeout
        elif kind == "start":
            current = str(event.get("technique"))
            started = True
            deadline = time.monotonic() + limits.timeout
        elif kind == "result":
            result = TechniqueResult.from_json(event.get("result"), "worker")
            results[result.technique] = result
            current = None
            deadline = time.monotonic() + limits.timeout
        elif kind == "done":
            for t in techniques:  # a job it did not finish would be a bug of the worker's: not graded again
                results.setdefault(t, TechniqueResult(t, "error", error="the grader skipped it"))
            return [], not event.get("restart")
    code = proc.wait()
    left = [t for t in techniques if t not in results]
    if not left:
        return [], False
    if reused and not started:  # it died waiting for this job (killed from outside): a fresh one grades it
        return left, False
    why = f"the grader crashed ({exit_text(code, rules.platform)}{_memory_note(limits, rules)})"
    tail = _tail(worker.err_path, err_from)
    if tail:
        why += f": {tail}"
    if current is not None:
        results[current] = TechniqueResult(current, "error", error=why)
        return [t for t in left if t != current], False
    if not started:  # it died before grading anything: a fresh worker would too
        for t in left:
            results[t] = TechniqueResult(t, "error", error=why)
        return [], False
    return left, False


def _follow(proc: subprocess.Popen[bytes], techniques: list[str], limits: Limits, results: dict[str, TechniqueResult],
            err_path: Path, rules: ChildPolicy | None = None) -> list[str]:
    """Read the events of a worker just started (``proc``, in its own group by ``rules``: this
    platform's :func:`policy` unless given) for one job over ``techniques``; the techniques left
    for a fresh worker. The worker is killed unless it said the job was done."""
    worker = _Worker(proc, err_path, rules or policy())
    left, usable = _events(worker, techniques, limits, results)
    if usable:
        worker.close()
    return left


class _Pool:
    """The batch's workers: one is started when a submission finds none idle, so there are at
    most as many as submissions graded at once, and each is given back after a job for the next
    one, unless it failed (crashed, timed out, ran out of memory): that one is gone, and the next
    job starts a fresh one. Closing the pool ends the idle ones."""

    def __init__(self, references: Path, limits: Limits, rule: PassRule | None, exercise: Exercise,
                 live: _Live) -> None:
        self.rules = policy()
        self.cmd = _worker_command(references.resolve(), limits, rule, self.rules, exercise)
        self.env = dict(os.environ)
        self.env.setdefault("LP_NUM_THREADS", "1")  # one worker per core: each rasterizes on one thread
        self.live = live
        self.idle: list[_Worker] = []
        # Windows cannot delete a file a process still holds: should a worker's stderr outlive it
        # there, a stray temporary folder is better than a grade lost to the clean-up.
        self._tmp = tempfile.TemporaryDirectory(prefix="shaderlab-grade-", ignore_cleanup_errors=True)
        self._started = 0

    def take(self) -> _Worker | None:
        """An idle worker, or a new one; None once the batch is stopped."""
        with self.live.lock:
            if self.live.cancelled:
                return None
            if self.idle:
                return self.idle.pop()
            self._started += 1
            err_path = Path(self._tmp.name) / f"stderr-{self._started}"
            with err_path.open("wb") as err:
                proc = subprocess.Popen(self.cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err,
                                        env=self.env, start_new_session=self.rules.start_new_session,
                                        creationflags=self.rules.creationflags)
            self.live.procs.add(proc)
        return _Worker(proc, err_path, self.rules)

    def put(self, worker: _Worker, usable: bool) -> None:
        """Back into the pool after a job (``usable``), or gone for good."""
        with self.live.lock:
            if usable and not self.live.cancelled and worker.proc.poll() is None:
                self.idle.append(worker)
                return
            self.live.procs.discard(worker.proc)
        kill_tree(worker.proc, self.rules.platform)

    def close(self) -> None:
        with self.live.lock:
            idle, self.idle = self.idle, []
        for worker in idle:
            worker.close()
            with self.live.lock:
                self.live.procs.discard(worker.proc)
        self._tmp.cleanup()

    def grade(self, folder: Path, techniques: list[str], limits: Limits, diff_dir: Path | None,
              results: dict[str, TechniqueResult]) -> list[str]:
        """One job on a worker of the pool; the techniques a fresh worker must grade."""
        worker = self.take()
        if worker is None:
            return []
        try:
            err_from = worker.err_size()
            worker.send(folder, techniques, diff_dir)
            left, usable = _events(worker, techniques, limits, results, err_from)
        except BaseException:  # Ctrl-C, or anything else: the worker must not outlive this
            self.put(worker, False)
            raise
        self.put(worker, usable)
        return left


def grade_submission(folder: Path, references: Path, limits: Limits = Limits(), *,
                     techniques: Sequence[str] | None = None, diff_dir: Path | None = None,
                     rule: PassRule | None = None, exercise: Exercise = ASSIGNMENT3,
                     _live: _Live | None = None, _pool: _Pool | None = None) -> SubmissionResult:
    """Grade one submission folder in worker processes (see the module docstring) by ``exercise``
    (``rule``, where given, instead of the exercise's)."""
    techniques = list(techniques or exercise.names)
    if _live is None:  # graded alone (a self-check): a note for whoever asks with -v
        _note_unlimited_memory(limits, policy(), logging.INFO)
    live = _live or _Live()
    result = SubmissionResult(str(folder))
    pool = _pool
    try:
        with open_handin(folder, techniques, exercise) as handin:
            if not handin.folder.is_dir():
                why = (f"{folder}: no such folder" if not folder.exists() else
                       f"{folder} is a file; a submission is a folder holding shaders/ (or a .zip or .tar.gz of one)")
                result.results = [TechniqueResult(t, "error", error=why) for t in techniques]
                return result
            result.found_in = handin.found_in
            result.fingerprints = fingerprint_folder(handin.folder, techniques, exercise)  # while an archive is unpacked
            done: dict[str, TechniqueResult] = {}
            left = list(techniques)
            if pool is None:
                pool = _Pool(references, limits, rule, exercise, live)
            while left and not live.cancelled:
                left = pool.grade(handin.folder.resolve(), left, limits, diff_dir, done)
    except ShaderlabError as exc:  # an archive refused, two candidate folders
        result.results = [TechniqueResult(t, "error", error=str(exc)) for t in techniques]
        return result
    finally:
        if _pool is None and pool is not None:
            pool.close()
    result.results = [done.get(t) or TechniqueResult(t, "error", error="not graded: the batch was stopped")
                      for t in techniques]
    return result


def grade_batch(submissions: Sequence[Path], references: Path, *, jobs: int | None = None, limits: Limits = Limits(),
                diff_dir: Path | None = None, on_done: Callable[[SubmissionResult], None] | None = None,
                rule: PassRule | None = None, techniques: Sequence[str] | None = None,
                exercise: Exercise = ASSIGNMENT3) -> list[SubmissionResult]:
    """Grade ``techniques`` of every submission, ``jobs`` at a time (default: one per core); results in input order.

    ``on_done`` is called with each submission's result as it finishes, one call at a time. With
    ``diff_dir``, each submission's heat maps go to ``diff_dir/<its folder name>/`` (its
    number in the list is put in front where two share a name).
    """
    names = [s.resolve().name or str(i) for i, s in enumerate(submissions)]
    clash = {n for n in names if names.count(n) > 1}
    dirs = [None if diff_dir is None else diff_dir / (f"{i + 1}-{n}" if n in clash else n) for i, n in enumerate(names)]

    _note_unlimited_memory(limits, policy(), logging.WARNING)  # a class: the teacher should know
    live = _Live()
    done_lock = threading.Lock()
    workers = _Pool(references, limits, rule, exercise, live)

    def one(i: int) -> SubmissionResult:
        sub = grade_submission(submissions[i], references, limits, techniques=techniques, diff_dir=dirs[i], rule=rule,
                               exercise=exercise, _live=live, _pool=workers)
        sub.path = str(submissions[i])
        if on_done is not None and not live.cancelled:
            with done_lock:  # one call at a time, whichever thread finished
                on_done(sub)
        return sub

    pool = ThreadPoolExecutor(max_workers=jobs or default_jobs())
    futures: list[Future[SubmissionResult]] = []
    try:
        # Submitted inside the try: a Ctrl-C (or SIGTERM) that lands while the first threads have
        # started workers but the rest are still being submitted must cancel them too; outside
        # it, nothing killed them, and the interpreter's exit joined the threads that followed them.
        for i in range(len(submissions)):
            futures.append(pool.submit(one, i))
        return [f.result() for f in futures]
    except BaseException:  # Ctrl-C: kill the workers running, start no more
        live.cancel()
        for f in futures:
            f.cancel()
        raise
    finally:
        pool.shutdown(wait=True)
        workers.close()
