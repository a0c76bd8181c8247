"""Image comparison: the figures on images with known differences, the tolerance rules, the heat
map, and the exit codes of ``shaderlab compare`` and ``shaderlab render --compare``."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.compare import DEFAULT_MAX_DIFF, Tolerance, compare_images, diff_heatmap, load_rgb
from shaderlab.errors import AssetError


def image(h: int = 10, w: int = 20, value: int = 100, channels: int = 3) -> np.ndarray:
    return np.full((h, w, channels), value, dtype=np.uint8)


def save(path: Path, pixels: np.ndarray) -> Path:
    Image.fromarray(pixels).save(path)
    return path


def run_cli(cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    env.pop("PYTHONWARNINGS", None)
    return subprocess.run([sys.executable, "-m", "shaderlab", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=120, env=env)


# -- figures ---------------------------------------------------------------------------------------


def test_identical_images_have_zero_difference_and_infinite_psnr():
    a = np.random.default_rng(0).integers(0, 256, (12, 16, 3), dtype=np.uint8)
    r = compare_images(a, a.copy())
    assert r.max_diff == 0 and r.mean_diff == 0.0 and math.isinf(r.psnr) and r.over_share == 0.0
    assert r.passed and r.size == (16, 12)


def test_known_differences_give_known_figures():
    a = image(value=100)
    b = a.copy()
    b[0, 0] = (103, 100, 100)      # one pixel 3 levels off in one channel
    b[5, 5:10] = (101, 101, 101)   # five pixels 1 level off in every channel
    r = compare_images(b, a)
    assert r.max_diff == 3
    assert r.mean_diff == pytest.approx((3 + 5 * 3) / (10 * 20 * 3))
    mse = (9 + 5 * 3) / (10 * 20 * 3)
    assert r.psnr == pytest.approx(10 * math.log10(255**2 / mse))
    # Default threshold 1: only the 3-level pixel is "over"; the comparison fails on it.
    from shaderlab.cli._compare import _DEFAULT_MAX_DIFF_TEXT

    assert DEFAULT_MAX_DIFF == 1 and _DEFAULT_MAX_DIFF_TEXT == str(DEFAULT_MAX_DIFF)  # what --help says
    assert r.over_share == pytest.approx(1 / 200) and not r.passed
    assert compare_images(b, a, Tolerance(max_diff=3)).passed
    r2 = compare_images(b, a, Tolerance(max_diff=0))
    assert r2.over_share == pytest.approx(6 / 200) and not r2.passed


def test_psnr_only_and_both_tolerances():
    a = image(value=0)
    b = image(value=10)  # MSE 100: PSNR = 10 log10(65025 / 100) = 28.13 dB
    assert compare_images(a, b, Tolerance(min_psnr=28.0)).passed        # max_diff not checked
    assert not compare_images(a, b, Tolerance(min_psnr=29.0)).passed
    assert not compare_images(a, b, Tolerance(max_diff=5, min_psnr=28.0)).passed  # both must hold
    assert compare_images(a, b, Tolerance(max_diff=10, min_psnr=28.0)).passed
    assert Tolerance(min_psnr=28.0).describe() == "PSNR >= 28 dB"
    assert Tolerance(max_diff=2, min_psnr=30).describe() == "max difference <= 2 and PSNR >= 30 dB"


def test_alpha_is_compared_when_either_image_has_it():
    rgb = image()
    rgba = image(channels=4, value=100)
    rgba[..., 3] = 255
    assert compare_images(rgb, rgba).max_diff == 0  # no alpha means opaque
    rgba[0, 0, 3] = 0
    assert compare_images(rgb, rgba).max_diff == 255


def test_different_sizes_and_bad_arrays_are_asset_errors():
    with pytest.raises(AssetError, match=r"different sizes: A is 20x10, B is 10x20 \(render at the reference's "
                                         r"size, e\.g\. --size 10x20\)"):
        compare_images(image(10, 20), image(20, 10), names=("A", "B"))
    with pytest.raises(AssetError, match=r"expected \(H, W, 3\|4\) uint8"):
        compare_images(image().astype(np.float32), image())


def test_heatmap_marks_only_the_pixels_that_differ():
    a = image(value=200)
    b = a.copy()
    b[2, 3] = (201, 200, 200)
    b[7, 15] = (0, 0, 0)
    heat = diff_heatmap(b, a)
    assert heat.shape == (10, 20, 3) and heat.dtype == np.uint8
    equal = np.ones((10, 20), dtype=bool)
    equal[2, 3] = equal[7, 15] = False
    assert (heat[equal] == 50).all()  # the first image at a quarter brightness
    assert heat[7, 15].min() > 200  # 200 levels: near the white end
    small = heat[2, 3].astype(int)
    assert small[2] > small[0] and small[2] > small[1]  # one level: blue


def test_load_rgb_reads_files_and_names_bad_ones(tmp_path: Path):
    save(tmp_path / "a.png", image())
    assert load_rgb(tmp_path / "a.png").shape == (10, 20, 3)
    Image.fromarray(image(channels=4)).save(tmp_path / "b.png")
    assert load_rgb(tmp_path / "b.png").shape == (10, 20, 4)
    (tmp_path / "bad.png").write_bytes(b"not a png")
    with pytest.raises(AssetError, match=r"cannot read image .*bad\.png"):
        load_rgb(tmp_path / "bad.png")
    with pytest.raises(AssetError, match=r"image not found: .*missing\.png"):
        load_rgb(tmp_path / "missing.png")


# -- the command line ------------------------------------------------------------------------------


def test_compare_exit_codes_and_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    a = save(tmp_path / "a.png", image(value=100))
    near = image(value=100)
    near[0, 0, 0] = 101
    b = save(tmp_path / "b.png", near)
    far = image(value=100)
    far[0:5, 0:4] = 140
    c = save(tmp_path / "c.png", far)

    assert main(["compare", str(a), str(a)]) == 0
    out = capsys.readouterr().out
    assert "max difference:  0 levels" in out and "PSNR:            inf dB" in out and "result:          ok" in out

    assert main(["compare", str(a), str(b)]) == 0  # 1 level is within the default
    assert main(["compare", str(a), str(b), "--max-diff", "0"]) == 1
    capsys.readouterr()
    diff = tmp_path / "out" / "diff.png"
    assert main(["compare", str(a), str(c), "--diff", str(diff)]) == 1
    out = capsys.readouterr().out
    assert "max difference:  40 levels" in out and "10.000% of pixels (20 of 200)" in out
    assert "FAIL (allowed: max difference <= 1)" in out and f"diff:            {diff}" in out
    with Image.open(diff) as img:
        assert img.size == (20, 10)
    assert main(["compare", str(a), str(c), "--max-diff", "40"]) == 0
    assert main(["compare", str(a), str(c), "--min-psnr", "20"]) == 0
    assert main(["compare", str(a), str(c), "--min-psnr", "40"]) == 1


def test_compare_bad_input_exits_1_with_one_message(tmp_path: Path):
    save(tmp_path / "a.png", image(10, 20))
    save(tmp_path / "small.png", image(5, 5))
    (tmp_path / "junk.png").write_bytes(b"junk")
    for args, part in (
        (("a.png", "small.png"), "different sizes: a.png is 20x10, small.png is 5x5"),
        (("a.png", "junk.png"), "cannot read image"),
        (("a.png", "missing.png"), "image not found"),
        (("a.png", "a.png", "--diff", "d.jpg"), "give a file name ending in .png"),
    ):
        result = run_cli(tmp_path, "compare", *args)
        assert result.returncode == 1, result.stdout + result.stderr
        assert result.stderr.startswith("shaderlab: error: ") and part in result.stderr, result.stderr
        assert "Traceback" not in result.stderr
    result = run_cli(tmp_path, "compare", "a.png", "a.png", "--max-diff", "300")
    assert result.returncode == 2 and "between 0 and 255" in result.stderr


@pytest.mark.gpu
def test_render_compare_checks_a_fresh_render(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    ref = tmp_path / "ref.png"
    assert main(["render", "sphere", "--size", "48x32", "-o", str(ref)]) == 0
    capsys.readouterr()
    out = tmp_path / "again.png"
    assert main(["render", "sphere", "--size", "48x32", "-o", str(out), "--compare", str(ref)]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0] == str(out) and "PSNR:            inf dB" in text
    diff = tmp_path / "diff.png"
    changed = ["render", "sphere", "--size", "48x32", "-o", str(out), "--compare", str(ref),
               "--set", "sphere.shininess_value=2.0", "--diff", str(diff)]
    assert main(changed) == 1
    assert "FAIL" in capsys.readouterr().out and diff.is_file()
    assert main(["render", "sphere", "--size", "40x40", "-o", str(out), "--compare", str(ref)]) == 1
    assert "different sizes" in capsys.readouterr().err
    # Without --size it renders at the reference's size.
    assert main(["render", "sphere", "-o", str(out), "--compare", str(ref)]) == 0
    assert "(48x32)" in capsys.readouterr().out
    assert main(["render", "sphere", "-o", str(out), "--compare", str(tmp_path / "none.png")]) == 1
    assert main(["render", "sphere", "-o", str(out), "--max-diff", "3"]) == 2  # without --compare: usage
