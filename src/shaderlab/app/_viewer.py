"""The interactive viewer: window, camera, live reload and the ImGui panels around one Renderer.

It draws through the same Renderer as ``shaderlab render`` into the same kind of offscreen target,
then presents that to the window, so an F12 screenshot equals a headless render of the same view.
User mistakes never end it: a failed compile keeps the last good program drawing, puts every
diagnostic in the Log (and on stderr) and shows a red banner until the next good save.
"""

from __future__ import annotations

import copy
import logging
import os
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TextIO

from imgui_bundle import imgui

import glfw  # isort: skip  (after imgui_bundle, see _window)
import moderngl
import numpy as np

from shaderlab.app._camera import CameraController, MoveInput
from shaderlab.app._layout import Layout, ViewRect, initial_window_size
from shaderlab.app._log import LogBuffer
from shaderlab.app._overlays import Inspection, Overlays
from shaderlab.app._uniform_widgets import UniformWidgets
from shaderlab.app._watcher import FileWatcher
from shaderlab.app._window import Window, is_command
from shaderlab.clock import Clock, shadertoy_mouse
from shaderlab.errors import ShaderError, ShaderlabError
from shaderlab.gl import LineOverlay, Presenter, Program, describe_context
from shaderlab.render import FrameStats, Offscreen, Renderer, save_png
from shaderlab.scene import Node, Scene, apply_edits, builtin_scenes, kept_edits, load_scene, save_scene, scene_edits
from shaderlab.scene._save import Key

__all__ = ["SCREENSHOT_DIR", "Viewer", "ViewerState"]

log = logging.getLogger(__name__)

SCREENSHOT_DIR = Path("shaderlab-out")
POLYGON_MODES = ("fill", "line", "point")


@dataclass
class ViewerState:
    """What the panels show and edit, apart from the scene itself."""

    show_gui: bool = True
    show_log: bool = True
    show_help: bool = False
    polygon_mode: str = "fill"
    selected: str | None = None  # node name
    errors: dict[str, ShaderError] = field(default_factory=dict)  # program -> its latest failure
    scene_error: str | None = None  # the scene file's latest mistake, while it lasts
    notice: str | None = None  # a yellow line in the view (the Esc guard's question)
    material_controls: dict[str, str | None] = field(default_factory=dict)  # what the Scene panel shows
    inspector: bool = True  # hovering the view shows the pixel under the cursor
    inspection: Inspection | None = None
    light_marker: bool = True
    wire_overlay: bool = False
    basis_nodes: set[str] = field(default_factory=set)  # nodes whose tangent, binormal, normal show
    frame_ms: float = 0.0
    stats: FrameStats = field(default_factory=FrameStats)
    log_filter: str = ""
    log_severities: dict[str, bool] = field(default_factory=lambda: {"error": True, "warning": True, "info": True})
    log_seen: int = -1  # the Log group last drawn as the newest
    log_seen_count: int = 0
    # Where named widgets were last drawn (x0, y0, x1, y1 in window coordinates), for tests.
    widget_rects: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)


