"""The viewer's layout and its small manners (issue 19): every control in sight at the sizes people
use, the view kept at a minimum size while the panels shrink, the light marker grabbed where the
button went down, the inspector's tooltip off the help, a banner that opens its error, float
uniforms that go past 1, a hint for a hidden Log, a time slider that keeps its scale, and a
truncate-then-write save that never shows as an empty file.

Each test is one viewer process under Xvfb, driven by real pointer and key events from xdotool
(the script and its helpers are test_viewer_workspace's); waits are on conditions, never sleeps.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from test_viewer_workspace import _overlaps, _run

pytestmark = pytest.mark.gpu

# What the panels draw for the builtin default scene, each of which must be in sight.
CONTROLS = {
    "Scene": ["save", "node", "program", "visible", "cull", "material ambient", "material emissive",
              "material shininess", "use_normal_mapping", "light", "background", "polygons", "wireframe",
              "light marker", "basis", "inspector", "copy camera", "orbit", "reset camera", "reload"],
    "Time": ["time play", "time reset", "time speed", "time scrub"],
    "Log": ["log filter", "log error", "log warning", "log info", "log copy", "log clear"],
}
MIN_VIEW = (320, 240)

SIZES = r"""
viewer = open_viewer(builtin_scene_path("default"), size=(1366, 768))
frames(viewer, 2)
result = {}

def look(w, h):
    glfw.set_window_size(viewer.window.handle, w, h)
    until(viewer, lambda: viewer.window.framebuffer_size == (w, h), f"the window at {w} x {h}")
    frames(viewer, 4)  # the panels are fitted to what the frame before measured
    viewer.state.widget_rects.clear()
    viewer.state.widget_areas.clear()
    viewer.capture_window = True
    frames(viewer, 1)
    Image.fromarray(viewer.window_image).save(f"window-{w}x{h}.png")
    panels = {}
    for name in ("Scene", "Uniforms", "Time", "Stats", "Log"):
        win = imgui.internal.find_window_by_name(name)
        panels[name] = [win.pos.x, win.pos.y, win.pos.x + win.size.x, win.pos.y + win.size.y, win.scroll_max.y]
    return {"view": view_of(viewer), "panels": panels, "rects": dict(viewer.state.widget_rects),
            "areas": dict(viewer.state.widget_areas)}

for w, h in ((1600, 1000), (1366, 768), (900, 600)):
    result[f"{w}x{h}"] = look(w, h)
# Real clicks on two controls at the smallest size: they are there to be clicked.
rect = viewer.state.widget_rects["wireframe"]
click(viewer, rect[0] + 8, centre(rect)[1])
until(viewer, lambda: viewer.state.wire_overlay, "the wireframe checkbox")
rect = viewer.state.widget_rects["orbit"]
click(viewer, rect[0] + 8, centre(rect)[1])
until(viewer, lambda: viewer.camera.orbit, "the orbit checkbox")
# Smaller still: the panels give way first; then back to 1366 x 768, where they are as before.
result["640x440"] = look(640, 440)
result["again"] = look(1366, 768)
done(viewer, result)
"""


def _inside(rect, area) -> bool:
    return area[0] <= rect[0] and rect[2] <= area[2] and area[1] <= rect[1] and rect[3] <= area[3]


def test_every_control_is_in_sight_and_the_view_keeps_its_minimum(display, tmp_path):
    r = _run(display, SIZES, cwd=tmp_path, config=tmp_path / "config", timeout=300)
    for size in ("1600x1000", "1366x768", "900x600"):
        got = r[size]
        x, y, w, h = got["view"]
        view = [x, y, x + w, y + h]
        width, height = (int(v) for v in size.split("x"))
        assert w >= MIN_VIEW[0] and h >= MIN_VIEW[1], f"{size}: the view is {w} x {h}"
        for name, panel in got["panels"].items():
            assert not _overlaps(panel[:4], view), f"{size}: {name} {panel} covers the view {view}"
            assert panel[0] >= 0 and panel[1] >= 0 and panel[2] <= width and panel[3] <= height, f"{size}: {name} is cut off"
        for panel, names in CONTROLS.items():
            missing = [n for n in names if n not in got["rects"]]
            assert not missing, f"{size}: the {panel} panel drew no {missing}"
        # Each control lies inside the visible part of its panel, which needs no scrolling.
        for name, rect in got["rects"].items():
            area = got["areas"].get(name)
            if area is None:
                continue  # drawn over the view (the hints), not in a panel
            assert area[4] == 0, f"{size}: the panel holding {name!r} scrolls ({area[4]} px)"
            assert _inside(rect, area), f"{size}: {name!r} at {rect} is cut off by its panel {area[:4]}"
        assert got["panels"]["Scene"][4] == 0 and got["panels"]["Time"][4] == 0
    # The column gives the Scene panel what it needs: at 1600 x 1000 the Uniforms panel below it
    # starts where the Scene panel's controls end, not at a fixed share of the column.
    big = r["1600x1000"]
    assert big["panels"]["Uniforms"][1] - big["rects"]["reload"][3] < 40, big["panels"]
    # In a window too small for both, the panels shrink and the view keeps its minimum.
    small = r["640x440"]
    assert small["view"][2] >= MIN_VIEW[0] and small["view"][3] >= MIN_VIEW[1], small["view"]
    assert small["view"][0] < 340, "the side column did not give way"
    assert r["again"]["view"] == r["1366x768"]["view"], "the panels did not come back to their sizes"


SCENE = """name = "manners"
[render]
size = [960, 600]  # a view wide enough for the F1 help (about 810 x 290) and a tooltip beside it
[camera]
position = [0.0, 0.5, 6.0]
[light]
position = [0.8, 1.2, 2.0]
[programs.mine]
vertex = "mine.vert"
fragment = "mine.frag"
[[nodes]]
name = "ball"
shape = { type = "sphere", radius = 1.0 }
program = "mine"
uniforms = { strength = 0.5 }
"""
VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
FRAG = """#version 410
uniform float strength;
out vec4 frag_color;
void main() { frag_color = vec4(vec3(0.2 * strength), 1.0); }
"""
BROKEN = """#version 410
out vec4 frag_color;
void main() { frag_color = vec4(no_such_colour, 1.0); }
"""

MANNERS = r"""
os.environ["VISUAL"] = sys.argv[1]
viewer = open_viewer("scene.toml")
frames(viewer, 3)
result = {}
v = viewer.view

