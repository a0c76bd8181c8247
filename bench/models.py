"""Model loading against ``trimesh.load``: time and peak memory, on files generated here.

    .venv/bin/python bench/models.py [--triangles N ...] [--rounds R] [--quick] [--out FILE]

The model is a torus of about N triangles with texture coordinates, its surface rippled so that
some edges are sharper than the crease angle, written at run time (nothing is downloaded) as
- an OBJ without normals (``v``/``vt``/``f``): shaderlab computes crease normals;
- a GLB with normals and texcoords.
Two things of shaderlab's are timed, each against ``trimesh.load`` of the same file with the
arguments the loader passes it (``force="scene", process=False``: the cheapest reading trimesh
offers, so the strictest baseline), in the same alternating rounds:
- ``load``: ``load_model`` as it is (trimesh's parse plus shaderlab's normals and checks; tangents
  are left until something reads them);
- ``load_and_tangents``: ``load_model`` and then ``mesh.tangents``, what the first normal-mapped
  draw of a model pays (a phong draw never generates them).
The issue's bounds judge the OBJ on ``load_and_tangents`` ("normals, tangents and all") and the GLB
on ``load``, the other printed beside it. Best round of each, in CPU time (the machine is shared;
wall time is in the JSON too). Peak memory is traced separately (``tracemalloc``, which sees numpy's
buffers) for each on its own: shaderlab's peak includes trimesh's, since it calls it.

The JSON (``bench/results/models.json``) holds, per model (``obj_1000000``, ``glb_1000000``...):
``load_model_ms``, ``load_and_tangents_ms`` and ``trimesh_ms`` (best, median, best_wall),
``time_ratio`` and ``memory_ratio`` for both (``load``, ``load_and_tangents``), ``peak_mib``
(``shaderlab`` is the plain load's), and ``judged_on`` with ``bounds`` and ``within_bounds``.
"""

from __future__ import annotations

import argparse
import gc
import json
import statistics
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results" / "models.json"

# The bounds, as ratios to trimesh.load of the same file.
BOUNDS = {"obj_time": 2.5, "glb_time": 2.0, "peak_memory": 2.0}


