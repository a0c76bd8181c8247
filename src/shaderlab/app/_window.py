"""The glfw window: an OpenGL 4.1 core context, input callbacks, fullscreen, HiDPI sizes.

imgui_bundle is imported before glfw on purpose: it points the glfw package at its own libglfw,
so the window and ImGui's glfw backend use the same library.
"""

from __future__ import annotations

import ctypes
import os
import sys
import time
from dataclasses import dataclass, field

from imgui_bundle import imgui  # noqa: F401  (before glfw: see the module docstring)

import glfw  # isort: skip

from shaderlab import _log
from shaderlab.errors import ShaderlabError

__all__ = ["Window", "WindowEvents", "context_hints", "is_command"]

log = _log.get(__name__)


# glfw.init() can fail for a moment on a display that is starting or busy (seen under Xvfb on a
# loaded machine); a display that is really not there fails every try, costing about a second.
_INIT_TRIES = (0.0, 0.1, 0.3, 0.6)


def _init_glfw() -> bool:
    for pause in _INIT_TRIES:
        time.sleep(pause)
        if glfw.init():
            return True
    return False


def context_hints(platform: str | None = None) -> list[tuple[str, int | bool | str]]:
    """The glfw window hints (names of glfw's constants, and values) for an OpenGL 4.1 core context:
    macOS gives 4.1 core only to a forward-compatible context, and a Retina framebuffer (twice the
    window's size) only when asked; elsewhere neither is needed."""
    hints: list[tuple[str, int | bool | str]] = [
        ("CONTEXT_VERSION_MAJOR", 4), ("CONTEXT_VERSION_MINOR", 1), ("OPENGL_PROFILE", "OPENGL_CORE_PROFILE"),
        ("SCALE_TO_MONITOR", True),
    ]
    if (platform or sys.platform) == "darwin":
        hints += [("OPENGL_FORWARD_COMPAT", True), ("COCOA_RETINA_FRAMEBUFFER", True)]
    return hints


def is_command(mods: int, platform: str | None = None) -> bool:
    """Whether glfw modifier bits ``mods`` hold the shortcut key: Ctrl everywhere, and on macOS also
    Cmd (glfw's SUPER), so Ctrl+S and Cmd+S both save there."""
    wanted = glfw.MOD_CONTROL | (glfw.MOD_SUPER if (platform or sys.platform) == "darwin" else 0)
    return bool(mods & wanted)


@dataclass
class WindowEvents:
    """Input gathered by callbacks between two frames."""

    keys_pressed: list[tuple[int, int]] = field(default_factory=list)  # (key, mods)
    scroll: float = 0.0


