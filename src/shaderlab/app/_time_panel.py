"""The Time panel: the viewer's clock (shown, paused and resumed, sped up, scrubbed, reset).

The clock itself is :class:`shaderlab.clock.Clock` (pure); this module only draws its controls.
``P`` pauses and resumes it too (the viewer's key handling).
"""

from __future__ import annotations

import math

from imgui_bundle import ImVec2, imgui

from shaderlab.app._placing import button_width, flow, mark
from shaderlab.app._state import ViewerApi

__all__ = ["SCRUB_STEP", "SPEEDS", "draw_time_panel", "scrub_range"]

#: The speed slider's range: backwards at 4x to forwards at 4x.
SPEEDS = (-4.0, 4.0)
#: The scrub slider's range grows in steps of this many seconds.
SCRUB_STEP = 60.0


def scrub_range(seconds: float, current: float = SCRUB_STEP) -> float:
    """The scrub slider's end: ``current`` while the time lies within it, else the next multiple of
    :data:`SCRUB_STEP` past the time. It never shrinks as time runs (only Reset starts it again),
    so a point on the slider keeps its time and the slider's scale does not change under the user."""
    if seconds <= current:
        return current
    return max(current, math.ceil((seconds + 1e-9) / SCRUB_STEP) * SCRUB_STEP)


def draw_time_panel(viewer: ViewerApi) -> None:
    clock, state = viewer.clock, viewer.state
    if imgui.begin("Time")[0]:
        imgui.text(f"{clock.time:.3f} s  frame {clock.frame}{'  (paused)' if clock.paused else ''}")
        flow(70.0)
        if imgui.button("Play" if clock.paused else "Pause", ImVec2(70, 0)):
            viewer.toggle_clock()
        if imgui.is_item_hovered():
            imgui.set_tooltip("P pauses and resumes the clock too")
        mark(state, "time play")
        flow(button_width("Reset"))
        if imgui.button("Reset"):
            clock.reset()
            state.time_range = SCRUB_STEP
            viewer.log.note("info", "clock reset to 0 s")
        mark(state, "time reset")
        changed, speed = imgui.slider_float("speed", clock.speed, SPEEDS[0], SPEEDS[1], "%.2fx")
        if changed:
            clock.speed = speed
        mark(state, "time speed")
        state.time_range = scrub_range(clock.time, state.time_range)
        changed, at = imgui.slider_float("time", clock.time, 0.0, state.time_range, "%.2f s")
        if changed:
            clock.seek(at)
        mark(state, "time scrub")
    imgui.end()

