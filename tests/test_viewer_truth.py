"""The viewer tells the truth about every program and never quits or saves by surprise (issue 19).

The course exercise as ``init --exercise`` writes it, opened with ``shaderlab view`` and driven with
real keys from xdotool: every program the scene declares is compiled and reported, drawn or not;
F1 then Esc closes the help and leaves the viewer running; flying the camera is looking, so one Esc
quits; Ctrl+S saves only when no movement key is held. Waits are on conditions (a line on stderr,
a file that changed, the process that exited), never on sleeps.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from helpers.xvfb import WindowGone

pytestmark = pytest.mark.gpu


class Viewer:
    """A running ``shaderlab view`` with its stderr in a file, keys sent by xdotool."""

    def __init__(self, display, folder: Path, title: str) -> None:
        self.display = display
        self.err_path = folder / "stderr.txt"
        self.err = self.err_path.open("w")
        env = {**display.env, "XDG_CONFIG_HOME": str(folder / "user-config")}
        self.proc = subprocess.Popen([sys.executable, "-m", "shaderlab", "view", "scene.toml"], cwd=folder,
                                     env=env, stdout=subprocess.DEVNULL, stderr=self.err)
        try:
            self.window = display.find_window(title, pid=self.proc.pid, alive=lambda: self.proc.poll() is None)
        except TimeoutError as exc:
            self.stop()
            raise AssertionError(f"{exc}; stderr:\n{self.stderr()}") from None

    def stderr(self) -> str:
        return self.err_path.read_text()

    def wait_stderr(self, pattern: str, after: int = 0, timeout: float = 90.0) -> re.Match[str]:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            found = re.search(pattern, self.stderr()[after:], re.MULTILINE)
            if found:
                return found
            if self.proc.poll() is not None:
                break
            time.sleep(0.05)
        state = "running" if self.proc.poll() is None else f"exited {self.proc.returncode}"
        raise AssertionError(f"the viewer ({state}) never wrote {pattern!r}; stderr:\n{self.stderr()}")

    def key(self, *keys: str) -> None:
        self.display.key(self.window, *keys)

    def xdotool(self, *args: str) -> None:
        self.display.xdotool(*args, retry_for=20.0)

    def mark(self) -> int:
        return len(self.stderr())

    def sync(self) -> None:
        """Wait until every key sent so far has been handled: keys are handled in order, and P
        logs the clock's state; a second P puts the clock back."""
        for _ in range(2):
            at = self.mark()
            self.key("p")
            self.wait_stderr(r"clock (paused|running) at", after=at)

    def wait_exit(self, timeout: float = 90.0) -> int:
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"the viewer did not exit in {timeout:.0f} s; stderr:\n{self.stderr()}") from None

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=30)
        self.err.close()