def torus_grid(triangles: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions (V, 3), texcoords (V, 2) and faces (F, 3) of a rippled torus of about
    ``triangles`` faces; the seams carry duplicated vertices, as exported models do."""
    around = max(3, int(round((triangles / 8) ** 0.5)) * 2)
    tube = max(3, triangles // (2 * around))
    u, v = np.meshgrid(np.linspace(0.0, 1.0, around + 1), np.linspace(0.0, 1.0, tube + 1), indexing="ij")
    a, b = u * 2 * np.pi, v * 2 * np.pi
    # Ripples of a few cells, every fifth ring raised: creases for the crease-angle split to find.
    r = 0.4 + 0.02 * np.sin(a * 40) * np.cos(b * 12) + 0.03 * ((np.arange(around + 1) % 5 == 0)[:, None])
    x = (1.0 + r * np.cos(b)) * np.cos(a)
    z = (1.0 + r * np.cos(b)) * np.sin(a)
    y = r * np.sin(b)
    positions = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    texcoords = np.stack([u, v], axis=-1).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(around), np.arange(tube), indexing="ij")
    p00 = (i * (tube + 1) + j).ravel()
    p10, p01, p11 = p00 + tube + 1, p00 + 1, p00 + tube + 2
    faces = np.concatenate([np.stack([p00, p01, p11], 1), np.stack([p00, p11, p10], 1)])
    return positions, texcoords, faces


def write_obj(path: Path, positions: np.ndarray, texcoords: np.ndarray, faces: np.ndarray) -> None:
    f1 = faces + 1
    with path.open("w") as fh:
        fh.write("".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in positions.tolist()))
        fh.write("".join(f"vt {s:.6f} {t:.6f}\n" for s, t in texcoords.tolist()))
        fh.write("".join(f"f {a}/{a} {b}/{b} {c}/{c}\n" for a, b, c in f1.tolist()))


def write_glb(path: Path, positions: np.ndarray, texcoords: np.ndarray, faces: np.ndarray) -> None:
    import trimesh
    from trimesh.visual import TextureVisuals

    from shaderlab.geometry import vertex_normals

    # Normals given (trimesh's own computation needs scipy to be quick), so the export includes them.
    mesh = trimesh.Trimesh(positions, faces, vertex_normals=vertex_normals(positions, faces),
                           visual=TextureVisuals(uv=texcoords), process=False)
    path.write_bytes(trimesh.exchange.gltf.export_glb(trimesh.Scene(mesh), include_normals=True))


def _timed(fns: dict[str, Callable[[], object]], rounds: int) -> dict[str, list[tuple[float, float]]]:
    """(CPU seconds, wall seconds) of each call. On a shared machine CPU time is the fairer measure
    (both sides are single-threaded); wall time is reported beside it."""
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in fns}
    for _ in range(rounds):
        for name, fn in fns.items():
            gc.collect()
            cpu, start = time.process_time(), time.perf_counter()
            fn()
            times[name].append((time.process_time() - cpu, time.perf_counter() - start))
    return times


def _peak_mib(fn: Callable[[], object]) -> float:
    gc.collect()
    tracemalloc.start()
    try:
        result = fn()
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    del result
    return round(peak / 2**20, 1)


def model_case(path: Path, rounds: int) -> dict:
    import trimesh

    from shaderlab.assets import _models, load_model

    def ours() -> object:
        _models._load.cache_clear()  # the loader remembers files: time a fresh read each round
        return load_model(path)

    def ours_with_tangents() -> object:
        model = ours()
        model.mesh.tangents  # noqa: B018 (generated on this first read, binormals with them)
        return model

    def base() -> object:
        return trimesh.load(str(path), force="scene", process=False)

    model = ours()
    fns = {"load": ours, "load_and_tangents": ours_with_tangents, "trimesh": base}
    times = _timed(fns, rounds)
    peaks = {name: _peak_mib(fn) for name, fn in fns.items()}
    cpu = {k: [t[0] for t in v] for k, v in times.items()}
    wall = {k: [t[1] for t in v] for k, v in times.items()}

    def ms(name: str) -> dict:
        return {"best": round(min(cpu[name]) * 1000, 1), "median": round(statistics.median(cpu[name]) * 1000, 1),
                "best_wall": round(min(wall[name]) * 1000, 1)}

    ours_names = ("load", "load_and_tangents")
    time_ratio = {k: round(min(cpu[k]) / min(cpu["trimesh"]), 2) for k in ours_names}
    memory_ratio = {k: round(peaks[k] / peaks["trimesh"], 2) for k in ours_names}
    judged = "load_and_tangents" if path.suffix == ".obj" else "load"
    bounds = {"time": BOUNDS["obj_time"] if path.suffix == ".obj" else BOUNDS["glb_time"],
              "memory": BOUNDS["peak_memory"]}
    return {
        "file": path.name, "bytes": path.stat().st_size,
        "triangles": int(model.mesh.triangle_count), "vertices": int(model.mesh.vertex_count),  # type: ignore[attr-defined]
        "load_model_ms": ms("load"), "load_and_tangents_ms": ms("load_and_tangents"), "trimesh_ms": ms("trimesh"),
        "time_ratio": time_ratio,
        "wall_ratio": {k: round(min(wall[k]) / min(wall["trimesh"]), 2) for k in ours_names},
        "peak_mib": {"shaderlab": peaks["load"], "shaderlab_with_tangents": peaks["load_and_tangents"],
                     "trimesh": peaks["trimesh"]},
        "memory_ratio": memory_ratio,
        "judged_on": judged, "bounds": bounds,
        "within_bounds": {"time": time_ratio[judged] <= bounds["time"],
                          "memory": memory_ratio[judged] <= bounds["memory"]},
    }


def model_cases(sizes: tuple[int, ...], rounds: int) -> dict:
    out: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        for size in sizes:
            positions, texcoords, faces = torus_grid(size)
            for kind, write in (("obj", write_obj), ("glb", write_glb)):
                path = Path(tmp) / f"torus{size}.{kind}"
                write(path, positions, texcoords, faces)
                out[f"{kind}_{size}"] = model_case(path, rounds if size < 1_000_000 else max(2, rounds // 2))
                path.unlink()
    return out


def print_models(cases: dict) -> None:
    """One row per model and measure: the judged one marked with its bound."""
    print("CPU time, best round; ratios to trimesh.load of the same file in the same run:")
    print(f"{'model':<14} {'measure':<18} {'ms':>8} {'trimesh ms':>10} {'ratio':>6} {'bound':>7} "
          f"{'peak MiB':>9} {'trimesh':>8} {'ratio':>6} {'bound':>7}")
    for name, c in cases.items():
        for measure, key, peak in (("load", "load_model_ms", "shaderlab"),
                                   ("load_and_tangents", "load_and_tangents_ms", "shaderlab_with_tangents")):
            judged = c["judged_on"] == measure
            t_bound = f"<= {c['bounds']['time']}" if judged else "-"
            m_bound = f"<= {c['bounds']['memory']}" if judged else "-"
            verdict = ""
            if judged:
                ok = c["within_bounds"]
                verdict = "  ok" if ok["time"] and ok["memory"] else "  OVER: " + ", ".join(k for k, v in ok.items() if not v)
            print(f"{name if measure == 'load' else '':<14} {measure:<18} {c[key]['best']:>8.1f} "
                  f"{c['trimesh_ms']['best']:>10.1f} {c['time_ratio'][measure]:>6.2f} {t_bound:>7} "
                  f"{c['peak_mib'][peak]:>9.1f} {c['peak_mib']['trimesh']:>8.1f} {c['memory_ratio'][measure]:>6.2f} "
                  f"{m_bound:>7}{verdict}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--triangles", type=int, nargs="*", default=[1_000_000])
    parser.add_argument("--quick", action="store_true", help="a small model, one round (for the test suite)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    sizes = (2000,) if args.quick else tuple(args.triangles)
    cases = model_cases(sizes, 1 if args.quick else args.rounds)
    print_models(cases)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"models": cases, "bounds": BOUNDS}, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
