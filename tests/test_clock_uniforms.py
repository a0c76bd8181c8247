"""Uniforms tied to the clock: ``t = { clock = "seconds", scale = 2.0, offset = 0.1 }``.

The renderer sets them per draw from the frame's time or frame number; the loader refuses a bad
table (and a clock uniform the shader declares as a vector) at its line; a save keeps the table.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest

from shaderlab.app._uniform_widgets import clock_text
from shaderlab.errors import SceneError
from shaderlab.render import FrameInputs, Session, render_image
from shaderlab.scene import ClockUniform, load_scene, save_scene
from shaderlab.scene._write import scene_text

VERT = """#version 410
layout(location = 0) in vec3 aPos;
void main() { gl_Position = vec4(aPos.xy, 0.0, 1.0); }
"""
# Red is fract(t), green fract(f): the analytic value of each clock uniform, in one pixel.
FRAG = """#version 410
uniform float t;
uniform float f;
out vec4 c;
void main() { c = vec4(fract(t), fract(f), 0.0, 1.0); }
"""


def _scene(folder: Path, uniforms: str, frag: str = FRAG) -> Path:
    (folder / "red.vert").write_text(VERT)
    (folder / "red.frag").write_text(frag)
    path = folder / "scene.toml"
    path.write_text(textwrap.dedent(f"""\
        name = "clocked"
        [render]
        size = [8, 8]
        [programs.red]
        vertex = "red.vert"
        fragment = "red.frag"
        [[nodes]]
        name = "water"
        shape = {{ type = "quad", width = 2.0, height = 2.0 }}
        program = "red"
        uniforms = {uniforms}
        """))
    return path


UNIFORMS = '{ t = { clock = "seconds", scale = 2.0, offset = 0.1 }, f = { clock = "frame", scale = 0.1 } }'


def test_a_clock_uniform_is_the_clock_times_scale_plus_offset() -> None:
    assert ClockUniform("seconds", 2.0, 0.1).at(0.3, 0) == pytest.approx(0.7)
    assert ClockUniform("frame", 0.1).at(99.0, 3) == pytest.approx(0.3)


def test_a_clock_table_loads_as_a_clock_uniform(tmp_path: Path) -> None:
    node = load_scene(_scene(tmp_path, UNIFORMS)).nodes[0]
    assert node.uniforms == {"t": ClockUniform("seconds", 2.0, 0.1), "f": ClockUniform("frame", 0.1, 0.0)}


@pytest.mark.gpu
def test_render_image_sets_the_uniform_from_the_clock(tmp_path: Path, ctx) -> None:
    scene = load_scene(_scene(tmp_path, UNIFORMS))
    for time, frame in ((0.3, 3), (1.7, 7)):
        pixels = render_image(scene, ctx=ctx, inputs=FrameInputs(time=time, frame=frame))
        red, green = (int(v) for v in pixels[4, 4, :2])
        assert abs(red - (time * 2.0 + 0.1) % 1.0 * 255) <= 1, (time, red)
        assert abs(green - (frame * 0.1) % 1.0 * 255) <= 1, (frame, green)


@pytest.mark.gpu
def test_session_render_at_two_times_gives_the_analytic_red(tmp_path: Path, ctx) -> None:
    path = _scene(tmp_path, '{ t = { clock = "seconds", scale = 2.0, offset = 0.1 }, f = 0.0 }')
    with Session() as session:
        first = session.render(path, at=0.3).pixels[4, 4, 0]
        second = session.render(path, at=1.7).pixels[4, 4, 0]
    assert abs(int(first) - 0.7 * 255) <= 1
    assert abs(int(second) - 0.5 * 255) <= 1


@pytest.mark.parametrize(("table", "problem"), [
    ('{ clock = "minutes" }',
     'uniforms.t clock: must be one of seconds, frame, got \'minutes\' '
     '(e.g. { clock = "seconds", scale = 2.0, offset = 0.0 })'),
    ('{ clock = "seconds", scale = "fast" }',
     'uniforms.t scale: must be a number, got \'fast\' (e.g. { clock = "seconds", scale = 2.0, offset = 0.0 })'),
    ('{ clock = "seconds", speed = 2.0 }',
     "uniforms.t: unknown key 'speed' in a clock table; valid keys: clock, scale, offset, "
     'e.g. { clock = "seconds", scale = 2.0, offset = 0.0 }'),
])
def test_a_bad_clock_table_names_its_line_key_value_and_fix(tmp_path: Path, table: str, problem: str) -> None:
    path = _scene(tmp_path, f"{{ t = {table}, f = 0.0 }}")
    with pytest.raises(SceneError) as exc:
        load_scene(path)
    assert str(exc.value) == f"{path}:11: node 'water' {problem}"


def test_a_clock_uniform_declared_as_a_vector_is_refused_at_its_line(tmp_path: Path) -> None:
    frag = FRAG.replace("uniform float t;", "uniform vec3 t;").replace("fract(t)", "fract(t.x)")
    path = _scene(tmp_path, '{ t = { clock = "seconds" }, f = 0.0 }', frag)
    with pytest.raises(SceneError) as exc:
        load_scene(path)
    assert str(exc.value) == (
        f"{path}:11: node 'water': uniforms.t: {{'clock': 'seconds'}} is set from the clock (one number), but "
        "program 'red' declares 't' vec3; declare it float (or int for a frame count), or give it a fixed value")


def test_a_save_keeps_the_clock_table_as_written(tmp_path: Path) -> None:
    path = _scene(tmp_path, UNIFORMS)
    before = path.read_text()
    scene = load_scene(path)
    base = load_scene(path)
    scene.nodes[0].translate = (0.5, 0.0, 0.0)  # another edit, so the save writes the file
    save_scene(scene, base=base)
    after = path.read_text()
    assert f"uniforms = {UNIFORMS}\n" in after
    assert after != before and "translate" in after
    assert load_scene(path).nodes[0].uniforms == base.nodes[0].uniforms


def test_a_new_file_writes_the_clock_table_and_reads_it_back(tmp_path: Path) -> None:
    scene = load_scene(_scene(tmp_path, UNIFORMS))
    copy = tmp_path / "copy.toml"
    copy.write_text(scene_text(scene, copy))
    written = tomllib.loads(copy.read_text())["nodes"][0]["uniforms"]
    assert written == {"t": {"clock": "seconds", "scale": 2.0, "offset": 0.1}, "f": {"clock": "frame", "scale": 0.1}}
    assert load_scene(copy).nodes[0].uniforms == scene.nodes[0].uniforms


def test_an_edited_clock_uniform_is_saved_as_its_table(tmp_path: Path) -> None:
    path = _scene(tmp_path, UNIFORMS)
    scene, base = load_scene(path), load_scene(path)
    scene.nodes[0].uniforms["t"] = ClockUniform("frame", 0.5)
    save_scene(scene, base=base)
    assert load_scene(path).nodes[0].uniforms["t"] == ClockUniform("frame", 0.5)


def test_the_uniforms_panel_shows_a_clock_uniform_read_only() -> None:
    assert clock_text("t", "float", ClockUniform("seconds", 2.0, 0.1), 0.7) == (
        "t (float) = 0.7, from the clock: seconds x 2 + 0.1 (edit the scene file to change it)")


VIEWER = r"""
import io, json, sys
from pathlib import Path
from shaderlab.app import Viewer
from shaderlab.scene import load_scene

