"""Model loading against ``trimesh.load``: time and peak memory, on files generated here.

    .venv/bin/python bench/models.py [--triangles N ...] [--quick] [--out FILE]

The model is a torus of about N triangles with texture coordinates, its surface rippled so that
some edges are sharper than the crease angle, written at run time (nothing is downloaded) as
- an OBJ without normals (``v``/``vt``/``f``): shaderlab computes crease normals and tangents;
- a GLB with normals and texcoords: shaderlab computes tangents.
``load_model`` (trimesh's parse plus shaderlab's normals, tangents and checks) is timed against
``trimesh.load`` of the same file with the same arguments the loader passes it (``force="scene",
process=False``: the cheapest reading trimesh offers, so the strictest baseline), in alternating
rounds, best round of each, in CPU time (the machine is shared; wall time is in the JSON too). Peak memory is traced separately (``tracemalloc``, which sees numpy's
buffers) for each on its own: shaderlab's peak includes trimesh's, since it calls it.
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

    def base() -> object:
        return trimesh.load(str(path), force="scene", process=False)

    model = ours()
    times = _timed({"shaderlab": ours, "trimesh": base}, rounds)
    peaks = {"shaderlab": _peak_mib(ours), "trimesh": _peak_mib(base)}
    cpu = {k: [t[0] for t in v] for k, v in times.items()}
    wall = {k: [t[1] for t in v] for k, v in times.items()}
    return {
        "file": path.name, "bytes": path.stat().st_size,
        "triangles": int(model.mesh.triangle_count), "vertices": int(model.mesh.vertex_count),
        "load_model_ms": {"best": round(min(cpu["shaderlab"]) * 1000, 1),
                          "median": round(statistics.median(cpu["shaderlab"]) * 1000, 1),
                          "best_wall": round(min(wall["shaderlab"]) * 1000, 1)},
        "trimesh_ms": {"best": round(min(cpu["trimesh"]) * 1000, 1),
                       "median": round(statistics.median(cpu["trimesh"]) * 1000, 1),
                       "best_wall": round(min(wall["trimesh"]) * 1000, 1)},
        "time_ratio": round(min(cpu["shaderlab"]) / min(cpu["trimesh"]), 2),
        "wall_ratio": round(min(wall["shaderlab"]) / min(wall["trimesh"]), 2),
        "peak_mib": peaks, "memory_ratio": round(peaks["shaderlab"] / peaks["trimesh"], 2),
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
    print("CPU time, best round:")
    print(f"{'model':<12} {'triangles':>9} {'load_model ms':>14} {'trimesh ms':>11} {'ratio':>6} {'bound':>6} "
          f"{'peak MiB':>9} {'trimesh':>8} {'ratio':>6}")
    for name, c in cases.items():
        bound = BOUNDS["obj_time"] if name.startswith("obj") else BOUNDS["glb_time"]
        print(f"{name:<12} {c['triangles']:>9} {c['load_model_ms']['best']:>14.1f} {c['trimesh_ms']['best']:>11.1f} "
              f"{c['time_ratio']:>6.2f} {'<= ' + str(bound):>6} {c['peak_mib']['shaderlab']:>9.1f} "
              f"{c['peak_mib']['trimesh']:>8.1f} {c['memory_ratio']:>6.2f}")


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
