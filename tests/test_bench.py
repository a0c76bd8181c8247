"""The benchmarks still run and still compare like with like (no timings are asserted here)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"


@pytest.mark.gpu
def test_renderer_benchmark_runs_and_draws_what_the_baseline_draws(tmp_path):
    out = tmp_path / "bench.json"
    run = subprocess.run([sys.executable, str(BENCH / "run.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    for name, draws, unbatched in (("default_1280x720", 2, 2), ("grid1000_64x64", 1000, 1000),
                                   ("diffuse_tiles1000_64x64", 1, 1000), ("diffuse_grid1000_64x64", 1, 1000)):
        case = result["cases"][name]
        assert (case["draw_calls"], case["draw_calls_unbatched"]) == (draws, unbatched)
        # The plain moderngl loop must draw the same picture, or the ratio means nothing.
        assert case["max_pixel_difference"] <= 1
        assert case["shaderlab_ms"]["median"] > 0 and case["moderngl_ms"]["median"] > 0
    assert result["sphere_1000x1000"]["vertices"] == 1002 * 1002


@pytest.mark.gpu
def test_reload_latency_benchmark_sees_its_reloads(display, tmp_path):
    out = tmp_path / "latency.json"
    run = subprocess.run([sys.executable, str(BENCH / "reload_latency.py"), "--saves", "2", "--out", str(out)],
                         env=display.env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["saves"] == 2 and result["save_to_frame_ms"]["median"] > 0


@pytest.mark.gpu
def test_idle_viewer_benchmark_measures_both_viewers(display, tmp_path):
    out = tmp_path / "idle.json"
    run = subprocess.run([sys.executable, str(BENCH / "idle_viewer.py"), "--seconds", "0.5", "--settle", "0.2",
                          "--out", str(out)], env=display.env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    # The viewer that draws every frame used some CPU: the measurement read the right process.
    assert result["drawing_cores"] > 0 and result["still_cores"] >= 0 and result["seconds"] == 0.5


def test_loading_benchmark_loads_what_it_generates(tmp_path):
    out = tmp_path / "loading.json"
    run = subprocess.run([sys.executable, str(BENCH / "loading.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    for count in ("10", "100"):
        case = result["scenes"]["cases"][count]
        assert case["nodes"] == int(count) and case["lines"] > 6 * int(count)
        assert case["load_scene_ms"]["best"] > 0 and case["tomllib_ms"]["best"] > 0
    for kind in ("obj", "glb"):  # generated, loaded by both, the same triangles
        case = result["models"][f"{kind}_2000"]
        assert 1900 <= case["triangles"] <= 2100 and case["load_model_ms"]["best"] > 0 and case["trimesh_ms"]["best"] > 0
        assert case["peak_mib"]["shaderlab"] > 0 and case["peak_mib"]["trimesh"] > 0


def test_preprocess_benchmark_reads_every_case(tmp_path):
    out = tmp_path / "preprocess.json"
    run = subprocess.run([sys.executable, str(BENCH / "preprocess.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    cases = json.loads(out.read_text())["cases"]
    assert set(cases) == {"line_comments", "block_comment", "one_long_line", "code"}
    for case in cases.values():
        assert case["megabytes"] > 0.8
        assert all(case[part]["mb_per_s"] > 0 for part in ("read", "preprocess", "checks"))


@pytest.mark.gpu
def test_scaling_benchmark_writes_its_table_and_plot(tmp_path):
    out, png = tmp_path / "scale.json", tmp_path / "scale.png"
    run = subprocess.run([sys.executable, str(BENCH / "scale.py"), "--quick", "--out", str(out), "--plot", str(png)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert [row["nodes"] for row in result["scenes"]] == [1, 10, 100]
    assert [row["draw_calls"] for row in result["scenes"]] == [1, 10, 100]
    for row in result["scenes"] + result["models"]:
        for key in ("load_ms", "first_frame_ms", "plain_first_frame_ms", "steady_frame_ms", "plain_steady_frame_ms"):
            assert row[key] > 0, key
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.gpu
def test_cold_start_benchmark_draws_the_plain_scripts_picture(tmp_path):
    out = tmp_path / "cold.json"
    run = subprocess.run([sys.executable, str(BENCH / "cold_start.py"), "--rounds", "1", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["max_pixel_difference"] == 0  # the same picture, or the ratio means nothing
    assert result["cpu_s"]["shaderlab"] > 0 and result["cpu_s"]["plain"] > 0
    assert result["list_imports"] == {"numpy": False, "PIL": False}


@pytest.mark.gpu
def test_gif_benchmark_writes_both_outputs_and_measures_both_quantizers(tmp_path):
    out = tmp_path / "gif.json"
    run = subprocess.run([sys.executable, str(BENCH / "gif_speed.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    cases = json.loads(out.read_text())["cases"]
    assert sorted(cases) == ["default_64x36", "plasma_64x36"]
    for case in cases.values():
        assert case["frames"] == 2 and case["gif_bytes"] > 0 and case["ratio"] > 0
        # Both quantizers measured on the same frames; neither is lossless on these.
        assert 15.0 < case["psnr_db"]["fastoctree"] < 99.0 and 15.0 < case["psnr_db"]["median_cut"] < 99.0


@pytest.mark.gpu
def test_vertex_draw_benchmark_draws_what_the_fragment_alone_draws(tmp_path):
    out = tmp_path / "vertex.json"
    run = subprocess.run([sys.executable, str(BENCH / "vertex_draws.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["max_pixel_difference"] <= 1 and result["draw_calls"] == 2
    assert result["shaderlab_ms"]["best"] > 0 and result["moderngl_ms"]["best"] > 0


@pytest.mark.gpu
def test_passes_benchmark_draws_what_the_plain_two_passes_draw(tmp_path):
    out = tmp_path / "passes.json"
    run = subprocess.run([sys.executable, str(BENCH / "passes.py"), "--quick", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["passes"] == 2 and result["draw_calls"] == 3  # the sphere, the sky, the post triangle
    assert result["max_pixel_difference"] <= 1
    assert result["shaderlab_ms"]["median"] > 0 and result["moderngl_ms"]["median"] > 0


@pytest.mark.gpu
def test_check_speed_benchmark_times_both_checkers_and_a_watched_save(tmp_path):
    import shutil

    if shutil.which("glslangValidator") is None:
        pytest.skip("glslangValidator is not installed: the benchmark has nothing to compare with")
    out = tmp_path / "check.json"
    run = subprocess.run([sys.executable, str(BENCH / "check_speed.py"), "--rounds", "1", "--saves", "2",
                          "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(out.read_text())
    assert result["check"]["cpu_min_s"] > 0 and result["glslang"]["cpu_min_s"] > 0
    assert result["check_edited"]["cpu_min_s"] > 0 and result["cpu_ratios"]["check_edited"] > 0
    # What check's own process imported: none of these (subprocess where the worker is forked).
    assert result["check_imports"] == {"numpy": False, "moderngl": False, "logging": False, "shutil": False,
                                       "subprocess": sys.platform != "linux"}
    assert result["watch_save_to_report_s"]["min"] > 0