def _exercise(folder: Path) -> None:
    # The hand-out's files as `init --exercise` writes them (its references are not needed to view).
    out = subprocess.run([sys.executable, "-c", "import sys; from shaderlab.course._exercise import "
                          "write_exercise_files; write_exercise_files(sys.argv[1])", str(folder)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr


def _break(path: Path) -> int:
    """Put an undeclared name on the first line of ``main``'s body; its line number."""
    lines = path.read_text().splitlines()
    main = next(i for i, text in enumerate(lines) if "void main" in text)
    at = next(i for i in range(main, len(lines)) if "{" in lines[i]) + 1
    lines.insert(at, "    no_such_name = 1.0;")
    path.write_text("\n".join(lines) + "\n")
    return at + 1


def test_the_exercise_reports_every_program_and_esc_and_ctrl_s_do_what_they_say(display, tmp_path):
    _exercise(tmp_path)
    viewer = Viewer(display, tmp_path, "shaderlab - assignment")
    try:
        viewer.sync()  # its first frame is drawn: every program has compiled once
        # It opens on the first technique the student writes.
        scene = (tmp_path / "scene.toml").read_text()
        assert re.search(r'name = "demo"[^\[]*program = "phong"', scene), "the demo sphere must start on phong"

        # A broken phong.frag (drawn) is reported at its file and line.
        phong = tmp_path / "shaders" / "phong.frag"
        at = viewer.mark()
        line = _break(phong)
        viewer.wait_stderr(re.escape(f"{phong.resolve()}:{line}:") + r".*no_such_name", after=at)

        # A broken normal_mapping.frag, which no node draws, is compiled and reported too.
        normal = tmp_path / "shaders" / "normal_mapping.frag"
        at = viewer.mark()
        line = _break(normal)
        viewer.wait_stderr(re.escape(f"{normal.resolve()}:{line}:") + r".*no_such_name", after=at)
        viewer.wait_stderr(r"program 'normal_mapping' is not drawn now", after=at)

        # R reloads every program, the ones no node draws included.
        at = viewer.mark()
        viewer.key("r")
        viewer.wait_stderr(re.escape(f"{normal.resolve()}:{line}:"), after=at)
        viewer.wait_stderr(re.escape(f"{phong.resolve()}:"), after=at)

        # F1 opens the help, Esc closes it: the viewer is still running.
        viewer.key("F1")
        viewer.key("Escape")
        viewer.sync()
        assert viewer.proc.poll() is None, "Esc with the help open quit the viewer"

        # Flying: Ctrl+S while W is held is Ctrl (slow) with S (back), not a save.
        before = (tmp_path / "scene.toml").read_text()
        viewer.xdotool("keydown", "--window", viewer.window, "w")
        viewer.key("ctrl+s")
        viewer.sync()
        viewer.xdotool("keyup", "--window", viewer.window, "w")
        viewer.sync()
        assert (tmp_path / "scene.toml").read_text() == before, "Ctrl+S while flying saved the scene"
        assert "saved " not in viewer.stderr()

        # Having flown, one Esc quits, with exit 0 and no question: the camera is not an edit.
        at = viewer.mark()
        try:
            viewer.key("Escape")
        except WindowGone:
            pass  # closed before xdotool sent the key-up: what Esc is for
        assert viewer.wait_exit() == 0
        assert "unsaved edits" not in viewer.stderr()[at:]
        assert (tmp_path / "scene.toml").read_text() == before
    finally:
        viewer.stop()


def test_ctrl_s_with_no_movement_key_saves_the_camera(display, tmp_path):
    _exercise(tmp_path)
    viewer = Viewer(display, tmp_path, "shaderlab - assignment")
    try:
        viewer.sync()
        viewer.xdotool("keydown", "--window", viewer.window, "shift+a")  # Shift: x4, to the left
        viewer.sync()
        viewer.xdotool("keyup", "--window", viewer.window, "shift+a")
        at = viewer.mark()
        viewer.key("ctrl+s")
        viewer.wait_stderr(r"saved \d+ edit\(s\) to .*scene\.toml", after=at)
        camera = re.search(r"\[camera\]\nposition = \[([^\]]*)\]", (tmp_path / "scene.toml").read_text())
        assert camera, "the camera was not written"
        x = float(camera.group(1).split(",")[0])
        assert x < -0.01, f"the saved camera did not move left: x = {x}"
    finally:
        try:
            viewer.key("Escape")
        except (WindowGone, RuntimeError):
            pass
        viewer.stop()


DIAGNOSIS = r"""
import io, json
from pathlib import Path
from shaderlab.app import Viewer
from shaderlab.scene import load_scene

def frames(viewer, n=2):
    assert all(viewer.frame() for _ in range(n))

viewer = Viewer(load_scene("scene.toml"), stream=io.StringIO(), load_scene=lambda: load_scene("scene.toml"))
frames(viewer)
ball = viewer.scene.find_node("ball")
at = len(viewer.log.entries)
viewer.switch_program(ball, "normal")   # a look: the picture changes, the diagnosis does not
frames(viewer)
path = Path("mine.frag")
path.write_text(path.read_text() + "\n// saved again\n")   # saved while no node draws it now
viewer.reload(["mine"], only_if_changed=True)
frames(viewer)
viewer.toggle_clock()  # a notice of the viewer's own, after a compile's group
warnings = [e.text for e in viewer.log.entries[at:] if e.severity == "warning"]
reloaded = [e.text for e in viewer.log.entries[at:] if "reloaded" in e.text]
groups = {}
for e in viewer.log.entries:
    groups.setdefault(viewer.log.groups[e.group].title, []).append(e.severity)
unsaved = sorted(".".join(k) for k in viewer.unsaved_edits())
changes = sorted(".".join(k) for k in viewer.unsaved_changes())
clock = next(e for e in viewer.log.entries if "clock paused" in e.text)
viewer.request_quit()
print("RESULT " + json.dumps({"warnings": warnings, "reloaded": reloaded, "groups": groups, "unsaved": unsaved,
                             "changes": changes, "quit": viewer.window.should_close(),
                             "clock_group": viewer.log.groups[clock.group].title,
                             "last_compile": viewer.log.groups[clock.group - 1].title}))
viewer.close()
"""

DIAGNOSIS_SCENE = """
name = "diagnosis"
[programs.mine]
vertex = "mine.vert"
fragment = "mine.frag"
[[nodes]]
name = "ball"
shape = { type = "sphere", radius = 1.5, longitude_splits = 24, latitude_splits = 12 }
program = "mine"
uniforms = { pulse = 0.5 }
"""
DIAGNOSIS_VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
# pulse is set by the node that draws it in the file: a switch away leaves it set by nothing now.
DIAGNOSIS_FRAG = """#version 410
uniform float pulse;
out vec4 frag_color;
void main() { frag_color = vec4(pulse, 0.2, 0.4, 1.0); }
"""


def test_a_program_switch_changes_the_picture_not_the_diagnosis(display, tmp_path):
    (tmp_path / "scene.toml").write_text(DIAGNOSIS_SCENE)
    (tmp_path / "mine.vert").write_text(DIAGNOSIS_VERT)
    (tmp_path / "mine.frag").write_text(DIAGNOSIS_FRAG)
    check = subprocess.run([sys.executable, "-m", "shaderlab", "check", "scene.toml"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=240)
    assert check.returncode == 0 and "0 errors, 0 warnings" in check.stdout, check.stdout + check.stderr
    out = subprocess.run([sys.executable, "-c", DIAGNOSIS], cwd=tmp_path, capture_output=True, text=True,
                         timeout=240, env={**display.env, "XDG_CONFIG_HOME": str(tmp_path / "cfg")})
    assert out.returncode == 0, out.stderr[-4000:]
    r = json.loads(next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))[7:])
    # check says 0 warnings for the file; the viewer, having switched the node away, says the same.
    assert r["reloaded"] == ["program 'mine' reloaded (generation 2), not drawn now"], r["reloaded"]
    assert r["warnings"] == [], r["warnings"]
    # A program switch is looking: Ctrl+S would save it, Esc does not ask about it.
    assert r["unsaved"] == ["node.ball.program"] and r["changes"] == []
    assert r["quit"] is True, "Esc asked about a program switch"
    # The viewer's own notices have a group of their own, never a compile's.
    assert r["clock_group"] == "viewer" and r["last_compile"].startswith("reload: mine"), r
    assert r["groups"]["viewer"] == ["info"], r["groups"]


REFERENCE = r"""
import io, json, time
from pathlib import Path
import glfw
import numpy as np
from shaderlab.app import Viewer
from shaderlab.compare import load_rgb
from shaderlab.scene import load_scene
from shaderlab.starter import starter_files

def frames(viewer, n=2):
    assert all(viewer.frame() for _ in range(n))

def until(viewer, condition, what, timeout=120.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        viewer.window.poll()
        viewer.frame()

def press(viewer, key):
    viewer.window.events.keys_pressed.append((key, 0))  # what glfw's key callback appends
    frames(viewer, 1)

def shown(viewer):
    # The window as drawn: the picture sits centred in the 3D view, each pixel a scale x scale block.
    viewer.capture_window = True
    frames(viewer, 1)
    picture = viewer.reference.pixels()
    h, w = picture.shape[:2]
    v = viewer.view
    scale = max(1, min(v.width // w, v.height // h))
    x, y = v.x + (v.width - w * scale) // 2, v.y + (v.height - h * scale) // 2
    # The status line covers the top or bottom rows: compare the middle half of the picture.
    block = viewer.window_image[y + scale * h // 4: y + scale * 3 * h // 4: scale, x: x + scale * w: scale]
    return bool(np.array_equal(block, picture[h // 4: 3 * h // 4])), scale

viewer = Viewer(load_scene("scene.toml"), stream=io.StringIO(), load_scene=lambda: load_scene("scene.toml"))
frames(viewer)
out = {"selected": viewer.state.selected}
press(viewer, glfw.KEY_G)
out["start"] = {"active": viewer.reference.active, "line": viewer.reference.describe(),
                "picture": viewer.reference.picture, "verdict": viewer.reference.verdict()}
out["render_shown"], out["scale"] = shown(viewer)
press(viewer, glfw.KEY_G)
out["reference_is_file"] = bool(np.array_equal(viewer.reference.pixels(), load_rgb("references/phong.png")[..., :3]))
out["reference_shown"], _ = shown(viewer)
press(viewer, glfw.KEY_G)
out["difference"] = viewer.reference.picture
# The solution saved: the mode renders again by itself and the verdict turns.
for rel, text in starter_files().items():
    if rel in ("shaders/phong.vert", "shaders/phong.frag"):
        Path(rel).write_text(text)
until(viewer, lambda: viewer.reference.verdict() == "PASS", "the verdict after the save")
out["after"] = {"line": viewer.reference.describe(), "share": viewer.reference.current.off_share}
press(viewer, glfw.KEY_ESCAPE)  # leaves the mode, not the viewer
out["after_esc"] = {"active": viewer.reference.active, "closing": viewer.window.should_close()}
print("RESULT " + json.dumps(out))
viewer.close()
"""


def test_reference_mode_shows_the_graders_pictures_and_verdict_live(display, tmp_path):
    folder = tmp_path / "ex"
    made = subprocess.run([sys.executable, "-m", "shaderlab", "init", str(folder), "--exercise"],
                          capture_output=True, text=True, timeout=300)
    assert made.returncode == 0, made.stderr
    out = subprocess.run([sys.executable, "-c", REFERENCE], cwd=folder, capture_output=True, text=True,
                         timeout=300, env={**display.env, "XDG_CONFIG_HOME": str(tmp_path / "cfg")})
    assert out.returncode == 0, out.stderr[-4000:]
    r = json.loads(next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))[7:])
    start = r["start"]
    # G on the demo sphere (drawn with phong): the phong view, the starter's placeholder failing.
    assert r["selected"] == "demo" and start["active"] and start["picture"] == "render", r
    assert start["verdict"] == "FAIL" and "phong, view 'phong' (1/1), showing your render" in start["line"], start
    assert re.search(r"\d+\.\d\d% of pixels off \(fail\)", start["line"]), start["line"]
    assert r["render_shown"] and r["scale"] >= 1, "the window does not show the grader's render pixel for pixel"
    assert r["reference_is_file"] and r["reference_shown"], "G did not show references/phong.png"
    assert r["difference"] == "difference"
    # After the solution is saved: what grade says, and the mode says the same.
    assert "0.00% of pixels off (pass); phong: PASS" in r["after"]["line"] and r["after"]["share"] == 0.0, r["after"]
    graded = subprocess.run([sys.executable, "-m", "shaderlab", "grade", "."], cwd=folder, capture_output=True,
                            text=True, timeout=300)
    assert re.search(r"^\s*phong\b.*PASS", graded.stdout, re.MULTILINE), graded.stdout + graded.stderr
    assert r["after_esc"] == {"active": False, "closing": False}


