"""The key bindings: what each pressed key does, and :data:`HELP`, the F1 panel's list of them.

Esc, F1-F3, F11 and F12 work even while a panel has the keyboard (Esc first closes an open popup,
then the F1 help, and quits only when nothing is open); the others only while no widget is being
edited, so typing an "r" into the Log's filter does not reload. Held keys (W, A, S, D, Q, E, Shift,
Ctrl) move the camera: :mod:`shaderlab.app._input`. Ctrl (the slow modifier) and S (back) are also
the save chord, so Ctrl+S saves only when pressed while no other movement key is held: flying,
it is Ctrl held with S, slower backwards.
"""

from __future__ import annotations

from imgui_bundle import imgui

import glfw  # isort: skip  (after imgui_bundle, see _window)

from shaderlab.app._state import ViewerApi
from shaderlab.app._window import is_command

__all__ = ["HELP", "handle_keys"]

HELP = (
    ("drag (left mouse)", "look around (fly) or orbit the target (orbit mode)"),
    ("W / S, A / D, Q / E", "forward / back, left / right, down / up; orbit mode: dolly, orbit"),
    ("Shift, Ctrl", "move x4, x0.25 (as in the course's camera)"),
    ("mouse wheel", "zoom (orbit) or step forward (fly)"),
    ("O", "switch between fly and orbit camera"),
    ("Home", "back to the scene's camera"),
    ("R", "reload every program"),
    ("G", "reference mode (an exercise): the grader's view; again: the reference, the difference, your render"),
    ("V", "reference mode: the technique's next graded view"),
    ("P", "pause or resume the clock (time, iTime, u_time...; the Time panel)"),
    ("F1", "this help"),
    ("F2", "hide or show the panels (the 3D view takes the window)"),
    ("F3", "hide or show the Log"),
    ("F11", "fullscreen"),
    ("F12", "save the 3D view (just the view) as a PNG under shaderlab-out/"),
    ("Ctrl+S", "save the GUI's edits (and the camera) into the scene file; not while W/A/D/Q/E is held"),
    ("Esc", "close a popup, then this help, then reference mode; else quit (twice with unsaved edits; the camera is not one)"),
)


def handle_keys(viewer: ViewerApi, keys: list[tuple[int, int]]) -> None:
    """Act on this frame's pressed keys, (glfw key, modifier bits) in the order they came."""
    io = imgui.get_io()
    for key, mods in keys:
        typing = io.want_text_input
        if key == glfw.KEY_ESCAPE and not typing:
            # First an open popup (a combo's list, a colour picker) closes; only then Esc quits.
            if imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id):
                imgui.internal.close_popups_except_modals()
            elif viewer.state.show_help:
                viewer.state.show_help = False
            elif viewer.reference.active:
                viewer.leave_reference()
            else:
                viewer.request_quit()
        elif key == glfw.KEY_F1:
            viewer.state.show_help = not viewer.state.show_help
        elif key == glfw.KEY_F2:
            viewer.state.show_gui = not viewer.state.show_gui
        elif key == glfw.KEY_F3:
            viewer.state.show_log = not viewer.state.show_log
            viewer.log.note("info", "Log shown (F3)" if viewer.state.show_log else "Log hidden: F3 shows it")
        elif key == glfw.KEY_F11:
            viewer.window.toggle_fullscreen()
        elif key == glfw.KEY_F12:
            viewer.request_screenshot()  # taken after this frame's 3D view is drawn
        elif typing or io.want_capture_keyboard:
            continue
        elif key == glfw.KEY_S and is_command(mods):  # Ctrl+S; Cmd+S too on macOS
            # While the camera flies (another movement key held) this S is a slow step back.
            if not viewer.moving():
                viewer.claim_save_key()  # this S press saves; it moves nothing until released
                viewer.save()
        elif key == glfw.KEY_R:
            viewer.reload(group="R: reload every program")
            viewer.log.add("info", "reloading every program (R)")
            viewer.refresh_reference()
        elif key == glfw.KEY_G:
            viewer.reference_key()
        elif key == glfw.KEY_V:
            viewer.reference_next_view()
        elif key == glfw.KEY_HOME:
            viewer.camera.reset()
        elif key == glfw.KEY_P:
            viewer.toggle_clock()
        elif key == glfw.KEY_O:
            viewer.camera.orbit = not viewer.camera.orbit
            viewer.log.note("info", f"camera: {'orbit' if viewer.camera.orbit else 'fly'} mode")