# The light marker lights up under the pointer, 15 px off its centre (inside the pick radius).
at = viewer.input.light_in_view()
move(viewer, round(at[0]) + 15, round(at[1]))
until(viewer, lambda: viewer.state.light_hover is not None, "the marker's highlight")
result["highlight"] = viewer.state.widget_rects["light highlight"]
result["marker"] = list(at)
# A quick drag from there: press and move in one go, before the viewer sees a frame.
yaw, light = viewer.camera.yaw, list(viewer.scene.light.position)
xdo(viewer, "mousemove", "--window", "WIN", round(at[0]) + 15, round(at[1]), "mousedown", 1,
    "mousemove", "--window", "WIN", round(at[0]) + 75, round(at[1]))
until(viewer, lambda: viewer.window.mouse_down(0), "the button down")
frames(viewer, 2)
xdo(viewer, "mouseup", 1)
until(viewer, lambda: not viewer.window.mouse_down(0), "the button up")
frames(viewer, 1)
result["drag"] = {"yaw": [yaw, viewer.camera.yaw], "light": [light, list(viewer.scene.light.position)],
                  "now": list(viewer.input.light_in_view())}

# The pixel inspector's tooltip beside the F1 help: inside the view, over none of it.
xdo(viewer, "key", "--window", "WIN", "F1")
until(viewer, lambda: viewer.state.show_help, "F1")
frames(viewer, 2)
help_window = imgui.internal.find_window_by_name("Keys (F1)")
keys = [help_window.pos.x, help_window.pos.y, help_window.pos.x + help_window.size.x,
        help_window.pos.y + help_window.size.y]
# Just above the help, where a tooltip below right of the pointer would cover it; the view's corners.
spots = [(keys[0] + 100, keys[1] - 10), (v.x + v.width - 10, v.y + v.height - 10), (v.x + 10, v.y + v.height - 10)]
tips = []
for sx, sy in spots:
    if not (v.x < sx < v.x + v.width and v.y < sy < v.y + v.height):
        continue
    viewer.state.widget_rects.pop("inspector tooltip", None)
    move(viewer, sx, sy)
    until(viewer, lambda: "inspector tooltip" in viewer.state.widget_rects, f"the tooltip at {sx}, {sy}")
    tips.append(viewer.state.widget_rects["inspector tooltip"])
result["help"], result["tips"] = keys, tips
xdo(viewer, "key", "--window", "WIN", "Escape")
until(viewer, lambda: not viewer.state.show_help, "Esc closing the help")

# The float uniform is a drag field: 200 px to the right takes 0.5 past 1.
rect = viewer.state.widget_rects["uniform strength"]
drag(viewer, (rect[0] + 30, centre(rect)[1]), (rect[0] + 230, centre(rect)[1]), steps=8)
result["strength"] = viewer.scene.find_node("ball").uniforms["strength"]

# The time slider keeps its scale: at 445 s it ends at 480 s; a click at its start seeks there,
# and the end stays; Reset starts it again.
viewer.clock.seek(445.0)
frames(viewer, 2)
result["range_445"] = viewer.state.time_range
rect = viewer.state.widget_rects["time scrub"]
click(viewer, rect[0] + 12, centre(rect)[1])
until(viewer, lambda: viewer.clock.time < 100.0, "the click on the time slider")
result["after_click"] = [viewer.clock.time, viewer.state.time_range]
rect = viewer.state.widget_rects["time reset"]
click(viewer, *centre(rect))
until(viewer, lambda: viewer.state.time_range == 60.0, "Reset")