MODIFIERS = r"""
import io, json
import glfw
from shaderlab.app import Viewer
from shaderlab.scene import load_scene

viewer = Viewer(load_scene("scene.toml"), stream=io.StringIO())
viewer.frame()
held = set()
viewer.window.key_down = lambda key: key in held  # the keys glfw reports held
out = {}
for name, keys in {"shift": {glfw.KEY_W, glfw.KEY_LEFT_SHIFT}, "ctrl": {glfw.KEY_W, glfw.KEY_LEFT_CONTROL},
                   "both": {glfw.KEY_W, glfw.KEY_LEFT_SHIFT, glfw.KEY_LEFT_CONTROL}, "plain": {glfw.KEY_W}}.items():
    held.clear(); held.update(keys)
    move = viewer.input.move_input(0.0)
    before = viewer.camera.position.copy()
    viewer.camera.update(0.1, move)
    out[name] = {"fast": move.fast, "slow": move.slow, "step": float(((viewer.camera.position - before) ** 2).sum() ** 0.5)}
# Ctrl+S with W held: a slow step back, no save; with nothing else held: a save, and S moves nothing.
held.clear(); held.update({glfw.KEY_W, glfw.KEY_LEFT_CONTROL, glfw.KEY_S})
out["moving"] = viewer.moving()
held.clear(); held.update({glfw.KEY_LEFT_CONTROL, glfw.KEY_S})
out["still"] = viewer.moving()
viewer.claim_save_key()
out["after_save_forward"] = viewer.input.move_input(0.0).forward
held.discard(glfw.KEY_S); viewer.input.move_input(0.0); held.add(glfw.KEY_S)
out["pressed_again_forward"] = viewer.input.move_input(0.0).forward
print("RESULT " + json.dumps(out))
viewer.close()
"""


