"""The load progress bar: on a terminal, only past a second, gone afterwards; never in a pipe."""

from __future__ import annotations

import io

import pytest

from shaderlab.cli import _progress, main
from shaderlab.cli._progress import load_progress


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_load_past_the_delay_shows_its_stage_and_count():
    out = _Terminal()
    with load_progress("render", stream=out, delay=0.0) as progress:
        progress("reading nodes", 5, 10)
        assert progress.shown
    text = out.getvalue()
    assert "render: reading nodes" in text and "5/10" in text


def test_a_quick_load_draws_nothing():
    out = _Terminal()
    with load_progress("render", stream=out, delay=60.0) as progress:
        for i in range(100):
            progress("reading nodes", i, 100)
        assert not progress.shown
    assert out.getvalue() == ""


def test_a_pipe_gets_no_bar_however_long_the_load():
    out = io.StringIO()  # not a terminal
    with load_progress("render", stream=out, delay=0.0) as progress:
        progress("reading nodes", 1, 2)
        assert not progress.shown
    assert out.getvalue() == ""


@pytest.mark.gpu
def test_render_reports_its_load_on_a_terminal(monkeypatch, tmp_path, capsys):
    terminal = _Terminal()
    monkeypatch.setattr(_progress, "DELAY_S", 0.0)
    monkeypatch.setattr("sys.stderr", terminal)
    scene = tmp_path / "grid.toml"
    scene.write_text("\n".join(f'[[nodes]]\nname = "n{i}"\nshape = {{ type = "sphere" }}\n' for i in range(50)))
    assert main(["render", str(scene), "--size", "8x8", "-o", str(tmp_path / "grid.png")]) == 0
    assert (tmp_path / "grid.png").is_file()
    assert "render: " in terminal.getvalue()
