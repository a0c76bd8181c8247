"""The 3D view's part of a frame: drawn into an offscreen target, inspected, overlaid, saved (F12).

The view is drawn by the same Renderer as ``shaderlab render`` into the same kind of offscreen
target, so an F12 screenshot (taken before the inspector and the overlays draw on it) equals a
headless render of the same view. A draw the driver refuses is logged once, not every frame.
"""

from __future__ import annotations

import time
from pathlib import Path

import moderngl
import numpy as np
from imgui_bundle import imgui

from shaderlab.app._core import ViewerCore
from shaderlab.errors import ShaderlabError
from shaderlab.render import Offscreen, save_png

__all__ = ["SCREENSHOT_DIR", "Frames"]

SCREENSHOT_DIR = Path("shaderlab-out")


class Frames(ViewerCore):
    """Draws the 3D view, the pixel inspector and the overlays; reads back the view and the window."""

    def _target_for(self, size: tuple[int, int]) -> Offscreen:
        if self._target is None or self._target.size != size:
            if self._target is not None:
                self._target.release()
            self._target = Offscreen(self.ctx, size, texture=True)
        return self._target

    def draw_scene(self, size: tuple[int, int]) -> Offscreen:
        """Render the 3D view (no GUI) at ``size`` into the offscreen target."""
        target = self._target_for(size)
        ctx = self.ctx
        ctx.wireframe = self.state.polygon_mode == "line"
        mode = moderngl.POINTS if self.state.polygon_mode == "point" else moderngl.TRIANGLES
        ctx.point_size = 3.0
        try:
            diagnose, self._diagnose_next = self._diagnose_next, False
            self.state.stats = self.renderer.draw(target.framebuffer, self.camera.camera(), mode=mode,
                                                  diagnose=diagnose, inputs=self.clock.inputs(self.mouse))
        except (ShaderlabError, moderngl.Error) as exc:  # e.g. a value the driver refuses
            message = f"{exc}" if isinstance(exc, ShaderlabError) else f"the 3D view could not be drawn: {exc}"
            if message != self._draw_error:  # once, not every frame
                self.log.note("error", message)
            self._draw_error = message
        else:
            self._draw_error = None
        finally:
            ctx.wireframe = False
        return target

    def _inspect_and_overlay(self, target: Offscreen) -> None:
        """The pixel inspector (under the cursor, in the view) and the overlays that are on."""
        state = self.state
        camera = self.camera.camera()
        state.inspection = None
        try:
            cursor = self.window.cursor()
            if state.inspector and self.layout.in_view(*cursor) and not imgui.get_io().want_capture_mouse \
                    and self._draw_error is None:
                scale = imgui.get_io().display_framebuffer_scale
                fx, fy = self.view.pixel(cursor, (scale.x, scale.y))
                x, y = int(fx), int(fy)
                if 0 <= x < target.size[0] and 0 <= y < target.size[1]:
                    mode = moderngl.POINTS if state.polygon_mode == "point" else moderngl.TRIANGLES
                    self.ctx.wireframe = state.polygon_mode == "line"
                    try:
                        state.inspection = self.overlays.inspect(self.renderer, target.framebuffer, camera, x, y,
                                                                 mode=mode, inputs=self.clock.inputs(self.mouse))
                    finally:
                        self.ctx.wireframe = False
            basis = state.basis_nodes
            if state.light_marker or state.wire_overlay or basis:
                self.overlays.draw(target.framebuffer, self.scene, camera, light=state.light_marker,
                                   wireframe=state.wire_overlay, basis=basis)
        except (ShaderlabError, moderngl.Error) as exc:
            message = f"the overlays could not be drawn: {exc}"
            if message != self._draw_error:
                self.log.note("error", message)
            self._draw_error = message


    def _read_window(self, size: tuple[int, int]) -> np.ndarray:
        """The whole window as drawn this frame (panels too), (height, width, 3) uint8, top row first."""
        ctx = self.ctx
        data = ctx.screen.read(viewport=(0, 0, size[0], size[1]), components=3, alignment=1)
        _ = ctx.error  # screen.read leaves a GL error pending on some drivers (see DESIGN.md)
        return np.frombuffer(data, dtype=np.uint8).reshape(size[1], size[0], 3)[::-1].copy()

    def save_screenshot(self) -> Path | None:
        """F12: the 3D view (the region beside the panels) as a new PNG under shaderlab-out/ (never overwriting)."""
        if self._target is None:
            return None
        stamp = time.strftime("%Y%m%d-%H%M%S")
        while True:
            self._screenshots += 1
            path = SCREENSHOT_DIR / f"{self.scene.name}-{stamp}-{self._screenshots}.png"
            if not path.exists():
                break
        try:
            save_png(self._target.read(), path)
        except ShaderlabError as exc:  # the write's error, saying why (a full disk, a read-only folder)
            self.log.note("error", f"cannot save screenshot: {exc}")
            return None
        self.log.note("info", f"screenshot saved: {path.resolve()}")
        return path


    def request_screenshot(self) -> None:
        """F12: a screenshot of this frame's 3D view, taken once it is drawn."""
        self._screenshot_requested = True
