"""Placing the panels' widgets: :func:`flow` puts the next one on the same line only when it fits
(so a narrow panel wraps instead of cutting a label off), and :func:`mark` remembers where one was
drawn, in :class:`ViewerState`, for tests that click it and check that each is in sight.

Only ImGui's own bookkeeping is read: the last item's rectangle, and the visible part of the
window it was drawn in (inside the title bar and any scroll bar) with how far that window scrolls.
:data:`COLOURS` and :func:`wrapped` are the text every panel writes in.
"""

from __future__ import annotations

from imgui_bundle import ImVec4, imgui

from shaderlab.app._state import ViewerState

__all__ = ["COLOURS", "FLOATS", "button_width", "checkbox_width", "flow", "mark", "wrapped"]

#: The panels' text colours, by a message's severity (None: plain, grey).
COLOURS = {
    "error": ImVec4(1.0, 0.35, 0.3, 1.0),
    "warning": ImVec4(1.0, 0.8, 0.3, 1.0),
    "info": ImVec4(0.75, 0.85, 1.0, 1.0),
    None: ImVec4(0.7, 0.7, 0.7, 1.0),
}
FLOATS = imgui.ColorEditFlags_.float  # colours as 0..1, as the scene file writes them


def mark(state: ViewerState, name: str) -> None:
    """Remember the last widget as ``name``: its rectangle and its window's visible area (window
    coordinates, x0 y0 x1 y1), with the window's scroll range (0: everything in it shows)."""
    lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    state.widget_rects[name] = (lo.x, lo.y, hi.x, hi.y)
    window = imgui.internal.get_current_window()
    inner = window.inner_rect
    state.widget_areas[name] = (inner.min.x, inner.min.y, inner.max.x, inner.max.y,
                                max(window.scroll_max.x, window.scroll_max.y))


def flow(width: float) -> None:
    """Put the next item (``width`` wide) on the last one's line when it fits before the panel's
    right edge (inside its padding and any scroll bar); else it starts a new line."""
    edge = imgui.internal.get_current_window().work_rect.max.x
    if imgui.get_item_rect_max().x + imgui.get_style().item_spacing.x + width <= edge:
        imgui.same_line()


def checkbox_width(label: str) -> float:
    """How wide ``imgui.checkbox(label, ...)`` draws: the box, a gap and the label."""
    style = imgui.get_style()
    return imgui.get_frame_height() + style.item_inner_spacing.x + imgui.calc_text_size(label.split("##")[0]).x


def button_width(label: str) -> float:
    return imgui.calc_text_size(label.split("##")[0]).x + 2 * imgui.get_style().frame_padding.x


def wrapped(colour: ImVec4, text: str) -> None:
    """Coloured text wrapped at the panel's edge, so nothing is cut off in a narrow panel."""
    imgui.push_style_color(imgui.Col_.text, colour)
    imgui.text_wrapped(text)
    imgui.pop_style_color()
