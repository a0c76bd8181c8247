"""Reference images: the default scene with its demo sphere drawn by every built-in program.

Tolerance: 1 level of 255 per channel. Mesa's llvmpipe renders bit-identically run to run, so a
larger difference means the picture changed. After an intended change, regenerate with
``make references`` (pytest tests/test_references.py --update-references) and look at the PNGs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.render import render_image, save_png
from shaderlab.scene import apply_overrides, builtin_programs, load_scene

from helpers.images import assert_close

pytestmark = pytest.mark.gpu

REFERENCES = Path(__file__).parent / "references"
SIZE = (320, 180)


@pytest.mark.parametrize("program", sorted(builtin_programs()))
def test_default_scene_with_each_builtin_program(ctx, program, update_references):
    scene = load_scene("default")
    apply_overrides(scene, [f"demo={program}"])
    if program == "skybox":
        scene.find_node("demo").textures["cube_map"] = "sky"  # the sphere shows the sky it faces
    actual = render_image(scene, size=SIZE, ctx=ctx)
    ref = REFERENCES / f"default_{program}.png"
    if update_references:
        save_png(actual, ref)
        pytest.skip(f"wrote {ref}")
    if not ref.is_file():
        pytest.fail(f"no reference image {ref}; create it with `make references` and look at it")
    expected = np.asarray(Image.open(ref).convert("RGB"))
    assert_close(f"default_{program}", actual, expected, atol=1)
