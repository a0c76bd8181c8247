"""The Time panel: the viewer's clock (shown, paused and resumed, sped up, scrubbed, reset).

The clock itself is :class:`shaderlab.clock.Clock` (pure); this module only draws its controls.
``P`` pauses and resumes it too (the viewer's key handling).
"""

from __future__ import annotations

import math

from imgui_bundle import ImVec2, imgui

from shaderlab.app._state import ViewerApi

__all__ = ["SPEEDS", "draw_time_panel", "scrub_range"]

#: The speed slider's range: backwards at 4x to forwards at 4x.
SPEEDS = (-4.0, 4.0)


def scrub_range(seconds: float) -> float:
    """The scrub slider's end: 10 s, or the next multiple of 10 s past the time."""
    return max(10.0, math.ceil((seconds + 1e-9) / 10.0) * 10.0)


def draw_time_panel(viewer: ViewerApi) -> None:
    clock = viewer.clock
    if imgui.begin("Time")[0]:
        imgui.text(f"{clock.time:9.3f} s    frame {clock.frame}")
        if imgui.button("Play" if clock.paused else "Pause", ImVec2(70, 0)):
            viewer.toggle_clock()
        _rect(viewer, "time play")
        imgui.same_line()
        if imgui.button("Reset"):
            clock.reset()
            viewer.log.note("info", "clock reset to 0 s")
        _rect(viewer, "time reset")
        changed, speed = imgui.slider_float("speed", clock.speed, SPEEDS[0], SPEEDS[1], "%.2fx")
        if changed:
            clock.speed = speed
        _rect(viewer, "time speed")
        changed, at = imgui.slider_float("time", clock.time, 0.0, scrub_range(clock.time), "%.2f s")
        if changed:
            clock.seek(at)
        _rect(viewer, "time scrub")
        if clock.paused:
            imgui.text_disabled("paused (P resumes)")
    imgui.end()


def _rect(viewer: ViewerApi, name: str) -> None:
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    viewer.state.widget_rects[name] = (lo.x, lo.y, hi.x, hi.y)
