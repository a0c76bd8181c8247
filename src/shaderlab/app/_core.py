"""What the viewer holds while it runs: the scene, its renderer, the window and GL context, and the rest.

``Viewer`` is this state plus one mixin per concern (``_reload``, ``_save``, ``_input``,
``_frames``), each a subclass of :class:`ViewerCore`, so every part reads the same attributes and
a scene reload can swap the scene, renderer, camera and widgets for all of them at once. The
attributes are all set here, in one place, so the order things are made in (window, then
context, then renderer) is easy to see. (Not to be confused with ``shaderlab.Session``, the
headless renderer.)
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TextIO

import moderngl
import numpy as np

from shaderlab.app._camera import CameraController
from shaderlab.app._layout import Layout, ViewRect, initial_window_size
from shaderlab.app._log import LogBuffer
from shaderlab.app._overlays import Overlays
from shaderlab.app._reference import ReferenceMode
from shaderlab.app._state import ViewerState
from shaderlab.app._uniform_widgets import UniformWidgets
from shaderlab.app._watcher import FileWatcher
from shaderlab.app._window import Window
from shaderlab.clock import Clock
from shaderlab.gl import LineOverlay, PixelImage, Presenter, Program, describe_context
from shaderlab.render import Offscreen, Renderer
from shaderlab.scene import Scene, scene_edits
from shaderlab.scene._save import Key

__all__ = ["ViewerCore", "program_files"]


class ViewerCore:
    """The viewer's state, and the few questions about it that several of its parts ask."""

    layout: Layout  # made with the ImGui context (``Viewer._setup_imgui``), which needs the window

    def __init__(
        self,
        scene: Scene,
        *,
        stream: TextIO | None = None,
        size: tuple[int, int] | None = None,
        load_scene: Callable[[], Scene] | None = None,
    ) -> None:
        self.scene = scene
        self._load_scene = load_scene
        # The scene as its file says (with the command line's overrides): what the GUI's edits are
        # measured against, for Ctrl+S, for the Esc guard and when the file changes.
        self._file_scene = copy.deepcopy(scene)
        self._saved_text: str | None = None  # what Ctrl+S last wrote: its reload is a no-op
        self._quit_armed = False
        self._closing = False  # set once quitting is decided (Esc, or a second close)
        self.log = LogBuffer(stream)
        # Start on the first node that is not the skybox: the thing the shader is being written for.
        nodes = scene.all_nodes()
        subject = next((n for n in nodes if n.program != "skybox"), nodes[0] if nodes else None)
        self.state = ViewerState(selected=subject.name if subject else None)
        # Given no size, the window leaves the scene's render size to the 3D view beside the panels.
        self.window = Window(f"shaderlab - {scene.name}", size or initial_window_size(scene.render.size))
        try:
            self.ctx = moderngl.create_context(require=410)
            self.log.add("info", f"OpenGL: {describe_context(self.ctx)}")
            self.renderer = self._new_renderer(scene)
        except BaseException:  # a missing texture, say: no window left behind
            self.window.destroy()
            raise
        self.presenter = Presenter(self.ctx)
        self.reference = ReferenceMode()  # G: the grader's picture beside the student's
        self.reference_image = PixelImage(self.ctx)
        self.overlays = Overlays(LineOverlay(self.ctx))
        self.camera = CameraController(scene.camera)
        # One clock for every time uniform, by wall time; the mouse as Shadertoy's iMouse.
        self.clock = Clock(time.monotonic())
        self.mouse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self._mouse_held = False
        self.widgets = UniformWidgets()
        self.watcher = FileWatcher()
        self._target: Offscreen | None = None
        self._drag_from: tuple[float, float] | None = None
        self._dragging_light = False
        self._save_key_held = False  # the S of a Ctrl+S that saved, until it is released
        self._screenshots = 0
        self._screenshot_requested = False
        # The first frame of a scene is drawn with diagnosis: the Log then says what render warns.
        self._diagnose_next = True
        self._last_frame: float | None = None
        self._imgui_ready = False
        self.view = ViewRect(0, 0, 1, 1)  # where the 3D view is this frame (framebuffer pixels)
        self.capture_window = False  # set: the next frame keeps the whole window in window_image
        self.window_image: np.ndarray | None = None
        self._draw_error: str | None = None  # the last failure of the 3D view or a panel, logged once
        self._panel_error: str | None = None

    def _report(self, message: str) -> None:
        self.log.add("warning", message)

    def _new_renderer(self, scene: Scene) -> Renderer:
        """The viewer's renderer for ``scene``: forgiving, reporting to the Log, and diagnosing
        programs by the scene file's choices (what ``check`` reads), whatever the GUI switched."""
        return Renderer(self.ctx, scene, strict=False, report=self._report,
                        diagnosis_scene=lambda: self._file_scene)

    def drawn_now(self, program: str) -> bool:
        """Whether a visible node draws with ``program`` at the moment."""
        return any(n.program == program and n.visible for n in self.scene.all_nodes())

    def _watch_program_files(self) -> None:
        files: set[Path] = set()
        for prog in self.renderer.programs.values():
            files.update(program_files(prog))
        if self._load_scene is not None and self.scene.path is not None:
            files.add(self.scene.path.resolve())
        self.watcher.watch(files)

    def edited_scene(self) -> Scene:
        """The scene as the GUI shows it, the camera where the user has taken it."""
        return replace(self.scene, camera=self.camera.camera())

    def unsaved_edits(self) -> dict[Key, object]:
        """GUI edits the scene file does not have yet (the camera included)."""
        return scene_edits(self.edited_scene(), self._file_scene)


def program_files(prog: Program) -> set[Path]:
    """Both main files and every file they include, as the last compile read them."""
    return {Path(f).resolve() for f in (prog.source_files or prog.files)}
