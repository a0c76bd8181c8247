"""The ImGui panels: Scene, Uniforms, Log, Stats, the key help and the error banner.

Each panel reads and edits the viewer's scene and state directly; the renderer notices edits by
value on the next frame. Only this module calls ImGui widgets.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from imgui_bundle import ImVec2, ImVec4, imgui

from shaderlab.app._log import line_severity
from shaderlab.app._uniform_widgets import initial_value, slider_range
from shaderlab.app._viewer import POLYGON_MODES
from shaderlab.errors import ShaderlabError
from shaderlab.scene import Node

if TYPE_CHECKING:
    from shaderlab.app._viewer import Viewer

__all__ = ["HELP", "draw"]

HELP = (
    ("drag (left mouse)", "look around (fly) or orbit the target (orbit mode)"),
    ("W / S, A / D, Q / E", "forward / back, left / right, down / up"),
    ("Shift, Ctrl", "move x4, x0.25"),
    ("mouse wheel", "zoom (orbit) or step forward (fly)"),
    ("O", "switch between fly and orbit camera"),
    ("Home", "back to the scene's camera"),
    ("R", "reload every program"),
    ("F1", "this help"),
    ("F2", "hide or show the GUI"),
    ("F3", "hide or show the Log"),
    ("F11", "fullscreen"),
    ("F12", "save the 3D view as a PNG under shaderlab-out/"),
    ("Esc", "quit"),
)
_COLOURS = {
    "error": ImVec4(1.0, 0.35, 0.3, 1.0),
    "warning": ImVec4(1.0, 0.8, 0.3, 1.0),
    "info": ImVec4(0.75, 0.85, 1.0, 1.0),
    None: ImVec4(0.7, 0.7, 0.7, 1.0),
}
_CULLS = ("back", "none", "front")
_FIRST = imgui.Cond_.first_use_ever


def draw(viewer: Viewer) -> None:
    _banner(viewer)
    if viewer.state.show_help:
        _help(viewer)
    if not viewer.state.show_gui:
        return
    _scene_panel(viewer)
    _uniforms_panel(viewer)
    _stats_panel(viewer)
    if viewer.state.show_log:
        _log_panel(viewer)


def _banner(viewer: Viewer) -> None:
    text = viewer.banner()
    if text is None:
        return
    vp = imgui.get_main_viewport()
    imgui.set_next_window_pos(ImVec2(vp.work_pos.x + vp.work_size.x * 0.5, vp.work_pos.y + 8), 0, ImVec2(0.5, 0.0))
    imgui.push_style_color(imgui.Col_.window_bg, ImVec4(0.7, 0.05, 0.05, 0.92))
    flags = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.always_auto_resize
             | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_nav | imgui.WindowFlags_.no_move)
    imgui.begin("##error banner", None, flags)
    if viewer.state.scene_error is not None:
        imgui.text(f"scene file not loaded, last good scene still showing - {text}")
    else:
        imgui.text(f"compile failed, last good program still drawing - {text}")
    imgui.end()
    imgui.pop_style_color()


def _help(viewer: Viewer) -> None:
    imgui.set_next_window_pos(ImVec2(360, 60), _FIRST)
    opened, keep = imgui.begin("Keys (F1)", True, imgui.WindowFlags_.always_auto_resize)
    if opened:
        for key, what in HELP:
            imgui.text_colored(_COLOURS["info"], f"{key:<22}")
            imgui.same_line()
            imgui.text(what)
    imgui.end()
    if keep is False:
        viewer.state.show_help = False


def _scene_panel(viewer: Viewer) -> None:
    scene, state = viewer.scene, viewer.state
    imgui.set_next_window_pos(ImVec2(10, 40), _FIRST)  # below the error banner's place
    imgui.set_next_window_size(ImVec2(340, 440), _FIRST)
    if imgui.begin("Scene")[0]:
        nodes = scene.all_nodes()
        names = [n.name for n in nodes]
        if names:
            current = names.index(state.selected) if state.selected in names else 0
            changed, current = imgui.combo("node", current, names)
            state.selected = names[current]
            _node_controls(viewer, nodes[current])
        imgui.separator()
        changed, light = imgui.drag_float3("light", list(scene.light.position), 0.05)
        if changed:
            scene.light.position = (light[0], light[1], light[2])
        changed, bg = imgui.color_edit3("background", list(scene.render.background))
        if changed:
            scene.render.background = (bg[0], bg[1], bg[2])
        mode = POLYGON_MODES.index(state.polygon_mode)
        changed, mode = imgui.combo("polygons", mode, list(POLYGON_MODES))
        state.polygon_mode = POLYGON_MODES[mode]
        orbit = viewer.camera.orbit
        changed, orbit = imgui.checkbox("orbit camera (O)", orbit)
        viewer.camera.orbit = orbit
        if imgui.button("reset camera (Home)"):
            viewer.camera.reset()
        imgui.same_line()
        if imgui.button("reload (R)"):
            viewer.reload()
    imgui.end()


def _node_controls(viewer: Viewer, node: Node) -> None:
    programs = sorted(viewer.renderer.program_specs())
    current = programs.index(node.program) if node.program in programs else 0
    changed, current = imgui.combo("program", current, programs)
    if changed and programs[current] != node.program:
        try:
            prog = viewer.renderer.program(programs[current])
        except ShaderlabError as exc:
            viewer.log.add("error", str(exc))
        else:
            node.program = programs[current]
            viewer._log_compile(node.program, prog, None)
            viewer._watch_program_files()
    _, node.visible = imgui.checkbox("visible", node.visible)
    cull = _CULLS.index(node.cull)
    changed, cull = imgui.combo("cull", cull, list(_CULLS))
    node.cull = _CULLS[cull]  # type: ignore[assignment]
    m = node.material
    for field in ("ambient", "diffuse", "specular", "emissive"):
        changed, colour = imgui.color_edit3(field, list(getattr(m, field)))
        if changed:
            setattr(m, field, (colour[0], colour[1], colour[2]))
    changed, shininess = imgui.slider_float("shininess", float(m.shininess), 1.0, 1000.0, "%.1f",
                                            imgui.SliderFlags_.logarithmic)
    if changed:
        m.shininess = max(1.0, shininess)
    current_prog = viewer.renderer.programs.get(node.program)
    if current_prog is not None and "use_normal_mapping" in current_prog.uniforms:
        on = bool(node.uniforms.get("use_normal_mapping", True))
        changed, on = imgui.checkbox("use_normal_mapping", on)
        if changed:
            node.uniforms["use_normal_mapping"] = on
    for sampler, texture in sorted(node.textures.items()):
        imgui.text_colored(_COLOURS[None], f"{sampler}: {texture}")


def _uniforms_panel(viewer: Viewer) -> None:
    imgui.set_next_window_pos(ImVec2(10, 490), _FIRST)  # under the Scene panel
    imgui.set_next_window_size(ImVec2(340, 260), _FIRST)
    if imgui.begin("Uniforms")[0]:
        node = viewer.scene.find_node(viewer.state.selected or "")
        prog = viewer.renderer.programs.get(node.program) if node is not None else None
        if node is None or prog is None:
            imgui.text("no node selected")
        else:
            imgui.text_colored(_COLOURS["info"], f"{node.name}: program '{node.program}'")
            uniforms = {n: (u.type_name.split("[")[0], u.array_length) for n, u in prog.uniforms.items()}
            specs = viewer.widgets.specs(uniforms)
            if not specs:
                imgui.text("the renderer sets every uniform of this program")
            for name, spec in specs:
                _uniform_widget(viewer, node, prog, name, spec)
    imgui.end()


def _uniform_widget(viewer: Viewer, node: Node, prog: Any, name: str, spec: Any) -> None:
    info = prog.uniforms[name]
    if spec.kind == "sampler":
        bound = node.textures.get(name)
        imgui.text(f"{name} ({spec.type_name}): {bound or 'nothing bound'}")
        return
    if spec.kind in ("matrix", "readonly"):
        try:
            value = info.member.value
        except Exception:  # some drivers' arrays cannot be read back
            value = "?"
        imgui.text_colored(_COLOURS[None], f"{name} ({spec.type_name}) = {value}")
        return
    current: Any = node.uniforms.get(name)
    if current is None:
        current = initial_value(spec, info.member.value)
    changed, value = False, current
    if spec.kind == "slider_float":
        lo, hi = slider_range(spec.kind, float(current))
        changed, value = imgui.slider_float(name, float(current), lo, hi)
    elif spec.kind == "slider_int":
        lo, hi = slider_range(spec.kind, float(current))
        changed, value = imgui.slider_int(name, int(current), int(lo), int(hi))
    elif spec.kind == "checkbox":
        changed, value = imgui.checkbox(name, bool(current))
    elif spec.kind == "colour":
        edit = imgui.color_edit3 if spec.components == 3 else imgui.color_edit4
        changed, value = edit(name, [float(v) for v in current])
    elif spec.kind == "drag_float":
        drag = {2: imgui.drag_float2, 3: imgui.drag_float3, 4: imgui.drag_float4}[spec.components]
        changed, value = drag(name, [float(v) for v in current], 0.01)
    elif spec.kind == "drag_int":
        drag_i = {2: imgui.drag_int2, 3: imgui.drag_int3, 4: imgui.drag_int4}[spec.components]
        changed, value = drag_i(name, [int(v) for v in current])
    if changed:
        viewer.widgets.set(node, name, spec, value)


def _stats_panel(viewer: Viewer) -> None:
    vp = imgui.get_main_viewport()
    imgui.set_next_window_pos(ImVec2(vp.work_pos.x + vp.work_size.x - 10, 40), _FIRST, ImVec2(1.0, 0.0))
    flags = imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_focus_on_appearing
    if imgui.begin("Stats", None, flags)[0]:
        ms = viewer.state.frame_ms
        imgui.text(f"frame: {ms:.2f} ms ({1000.0 / ms if ms else 0.0:.0f} FPS)")
        imgui.text(f"draw calls: {viewer.state.stats.draw_calls}")
        imgui.text(f"triangles: {viewer.state.stats.triangles}")
        size = viewer.window.framebuffer_size
        imgui.text(f"framebuffer: {size[0]} x {size[1]}")
    imgui.end()


def _log_panel(viewer: Viewer) -> None:
    state = viewer.state
    vp = imgui.get_main_viewport()
    imgui.set_next_window_pos(ImVec2(360, vp.work_size.y - 230), _FIRST)
    imgui.set_next_window_size(ImVec2(max(300.0, vp.work_size.x - 370), 220), _FIRST)
    opened, keep = imgui.begin("Log", True)
    if opened:
        imgui.set_next_item_width(180)
        _, state.log_filter = imgui.input_text_with_hint("##filter", "filter", state.log_filter)
        for severity in ("error", "warning", "info"):
            imgui.same_line()
            _, state.log_severities[severity] = imgui.checkbox(severity, state.log_severities[severity])
        entries = viewer.log.visible(state.log_filter, [s for s, on in state.log_severities.items() if on])
        imgui.same_line()
        if imgui.button("copy"):
            imgui.set_clipboard_text(viewer.log.as_text(entries))
        imgui.same_line()
        if imgui.button("clear"):
            viewer.log.clear()
            entries = []
        imgui.begin_child("##log lines", ImVec2(0, 0), imgui.ChildFlags_.borders, imgui.WindowFlags_.horizontal_scrollbar)
        for entry in entries:
            for line in entry.text.split("\n"):
                imgui.text_colored(_COLOURS.get(line_severity(line), _COLOURS[None]), line)
        if len(viewer.log.entries) != state.log_seen:  # new messages: follow them
            state.log_seen = len(viewer.log.entries)
            imgui.set_scroll_here_y(1.0)
        imgui.end_child()
    imgui.end()
    if keep is False:
        state.show_log = False