# F3 hides the Log and the view says how to bring it back; F3 again shows it.
xdo(viewer, "key", "--window", "WIN", "F3")
until(viewer, lambda: "hint: Log hidden: F3 shows it" in viewer.state.widget_rects, "the hidden Log's hint")
result["log_hint"] = viewer.state.widget_rects["hint: Log hidden: F3 shows it"]
result["log_hint_view"] = view_of(viewer)
xdo(viewer, "key", "--window", "WIN", "F3")
until(viewer, lambda: viewer.state.show_log and "hint: Log hidden: F3 shows it" not in viewer.state.widget_rects,
      "the Log back")

# A broken save: the banner names it, and a click on the banner opens the file at the line.
Path("mine.frag").write_text(sys.argv[2])
until(viewer, lambda: "mine" in viewer.state.errors and "error banner" in viewer.state.widget_rects, "the banner")
frames(viewer, 2)
rect = viewer.state.widget_rects["error banner"]
yaw = viewer.camera.yaw
click(viewer, *centre(rect))
until(viewer, lambda: Path("editor-args.txt").exists() and Path("editor-args.txt").read_text().endswith("\n"),
      "the editor to start")
result["editor"] = Path("editor-args.txt").read_text().split("\n")[0]
result["banner_yaw"] = [yaw, viewer.camera.yaw]

# A save as truncate-then-write: the watcher holds the empty file, and reports the written one.
prog = viewer.renderer.programs["mine"]
generation, mark = prog.generation, len(viewer.log.entries)
with open("mine.frag", "w"):
    pass
until(viewer, lambda: Path("mine.frag").resolve() in viewer.watcher.held(), "the watcher to hold the empty file")
Path("mine.frag").write_text(sys.argv[3])
until(viewer, lambda: prog.generation != generation and "mine" not in viewer.state.errors, "the reload")
result["after_truncate"] = [e.text for e in viewer.log.entries[mark:]]
done(viewer, result)
"""


def test_marker_tooltip_banner_drag_field_hints_time_and_a_truncated_save(display, tmp_path):
    for name, text in (("scene.toml", SCENE), ("mine.vert", VERT), ("mine.frag", FRAG)):
        (tmp_path / name).write_text(text)
    editor = tmp_path / "fake-editor"
    editor.write_text('#!/bin/sh\necho "$@" > editor-args.txt.tmp && mv editor-args.txt.tmp editor-args.txt\n')
    editor.chmod(0o755)
    r = _run(display, MANNERS, str(editor), BROKEN, FRAG, cwd=tmp_path, config=tmp_path / "config", timeout=300)
    # The highlight rings the marker.
    ring, marker = r["highlight"], r["marker"]
    assert (ring[0] + ring[2]) / 2 == pytest.approx(marker[0], abs=1.0)
    assert (ring[1] + ring[3]) / 2 == pytest.approx(marker[1], abs=1.0)
    # The quick drag began on the marker: the light moved with the pointer, the camera did not turn.
    drag = r["drag"]
    assert drag["yaw"][0] == drag["yaw"][1], "a quick drag from the marker turned the camera"
    assert drag["light"][1][0] > drag["light"][0][0] + 0.05, drag
    assert drag["now"][0] - marker[0] == pytest.approx(60.0, abs=2.0), "the marker did not follow the pointer"
    # Every tooltip lies inside the view and off the help.
    x, y, w, h = r["log_hint_view"]
    view = [x, y, x + w, y + h]
    assert len(r["tips"]) == 3, r
    for tip in r["tips"]:
        assert _inside(tip, view), f"the tooltip {tip} leaves the view {view}"
        assert not _overlaps(tip, r["help"]), f"the tooltip {tip} covers the help {r['help']}"
    assert r["strength"] > 1.0, f"the drag field stopped at {r['strength']}"
    assert r["range_445"] == 480.0
    time_now, end = r["after_click"]
    assert time_now < 100.0 and end == 480.0, "the slider's range changed under the click"
    hint = r["log_hint"]
    assert _inside(hint, view), f"the Log's hint {hint} is not in the view {view}"
    # The banner opened the broken file at its line, and the click did not turn the camera.
    assert r["editor"] == f"+3 {(tmp_path / 'mine.frag').resolve()}"
    assert r["banner_yaw"][0] == r["banner_yaw"][1]
    # The half-written save was never reported as an empty file.
    logged = "\n".join(r["after_truncate"])
    assert "empty" not in logged, logged
    assert Path(tmp_path / "mine.frag").read_text() == FRAG