class Viewer:
    """``Viewer(scene).run()`` opens the window and returns the exit status when it closes."""

    def __init__(
        self,
        scene: Scene,
        *,
        stream: TextIO | None = None,
        size: tuple[int, int] | None = None,
        load_scene: Callable[[], Scene] | None = None,
    ) -> None:
        """``load_scene`` reads the scene file again (with the command line's overrides): given it,
        saving the scene file reloads the scene too."""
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
            self.renderer = Renderer(self.ctx, scene, strict=False, report=self._report)
        except BaseException:  # a missing texture, say: no window left behind
            self.window.destroy()
            raise
        self.presenter = Presenter(self.ctx)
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
        self._setup_imgui()
        for name, prog in self.renderer.programs.items():
            self._log_compile(name, prog, None)
        self._watch_program_files()
        # A save between the first compile and the watch starting would go unseen: look once more
        # now that the watch is on (only compiles when the text differs).
        self.reload([n for n, p in self.renderer.programs.items() if p.error is None], only_if_changed=True)

    # -- setup --------------------------------------------------------------------------------

    def _report(self, message: str) -> None:
        self.log.add("warning", message)

    def _setup_imgui(self) -> None:
        imgui.create_context()
        io = imgui.get_io()
        self.layout = Layout()  # docking, and the layout file in the user's config folder (never here)
        io.config_error_recovery_enable_tooltip = False  # a panel's failure goes to the Log instead
        # No keyboard navigation: with it, a focused panel captures every key and R would stop
        # reloading; without it ImGui claims the keyboard only while a widget is being edited.
        scale = glfw.get_window_content_scale(self.window.handle)[0] or 1.0
        imgui.get_style().font_scale_dpi = float(scale)
        imgui.style_colors_dark()
        imgui.backends.glfw_init_for_opengl(self.window.address, True)
        imgui.backends.opengl3_init("#version 410")
        self._imgui_ready = True
        # One frame of the panels, not shown: ImGui lays a dock space read from the layout file
        # out only on its second frame, and the 3D view's first frame must already have its size.
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        imgui.new_frame()
        self.view = self.layout.frame(self.state.show_gui)
        self._draw_panels()
        imgui.end_frame()

    def _watch_program_files(self) -> None:
        files: set[Path] = set()
        for prog in self.renderer.programs.values():
            files.update(_program_files(prog))
        if self._load_scene is not None and self.scene.path is not None:
            files.add(self.scene.path.resolve())
        self.watcher.watch(files)

    def reload_scene(self) -> bool:
        """Read the scene file again; on a mistake keep the scene as it was and say so."""
        if self._load_scene is None:
            return False
        edits = {k: v for k, v in self.unsaved_edits().items() if k[0] != "camera"}
        self.log.begin_group(f"scene file: {self.scene.path.name if self.scene.path else self.scene.name}")
        try:
            scene = self._load_scene()
            file_scene = copy.deepcopy(scene)
            # GUI edits to keys the file did not change stay; where the file changed a key, it wins.
            kept = kept_edits(edits, self._file_scene, scene)
            apply_edits(scene, kept)
            renderer = Renderer(self.ctx, scene, strict=False, report=self._report)
        except ShaderlabError as exc:
            self.state.scene_error = str(exc).splitlines()[0]
            self.log.add("error", f"{exc}\n(the scene file has a mistake: still showing the last good scene)")
            return False
        except Exception as exc:  # a mistake the loader does not foresee must not end the session
            self.state.scene_error = f"{type(exc).__name__}: {exc}".splitlines()[0]
            self.log.add("error", f"could not reload the scene {self.scene.path}: {type(exc).__name__}: {exc}\n"
                                  f"{traceback.format_exc().rstrip()}\n(still showing the last good scene)")
            return False
        self.renderer.release()
        if scene.camera != self._file_scene.camera:  # the file moved the camera: go there
            orbit = self.camera.orbit
            self.camera = CameraController(scene.camera, orbit=orbit)
        else:  # the view the user flew to stays; Home still goes to the file's camera
            scene.camera = self.camera.home
        self._file_scene = file_scene
        if len(kept) < len(edits):
            gone = sorted(".".join(k[1:]) if k[0] == "node" else ".".join(k) for k in edits if k not in kept)
            self.log.add("info", f"the scene file changed {', '.join(gone)}: the file's values replace the GUI's edits")
        if scene.name != self.scene.name:
            self.window.set_title(f"shaderlab - {scene.name}")
        self.scene, self.renderer = scene, renderer
        self._diagnose_next = True
        self.widgets = UniformWidgets()
        self.state.scene_error = None
        self.state.errors.clear()
        if self.state.selected is None or scene.find_node(self.state.selected) is None:
            nodes = scene.all_nodes()
            self.state.selected = nodes[0].name if nodes else None
        self.log.add("info", f"scene reloaded: {scene.path}" + (f" (kept {len(kept)} GUI edit(s))" if kept else ""))
        for name, prog in renderer.programs.items():
            self._log_compile(name, prog, None)
        self._watch_program_files()
        return True

    def switch_program(self, node: Node, name: str) -> bool:
        """The Scene panel's program combo: draw ``node`` with program ``name`` from now on
        (compiling it on first use). Widget values whose uniform has another type in the new
        program are dropped. False, with the reason in the Log, when there is no such program."""
        try:
            prog = self.renderer.program(name)
        except ShaderlabError as exc:
            self.log.add("error", str(exc))
            return False
        node.program = name
        self.log.begin_group(f"program '{name}' for node '{node.name}'")
        self._log_compile(name, prog, None)
        self._reconcile_widgets(node, prog)
        self._watch_program_files()
        return True

    def _reconcile_widgets(self, node: Node, prog: Program) -> None:
        uniforms = {n: (u.type_name.split("[")[0], u.array_length) for n, u in prog.uniforms.items()}
        for dropped in self.widgets.reconcile(node, uniforms):
            self.log.add("info", f"node '{node.name}': uniform '{dropped}' changed type; its value was reset")

    # -- reload and logging -------------------------------------------------------------------

    def _log_compile(self, name: str, prog: Program, before: int | None) -> None:
        """Log a program's latest compile: its failure, or (on success) its warnings."""
        if prog.error is not None:
            self.state.errors[name] = prog.error
            keeps = "keeps drawing its last good version" if prog.ok else "draws with 'fallback' until it compiles"
            # An error whatever its diagnostics say: a missing file or an include that cannot be
            # found has none, and the Log's error filter must still show it.
            self.log.add("error", f"{prog.error}\n(program '{name}' {keeps})")
            return
        self.state.errors.pop(name, None)
        if before is not None and prog.generation != before:
            self.log.add("info", f"program '{name}' reloaded (generation {prog.generation})")
        if prog.warnings:  # the driver's warnings and the interface checks, with source lines
            self.log.add_diagnostics(prog.warnings, prog.format_warnings())

    def reload(self, names: Sequence[str] | None = None, *, only_if_changed: bool = False,
               group: str | None = None) -> None:
        """Recompile programs (all, or ``names``); failures keep their last good version. What
        the compile says goes under a new Log group (``group``, or one named after the programs)."""
        if group is not None:
            self.log.begin_group(group)
        done: list[tuple[str, Program, int]] = []
        for name in list(names if names is not None else self.renderer.programs):
            prog = self.renderer.programs[name]
            before = prog.generation
            had_error = prog.error is not None
            prog.reload(only_if_changed=only_if_changed)
            if prog.generation != before or prog.error is not None or had_error or not only_if_changed:
                done.append((name, prog, before))
        if done and group is None:
            self.log.begin_group(f"reload: {', '.join(n for n, _, _ in done)}")
        for name, prog, before in done:
            self._log_compile(name, prog, before)
            if prog.generation != before:
                for node in self.scene.all_nodes():
                    if node.program == name:
                        self._reconcile_widgets(node, prog)
                self.renderer.diagnose_programs([name])
        self._watch_program_files()

    def _reload_changed_files(self) -> bool:
        changed = self.watcher.poll()
        if not changed:
            return False
        if self.scene.path is not None and self.scene.path.resolve() in changed:
            if self._saved_text is not None and _read_text(self.scene.path) == self._saved_text:
                changed.discard(self.scene.path.resolve())  # our own Ctrl+S: the scene already is so
            elif self.reload_scene():
                return True  # the new renderer compiled everything afresh
        names = [n for n, p in self.renderer.programs.items() if changed & _program_files(p)]
        if names:
            self.reload(names, only_if_changed=True)
        return True

    def banner(self) -> str | None:
        """The red banner's text: the first error's place and message and what draws meanwhile,
        or None when everything compiles."""
        if self.state.scene_error is not None:
            return f"scene: {self.state.scene_error} (not loaded: the last good scene is still showing)"
        for name, err in self.state.errors.items():
            prog = self.renderer.programs.get(name)
            meanwhile = ("compile failed: the last good version is still drawing" if prog is not None and prog.ok
                         else "never compiled: its nodes draw with 'fallback' until it compiles")
            first = next((d for d in err.diagnostics if d.severity == "error"), None)
            if first is not None and first.file:
                where = f"{first.file}:{first.line}" if first.line else first.file
                return f"{name}: {where}: {first.message.splitlines()[0]} ({meanwhile})"
            if first is not None:  # a link error names no file: its message is the reason
                return f"{name}: {first.stage or 'link'}: {first.message.splitlines()[0]} ({meanwhile})"
            lines = [ln for ln in str(err).splitlines() if ln.strip() and not ln.rstrip().endswith(":")]
            return f"{name}: {lines[0] if lines else str(err).strip()} ({meanwhile})"
        return None

    # -- input --------------------------------------------------------------------------------

    def _handle_keys(self, keys: list[tuple[int, int]]) -> None:
        io = imgui.get_io()
        for key, mods in keys:
            typing = io.want_text_input
            if key == glfw.KEY_ESCAPE and not typing:
                # First an open popup (a combo's list, a colour picker) closes; only then Esc quits.
                if imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id):
                    imgui.internal.close_popups_except_modals()
                else:
                    self.request_quit()
            elif key == glfw.KEY_F1:
                self.state.show_help = not self.state.show_help
            elif key == glfw.KEY_F2:
                self.state.show_gui = not self.state.show_gui
            elif key == glfw.KEY_F3:
                self.state.show_log = not self.state.show_log
            elif key == glfw.KEY_F11:
                self.window.toggle_fullscreen()
            elif key == glfw.KEY_F12:
                self._screenshot_requested = True  # taken after this frame's 3D view is drawn
            elif typing or io.want_capture_keyboard:
                continue
            elif key == glfw.KEY_S and is_command(mods):  # Ctrl+S; Cmd+S too on macOS
                self.save()
            elif key == glfw.KEY_R:
                self.reload(group="R: reload every program")
                self.log.add("info", "reloading every program (R)")
            elif key == glfw.KEY_HOME:
                self.camera.reset()
            elif key == glfw.KEY_P:
                self.toggle_clock()
            elif key == glfw.KEY_O:
                self.camera.orbit = not self.camera.orbit
                self.log.add("info", f"camera: {'orbit' if self.camera.orbit else 'fly'} mode")

    def toggle_clock(self) -> None:
        """P and the Time panel's button: pause or resume the clock."""
        running = self.clock.toggle(time.monotonic())
        self.log.add("info", f"clock {'running' if running else 'paused'} at {self.clock.time:.3f} s")

    def _track_mouse(self) -> None:
        """``iMouse`` / ``u_mouse``: the left button's pointer in the 3D view's pixels, origin at
        its bottom left, by Shadertoy's rule (:func:`shaderlab.clock.shadertoy_mouse`). A press
        that starts over a panel is not the shader's."""
        win = self.window
        io = imgui.get_io()
        cx, cy = win.cursor()
        down = win.mouse_down(0)
        if down and not self._mouse_held and (not self.layout.in_view(cx, cy) or io.want_capture_mouse):
            return  # a click on a panel; not tracked until released
        view = self.view
        px, py = view.pixel((cx, cy), (io.display_framebuffer_scale.x, io.display_framebuffer_scale.y))
        py = view.height - py  # Shadertoy's origin is the bottom left
        inside = 0.0 <= px <= view.width and 0.0 <= py <= view.height
        self.mouse = shadertoy_mouse((px, py) if inside or self._mouse_held else None, down, self._mouse_held,
                                     self.mouse)
        self._mouse_held = down

    def edited_scene(self) -> Scene:
        """The scene as the GUI shows it, the camera where the user has taken it."""
        return replace(self.scene, camera=self.camera.camera())

    def unsaved_edits(self) -> dict[Key, object]:
        """GUI edits the scene file does not have yet (the camera included)."""
        return scene_edits(self.edited_scene(), self._file_scene)

    def save_target(self) -> Path:
        """Where Ctrl+S writes: the scene file, or for a built-in scene (or one made in code) a new
        file in the working directory."""
        path = self.scene.path
        builtin = path is not None and path.parent == _builtin_scenes_dir()
        if path is not None and not builtin:
            return path
        candidate = Path(f"{self.scene.name}.toml")
        n = 1
        while candidate.exists():
            candidate = Path(f"{self.scene.name}-{n}.toml")
            n += 1
        return candidate.resolve()

    def save(self) -> Path | None:
        """Ctrl+S: write the GUI's edits into the scene file (comments and formatting kept)."""
        edited = self.edited_scene()
        target = self.save_target()
        try:
            written = save_scene(edited, target, base=self._file_scene)
        except ShaderlabError as exc:
            self.log.add("error", f"not saved: {exc}")
            return None
        changed = len(scene_edits(edited, self._file_scene))
        self._saved_text = written.read_text(encoding="utf-8-sig")
        self.scene.camera = edited.camera  # Home now returns to the saved camera
        self.camera.home = edited.camera
        self._file_scene = copy.deepcopy(edited)
        if written != self.scene.path:  # a built-in scene saved as a new file: that file is the scene now
            self.scene.path = written
            self._load_scene = lambda: load_scene(written)
            self._watch_program_files()
        self._quit_armed = False
        self.state.notice = None
        self.log.add("info", f"saved {changed} edit(s) to {written}")
        return written

    def open_in_editor(self, file: str, line: int) -> None:
        """A click on a Log message: open its file at its line in the user's editor."""
        from shaderlab.app import _editor
        from shaderlab.app._layout import config_dir

        config = config_dir() / _editor.CONFIG_NAME
        setting, problem = _editor.read_editor_setting(config)
        if problem is not None:
            self.log.add("error", problem)
        command = _editor.editor_command(file, line, os.environ, setting)
        if command is None:
            self.log.add("info", f"no editor to open {file}:{line} in: set $VISUAL or $EDITOR, or put "
                                 f"editor = \"code -g {{file}}:{{line}}\" in {config}")
            return
        failure = _editor.open_in_editor(command)
        if failure is not None:
            self.log.add("error", failure)
        else:
            self.log.add("info", f"opened {file}:{line} in {command[0]}")

    def _confirm_close(self) -> bool:
        """The window's close button with unsaved edits: asked like Esc (a second close quits)."""
        if self._closing:
            return True
        self.window.cancel_close()
        self.request_quit()
        return self._closing

    def request_quit(self) -> None:
        """Esc: quit; with unsaved edits, only at the second Esc."""
        edits = self.unsaved_edits()
        if edits and not self._quit_armed:
            self._quit_armed = True
            self.state.notice = "unsaved edits: Ctrl+S saves them, Esc again quits without saving"
            names = sorted({k[1] if k[0] == "node" else k[0] for k in edits})
            self.log.add("warning", f"unsaved edits ({', '.join(names)}): Ctrl+S saves them to "
                                    f"{self.save_target()}; press Esc again to quit without saving")
            return
        self._closing = True
        self.window.close()

    def light_in_view(self) -> tuple[float, float] | None:
        """Where the light is drawn, in window coordinates; None when it is behind the camera."""
        cam = self.camera.camera()
        pos, size = self.layout.view
        clip = cam.world_to_clip(size.x / max(size.y, 1.0)) @ np.array([*self.scene.light.position, 1.0])
        if clip[3] <= 1e-9:
            return None
        ndc = clip[:3] / clip[3]
        vp = imgui.get_main_viewport()
        return (float(pos.x - vp.pos.x + (ndc[0] * 0.5 + 0.5) * size.x),
                float(pos.y - vp.pos.y + (0.5 - ndc[1] * 0.5) * size.y))

    def _near_light(self, cursor: tuple[float, float]) -> bool:
        at = self.light_in_view()
        return at is not None and (at[0] - cursor[0]) ** 2 + (at[1] - cursor[1]) ** 2 <= 12.0 ** 2

    def _move_light(self, delta: tuple[float, float]) -> None:
        """Move the light in the plane facing the camera through it, following the cursor."""
        cam = self.camera
        light = np.asarray(self.scene.light.position, dtype=np.float64)
        depth = float(np.dot(light - cam.position, cam.forward))
        if depth <= 1e-6:
            return
        height = max(self.layout.view[1].y, 1.0)
        per_pixel = 2.0 * depth * float(np.tan(np.radians(cam.home.fov_y) / 2.0)) / height
        moved = light + (delta[0] * cam.right - delta[1] * cam.view_up) * per_pixel
        self.scene.light.position = (float(moved[0]), float(moved[1]), float(moved[2]))

    def _move_input(self, scroll: float) -> MoveInput:
        io = imgui.get_io()
        win = self.window
        look = (0.0, 0.0)
        if win.mouse_down(0):
            pos = win.cursor()
            if self._drag_from is None:
                # A drag that starts over a panel (or a splitter) belongs to ImGui for its whole length.
                in_view = self.layout.in_view(*pos) and not io.want_capture_mouse
                self._drag_from = pos if in_view else (float("nan"), 0.0)
                # A drag that starts on the light marker moves the light, not the camera.
                self._dragging_light = in_view and self.state.light_marker and self._near_light(pos)
            elif self._drag_from[0] == self._drag_from[0]:  # not NaN
                delta = (pos[0] - self._drag_from[0], pos[1] - self._drag_from[1])
                if self._dragging_light:
                    self._move_light(delta)
                else:
                    look = delta
                self._drag_from = pos
        else:
            self._drag_from = None
        wheel = scroll if self.layout.in_view(*win.cursor()) and not io.want_capture_mouse else 0.0
        move = MoveInput(look=look, wheel=wheel)
        if not io.want_capture_keyboard:
            def axis(plus: int, minus: int) -> float:
                return float(win.key_down(plus)) - float(win.key_down(minus))

            ctrl = win.key_down(glfw.KEY_LEFT_CONTROL) or win.key_down(glfw.KEY_RIGHT_CONTROL)
            # Ctrl+S saves: with Ctrl held, S does not also move the camera back.
            move.forward = float(win.key_down(glfw.KEY_W)) - float(win.key_down(glfw.KEY_S) and not ctrl)
            move.right = axis(glfw.KEY_D, glfw.KEY_A)
            move.up = axis(glfw.KEY_E, glfw.KEY_Q)
            move.slow = win.key_down(glfw.KEY_LEFT_SHIFT) or win.key_down(glfw.KEY_RIGHT_SHIFT)
            move.fast = ctrl  # as in the course: Shift slow, Ctrl fast
        return move

    # -- frames -------------------------------------------------------------------------------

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
                self.log.add("error", message)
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
                self.log.add("error", message)
            self._draw_error = message

    def _draw_panels(self) -> None:
        """The panels, and should one fail, ImGui's windows closed again and the failure logged
        once, so the frame still ends and the 3D view keeps drawing."""
        from shaderlab.app import _panels

        saved = imgui.internal.ErrorRecoveryState()
        imgui.internal.error_recovery_store_state(saved)
        try:
            _panels.draw(self)
        except Exception as exc:
            io = imgui.get_io()
            asserting = io.config_error_recovery_enable_assert
            io.config_error_recovery_enable_assert = False  # what is left open is expected now
            try:
                imgui.internal.error_recovery_try_to_recover_state(saved)
            finally:
                io.config_error_recovery_enable_assert = asserting
            message = f"{type(exc).__name__}: {exc}"
            if message != self._panel_error:
                self.log.add("error", f"a panel failed to draw (a bug in shaderlab; the rest keeps working): "
                                      f"{message}\n{traceback.format_exc().rstrip()}")
            self._panel_error = message
        else:
            self._panel_error = None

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
            self.log.add("error", f"cannot save screenshot: {exc}")
            return None
        self.log.add("info", f"screenshot saved: {path.resolve()}")
        return path

    def frame(self) -> bool:
        """One frame; False when the window is minimized (nothing drawn)."""
        start = time.perf_counter()
        events = self.window.take_events()
        self._reload_changed_files()
        size = self.window.framebuffer_size
        if size[0] == 0 or size[1] == 0:
            return False
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        imgui.new_frame()
        self._handle_keys(events.keys_pressed)
        # Movement follows the true time between frames (vsync waits included); the controller
        # caps one step at MAX_STEP, so a stall of seconds does not fling the camera.
        dt = start - self._last_frame if self._last_frame is not None else 1.0 / 60.0
        self._last_frame = start
        self.view = self.layout.frame(self.state.show_gui)
        self.camera.update(dt, self._move_input(events.scroll))
        self.clock.tick(time.monotonic())
        self._track_mouse()
        target = self.draw_scene(self.view.size)
        if self._screenshot_requested:
            self._screenshot_requested = False
            self.save_screenshot()
        self._inspect_and_overlay(target)  # after the screenshot: F12 stays a headless render
        self._draw_panels()
        imgui.render()
        self.presenter.present(target.color, size, (self.view.x, self.view.y),  # type: ignore[arg-type]
                               self.scene.render.background)
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        if self.capture_window:
            self.capture_window = False
            self.window_image = self._read_window(size)
        self.window.swap()
        elapsed = (time.perf_counter() - start) * 1000.0
        self.state.frame_ms = elapsed if not self.state.frame_ms else 0.9 * self.state.frame_ms + 0.1 * elapsed
        return True

    def run(self, *, max_frames: int | None = None, on_frame: Callable[[Viewer, int], None] | None = None) -> int:
        """The main loop until Esc or the window closes; returns the exit status (0)."""
        frames = 0
        try:
            while not self.window.should_close() or not self._confirm_close():
                self.window.poll()
                if not self.frame():
                    self.window.poll(0.05)  # minimized: idle, but keep watching files
                    continue
                frames += 1
                if on_frame is not None:
                    on_frame(self, frames)
                if max_frames is not None and frames >= max_frames:
                    break
        finally:
            self.close()
        return 0

    def close(self) -> None:
        self.watcher.stop()
        if self._imgui_ready:
            imgui.backends.opengl3_shutdown()
            imgui.backends.glfw_shutdown()
            imgui.destroy_context()
            self._imgui_ready = False
        if self._target is not None:
            self._target.release()
            self._target = None
        self.renderer.release()
        self.presenter.release()
        self.overlays.lines.release()
        self.window.destroy()


def _builtin_scenes_dir() -> Path | None:
    from shaderlab.scene import builtin_scene_path

    names = builtin_scenes()
    path = builtin_scene_path(names[0]) if names else None
    return path.parent if path is not None else None


def _read_text(path: Path) -> str | None:
    try:
        return path.read_bytes().decode("utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return None


def _program_files(prog: Program) -> set[Path]:
    """Both main files and every file they include, as the last compile read them."""
    return {Path(f).resolve() for f in (prog.source_files or prog.files)}
