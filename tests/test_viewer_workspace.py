"""The viewer as a workspace (issue 10): the docked layout and the 3D view beside it, F2, the
layout file, real clicks and drags at widget positions.

Each test runs a script in a fresh Python process under Xvfb (an EGL context made earlier in the
same process, by the other GPU tests, aborts a GLX window). The script drives the real window:
xdotool moves and clicks the mouse at the positions where the panels drew their widgets, and the
script pumps frames until what it waits for has happened (never a fixed sleep). It prints one
``RESULT {json}`` line; the assertions are made here.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.gpu

PRELUDE = r"""
import io, json, os, subprocess, sys, time
from pathlib import Path

import glfw
import numpy as np
from imgui_bundle import imgui
from PIL import Image

from shaderlab.app import Viewer
from shaderlab.scene import builtin_scene_path, load_scene


def frames(viewer, n=2):
    drawn = [viewer.frame() for _ in range(n)]
    assert all(drawn), drawn


def until(viewer, condition, what, timeout=30.0):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        viewer.window.poll()
        viewer.frame()


def press(viewer, *keys, mods=0):
    for key in keys:
        viewer.window.events.keys_pressed.append((key, mods))  # what glfw's key callback appends
    frames(viewer, 1)


def xdo(viewer, *args):
    window = str(glfw.get_x11_window(viewer.window.handle))
    args = [window if a == "WIN" else str(a) for a in args]
    subprocess.run(["xdotool", *args], check=True, timeout=30)


def move(viewer, x, y):
    xdo(viewer, "mousemove", "--window", "WIN", int(x), int(y))
    until(viewer, lambda: tuple(round(v) for v in viewer.window.cursor()) == (int(x), int(y)), "the pointer")
    frames(viewer, 2)


def click(viewer, x, y):
    move(viewer, x, y)
    xdo(viewer, "mousedown", 1)
    until(viewer, lambda: viewer.window.mouse_down(0), "the button down")
    frames(viewer, 1)
    xdo(viewer, "mouseup", 1)
    until(viewer, lambda: not viewer.window.mouse_down(0), "the button up")
    frames(viewer, 2)


def drag(viewer, start, end, steps=5):
    move(viewer, *start)
    xdo(viewer, "mousedown", 1)
    until(viewer, lambda: viewer.window.mouse_down(0), "the button down")
    frames(viewer, 1)
    for i in range(1, steps + 1):
        x = start[0] + (end[0] - start[0]) * i / steps
        y = start[1] + (end[1] - start[1]) * i / steps
        move(viewer, x, y)
    xdo(viewer, "mouseup", 1)
    until(viewer, lambda: not viewer.window.mouse_down(0), "the button up")
    frames(viewer, 1)


def reveal(viewer, name, panel):
    # Scroll the panel until the widget lies inside it (a short panel scrolls); returns its rect.
    for _ in range(20):
        rect = viewer.state.widget_rects[name]
        w = imgui.internal.find_window_by_name(panel)
        top, bottom = w.pos.y + 24, w.pos.y + w.size.y - 4
        if rect[1] >= top and rect[3] <= bottom:
            return rect
        shift = rect[3] - bottom + 10 if rect[3] > bottom else rect[1] - top - 10
        imgui.internal.set_scroll_y(w, max(0.0, w.scroll.y + shift))
        frames(viewer, 2)
    raise AssertionError(f"{name} never came into view in {panel}")


