"""The viewer's docked layout: a side column (Scene, Uniforms), the Log along the bottom with the
Time and Stats panels at its right, and the 3D view in what is left, so no panel ever covers it.

ImGui's docking splits the window; the splitters between the nodes resize them, and a panel's tab
can be dragged elsewhere. The layout is kept per user in the platform's config folder
(``platformdirs``: ``~/.config/shaderlab/layout.ini`` on Linux), never in the project folder.
The 3D view is the dock space's central node; the viewer renders at exactly its size.

Each frame the panels are fitted to what they hold (:meth:`Layout.frame`, before the dock space is
laid out, from the sizes ImGui measured the frame before): the Scene panel gets the height its
controls need and the Uniforms panel the rest of the column (:func:`share`), the Time panel its
height over Stats, and the Time column a fixed width beside the Log. The side column's width and
the Log's height are the user's (a splitter drag, the layout file), except that in a small window
they shrink, down to :data:`MIN_SIDE` and :data:`MIN_BOTTOM`, before the view gets smaller than
:data:`MIN_VIEW`. Panels the user docked elsewhere are left as they are.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import platformdirs
from imgui_bundle import ImVec2, imgui

from shaderlab import _log

__all__ = ["DOCKED_PANELS", "MIN_GUI_SIZE", "MIN_VIEW", "Layout", "ViewRect", "config_dir", "initial_window_size",
           "share", "view_region"]

log = _log.get(__name__)

DOCKED_PANELS = ("Scene", "Uniforms", "Stats", "Time", "Log")
# Room the panels take around the 3D view when the window opens (ImGui units = window pixels at
# scale 1): the window is the scene's render size plus this, so the view starts at that size.
SIDE_COLUMN = 340.0
LOG_HEIGHT = 200.0
# Below this window size (in ImGui's units) the panels are not drawn and the view takes the
# window: dock nodes squeezed to a few pixels would lose their sizes for good.
MIN_GUI_SIZE = (300.0, 200.0)
# The 3D view keeps at least this size while the panels around it can still shrink (to MIN_SIDE
# wide and MIN_BOTTOM high); the Time column beside the Log is TIME_WIDTH wide, less in a narrow
# window, where the Log keeps at least LOG_MIN_WIDTH.
MIN_VIEW = (320.0, 240.0)
MIN_SIDE = 220.0
MIN_BOTTOM = 120.0
TIME_WIDTH = 300.0
LOG_MIN_WIDTH = 260.0
# The Uniforms panel keeps this much of a column too short for both panels (a title and ~3 rows).
UNIFORMS_MIN = 110.0
# Named for the layout it builds: a layout file with the older one (Time and Stats in the column)
# is not reused, so the new layout shows once and is kept from then on.
_DOCKSPACE = "shaderlab-dockspace-2"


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
        # The side column's width and the Log's height as the user left them (by node id), and what
        # this last set, so a splitter drag (a size this did not set) becomes the new wish.
        self._wanted: dict[int, tuple[float, int]] = {}  # the size, and the room when it was chosen
        self._set: dict[int, float] = {}
        self._built = False  # this session laid the panels out afresh (no layout file of ours)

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
            self._fit(vp)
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
        self._built = True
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
        bottom_width = max(width - SIDE_COLUMN - sep, 1.0)
        clock_column, log_node = split(bottom, imgui.Dir.right, min(0.5, (TIME_WIDTH - sep) / bottom_width))
        clock, stats = split(clock_column, imgui.Dir.up, 0.6)
        scene, uniforms = split(side, imgui.Dir.up, 0.7)
        for name, where in (("Scene", scene), ("Uniforms", uniforms), ("Stats", stats), ("Time", clock),
                            ("Log", log_node)):
            internal.dock_builder_dock_window(name, where)
        internal.dock_builder_finish(self.dock_id)


    def _fit(self, vp: imgui.Viewport) -> None:
        """Size the dock nodes for this frame (see the module docstring). Each step applies only
        where the panels sit as :meth:`_build` put them."""
        style = imgui.get_style()
        sep = style.docking_separator_size
        panels = {name: imgui.internal.find_window_by_name(name) for name in DOCKED_PANELS}
        nodes = {name: w.dock_node for name, w in panels.items() if w is not None and w.dock_node is not None}
        scene, uniforms, clock, stats, log_ = (nodes.get(n) for n in ("Scene", "Uniforms", "Time", "Stats", "Log"))
        central = imgui.internal.dock_builder_get_central_node(self.dock_id)
        rest = central.parent_node if central is not None else None
        if scene is not None and uniforms is not None and _siblings(scene, uniforms, 1):
            side = scene.parent_node
            if rest is not None and side.parent_node is not None and side.parent_node.id_ == self.dock_id:
                self._keep(side, 0, vp.work_size.x - sep - MIN_VIEW[0], MIN_SIDE)
            heights = share(side.size.y - sep, _need(panels["Scene"], style), _need(panels["Uniforms"], style),
                            UNIFORMS_MIN)
            _set_size(scene, 1, heights[0])
            _set_size(uniforms, 1, heights[1])
        if clock is not None and stats is not None and _siblings(clock, stats, 1):
            column = clock.parent_node
            heights = share(column.size.y - sep, _need(panels["Time"], style), _need(panels["Stats"], style), 0.0)
            _set_size(clock, 1, heights[0])
            _set_size(stats, 1, heights[1])
            if log_ is not None and _siblings(column, log_, 0):
                bottom = column.parent_node
                if rest is not None and bottom.parent_node is not None and bottom.parent_node.id_ == rest.id_:
                    self._keep(bottom, 1, rest.size.y - sep - MIN_VIEW[1], MIN_BOTTOM)
                across = bottom.size.x - sep
                time_width = max(min(TIME_WIDTH, across - LOG_MIN_WIDTH), min(TIME_WIDTH, across * 0.5))
                _set_size(column, 0, time_width)
                _set_size(log_, 0, across - time_width)

    def _keep(self, node: imgui.internal.DockNode, axis: int, room: float, floor: float) -> None:
        """Give ``node`` the size the user wants along ``axis``; in a window of another size than
        the one it was chosen in, no more than ``room`` (what leaves the view its minimum) and no
        less than ``floor``. (A splitter dragged in this window is the user's choice: kept.)"""
        now = node.size_ref[axis]
        window = round(room)
        if node.id_ not in self._wanted:
            # Read from the layout file: the user's, kept at this size; as first built: fitted.
            self._wanted[node.id_] = (now, -1 if self._built else window)
        elif abs(now - self._set[node.id_]) > 0.5:  # a splitter drag
            self._wanted[node.id_] = (now, window)
        wanted, chosen_in = self._wanted[node.id_]
        size = wanted if window == chosen_in else max(floor, min(wanted, room))
        _set_size(node, axis, size)
        self._set[node.id_] = size


def share(total: float, first: float, second: float, second_min: float) -> tuple[float, float]:
    """Split ``total`` between two stacked panels that need ``first`` and ``second``: the first gets
    what it needs and the second the rest; in too little room the second keeps ``second_min`` (or
    what it needs, if less) and the first gets what is left. Both are at least 1."""
    total = max(total, 2.0)
    keep = min(second, second_min)
    top = min(first, total - keep) if first + keep > total else first
    top = max(1.0, min(top, total - 1.0))
    return top, total - top


def _need(window: imgui.internal.Window | None, style: imgui.Style) -> float:
    """The height ``window`` needs to show everything it drew last frame without scrolling."""
    if window is None:
        return 0.0
    top = window.inner_rect.min.y - window.pos.y  # the tab bar (or title bar)
    return top + window.content_size_ideal.y + 2.0 * style.window_padding.y


def _siblings(a: imgui.internal.DockNode, b: imgui.internal.DockNode, axis: int) -> bool:
    """Whether ``a`` and ``b`` are the two halves of one node split along ``axis`` (0: x, 1: y)."""
    pa, pb = a.parent_node, b.parent_node
    return pa is not None and pb is not None and pa.id_ == pb.id_ and int(pa.split_axis) == axis


def _set_size(node: imgui.internal.DockNode, axis: int, size: float) -> None:
    # ImGui shares a split node's room between its two children by the ratio of their SizeRef.
    ref = node.size_ref
    node.size_ref = ImVec2(size, ref.y) if axis == 0 else ImVec2(ref.x, size)


def view_region(pos: tuple[float, float], size: tuple[float, float], scale: tuple[float, float]) -> ViewRect:
    """The view's region in framebuffer pixels from its place and size in window coordinates:
    on a Retina display (``scale`` 2) the renderer draws twice as many pixels each way."""
    sx, sy = scale[0] or 1.0, scale[1] or 1.0
    return ViewRect(round(pos[0] * sx), round(pos[1] * sy), max(1, round(size[0] * sx)), max(1, round(size[1] * sy)))