path = Path("scene.toml")
viewer = Viewer(load_scene(path), stream=io.StringIO(), load_scene=lambda: load_scene(path))
viewer.clock.pause()
sent = []
for seconds in (0.3, 1.7):
    viewer.clock.seek(seconds)
    assert viewer.frame() and viewer.frame()  # the Uniforms panel is drawn with the frame
    sent.append(viewer.renderer.programs["red"].uniforms["t"].member.value)
node = viewer.scene.find_node("water")
node.translate = (0.25, 0.0, 0.0)  # an edit, so that Ctrl+S writes the file
viewer.save()
kept = repr(node.uniforms["t"])
# The Uniforms panel drew a widget for the fixed f but none for t: a drag there would replace the clock.
widgets = sorted(n for n in viewer.state.widget_rects if n.startswith("uniform "))
viewer.window.close()
viewer.close()
print("RESULT " + json.dumps({"sent": sent, "kept": kept, "widgets": widgets}))
"""


FIXED_F = '{ t = { clock = "seconds", scale = 2.0, offset = 0.1 }, f = 0.25 }'


@pytest.mark.gpu
def test_the_viewer_clock_drives_the_uniform_and_ctrl_s_keeps_the_table(display, tmp_path: Path) -> None:
    path = _scene(tmp_path, FIXED_F)
    out = subprocess.run([sys.executable, "-c", VIEWER], env=display.env, cwd=tmp_path, capture_output=True,
                         text=True, timeout=240)
    assert out.returncode == 0, out.stderr[-4000:]
    result = json.loads(next(ln for ln in out.stdout.splitlines() if ln.startswith("RESULT "))[7:])
    assert result["sent"] == pytest.approx([0.3 * 2.0 + 0.1, 1.7 * 2.0 + 0.1])
    assert result["kept"] == "ClockUniform(clock='seconds', scale=2.0, offset=0.1)"  # no widget overwrote it
    assert result["widgets"] == ["uniform f"]
    saved = path.read_text()
    assert "translate = [0.25, 0.0, 0.0]" in saved and f"uniforms = {FIXED_F}\n" in saved