def centre(rect):
    return ((rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2)


def panel_rects():
    out = {}
    for name in ("Scene", "Uniforms", "Stats", "Log"):
        w = imgui.internal.find_window_by_name(name)
        if w is not None and w.active:
            out[name] = [w.pos.x, w.pos.y, w.pos.x + w.size.x, w.pos.y + w.size.y]
    return out


def view_of(viewer):
    v = viewer.view
    return [v.x, v.y, v.width, v.height]


def open_viewer(path, size=None):
    return Viewer(load_scene(path), stream=io.StringIO(), size=size, load_scene=lambda: load_scene(path))


def done(viewer, result):
    viewer.window.close()
    viewer.close()
    print("RESULT " + json.dumps(result))
"""

SCENE = """# A test scene: comments and order must survive a save.
name = "workspace"

[render]
size = [320, 240]
background = [0.2, 0.3, 0.4]

[camera]
position = [0.0, 0.5, 6.0]  # a little above

[[nodes]]
name = "ball"
shape = { type = "sphere", radius = 1.5, longitude_splits = 32, latitude_splits = 16 }
program = "phong"
"""


def _run(display, script: str, *args: str, cwd: Path, config: Path, timeout: float = 180) -> dict:
    env = {**display.env, "XDG_CONFIG_HOME": str(config)}
    out = subprocess.run([sys.executable, "-c", PRELUDE + script, *args], env=env, cwd=cwd,
                         capture_output=True, text=True, timeout=timeout)
    assert out.returncode == 0, f"the script failed (exit {out.returncode}):\n{out.stderr[-6000:]}"
    line = next((ln for ln in out.stdout.splitlines() if ln.startswith("RESULT ")), None)
    assert line is not None, f"no result; stdout:\n{out.stdout[-3000:]}\nstderr:\n{out.stderr[-3000:]}"
    return json.loads(line.removeprefix("RESULT "))


def _headless(folder: Path, size: tuple[int, int], name: str = "headless.png") -> np.ndarray:
    out = folder / name
    subprocess.run([sys.executable, "-m", "shaderlab", "render", "scene.toml", "--size", f"{size[0]}x{size[1]}",
                    "-o", str(out)], cwd=folder, check=True, capture_output=True)
    return np.asarray(Image.open(out).convert("RGB"))


def _overlaps(a: list[float], b: list[float]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    work = tmp_path / "project"
    work.mkdir()
    (work / "scene.toml").write_text(SCENE)
    return work


@pytest.fixture
def config(tmp_path: Path) -> Path:
    return tmp_path / "config"


LAYOUT = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 3)
result = {"window": list(viewer.window.framebuffer_size), "view": view_of(viewer), "panels": panel_rects(),
          "target": list(viewer.view_target.target.size)}
viewer.capture_window = True
frames(viewer, 1)
Image.fromarray(viewer.window_image).save("window.png")
shot = viewer.view_target.save_screenshot()
result["shot"] = str(shot)
result["hint"] = viewer.state.widget_rects["F1 hint"]
Image.fromarray(viewer.view_target.target.read()).save("target.png")
# F2: the whole window for the view; F2 again: the panels back where they were.
press(viewer, glfw.KEY_F2)
frames(viewer, 2)
result["f2_view"] = view_of(viewer)
result["f2_shot"] = str(viewer.view_target.save_screenshot())
press(viewer, glfw.KEY_F2)
frames(viewer, 2)
result["back_view"] = view_of(viewer)
# A resize: the view follows, the panels stay inside the window and off the view.
glfw.set_window_size(viewer.window.handle, 900, 600)
until(viewer, lambda: viewer.window.framebuffer_size == (900, 600), "the resize")
frames(viewer, 3)
result["resized"] = {"view": view_of(viewer), "panels": panel_rects(), "target": list(viewer.view_target.target.size)}
result["resized_shot"] = str(viewer.view_target.save_screenshot())
# The program combo opens on a real click and lists every program without scrolling.
rect = reveal(viewer, "program", "Scene")
click(viewer, rect[0] + 20, centre(rect)[1])  # the frame; the label on its right is no button
until(viewer, lambda: imgui.internal.find_window_by_name("##Combo_00") is not None
      and imgui.internal.find_window_by_name("##Combo_00").active, "the program combo's list")
popup = imgui.internal.find_window_by_name("##Combo_00")
result["combo"] = {"scroll_max": popup.scroll_max.y, "programs": len(viewer.renderer.program_specs()),
                   "height": popup.size.y}
press(viewer, glfw.KEY_ESCAPE)  # closes the list, not the viewer
result["after_esc"] = not viewer.window.should_close()
done(viewer, {**result, "ini": str(viewer.layout.ini_path)})
"""


def test_the_view_is_beside_the_panels_and_f12_saves_exactly_it(display, folder, config):
    r = _run(display, LAYOUT, cwd=folder, config=config)
    x, y, w, h = r["view"]
    view = [x, y, x + w, y + h]
    # The window opens with room for the panels around the scene's render size.
    assert r["window"] == [660, 440]
    assert abs(w - 320) <= 2 and abs(h - 240) <= 2, r["view"]
    assert r["target"] == [w, h], "the renderer draws at the view's size"
    assert set(r["panels"]) == {"Scene", "Uniforms", "Stats", "Log"}
    for name, rect in r["panels"].items():
        assert not _overlaps(rect, view), f"{name} {rect} covers the 3D view {view}"
    # What the window shows in the view region is the target, pixel for pixel; F12 saved the
    # target, and that equals a headless render at the view's size.
    window = np.asarray(Image.open(folder / "window.png").convert("RGB"))
    target = np.asarray(Image.open(folder / "target.png").convert("RGB"))
    assert window.shape[:2] == (440, 660)
    # ... except the "F1: keys" hint drawn over its bottom right corner (and never saved by F12).
    hint = [round(v) for v in r["hint"]]
    assert x < hint[0] and hint[2] <= x + w and y < hint[1] and hint[3] <= y + h, "the hint lies in the view"
    shown = window[y:y + h, x:x + w].copy()
    differs = (shown != target).any(axis=2)
    differs[hint[1] - y:hint[3] - y, hint[0] - x:hint[2] - x] = False
    assert not differs.any(), "the presented view is not the rendered target"
    assert (window[hint[1]:hint[3], hint[0]:hint[2]] != target[hint[1] - y:hint[3] - y, hint[0] - x:hint[2] - x]).any()
    shot = np.asarray(Image.open(folder / r["shot"]).convert("RGB"))
    assert shot.shape[:2] == (h, w)
    assert (shot == target).all()
    headless = _headless(folder, (w, h))
    assert int(np.abs(shot.astype(int) - headless.astype(int)).max()) <= 2, "F12 differs from shaderlab render"
    # The panels are ImGui windows: they differ from the 3D view's pixels there.
    assert not (window[:, : x] == window[0, x + w // 2]).all()
    # F2: the whole window, and back.
    assert r["f2_view"] == [0, 0, 660, 440]
    assert np.asarray(Image.open(folder / r["f2_shot"])).shape[:2] == (440, 660)
    assert r["back_view"] == r["view"]
    # After a resize the view grows with the window and no panel covers it or leaves the window.
    rx, ry, rw, rh = r["resized"]["view"]
    assert rw > w and rh > h and r["resized"]["target"] == [rw, rh]
    for name, rect in r["resized"]["panels"].items():
        assert not _overlaps(rect, [rx, ry, rx + rw, ry + rh]), f"{name} covers the view after a resize"
        assert rect[0] >= 0 and rect[1] >= 0 and rect[2] <= 900 and rect[3] <= 600, f"{name} left the window"
    resized = np.asarray(Image.open(folder / r["resized_shot"]).convert("RGB"))
    assert int(np.abs(resized.astype(int) - _headless(folder, (rw, rh), "h2.png").astype(int)).max()) <= 2
    # The combo lists every program at once.
    assert r["combo"]["programs"] >= 5 and r["combo"]["scroll_max"] == 0, r["combo"]
    assert r["after_esc"], "Esc closed the viewer instead of the open combo"
    # The layout is kept in the user's config folder, never in the project folder.
    assert r["ini"] == str(config / "shaderlab" / "layout.ini") and (config / "shaderlab" / "layout.ini").is_file()
    assert not list(folder.glob("*.ini"))


DRAGS = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 3)
v = viewer.view
start_yaw = viewer.camera.yaw
# A drag that starts over a panel (the Uniforms panel's empty area) moves neither it nor the camera.
before = panel_rects()
uniforms = before["Uniforms"]
drag(viewer, (uniforms[0] + 40, uniforms[3] - 20), (uniforms[0] + 40 + 150, uniforms[3] - 60))
panel_yaw = viewer.camera.yaw
after = panel_rects()
# A drag in the 3D view turns the camera.
drag(viewer, (v.x + 40, v.y + v.height // 2), (v.x + 140, v.y + v.height // 2))
view_yaw = viewer.camera.yaw
done(viewer, {"start": start_yaw, "panel": panel_yaw, "view": view_yaw, "before": before, "after": after})
"""


def test_a_drag_over_a_panel_moves_nothing_and_one_in_the_view_turns_the_camera(display, folder, config):
    r = _run(display, DRAGS, cwd=folder, config=config)
    assert r["panel"] == r["start"], "a drag over a panel turned the camera"
    assert r["after"] == r["before"], "a drag inside a panel moved a panel"
    assert r["view"] > r["start"] + 0.1, "a drag to the right in the view should turn the camera right"


REOPEN = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 3)
# Widen the side column by dragging its splitter (between the column and the view) 80 px right.
v = viewer.view
drag(viewer, (v.x - 2, v.y + 100), (v.x + 78, v.y + 100))
first = view_of(viewer)
done(viewer, {"first": first})
"""
REOPEN_2 = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 3)
done(viewer, {"second": view_of(viewer)})
"""


def test_the_layout_is_kept_per_user_between_sessions(display, folder, config):
    first = _run(display, REOPEN, cwd=folder, config=config)["first"]
    assert first[0] > 400, f"the splitter drag did not widen the side column: view at {first}"
    second = _run(display, REOPEN_2, cwd=folder, config=config)["second"]
    assert second == first, "the next session should open with the layout the last one left"
    assert (config / "shaderlab" / "layout.ini").is_file()
    assert sorted(p.name for p in folder.iterdir()) == ["scene.toml"], "nothing written into the project"


def test_the_window_fits_the_screen(display, tmp_path):
    # A scene rendered at 3000 x 2000 would ask for a window larger than the 1600 x 1000 screen.
    scene = tmp_path / "scene.toml"
    scene.write_text(SCENE.replace("size = [320, 240]", "size = [3000, 2000]"))
    r = _run(display, 'viewer = open_viewer("scene.toml")\nframes(viewer, 2)\n'
                      'done(viewer, {"window": list(viewer.window.framebuffer_size)})\n',
             cwd=tmp_path, config=tmp_path / "config")
    assert r["window"][0] <= 1600 and r["window"][1] <= 1000, r


SAVE = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 3)
original = Path("scene.toml").read_text()
ball = viewer.scene.find_node("ball")
ball.material.diffuse = (0.1, 0.8, 0.2)  # as the colour editor leaves an edit
ball.cull = "back"
ball.uniforms["strength"] = 0.5
viewer.scene.light.position = (3.0, 3.0, 3.0)
frames(viewer, 1)
unsaved = sorted(".".join(k) for k in viewer.unsaved_edits())
generation = viewer.renderer.programs["phong"].generation
xdo(viewer, "key", "--window", "WIN", "ctrl+s")  # a real key press
until(viewer, lambda: Path("scene.toml").read_text() != original, "the save")
saved = Path("scene.toml").read_text()
# The watcher sees the file replaced; wait for it to be reported, then a few frames more.
until(viewer, lambda: not viewer.watcher.pending(), "the watcher to settle")
frames(viewer, 5)
after_save = {"log": [e.text for e in viewer.log.entries if "scene reloaded" in e.text],
              "generation": viewer.renderer.programs["phong"].generation, "unsaved": len(viewer.unsaved_edits())}
# An editor saves the file with another key changed (and cull, which the GUI also changed).
ball.material.specular = (0.0, 0.0, 1.0)  # a new GUI edit after the save
mark = len(viewer.log.entries)
Path("scene.toml").write_text(saved.replace('cull = "back"', 'cull = "front"')
                              .replace("# a little above", "# a little above\nfov_y = 30.0"))
until(viewer, lambda: any("scene reloaded" in e.text for e in viewer.log.entries[mark:]), "the reload")
frames(viewer, 2)
ball = viewer.scene.find_node("ball")
merged = {"specular": list(ball.material.specular), "diffuse": list(ball.material.diffuse), "cull": ball.cull,
          "log": [e.text for e in viewer.log.entries[mark:]], "fov": viewer.camera.home.fov_y}
# Esc with unsaved edits asks first; a second Esc quits.
xdo(viewer, "key", "--window", "WIN", "Escape")
until(viewer, lambda: viewer.state.notice is not None, "the Esc guard")
frames(viewer, 2)
first_esc = viewer.window.should_close()
viewer.capture_window = True
frames(viewer, 1)
Image.fromarray(viewer.window_image).save("esc_guard.png")
xdo(viewer, "key", "--window", "WIN", "Escape")
until(viewer, lambda: viewer.window.should_close(), "the second Esc")
done(viewer, {"unsaved": unsaved, "saved": saved, "generation": generation, "after_save": after_save,
              "merged": merged, "first_esc": first_esc})
"""


def test_ctrl_s_saves_the_gui_edits_keeping_comments_and_an_editor_save_keeps_the_rest(display, folder, config):
    r = _run(display, SAVE, cwd=folder, config=config)
    assert r["unsaved"] == ["light.position", "node.ball.cull", "node.ball.material.diffuse",
                            "node.ball.uniforms.strength"]
    saved = r["saved"]
    # Comments, blank lines and order kept; the edited values written where they belong.
    assert saved.startswith("# A test scene: comments and order must survive a save.\n")
    assert "position = [0.0, 0.5, 6.0]  # a little above" in saved, "the unmoved camera is left alone"
    assert 'program = "phong"\n' in saved and 'cull = "back"' in saved
    assert "material = {diffuse = [0.1, 0.8, 0.2]}" in saved or "diffuse = [0.1, 0.8, 0.2]" in saved
    assert "strength = 0.5" in saved
    assert "[light]\nposition = [3.0, 3.0, 3.0]" in saved
    kept = [line for line in SCENE.splitlines() if line and line not in saved]
    assert kept == [], f"lines of the original that the save changed: {kept}"
    # The reload the save causes is a no-op: no scene reload, no recompile, nothing left unsaved.
    after = r["after_save"]
    assert after["log"] == [] and after["generation"] == r["generation"] and after["unsaved"] == 0
    # The editor's save: its cull wins, the GUI's newer edit to a key it left alone stays.
    merged = r["merged"]
    assert merged["cull"] == "front" and merged["fov"] == 30.0, merged
    assert merged["specular"] == [0.0, 0.0, 1.0], "a GUI edit to a key the file did not change was lost"
    assert merged["diffuse"] == pytest.approx([0.1, 0.8, 0.2])
    assert any("kept 1 GUI edit" in t for t in merged["log"]), merged["log"]
    assert r["first_esc"] is False, "the first Esc with unsaved edits must not quit"
    assert (folder / "scene.toml").read_text().count("#") == SCENE.count("#")
    assert sorted(p.name for p in folder.iterdir()) == ["esc_guard.png", "scene.toml"], "no temporary file left"


BUILTIN_SAVE = r"""
viewer = open_viewer(builtin_scene_path("sphere"))
frames(viewer, 2)
viewer.scene.light.position = (0.5, 2.0, 1.0)
viewer.camera.position = viewer.camera.position + 1.0  # the camera counts as an edit too
press(viewer, glfw.KEY_S, mods=glfw.MOD_CONTROL)
written = sorted(str(p) for p in Path(".").glob("*.toml"))
# Copy as TOML: a real click on the button puts the [camera] table on the clipboard.
rect = reveal(viewer, "copy camera", "Scene")
click(viewer, rect[0] + 10, centre(rect)[1])
until(viewer, lambda: imgui.get_clipboard_text().startswith("[camera]"), "the clipboard")
done(viewer, {"written": written, "path": str(viewer.scene.path), "clipboard": imgui.get_clipboard_text(),
              "camera": list(viewer.camera.camera().position)})
"""


def test_a_builtin_scene_is_saved_as_a_new_file_and_the_camera_copies_as_toml(display, tmp_path, config):
    import tomllib

    from shaderlab.scene import load_scene

    r = _run(display, BUILTIN_SAVE, cwd=tmp_path, config=config)
    assert r["written"] == ["sphere.toml"] and r["path"] == str(tmp_path / "sphere.toml")
    scene = load_scene(tmp_path / "sphere.toml")
    assert scene.light.position == (0.5, 2.0, 1.0)
    assert list(scene.camera.position) == pytest.approx(r["camera"], abs=1e-5)
    table = tomllib.loads(r["clipboard"])["camera"]
    assert table["position"] == pytest.approx(r["camera"], abs=1e-5)
    assert set(table) == {"position", "target", "up", "fov_y", "near", "far"}


VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
FRAG = """#version 410
#include "colour.glsl"
out vec4 frag_color;
void main() { frag_color = vec4(base_colour(), 1.0); }
"""
LOG_SCENE = """name = "logtest"
[render]
size = [320, 240]
[programs.mine]
vertex = "mine.vert"
fragment = "mine.frag"
[[nodes]]
name = "ball"
shape = { type = "sphere", radius = 1.5 }
program = "mine"
"""
# A typo in the include (a missing semicolon) and a few dozen follow-on errors after it.
BROKEN_INCLUDE = "vec3 base_colour() { return vec3(0.1, 0.9, 0.1) }\n" + "".join(
    f"float f{i}() {{ return undefined_{i}; }}\n" for i in range(40))

LOG = r"""
viewer = open_viewer("scene.toml", size=(1000, 640))  # room for the Log beside the Time panel
frames(viewer, 3)
Path("colour.glsl").write_text(sys.argv[1])
until(viewer, lambda: "mine" in viewer.state.errors, "the failed compile")
frames(viewer, 4)
rect = viewer.state.widget_rects.get("log first error")
log_window = imgui.internal.find_window_by_name("Log")
child = [w for w in imgui.get_current_context().windows if w.name.startswith("Log/##log lines")][0]
visible = [child.pos.x, child.pos.y, child.pos.x + child.size.x, child.pos.y + child.size.y]
banner = viewer.banner()
banner_window = imgui.internal.find_window_by_name("##error banner")
banner_rect = [banner_window.pos.x, banner_window.pos.y, banner_window.pos.x + banner_window.size.x,
               banner_window.pos.y + banner_window.size.y]
viewer.capture_window = True
frames(viewer, 1)
Image.fromarray(viewer.window_image).save(sys.argv[2])
# A click on the first error opens the file at its line in $VISUAL.
click(viewer, rect[0] + 20, centre(rect)[1])
until(viewer, lambda: Path("editor-args.txt").exists() and Path("editor-args.txt").read_text().endswith("\n"),
      "the editor to start")
done(viewer, {"rect": rect, "visible": visible, "banner": banner, "banner_rect": banner_rect, "view": view_of(viewer),
              "args": Path("editor-args.txt").read_text().split("\n")[0],
              "groups": [g.title for g in viewer.log.groups]})
"""


def test_the_log_shows_the_first_error_of_the_newest_compile_and_opens_it_in_the_editor(display, tmp_path, config):
    for name, text in (("scene.toml", LOG_SCENE), ("mine.vert", VERT), ("mine.frag", FRAG),
                       ("colour.glsl", "vec3 base_colour() { return vec3(0.9, 0.3, 0.2); }\n")):
        (tmp_path / name).write_text(text)
    editor = tmp_path / "fake-editor"
    editor.write_text('#!/bin/sh\necho "$@" > editor-args.txt.tmp && mv editor-args.txt.tmp editor-args.txt\n')
    editor.chmod(0o755)
    shot = tmp_path / "log.png"
    env_script = f"import os\nos.environ['VISUAL'] = {str(editor)!r}\n" + LOG
    r = _run(display, env_script, BROKEN_INCLUDE, str(shot), cwd=tmp_path, config=config)
    # The newest compile's group; the editor's notice after the click is the viewer's own.
    assert [g for g in r["groups"] if g != "viewer"][-1] == "reload: mine" and r["groups"][-1] == "viewer"
    rect, visible = r["rect"], r["visible"]
    assert rect is not None, "no first error was drawn in the newest group"
    assert visible[1] <= rect[1] and rect[3] <= visible[3], f"the first error {rect} is scrolled out of {visible}"
    include = (tmp_path / "colour.glsl").resolve()
    assert r["args"] == f"+1 {include}", "the editor should open the include at the typo's line"
    # The banner names the include's line and says what draws meanwhile, inside the view.
    assert f"{include}:1" in r["banner"] and "last good version is still drawing" in r["banner"]
    x, y, w, h = r["view"]
    b = r["banner_rect"]
    assert x <= b[0] and b[2] <= x + w and y <= b[1] and b[3] <= y + h, f"banner {b} leaves the view {r['view']}"


CONTROLS = r"""
viewer = open_viewer(builtin_scene_path("default"), size=(700, 500))  # a small view: quick frames
frames(viewer, 2)
viewer.state.selected = "demo"  # normal_mapping, with brick textures bound
frames(viewer, 2)
textured = dict(viewer.state.material_controls)
node = viewer.scene.find_node("demo")
viewer.switch_program(node, "normal")  # a debug view: reads no material uniform
frames(viewer, 2)
plain = dict(viewer.state.material_controls)
viewer.switch_program(node, "phong")
node.textures.pop("diffuse_texture")
frames(viewer, 2)
phong = dict(viewer.state.material_controls)
# Hold W for a while at whatever frame rate this machine manages: the camera moves 3 units per
# second of true time between frames, however many frames that took.
viewer.switch_program(node, "normal_mapping")
xdo(viewer, "keydown", "--window", "WIN", "w")
until(viewer, lambda: viewer.window.key_down(glfw.KEY_W), "W down")
frames(viewer, 1)  # W was held through the whole of this frame's step: measure from here
start = viewer.camera.position.copy()
from shaderlab.app._camera import MAX_STEP
stamps = [viewer.last_frame]
while viewer.last_frame - stamps[0] < 1.0:
    viewer.window.poll(); viewer.frame(); stamps.append(viewer.last_frame)
# The time each frame stepped: its true length (a frame longer than MAX_STEP steps MAX_STEP).
stepped = sum(min(b - a, MAX_STEP) for a, b in zip(stamps, stamps[1:]))
n0 = len(stamps) - 1
moved_during = float(np.linalg.norm(viewer.camera.position - start))
xdo(viewer, "keyup", "--window", "WIN", "w")
until(viewer, lambda: not viewer.window.key_down(glfw.KEY_W), "W up")
done(viewer, {"textured": textured, "plain": plain, "phong": phong, "moved": moved_during, "seconds": stepped,
              "frames": n0})
"""


def test_controls_show_what_the_program_reads_and_w_moves_by_true_time(display, tmp_path, config):
    r = _run(display, CONTROLS, cwd=tmp_path, config=config)
    assert r["textured"]["diffuse"] == "brick_diffuse", r["textured"]
    assert r["plain"] == {}, "a program without material uniforms gets no material editors"
    assert r["phong"]["diffuse"] is None and "ambient" in r["phong"], r["phong"]
    # The camera moved 3 units per second of the time the frames took, W held all along.
    assert r["moved"] == pytest.approx(3.0 * r["seconds"], rel=1e-6), r


INSPECT = r"""
viewer = open_viewer("scene.toml")
viewer.state.light_marker = False  # the clean picture first
frames(viewer, 3)
v = viewer.view
move(viewer, v.x + v.width // 2, v.y + v.height // 2)
until(viewer, lambda: viewer.state.inspection is not None, "the inspector")
centre_pixel = viewer.state.inspection
target = viewer.view_target.target.read()
move(viewer, v.x + 5, v.y + 5)
until(viewer, lambda: viewer.state.inspection is not None and viewer.state.inspection.x == 5, "the corner")
corner = viewer.state.inspection
move(viewer, 100, 100)  # over the Scene panel: no inspection
until(viewer, lambda: viewer.state.inspection is None, "the inspector to stop")
# The basis axes, through a real click on their checkbox; then the wireframe and light marker.
rect = reveal(viewer, "basis", "Scene")
click(viewer, rect[0] + 8, centre(rect)[1])
until(viewer, lambda: viewer.state.basis_nodes == {"ball"}, "the basis toggle of the selected node")
viewer.capture_window = True
frames(viewer, 1)
basis = viewer.window_image[v.y:v.y + v.height, v.x:v.x + v.width].copy()
press(viewer, glfw.KEY_F12)  # F12, with the basis axes on: still the clean picture
shot = sorted(Path("shaderlab-out").glob("workspace-*.png"))[-1]
viewer.state.basis_nodes.clear()
viewer.state.wire_overlay = True
viewer.state.light_marker = True
viewer.capture_window = True
frames(viewer, 1)
wire = viewer.window_image[v.y:v.y + v.height, v.x:v.x + v.width].copy()
np.save("basis.npy", basis)
np.save("wire.npy", wire)
np.save("target.npy", target)
done(viewer, {"centre": centre_pixel.__dict__, "corner": corner.__dict__, "shot": str(shot),
              "centre_rgba": [int(c) for c in target[centre_pixel.y, centre_pixel.x]],
              "hint": viewer.state.widget_rects["F1 hint"], "view": view_of(viewer)})
"""


def test_the_pixel_inspector_and_the_overlays(display, folder, config):
    r = _run(display, INSPECT, cwd=folder, config=config)
    c = r["centre"]
    assert c["node"] == "ball" and c["depth"] < 1.0
    assert c["distance"] == pytest.approx(np.sqrt(0.5 ** 2 + 6.0 ** 2) - 1.5, abs=0.05), c  # the sphere's near side
    assert list(c["rgba"][:3]) == r["centre_rgba"][:3], "the inspector reads the picture's own pixel"
    corner = r["corner"]
    assert corner["node"] is None and corner["depth"] == 1.0 and corner["distance"] is None
    assert list(corner["rgba"][:3]) == [51, 76, 102]  # the background, 0.2 0.3 0.4 (0.3 x 255 = 76.5, rounded down)
    target = np.load(folder / "target.npy")
    shot = np.asarray(Image.open(folder / r["shot"]).convert("RGB"))
    assert (shot == target).all(), "F12 must not include the overlays"
    x, y, w, h = r["view"]
    hint = [round(v) for v in r["hint"]]
    mask = np.ones(target.shape[:2], bool)
    mask[hint[1] - y:hint[3] - y, hint[0] - x:hint[2] - x] = False  # the F1 hint is drawn over the view
    for name in ("basis", "wire"):
        shown = np.load(folder / f"{name}.npy")
        changed = (shown != target).any(axis=2) & mask
        assert changed.sum() > 200, f"the {name} overlay drew nothing over the view"
    basis = np.load(folder / "basis.npy").astype(int)
    changed = ((basis != target).any(axis=2) & mask)
    # The axes are red, green and blue lines: each of the three dominates somewhere.
    for channel in range(3):
        others = [o for o in range(3) if o != channel]
        strong = (basis[..., channel] > 150) & (basis[..., others[0]] < 120) & (basis[..., others[1]] < 160)
        assert (strong & changed).sum() > 5, f"no axis of channel {channel}"


CLOSE_BUTTON = r"""
viewer = open_viewer("scene.toml")
frames(viewer, 2)
viewer.scene.light.position = (1.0, 1.0, 1.0)
glfw.set_window_should_close(viewer.window.handle, True)  # what the window manager's close button does
drawn = []
viewer.run(max_frames=3, on_frame=lambda v, n: drawn.append(n))  # closes the viewer when it returns
print("RESULT " + json.dumps({"drawn": drawn, "notice": viewer.state.notice,
                             "warned": any("unsaved edits (light)" in e.text for e in viewer.log.entries)}))
"""


def test_the_close_button_with_unsaved_edits_asks_first(display, folder, config):
    r = _run(display, CLOSE_BUTTON, cwd=folder, config=config)
    assert r["drawn"] == [1, 2, 3], "the viewer closed at once despite unsaved edits"
    assert r["warned"] and "Esc again" in r["notice"]


LIGHT_DRAG = r"""
viewer = open_viewer("scene.toml")
viewer.scene.light.position = (0.8, 1.2, 2.0)
frames(viewer, 3)
yaw = viewer.camera.yaw
at = viewer.input.light_in_view()
before = list(viewer.scene.light.position)
drag(viewer, (round(at[0]), round(at[1])), (round(at[0]) + 40, round(at[1])), steps=4)
after = list(viewer.scene.light.position)
now = viewer.input.light_in_view()
done(viewer, {"before": before, "after": after, "yaw": [yaw, viewer.camera.yaw], "at": at, "now": now})
"""


def test_the_light_marker_drags_in_the_view(display, folder, config):
    r = _run(display, LIGHT_DRAG, cwd=folder, config=config)
    assert r["yaw"][0] == r["yaw"][1], "dragging the light turned the camera"
    moved = np.subtract(r["after"], r["before"])
    assert moved[0] > 0.05 and abs(moved[1]) < 0.02 and abs(moved[2]) < 0.05, moved  # to the right
    # The marker followed the cursor: 40 pixels to the right (to the pixel the drag began at).
    assert r["now"][0] - r["at"][0] == pytest.approx(40.0, abs=1.5) and r["now"][1] == pytest.approx(r["at"][1], abs=1.5)