class Window:
    """A glfw window with a current OpenGL 4.1 core context.

    Our callbacks are installed before ImGui's backend, which chains them, so both see every
    event; ``take_events()`` hands what arrived since the last frame to the viewer.
    """

    def __init__(self, title: str, size: tuple[int, int]) -> None:
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise ShaderlabError(
                "no display: DISPLAY is not set, so no window can open. Run shaderlab view on a desktop, "
                "under Xvfb (xvfb-run shaderlab view ...), or render headless with shaderlab render"
            )
        errors: list[str] = []

        def on_error(code: int, text: bytes | str) -> None:
            message = text.decode(errors="replace") if isinstance(text, bytes) else str(text)
            errors.append(message)
            log.debug("glfw error %s: %s", code, message)

        glfw.set_error_callback(on_error)
        if not _init_glfw():
            where = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            said = f" (glfw: {errors[-1]})" if errors else ""
            raise ShaderlabError(
                f"cannot open the display {where!r}: no X server answers there{said}. Check DISPLAY (is the "
                "desktop or Xvfb running?), or render headless with shaderlab render"
            )
        monitor = glfw.get_primary_monitor()
        if monitor:  # no bigger than the screen's work area (an HD scene plus panels on a laptop)
            _x, _y, work_w, work_h = glfw.get_monitor_workarea(monitor)
            if work_w > 0 and work_h > 0:
                size = (min(size[0], work_w), min(size[1], work_h))
        for hint, value in context_hints():
            glfw.window_hint(getattr(glfw, hint), int(getattr(glfw, value) if isinstance(value, str) else value))
        self.handle = glfw.create_window(size[0], size[1], title, None, None)
        if not self.handle:
            glfw.terminate()
            raise ShaderlabError(
                "could not open an OpenGL 4.1 core window; the display's driver may be too old "
                "(on Debian without a GPU: apt-get install -y libgl1-mesa-dri libglx-mesa0)"
            )
        glfw.make_context_current(self.handle)
        glfw.swap_interval(1)
        self.events = WindowEvents()
        self.event_count = 0  # every input event so far, of any kind (the viewer redraws when it moves)
        self._windowed: tuple[int, int, int, int] | None = None
        glfw.set_key_callback(self.handle, self._on_key)
        glfw.set_scroll_callback(self.handle, self._on_scroll)
        # Where the left button last went down, read when it did: a quick drag has moved on by the
        # next frame, and what it grabbed (the light marker or the view) is decided by the press.
        # The pointer as the events say, in order (querying the server would give where a quick
        # drag already is, not where the button went down).
        self.last_press: tuple[float, float] | None = None
        self._pointer: tuple[float, float] | None = None
        glfw.set_cursor_pos_callback(self.handle, self._on_cursor)
        glfw.set_mouse_button_callback(self.handle, self._on_mouse_button)
        # Every other event that may change what the window shows only counts (the viewer draws
        # when the count moves): typed text, focus, the pointer entering or leaving, a resize, and
        # an exposure (the window uncovered: its pixels must be drawn again).
        glfw.set_char_callback(self.handle, self._count)
        glfw.set_window_focus_callback(self.handle, self._count)
        glfw.set_cursor_enter_callback(self.handle, self._count)
        glfw.set_framebuffer_size_callback(self.handle, self._count)
        glfw.set_window_refresh_callback(self.handle, self._count)

    # -- callbacks ----------------------------------------------------------------------------

    def _count(self, *_args: object) -> None:
        self.event_count += 1

    def _on_key(self, _win: object, key: int, _scancode: int, action: int, mods: int) -> None:
        self.event_count += 1  # releases and repeats too: ImGui sees them
        if action == glfw.PRESS:
            self.events.keys_pressed.append((key, mods))

    def _on_cursor(self, _win: object, x: float, y: float) -> None:
        self.event_count += 1
        self._pointer = (float(x), float(y))

    def _on_mouse_button(self, _win: object, button: int, action: int, _mods: int) -> None:
        self.event_count += 1
        if button == glfw.MOUSE_BUTTON_LEFT and action == glfw.PRESS:
            self.last_press = self._pointer if self._pointer is not None else self.cursor()

    def _on_scroll(self, _win: object, _dx: float, dy: float) -> None:
        self.event_count += 1
        self.events.scroll += dy

    def take_events(self) -> WindowEvents:
        events, self.events = self.events, WindowEvents()
        return events

    # -- state --------------------------------------------------------------------------------

    @property
    def address(self) -> int:
        """The GLFWwindow pointer, for ImGui's C++ backend."""
        value = ctypes.cast(self.handle, ctypes.c_void_p).value
        assert value is not None  # a created window always has one
        return value

    @property
    def framebuffer_size(self) -> tuple[int, int]:
        """Pixels to render (on HiDPI screens larger than the window size); (0, 0) when minimized."""
        w, h = glfw.get_framebuffer_size(self.handle)
        return int(w), int(h)

    @property
    def window_size(self) -> tuple[int, int]:
        w, h = glfw.get_window_size(self.handle)
        return int(w), int(h)

    def should_close(self) -> bool:
        return bool(glfw.window_should_close(self.handle))

    def close(self) -> None:
        glfw.set_window_should_close(self.handle, True)

    def cancel_close(self) -> None:
        """Undo a close request (the window manager's close button) that is not to be honoured yet."""
        glfw.set_window_should_close(self.handle, False)

    def key_down(self, key: int) -> bool:
        return glfw.get_key(self.handle, key) == glfw.PRESS

    def mouse_down(self, button: int = 0) -> bool:
        return glfw.get_mouse_button(self.handle, button) == glfw.PRESS

    def cursor(self) -> tuple[float, float]:
        x, y = glfw.get_cursor_pos(self.handle)
        return float(x), float(y)

    def set_title(self, title: str) -> None:
        glfw.set_window_title(self.handle, title)

    def toggle_fullscreen(self) -> None:
        if self._windowed is None:
            monitor = glfw.get_primary_monitor()
            mode = glfw.get_video_mode(monitor) if monitor else None
            if not monitor or mode is None:
                log.warning("no monitor to go fullscreen on")
                return
            x, y = glfw.get_window_pos(self.handle)
            w, h = self.window_size
            self._windowed = (x, y, w, h)
            glfw.set_window_monitor(self.handle, monitor, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate)
        else:
            x, y, w, h = self._windowed
            self._windowed = None
            glfw.set_window_monitor(self.handle, None, x, y, w, h, 0)  # type: ignore[arg-type]

    def swap(self) -> None:
        glfw.swap_buffers(self.handle)

    @staticmethod
    def poll(timeout: float | None = None) -> None:
        """Process pending events; with ``timeout``, wait up to that long for one (a still or
        minimized viewer), or for :meth:`wake`."""
        if timeout is None:
            glfw.poll_events()
        else:
            glfw.wait_events_timeout(timeout)

    @staticmethod
    def wake() -> None:
        """End a :meth:`poll` that is waiting, from any thread (a file event arrived)."""
        glfw.post_empty_event()

    @staticmethod
    def now() -> float:
        return float(glfw.get_time())

    def destroy(self) -> None:
        glfw.destroy_window(self.handle)
        glfw.terminate()