def test_speed_modifiers_are_the_courses_and_the_save_key_does_not_move(display, tmp_path):
    (tmp_path / "scene.toml").write_text(DIAGNOSIS_SCENE)
    (tmp_path / "mine.vert").write_text(DIAGNOSIS_VERT)
    (tmp_path / "mine.frag").write_text(DIAGNOSIS_FRAG)
    out = subprocess.run([sys.executable, "-c", MODIFIERS], cwd=tmp_path, capture_output=True, text=True,
                         timeout=240, env={**display.env, "XDG_CONFIG_HOME": str(tmp_path / "cfg")})
    assert out.returncode == 0, out.stderr[-4000:]
    r = json.loads(next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))[7:])
    plain = r["plain"]["step"]
    assert plain == pytest.approx(0.3, rel=1e-6)  # 3 units per second for 0.1 s
    # As the course framework's camera: Ctrl x0.25, Shift x4, Ctrl first when both are held.
    assert (r["shift"]["fast"], r["shift"]["slow"]) == (True, False) and r["shift"]["step"] == pytest.approx(4 * plain)
    assert (r["ctrl"]["fast"], r["ctrl"]["slow"]) == (False, True) and r["ctrl"]["step"] == pytest.approx(plain / 4)
    assert r["both"]["step"] == pytest.approx(plain / 4)
    assert r["moving"] is True and r["still"] is False
    assert r["after_save_forward"] == 0.0, "the S of a Ctrl+S that saved moved the camera back"
    assert r["pressed_again_forward"] == -1.0, "S pressed again after the save must move back"
