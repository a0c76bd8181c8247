"""Loading benchmarks: scene files against ``tomllib``, model files against ``trimesh.load``.

    .venv/bin/python bench/loading.py [--quick] [--out FILE]     (also part of ``make bench``)

Each case times shaderlab and its baseline on the same file in the same run, alternating rounds so
the load other work puts on a shared machine hits both alike, and reports the best round of each
(the least disturbed; medians are in the JSON too), in CPU time. Files are generated here at run
time, nothing is downloaded:
- scenes of N ``[[nodes]]`` (shape, program, transform, material each), loaded with
  ``load_scene`` (parse, validate, every line lookup) against ``tomllib.loads`` of the same text;
- models: ``bench/models.py`` (run from here too).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

RESULTS = Path(__file__).parent / "results" / "loading.json"

# The bounds: 4000 nodes in at most 8x tomllib, and at most 5x the cost of 1000 nodes.
SCENE_BOUND_TOMLLIB = 8.0
SCENE_BOUND_GROWTH = 5.0


def scene_text(count: int) -> str:
    """A scene of ``count`` spheres on a grid, each its own table with a name, shape, program,
    position and colour: what a generated or exported scene looks like."""
    side = max(1, int(count ** 0.5))
    out = ['name = "grid"', "", "[camera]", f"position = [0.0, 0.0, {side * 0.6 + 2.0:.1f}]", ""]
    for i in range(count):
        x, y = (i % side - (side - 1) / 2) * 0.5, (i // side - (side - 1) / 2) * 0.5
        out += [
            "[[nodes]]",
            f'name = "n{i}"',
            'shape = { type = "sphere", radius = 0.2, longitude_splits = 12, latitude_splits = 6 }',
            f'program = "{"phong" if i % 2 else "diffuse"}"',
            f"translate = [{x}, {y}, 0.0]",
            f"material = {{ diffuse = [0.5, {i % 7 / 7:.3f}, 0.3], shininess = 20.0 }}",
            "",
        ]
    return "\n".join(out)


def best_of(fns: dict[str, Callable[[], object]], rounds: int) -> dict[str, list[float]]:
    """CPU seconds per call of each function, ``rounds`` times, alternating between them. Both
    sides run on one thread; CPU time, unlike wall time, does not count what other processes on a
    shared machine take of it (as bench/models.py measures too)."""
    times: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(rounds):
        for name, fn in fns.items():
            start = time.process_time()
            fn()
            times[name].append(time.process_time() - start)
    return times


def _ms(values: list[float]) -> dict[str, float]:
    return {"best": round(min(values) * 1000, 2), "median": round(statistics.median(values) * 1000, 2)}


def scene_case(count: int, folder: Path, rounds: int) -> dict:
    from shaderlab.scene import load_scene

    path = folder / f"grid{count}.toml"
    path.write_text(scene_text(count))
    scene = load_scene(path)
    assert len(scene.nodes) == count
    times = best_of({"shaderlab": lambda: load_scene(path),
                     "tomllib": lambda: tomllib.loads(path.read_text())}, rounds)
    ours, base = _ms(times["shaderlab"]), _ms(times["tomllib"])
    return {"nodes": count, "lines": path.read_text().count("\n") + 1, "load_scene_ms": ours, "tomllib_ms": base,
            "ratio": round(ours["best"] / base["best"], 2)}


def scene_cases(counts: tuple[int, ...], rounds: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cases = {str(n): scene_case(n, Path(tmp), rounds if n <= 1000 else max(2, rounds // 2)) for n in counts}
    out: dict = {"cases": cases}
    if "1000" in cases and "4000" in cases:
        out["growth_4000_over_1000"] = round(cases["4000"]["load_scene_ms"]["best"] / cases["1000"]["load_scene_ms"]["best"], 2)
    return out


def print_scenes(result: dict) -> None:
    print(f"{'scene nodes':>11} {'load_scene ms':>14} {'tomllib ms':>11} {'ratio':>6} {'bound':>6}")
    for name, case in result["cases"].items():
        bound = f"<= {SCENE_BOUND_TOMLLIB:g}" if name == "4000" else ""
        print(f"{name:>11} {case['load_scene_ms']['best']:>14.1f} {case['tomllib_ms']['best']:>11.1f} "
              f"{case['ratio']:>6.2f} {bound:>6}")
    if "growth_4000_over_1000" in result:
        print(f"4000 nodes cost {result['growth_4000_over_1000']:.2f}x 1000 nodes (bound <= {SCENE_BOUND_GROWTH:g})")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, few rounds (for the test suite)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    counts = (10, 100) if args.quick else (1000, 4000)
    results = {"scenes": scene_cases(counts, 2 if args.quick else 7)}
    print_scenes(results["scenes"])
    import models

    results["models"] = models.model_cases((2000,) if args.quick else (1_000_000,), 1 if args.quick else 3)
    results["model_bounds"] = models.BOUNDS
    models.print_models(results["models"])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
