"""One clock: the live clock's rules (pure), and headless renders where every time uniform of the
conventions table reads the same clock, ``--at`` picks the frame and frame i of ``--time`` equals
``--at i/FPS``."""

from __future__ import annotations

import datetime
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.clock import Clock, FrameInputs, date_of, inputs_at, shadertoy_mouse

SIZE = (8, 6)


def test_the_clock_module_is_pure():
    code = "import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None; import shaderlab.clock"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_live_clock_runs_by_wall_time_pauses_scrubs_and_resets():
    clock = Clock(now=100.0)
    assert clock.tick(100.5) == pytest.approx(0.5) and clock.frame == 1
    assert clock.time_delta == pytest.approx(0.5)
    clock.pause()
    assert clock.tick(107.0) == pytest.approx(0.5) and clock.time_delta == 0.0 and clock.frame == 1
    clock.resume(110.0)  # the time spent paused does not count
    assert clock.tick(110.25) == pytest.approx(0.75) and clock.frame == 2
    clock.speed = 2.0
    assert clock.tick(111.25) == pytest.approx(2.75)
    assert clock.toggle(111.25) is False and clock.paused
    assert clock.toggle(120.0) is True and clock.tick(120.5) == pytest.approx(3.75)
    clock.seek(10.0)
    assert clock.time == 10.0
    clock.speed = -1.0  # running backwards stops at 0
    clock.tick(200.0)
    assert clock.time == 0.0
    clock.reset()
    assert (clock.time, clock.frame, clock.time_delta) == (0.0, 0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        clock.seek(float("nan"))


def test_headless_inputs_and_dates():
    at = inputs_at(2.5, fps=30.0)
    assert at == FrameInputs(time=2.5, time_delta=1 / 30, frame=75, date=(2000.0, 0.0, 1.0, 2.5))
    assert all(inputs_at(i / 24, 24.0).frame == i for i in range(200))
    with pytest.raises(ValueError):
        inputs_at(1.0, fps=0.0)
    moment = datetime.datetime(2026, 12, 15, 1, 2, 3, 500000)
    assert date_of(moment) == (2026.0, 11.0, 15.0, 3723.5)
    assert Clock(0.0).inputs(moment=moment).date == (2026.0, 11.0, 15.0, 3723.5)


def test_shadertoy_mouse_convention():
    click = shadertoy_mouse((10.0, 20.0), True, False, (0.0, 0.0, 0.0, 0.0))
    assert click == (10.0, 20.0, 10.0, 20.0)  # the click's frame: all positive
    drag = shadertoy_mouse((30.0, 5.0), True, True, click)
    assert drag == (30.0, 5.0, 10.0, -20.0)  # held: the click stays, w negative
    up = shadertoy_mouse((50.0, 50.0), False, True, drag)
    assert up == (30.0, 5.0, -10.0, -20.0)  # released: xy stay, zw negative
    assert shadertoy_mouse(None, False, False, up) == up
    assert shadertoy_mouse(None, True, True, up) == up  # held outside the view: nothing moves


# -- headless renders --------------------------------------------------------------------------

_CLOCK_FRAG = """\
#version 410
uniform float time;
uniform float u_time;
uniform float iTime;
uniform float elapsed_time_s;
uniform int iFrame;
uniform float iTimeDelta;
uniform vec4 iDate;
out vec4 frag_color;
void main() {
    // Each channel a different reader of the one clock; blue 1 where they all agree.
    bool agree = abs(time - u_time) < 1e-6 && abs(time - iTime) < 1e-6 && abs(time - elapsed_time_s) < 1e-6
                 && abs(iDate.w - time) < 1e-3;
    frag_color = vec4(fract(iTime), float(iFrame) / 255.0, agree ? iTimeDelta * 10.0 : 0.0, 1.0);
}
"""


def _clock_scene(tmp_path: Path) -> Path:
    (tmp_path / "clock.vert").write_text(textwrap.dedent("""\
        #version 410
        layout(location = 0) in vec3 vertex;
        void main() { gl_Position = vec4(vertex.xy * 4.0, 0.0, 1.0); }
    """))
    (tmp_path / "clock.frag").write_text(_CLOCK_FRAG)
    path = tmp_path / "clock.toml"
    path.write_text(textwrap.dedent("""\
        [programs.clock]
        vertex = "clock.vert"
        fragment = "clock.frag"
        [[nodes]]
        name = "screen"
        shape = { type = "quad" }
        program = "clock"
    """))
    return path


def _png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


@pytest.mark.gpu
def test_render_at_sets_every_time_uniform_from_one_clock(tmp_path: Path):
    scene = _clock_scene(tmp_path)
    for at, fps in ((0.0, 30.0), (1.25, 30.0), (2.75, 10.0)):
        out = tmp_path / f"at_{at}.png"
        assert main(["render", str(scene), "--size", "8x6", "--at", str(at), "--fps", str(fps), "-o", str(out)]) == 0
        r, g, b = _png(out)[3, 4]
        assert abs(r - round((at % 1.0) * 255)) <= 1, (at, r)
        assert g == round(at * fps), (at, g)  # iFrame: the frame number at that time
        assert abs(b - round(10.0 / fps * 255)) <= 1, (at, b)  # all readers agree; iTimeDelta one frame


@pytest.mark.gpu
def test_frame_i_of_a_time_sequence_equals_render_at_i_over_fps(tmp_path: Path):
    scene = _clock_scene(tmp_path)
    frames = tmp_path / "frames"
    assert main(["render", str(scene), "--size", "8x6", "--time", "--frames", "6", "--fps", "12", "-o", str(frames)]) == 0
    for i in range(6):
        single = tmp_path / f"single_{i}.png"
        assert main(["render", str(scene), "--size", "8x6", "--at", str(i / 12), "--fps", "12", "-o", str(single)]) == 0
        assert np.array_equal(_png(frames / f"frame_{i:04d}.png"), _png(single)), i
    assert _png(frames / "frame_0005.png")[3, 4, 1] == 5


def test_render_at_rejects_a_negative_or_odd_time(capsys):
    for bad in ("-1", "nan", "soon"):
        with pytest.raises(SystemExit):
            main(["render", "default", "--at", bad])
        assert "--at" in capsys.readouterr().err


@pytest.mark.gpu
def test_shadertoy_frame_rate_and_frame_follow_the_sequence_fps(tmp_path: Path):
    toy = tmp_path / "rate.frag"
    toy.write_text("void mainImage(out vec4 o, in vec2 p) { o = vec4(iFrameRate / 255.0, float(iFrame) / 255.0, 0.0, 1.0); }\n")
    out = tmp_path / "rate.png"
    assert main(["render", str(toy), "--size", "2x2", "--at", "2", "--fps", "24", "-o", str(out)]) == 0
    assert tuple(_png(out)[0, 0]) == (24, 48, 0)
