"""A progress bar on stderr for loads that take over a second (on a terminal only).

Loading a big scene or model is quiet for seconds: ``render``, ``view`` and ``check`` wrap their
loading in :func:`load_progress`, whose callback the loaders call as ``progress(stage, done, total)``
(``total`` 0 when the stage has no count, e.g. while trimesh parses a file). Nothing is drawn
during the first second, so quick loads (most of them) print nothing; nothing is drawn at all when
stderr is not a terminal (pipes, CI logs, tests). The bar is transient: it is gone when the load
ends, leaving the terminal as it was. ``-q`` turns it off.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import IO, Any

__all__ = ["DELAY_S", "LoadProgress", "load_progress"]

#: Seconds a load runs before its bar appears.
DELAY_S = 1.0


class LoadProgress:
    """The callback a load reports to; shows a bar once the load has run :data:`DELAY_S` seconds.

    ``stream`` is where the bar goes (stderr); it is only used when it is a terminal. A timer shows
    the bar even while one step runs long without reporting (a model parse); rich redraws it from
    its own thread, so the elapsed time keeps moving.
    """

    def __init__(self, label: str, *, stream: IO[str] | None = None, delay: float = DELAY_S,
                 quiet: bool = False) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.delay = delay
        self.enabled = not quiet and bool(getattr(self.stream, "isatty", lambda: False)())
        self.stage, self.done, self.total = "starting", 0, 0
        self._shown_total = 0
        self._lock = threading.Lock()
        self._progress: Any = None
        self._task: Any = None
        self._timer: threading.Timer | None = None
        self._closed = False
        self._start = time.monotonic()

    def __call__(self, stage: str, done: int = 0, total: int = 0) -> None:
        if not self.enabled:
            return
        self.stage, self.done, self.total = stage, done, total
        if self._progress is None:
            if time.monotonic() - self._start < self.delay:
                return
            self._show()
        self._update()

    def open(self) -> None:
        if self.enabled:
            self._timer = threading.Timer(self.delay, self._show)
            self._timer.daemon = True
            self._timer.start()

    def close(self) -> None:
        if self._timer is not None:
            self._timer.cancel()
        with self._lock:
            if self._closed:
                return
            self._closed = True
            if self._progress is not None:
                self._progress.stop()

    @property
    def shown(self) -> bool:
        return self._progress is not None

    def _show(self) -> None:
        with self._lock:
            if self._progress is not None or self._closed:
                return
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
            self._progress = Progress(*columns, console=Console(file=self.stream), transient=True,
                                      refresh_per_second=4)
            self._task = self._progress.add_task(f"{self.label}: {self.stage}", total=self.total or None,
                                                 completed=self.done)
            self._shown_total = self.total
            self._progress.start()
        self._update()

    def _update(self) -> None:
        with self._lock:
            if self._progress is None or self._closed:
                return
            description = f"{self.label}: {self.stage}"
            if self.total != self._shown_total:  # a stage with another count (or none): a fresh bar
                self._progress.remove_task(self._task)
                self._task = self._progress.add_task(description, total=self.total or None, completed=self.done)
                self._shown_total = self.total
            else:
                self._progress.update(self._task, description=description, completed=self.done)


@contextmanager
def load_progress(label: str, *, stream: IO[str] | None = None, delay: float | None = None,
                  quiet: bool = False) -> Iterator[LoadProgress]:
    """``with load_progress("render") as progress:`` pass ``progress`` to the loaders (``quiet``: no bar)."""
    progress = LoadProgress(label, stream=stream, delay=DELAY_S if delay is None else delay, quiet=quiet)
    progress.open()
    try:
        yield progress
    finally:
        progress.close()


#: What loaders accept: ``progress(stage, done, total)``.
ProgressCallback = Callable[[str, int, int], None]
