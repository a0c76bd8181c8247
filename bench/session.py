"""A notebook's loop: renders of one scene through a kept Session against render_image without a
context (the plain baseline: a context, programs, meshes and textures made again every call).

    .venv/bin/python bench/session.py [--renders N] [--scene NAME] [--size WxH]

Both draw the same scene at the same size, alternating, N times each (default 8); the Session's
first render (compiles and uploads) is reported apart from the rest. Prints a table and writes JSON
(bench/results/session.json).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from shaderlab.render import Session, render_image
from shaderlab.scene import load_scene

RESULTS = Path(__file__).parent / "results" / "session.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--renders", type=int, default=8)
    parser.add_argument("--scene", default="default")
    parser.add_argument("--size", default="320x180")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    scene = load_scene(args.scene)
    cold: list[float] = []
    warm: list[float] = []
    with Session() as session:
        start = time.perf_counter()
        first = session.render(scene, size=(width, height))
        first_s = time.perf_counter() - start
        for _ in range(args.renders):
            start = time.perf_counter()
            pixels = render_image(scene, size=(width, height))
            cold.append(time.perf_counter() - start)
            start = time.perf_counter()
            again = session.render(scene, size=(width, height))
            warm.append(time.perf_counter() - start)
        assert (pixels == again.pixels).all() and (first.pixels == again.pixels).all()
    plain, kept = statistics.median(cold), statistics.median(warm)
    print(f"{args.scene} at {width}x{height}, {args.renders} renders each (median):")
    print(f"  render_image without a context  {plain * 1000:9.1f} ms")
    print(f"  Session, first render           {first_s * 1000:9.1f} ms")
    print(f"  Session, later renders          {kept * 1000:9.1f} ms   ({plain / kept:.1f}x cheaper)")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps({"scene": args.scene, "size": [width, height], "render_image_s": plain,
                                   "session_first_s": first_s, "session_s": kept}, indent=2) + "\n")


if __name__ == "__main__":
    main()
