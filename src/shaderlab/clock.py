"""One clock for every render: what the time-like uniforms of the conventions table read.

Pure Python: no GL, no window. A frame's clock and pointer are a :class:`FrameInputs`; the
renderer turns it into every time semantic (``time``, ``u_time``, ``iTime``, ``iTimeDelta``,
``iFrame``, ``iDate``, ``iMouse``...), so no shader sees a different time than another.

- Headless, time is a function of the frame: :func:`inputs_at` gives the frame at ``seconds``
  for a sequence of ``fps`` frames per second, so frame ``i`` of ``render --time`` is exactly
  ``render --at i/FPS``. Its date is a fixed day (2000-01-01) plus the time, so pictures are
  the same on every run.
- Live, :class:`Clock` runs by wall time (seconds from a monotonic counter the caller passes in),
  at a ``speed``, and can be paused, scrubbed and reset. Its date is the wall clock's.
"""

from __future__ import annotations

import datetime as _dt
import math
from dataclasses import dataclass

__all__ = ["DEFAULT_FPS", "HEADLESS_DATE", "Clock", "FrameInputs", "date_of", "inputs_at", "shadertoy_mouse"]

#: Frames per second of a headless sequence unless told otherwise (also ``iTimeDelta`` at ``--at``).
DEFAULT_FPS = 30.0
#: ``iDate`` of a headless render at time 0: 2000-01-01, midnight (month counts from 0 as in Shadertoy).
HEADLESS_DATE = (2000.0, 0.0, 1.0, 0.0)


@dataclass(frozen=True)
class FrameInputs:
    """What one frame's clock and pointer say: ``time`` and ``time_delta`` in seconds, ``frame``
    the frame number, ``date`` (year, month 0-11, day, seconds since midnight) and ``mouse`` in
    pixels (x, y, click x, click y), origin at the bottom left as in ``gl_FragCoord``."""

    time: float = 0.0
    time_delta: float = 0.0
    frame: int = 0
    date: tuple[float, float, float, float] = HEADLESS_DATE
    mouse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)


def _check_time(seconds: float, what: str) -> float:
    value = float(seconds)
    if not math.isfinite(value):
        raise ValueError(f"{what} must be a finite number of seconds, got {seconds!r}")
    return value


def inputs_at(seconds: float, fps: float = DEFAULT_FPS,
              mouse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)) -> FrameInputs:
    """The headless frame at ``seconds``: ``time_delta`` is one frame (1 / ``fps``), ``frame`` the
    frame number at that time (rounded), ``date`` :data:`HEADLESS_DATE` plus the time."""
    t = _check_time(seconds, "the time")
    if not (fps > 0.0 and math.isfinite(fps)):
        raise ValueError(f"frames per second must be a positive number, got {fps!r}")
    year, month, day, _ = HEADLESS_DATE
    return FrameInputs(time=t, time_delta=1.0 / fps, frame=int(round(t * fps)),
                       date=(year, month, day, t), mouse=mouse)


def date_of(moment: _dt.datetime) -> tuple[float, float, float, float]:
    """Shadertoy's ``iDate`` for a moment: year, month from 0, day, seconds since midnight."""
    midnight = moment.replace(hour=0, minute=0, second=0, microsecond=0)
    return (float(moment.year), float(moment.month - 1), float(moment.day), (moment - midnight).total_seconds())


def shadertoy_mouse(position: tuple[float, float] | None, down: bool, was_down: bool,
                    last: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    """``iMouse`` by Shadertoy's rule, from the pointer ``position`` (pixels, origin at the bottom
    left of the view; None when it is not over the view), whether the button is ``down`` now and
    ``was_down`` the frame before, and the ``last`` value:

    - on the frame the button goes down: xy and zw are the pointer (all positive);
    - while it is held: xy follow the pointer, zw stay at the click, w negative (z > 0: held);
    - once released: xy stay where the drag ended, zw the click, both negative.
    """
    x, y, cx, cy = last
    if down and position is not None:
        px, py = position
        if not was_down:
            return (px, py, px, py)
        return (px, py, abs(cx), -abs(cy))
    return (x, y, -abs(cx), -abs(cy))


class Clock:
    """A live clock: ``tick(now)`` once per frame with a monotonic time in seconds.

    ``time`` advances by the wall time since the last tick times ``speed`` while running; paused,
    it stands still (``time_delta`` 0) and the frame number does not advance. ``seek`` sets the
    time (a scrub slider), ``reset`` goes back to 0 and frame 0.
    """

    def __init__(self, now: float, *, speed: float = 1.0, paused: bool = False) -> None:
        self.time = 0.0
        self.time_delta = 0.0
        self.frame = 0
        self.speed = speed
        self.paused = paused
        self._last = float(now)

    def tick(self, now: float) -> float:
        """Advance to the wall time ``now``; returns the clock's time."""
        elapsed = max(0.0, float(now) - self._last)
        self._last = float(now)
        if self.paused:
            self.time_delta = 0.0
            return self.time
        self.time_delta = elapsed * self.speed
        self.time = max(0.0, self.time + self.time_delta)
        self.frame += 1
        return self.time

    def pause(self) -> None:
        self.paused = True

    def resume(self, now: float) -> None:
        """Run again from ``now``: the time spent paused is not counted."""
        self._last = float(now)
        self.paused = False

    def toggle(self, now: float) -> bool:
        """Pause or resume; returns True when the clock now runs."""
        if self.paused:
            self.resume(now)
        else:
            self.pause()
        return not self.paused

    def seek(self, seconds: float) -> None:
        self.time = max(0.0, _check_time(seconds, "the time"))

    def reset(self) -> None:
        self.time = 0.0
        self.time_delta = 0.0
        self.frame = 0

    def inputs(self, mouse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
               moment: _dt.datetime | None = None) -> FrameInputs:
        """This frame's :class:`FrameInputs`; ``moment`` (default now) gives ``iDate``."""
        return FrameInputs(time=self.time, time_delta=self.time_delta, frame=self.frame,
                           date=date_of(moment or _dt.datetime.now()), mouse=mouse)
