"""The viewer's docked layout: a side column (Scene, Uniforms, Time, Stats), the Log along the bottom,
and the 3D view in what is left, so no panel ever covers it.

ImGui's docking splits the window; the splitters between the nodes resize them, and a panel's tab
can be dragged elsewhere. The layout is kept per user in the platform's config folder
(``platformdirs``: ``~/.config/shaderlab/layout.ini`` on Linux), never in the project folder.
The 3D view is the dock space's central node; the viewer renders at exactly its size.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import platformdirs
from imgui_bundle import ImVec2, imgui

__all__ = ["DOCKED_PANELS", "MIN_GUI_SIZE", "Layout", "ViewRect", "config_dir", "initial_window_size", "view_region"]

log = logging.getLogger(__name__)

DOCKED_PANELS = ("Scene", "Uniforms", "Stats", "Time", "Log")
# Room the panels take around the 3D view when the window opens (ImGui units = window pixels at
# scale 1): the window is the scene's render size plus this, so the view starts at that size.
SIDE_COLUMN = 340.0
LOG_HEIGHT = 200.0
# Below this window size (in ImGui's units) the panels are not drawn and the view takes the
# window: dock nodes squeezed to a few pixels would lose their sizes for good.
MIN_GUI_SIZE = (300.0, 200.0)
_DOCKSPACE = "shaderlab-dockspace"


def config_dir() -> Path:
    """The per-user config folder (``$XDG_CONFIG_HOME/shaderlab`` on Linux)."""
    return Path(platformdirs.user_config_dir("shaderlab", appauthor=False))


def initial_window_size(view: tuple[int, int]) -> tuple[int, int]:
    """The window size that leaves a 3D view of ``view`` pixels beside the panels."""
    return int(view[0] + SIDE_COLUMN), int(view[1] + LOG_HEIGHT)


@dataclass(frozen=True)
class ViewRect:
    """The 3D view's region of the window in framebuffer pixels, origin at the top left."""

    x: int
    y: int
    width: int
    height: int

    @property
    def size(self) -> tuple[int, int]:
        return self.width, self.height

    def pixel(self, cursor: tuple[float, float], scale: tuple[float, float]) -> tuple[float, float]:
        """A point in window coordinates (glfw's cursor) as a pixel of this view, origin at its top
        left. ``scale`` is framebuffer pixels per window unit: 2 on a Retina display, where the
        framebuffer is twice the window's size; 1 elsewhere."""
        return cursor[0] * (scale[0] or 1.0) - self.x, cursor[1] * (scale[1] or 1.0) - self.y

    def contains(self, px: float, py: float) -> bool:
        return self.x <= px < self.x + self.width and self.y <= py < self.y + self.height


class Layout:
    """Sets up docking and the layout file, then each frame lays out the dock space."""

    def __init__(self) -> None:
        io = imgui.get_io()
        io.config_flags |= imgui.ConfigFlags_.docking_enable
        io.config_windows_move_from_title_bar_only = True  # a drag inside a panel never moves it
        self.ini_path: Path | None = config_dir() / "layout.ini"
        try:
            self.ini_path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            log.warning("cannot create %s (%s): the panel layout will not be kept", self.ini_path.parent, exc)
            self.ini_path = None
        io.set_ini_filename(str(self.ini_path) if self.ini_path is not None else None)
        self.dock_id = 0
        self.view = ImVec2(0, 0), ImVec2(0, 0)  # in ImGui units: position, size

    def gui_fits(self) -> bool:
        vp = imgui.get_main_viewport()
        return vp.work_size.x >= MIN_GUI_SIZE[0] and vp.work_size.y >= MIN_GUI_SIZE[1]

    def frame(self, show_gui: bool) -> ViewRect:
        """Lay out this frame (after ``imgui.new_frame``); returns where the 3D view goes."""
        vp = imgui.get_main_viewport()
        if not show_gui or not self.gui_fits():
            self.view = ImVec2(vp.work_pos.x, vp.work_pos.y), ImVec2(vp.work_size.x, vp.work_size.y)
        else:
            self.dock_id = imgui.get_id(_DOCKSPACE)
            node = imgui.internal.dock_builder_get_node(self.dock_id)
            if node is None or node.is_leaf_node():
                self._build(vp)
            flags = imgui.DockNodeFlags_.passthru_central_node | imgui.DockNodeFlags_.no_docking_over_central_node
            imgui.dock_space_over_viewport(self.dock_id, vp, flags)
            central = imgui.internal.dock_builder_get_central_node(self.dock_id)
            self.view = ImVec2(central.pos.x, central.pos.y), ImVec2(central.size.x, central.size.y)
        return self.view_rect()

    def in_view(self, x: float, y: float) -> bool:
        """Whether a point in window coordinates (glfw's cursor) lies in the 3D view."""
        vp = imgui.get_main_viewport()
        pos, size = self.view
        x, y = x + vp.pos.x, y + vp.pos.y
        return bool(pos.x <= x < pos.x + size.x and pos.y <= y < pos.y + size.y)

    def view_rect(self) -> ViewRect:
        io = imgui.get_io()
        vp = imgui.get_main_viewport()
        pos, size = self.view
        return view_region((pos.x - vp.pos.x, pos.y - vp.pos.y), (size.x, size.y),
                           (io.display_framebuffer_scale.x, io.display_framebuffer_scale.y))

    def _build(self, vp: imgui.Viewport) -> None:
        """The first layout (no layout file yet, or one without ours): panels at fixed sizes, so
        the view starts at the scene's render size when the window was opened for it."""
        internal = imgui.internal
        internal.dock_builder_remove_node(self.dock_id)
        internal.dock_builder_add_node(self.dock_id, internal.DockNodeFlagsPrivate_.dock_space)
        internal.dock_builder_set_node_size(self.dock_id, vp.work_size)
        width, height = max(vp.work_size.x, 1.0), max(vp.work_size.y, 1.0)
        def split(node: int, direction: imgui.Dir, ratio: float) -> tuple[int, int]:
            result = internal.dock_builder_split_node(node, direction, ratio)
            return result.id_at_dir, result.id_at_opposite_dir

        # The splitter between two nodes takes its width from both: ratios of what is left after it,
        # so the view gets exactly the window less the column and the Log.
        sep = imgui.get_style().docking_separator_size
        side, rest = split(self.dock_id, imgui.Dir.left, min(0.6, (SIDE_COLUMN - sep) / max(width - sep, 1.0)))
        bottom, _view = split(rest, imgui.Dir.down, min(0.5, (LOG_HEIGHT - sep) / max(height - sep, 1.0)))
        lower, column = split(side, imgui.Dir.down, 0.3)
        clock, stats = split(lower, imgui.Dir.up, 0.55)
        scene, uniforms = split(column, imgui.Dir.up, 0.55)
        for name, where in (("Scene", scene), ("Uniforms", uniforms), ("Stats", stats), ("Time", clock),
                            ("Log", bottom)):
            internal.dock_builder_dock_window(name, where)
        internal.dock_builder_finish(self.dock_id)


def view_region(pos: tuple[float, float], size: tuple[float, float], scale: tuple[float, float]) -> ViewRect:
    """The view's region in framebuffer pixels from its place and size in window coordinates:
    on a Retina display (``scale`` 2) the renderer draws twice as many pixels each way."""
    sx, sy = scale[0] or 1.0, scale[1] or 1.0
    return ViewRect(round(pos[0] * sx), round(pos[1] * sy), max(1, round(size[0] * sx)), max(1, round(size[1] * sy)))
