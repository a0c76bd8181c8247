"""The viewer's clock in a real window under Xvfb: it runs by wall time (two pictures a second
apart differ), P pauses it (they do not), the Time panel's controls, a lone Shadertoy file opened
with no scene live-reloads like a scene program, and iMouse follows the left button (xdotool).

As in tests/test_viewer_controls.py, the viewer runs in a fresh Python process (an EGL context
made earlier in the same process aborts a GLX window) and prints one ``RESULT {json}`` line.
Every wait is on a condition (wall time passed, a recompile seen), never a fixed sleep.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from helpers.xvfb import WindowGone, wait_for

pytestmark = pytest.mark.gpu

# Red rises 5 levels a second with the clock (no wrap for 50 s); green is 0.5.
TOY = """\
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    fragColor = vec4(clamp(iTime / 50.0, 0.0, 1.0), 0.5, 0.0, 1.0);
}
"""

SCRIPT = r"""
import io, json, sys, time
from pathlib import Path

import glfw
from shaderlab.app import Viewer
from shaderlab.scene._single import single_file_scene

path = Path(sys.argv[1])
load = lambda: single_file_scene([path])[0]
viewer = Viewer(load(), stream=io.StringIO(), load_scene=load)


def frame():
    viewer.window.poll()  # what run() does before each frame
    assert viewer.frame()


def shot():
    frame()
    return viewer.view_target.target.read()


def wait_wall(seconds):
    start = time.monotonic()
    while time.monotonic() - start < seconds:
        frame()


def wait_for(what, probe, timeout=120.0):
    start = time.monotonic()
    while not probe():
        if time.monotonic() - start > timeout:
            raise SystemExit(f"timed out waiting for {what}")
        frame()


def press(key):
    viewer.window.events.keys_pressed.append((key, 0))  # what glfw's key callback appends
    frame()


def red(pixels):
    return float(pixels[..., 0].mean())


result = {}
for _ in range(3):
    frame()
a = shot(); ta = viewer.clock.time
wait_wall(1.0)
b = shot(); tb = viewer.clock.time
result["running"] = [red(a), red(b), ta, tb]
press(glfw.KEY_P)
result["paused_flag"] = viewer.clock.paused
c = shot(); tc = viewer.clock.time
wait_wall(1.0)
d = shot(); td = viewer.clock.time
result["paused"] = [red(c), red(d), tc, td, bool((c == d).all())]
press(glfw.KEY_P)
wait_wall(0.2)
result["resumed"] = [viewer.clock.paused, viewer.clock.time - td]
viewer.clock.speed = 0.0
viewer.clock.seek(25.0)
e = shot()
result["seek"] = red(e)
viewer.clock.reset()
f = shot()
result["reset"] = [red(f), viewer.clock.time]
result["panel"] = sorted(k for k in viewer.state.widget_rects if k.startswith("time "))
# Live reload of the lone file: blue instead of red.
name = next(iter(viewer.renderer.programs))
generation = viewer.renderer.programs[name].generation
path.write_text(path.read_text().replace("0.5, 0.0, 1.0)", "0.5, 1.0, 1.0)"))
wait_for("the edited file to recompile", lambda: viewer.renderer.programs[name].generation > generation)
g = shot()
result["reloaded_blue"] = float(g[..., 2].mean())
viewer.window.close()
viewer.close()
print("RESULT " + json.dumps(result))
"""


def test_viewer_clock_runs_pauses_scrubs_and_a_lone_file_reloads(display, tmp_path: Path):
    toy = tmp_path / "toy.frag"
    toy.write_text(TOY)
    env = {**display.env, "XDG_CONFIG_HOME": str(tmp_path / "user-config")}
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(toy)], env=env, cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-6000:]
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))
    r = json.loads(line.removeprefix("RESULT "))
    ra, rb, ta, tb = r["running"]
    assert tb - ta >= 1.0 and rb > ra, r  # a second of wall time: the clock moved, the picture too
    assert abs(rb - ra - (tb - ta) * 255 / 50) <= 1.0, r  # red is iTime / 50 of the clock shown
    assert r["paused_flag"] is True
    rc, rd, tc, td, same = r["paused"]
    assert same and tc == td, r  # paused for a second: not one pixel changed
    paused_again, advanced = r["resumed"]
    assert paused_again is False and 0.0 < advanced < 5.0, r  # resumed from where it stopped, not by the pause
    assert abs(r["seek"] - 25.0 / 50.0 * 255) <= 1.0, r
    assert r["reset"][1] == 0.0 and r["reset"][0] <= 1.0, r
    assert r["panel"] == ["time play", "time reset", "time scrub", "time speed"], r
    assert r["reloaded_blue"] >= 254, r


MOUSE_TOY = """\
void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    fragColor = vec4(iMouse.xy / iResolution.xy, iMouse.z > 0.0 ? 1.0 : 0.0, 1.0);
}
"""

MOUSE_SCRIPT = r"""
import io, json, subprocess, sys, time
from pathlib import Path

