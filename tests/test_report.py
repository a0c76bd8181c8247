"""The HTML report: rows and their verdicts, a page that needs nothing beside it, the exit status of
``shaderlab report``, and the page as headless Chromium shows it (every image decoded)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import main
from shaderlab.compare import Tolerance
from shaderlab.report import compare_row, error_row, png_data_uri, render_report


def pixels(value: int, h: int = 12, w: int = 16) -> np.ndarray:
    return np.full((h, w, 3), value, dtype=np.uint8)


def save(path: Path, a: np.ndarray) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(a).save(path)
    return path


# -- pure ------------------------------------------------------------------------------------------


def test_rows_get_the_right_status(tmp_path: Path):
    tol = Tolerance()
    save(tmp_path / "same.png", pixels(80))
    save(tmp_path / "other.png", pixels(120))
    save(tmp_path / "small.png", pixels(80, 4, 4))
    assert compare_row("same", "s", pixels(80), tmp_path / "same.png", tol).status == "pass"
    fail = compare_row("other", "o", pixels(80), tmp_path / "other.png", tol)
    assert fail.status == "fail" and fail.comparison is not None and fail.comparison.max_diff == 40
    assert fail.diff is not None and fail.diff.shape == (12, 16, 3)
    missing = compare_row("gone", "g", pixels(80), tmp_path / "gone.png", tol)
    assert missing.status == "missing" and "gone.png" in missing.message and missing.render is not None
    sizes = compare_row("small", "sm", pixels(80), tmp_path / "small.png", tol)
    assert sizes.status == "error" and "different sizes" in sizes.message and sizes.reference is not None


def test_page_is_self_contained_and_escapes_text(tmp_path: Path):
    save(tmp_path / "a.png", pixels(10))
    rows = [
        compare_row("a", "scene a", pixels(10), tmp_path / "a.png", Tolerance()),
        compare_row("b", "scene b", pixels(10), tmp_path / "b.png", Tolerance()),
        error_row("c<script>", "scene <c>", "shader.frag:3: error: 'x' & <y>"),
    ]
    page = render_report(rows, title="CI <run>")
    assert page.startswith("<!DOCTYPE html>") and "<title>CI &lt;run&gt;</title>" in page
    srcs = re.findall(r'src="([^"]*)"', page)
    assert len(srcs) == 3 + 1  # a: reference, render, diff; b: render only
    assert all(s.startswith("data:image/png;base64,") for s in srcs)
    assert "http" not in page.replace("http-equiv", "") and "<link" not in page and "<script" not in page
    assert "&#x27;x&#x27; &amp; &lt;y&gt;" in page and "c&lt;script&gt;" in page
    assert 'data-status="error"' in page and "3 comparisons: 1 passed, 1 missing, 1 could not render" in page


def test_data_uri_round_trips():
    import base64
    import io

    a = np.random.default_rng(3).integers(0, 256, (5, 7, 3), dtype=np.uint8)
    uri = png_data_uri(a)
    back = np.asarray(Image.open(io.BytesIO(base64.b64decode(uri.split(",", 1)[1]))))
    assert np.array_equal(back, a)


# -- the command -----------------------------------------------------------------------------------


@pytest.fixture
def references(tmp_path: Path, ctx) -> Path:
    """References for `sphere` (matching) and `shapes` (deliberately wrong); none for `default`."""
    from shaderlab.render import render_image
    from shaderlab.scene import load_scene

    refs = tmp_path / "refs"
    save(refs / "sphere.png", render_image(load_scene("sphere"), size=(64, 36), ctx=ctx))
    wrong = render_image(load_scene("shapes"), size=(64, 36), ctx=ctx).copy()
    wrong[10:20, 10:30] = (255, 0, 255)
    save(refs / "shapes.png", wrong)
    return refs


@pytest.mark.gpu
def test_report_exit_status_says_pass_fail_or_missing(tmp_path: Path, references: Path, capsys):
    out = tmp_path / "r.html"
    common = ["--references", str(references), "--size", "64x36", "-o", str(out)]
    assert main(["report", "sphere", *common]) == 0
    assert main(["report", "sphere", "shapes", *common]) == 1
    assert main(["report", "sphere", "default", *common]) == 3
    err = capsys.readouterr().err
    assert "missing: default: no reference image" in err
    assert main(["report", "sphere", "nosuch", *common]) == 1  # a scene that does not load is a row
    assert 'data-name="nosuch"' in out.read_text()
    assert main(["report", "default", *common, "--write-missing"]) == 3
    assert (references / "default.png").is_file()
    assert main(["report", "default", *common]) == 0


@pytest.mark.gpu
def test_report_programs_names_rows_scene_program(tmp_path: Path, ctx, capsys):
    from shaderlab.render import render_image
    from shaderlab.scene import apply_overrides, builtin_programs, load_scene

    refs = tmp_path / "refs"
    scene = load_scene("default")
    apply_overrides(scene, ["demo=phong"])
    save(refs / "default_phong.png", render_image(scene, size=(48, 27), ctx=ctx))
    out = tmp_path / "p.html"
    status = main(["report", "default", "--programs", "--references", str(refs), "--size", "48x27", "-o", str(out)])
    assert status == 3  # phong passes; the others have no reference
    page = out.read_text()
    for program in builtin_programs():
        assert f'data-name="default_{program}"' in page
    assert re.search(r'data-name="default_phong" data-status="pass"', page)
    assert main(["report", "default", "--node", "demo", "--references", str(refs), "-o", str(out)]) == 2  # usage
    assert "--node picks the nodes --programs redraws" in capsys.readouterr().err


@pytest.mark.gpu
def test_report_programs_passes_against_the_shipped_references(tmp_path: Path, capsys):
    # The documented command: every row, default_skybox included (the demo sphere drawn with `skybox`
    # must get the scene's cube map, as the reference was made, not draw black).
    refs = Path(__file__).parent / "references"
    out = tmp_path / "r.html"
    assert main(["report", "default", "--programs", "--references", str(refs), "-o", str(out)]) == 0
    assert "9 rows: 9 passed" in capsys.readouterr().out
    assert re.search(r'data-name="default_skybox" data-status="pass"', out.read_text())


def test_report_argument_mistakes(tmp_path: Path, capsys):
    assert main(["report", "sphere", "--references", str(tmp_path), "-o", str(tmp_path / "r.txt")]) == 1
    assert "ending in .html" in capsys.readouterr().err
    assert main(["report", "sphere", "--references", str(tmp_path), "--diff", "d.png"]) == 2  # usage
    assert "heat map in every row" in capsys.readouterr().err


# -- in a browser ----------------------------------------------------------------------------------


@pytest.mark.gpu
def test_report_page_loads_in_chromium_with_every_image(tmp_path: Path, references: Path, browser, capsys):
    from selenium.webdriver.common.by import By

    out = tmp_path / "report.html"
    status = main(["report", "sphere", "shapes", "default", "--references", str(references),
                   "--size", "64x36", "-o", str(out)])
    assert status == 1
    browser.get(out.as_uri())
    assert browser.execute_script("return document.readyState") == "complete"
    assert browser.title == "shaderlab report"
    images = browser.find_elements(By.TAG_NAME, "img")
    assert len(images) == 3 + 3 + 1  # pass: 3, fail: 3, missing: the render only
    for img in images:
        done, width = browser.execute_script("return [arguments[0].complete, arguments[0].naturalWidth]", img)
        assert done and width == 64, img.get_attribute("alt")
    rows = {r.get_attribute("data-name"): r for r in browser.find_elements(By.CSS_SELECTOR, "tr.row")}
    assert set(rows) == {"sphere", "shapes", "default"}
    badge = {name: row.find_element(By.CSS_SELECTOR, ".badge").text for name, row in rows.items()}
    assert badge == {"sphere": "pass", "shapes": "FAIL", "default": "missing"}
    assert "no reference" in rows["default"].text
    assert "PSNR" in rows["shapes"].text and "inf dB" in rows["sphere"].text.replace("∞", "inf")
    summary = browser.find_element(By.ID, "summary")
    assert summary.get_attribute("data-status") == "fail"
    assert "1 passed, 1 failed, 1 missing" in summary.text
    browser.save_screenshot(str(tmp_path / "report.png"))
    assert (tmp_path / "report.png").stat().st_size > 0


def test_compare_report_and_starter_need_no_gl():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['moderngl'] = None\n"
        "import numpy as np\n"
        "from shaderlab import compare, report, starter\n"
        "a = np.zeros((4, 4, 3), np.uint8)\n"
        "r = compare.compare_images(a, a)\n"
        "page = report.render_report([report.ReportRow('x', 'x', 'pass', a, a, compare.diff_heatmap(a, a), r)])\n"
        "print(r.passed, 'data:image/png;base64,' in page, 'scene.toml' in starter.starter_files())\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["True", "True", "True"]
