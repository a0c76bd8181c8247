"""The examples/ folder runs: each script in a fresh process, writing into a temporary folder."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SCRIPTS = sorted(EXAMPLES.glob("*.py"))


def test_there_are_examples():
    assert {p.name for p in SCRIPTS} >= {"render_default.py", "notebook_loop.py", "scene_in_code.py"}


@pytest.mark.gpu
@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_example_runs(script: Path, tmp_path: Path):
    out = tmp_path / "out dir"
    done = subprocess.run([sys.executable, str(script), str(out)], cwd=tmp_path, capture_output=True, text=True,
                          timeout=240)
    assert done.returncode == 0, f"{script.name} failed:\n{done.stdout}\n{done.stderr}"
    pictures = sorted(out.glob("*.png"))
    assert pictures, f"{script.name} wrote no picture"
    for picture in pictures:
        with Image.open(picture) as image:
            pixels = image.convert("RGB").getextrema()
        assert any(high - low > 20 for low, high in pixels), f"{picture.name} is one flat colour"