import glfw
from shaderlab.app import Viewer
from shaderlab.scene._single import single_file_scene

viewer = Viewer(single_file_scene([Path(sys.argv[1])])[0], stream=io.StringIO())


def frame():
    viewer.window.poll()  # what run() does before each frame: X events reach glfw
    assert viewer.frame()


def wait_for(what, probe, timeout=120.0):
    start = time.monotonic()
    while not probe():
        if time.monotonic() - start > timeout:
            raise SystemExit(f"timed out waiting for {what}; iMouse {viewer.input.mouse}")
        frame()


def xdotool(*args):
    subprocess.run(["xdotool", *map(str, args)], check=True)


for _ in range(3):
    frame()
wid = glfw.get_x11_window(viewer.window.handle)
view = viewer.view  # the 3D view in the window (framebuffer pixels = window pixels under Xvfb)
result = {"view": [view.x, view.y, view.width, view.height]}
xdotool("mousemove", "--window", wid, view.x + 60, view.y + 30)
wait_for("the pointer over the view", lambda: viewer.window.cursor() == (view.x + 60.0, view.y + 30.0))
xdotool("mousedown", "1")
wait_for("the press", lambda: viewer.input.mouse[2] > 0)
frame()
result["held"] = list(viewer.input.mouse)
pixels = viewer.view_target.target.read()
result["pixel"] = pixels[30, 60].tolist()  # under the pointer (top row first)
xdotool("mousemove", "--window", wid, view.x + 100, view.y + 50)
wait_for("the drag", lambda: viewer.input.mouse[0] == 100.0)
result["dragged"] = list(viewer.input.mouse)
xdotool("mouseup", "1")
wait_for("the release", lambda: viewer.input.mouse[2] < 0)
result["released"] = list(viewer.input.mouse)
viewer.window.close()
viewer.close()
print("RESULT " + json.dumps(result))
"""


def test_imouse_follows_the_left_button_in_the_view_by_shadertoys_rule(display, tmp_path: Path):
    toy = tmp_path / "mouse.frag"
    toy.write_text(MOUSE_TOY)
    env = {**display.env, "XDG_CONFIG_HOME": str(tmp_path / "user-config")}
    out = subprocess.run([sys.executable, "-c", MOUSE_SCRIPT, str(toy)], env=env, cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-6000:]
    r = json.loads(next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT ")).removeprefix("RESULT "))
    _, _, width, height = r["view"]
    y = height - 30.0  # iMouse counts from the view's bottom left
    assert r["held"] == [60.0, y, 60.0, -y], r  # held: xy the pointer, zw the click (w < 0 after its frame)
    red, green, blue = r["pixel"]
    assert abs(red - 60.0 / width * 255) <= 1 and abs(green - y / height * 255) <= 1 and blue == 255, r
    assert r["dragged"] == [100.0, height - 50.0, 60.0, -y], r
    assert r["released"] == [100.0, height - 50.0, -60.0, -y], r


def test_shaderlab_view_of_a_lone_file_two_screenshots_a_second_apart(display, tmp_path: Path):
    """The command a person types, keys from xdotool: F12 screenshots a second apart differ while the
    clock runs; after P they do not."""
    (tmp_path / "toy.frag").write_text(TOY)
    env = {**display.env, "XDG_CONFIG_HOME": str(tmp_path / "user-config")}
    err_path = tmp_path / "stderr.txt"
    with err_path.open("w") as err:
        proc = subprocess.Popen([sys.executable, "-m", "shaderlab", "view", "toy.frag", "--size", "160x120"],
                                cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=err)
        window: str | None = None
        try:
            window = display.find_window("shaderlab - toy", pid=proc.pid, alive=lambda: proc.poll() is None)

            def saved() -> list[str]:
                return re.findall(r"screenshot saved: (.+\.png)$", err_path.read_text(), re.MULTILINE)

            def shot() -> np.ndarray:
                count = len(saved())
                display.key(str(window), "F12")
                wait_for("an F12 screenshot", lambda: len(saved()) > count, 120.0)
                return np.asarray(Image.open(saved()[-1]).convert("RGB")).astype(int)

            def a_second() -> None:
                start = time.monotonic()
                wait_for("a second of wall time", lambda: time.monotonic() - start >= 1.0, 10.0)

            a = shot()
            a_second()
            b = shot()
            assert b[..., 0].mean() > a[..., 0].mean(), "the clock did not move the picture in a second"
            display.key(window, "p")
            wait_for("the clock to pause", lambda: "clock paused at" in err_path.read_text(), 120.0)
            c = shot()
            a_second()
            d = shot()
            assert np.array_equal(c, d), "paused, the picture still changed"
        finally:
            if proc.poll() is None and window is not None:
                try:
                    display.key(window, "Escape")
                except WindowGone:
                    pass  # Escape closed it before the key-up: what Escape is for
            try:
                proc.wait(timeout=60)
            finally:
                if proc.poll() is None:
                    proc.kill()
