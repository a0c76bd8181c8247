"""Peak memory of writing an animated GIF: shaderlab's streamed writer against gathering every frame.

    .venv/bin/python bench/gif_memory.py [--frames 48] [--size 256]

The baseline, in the same run, is what ``write_frames`` did before it streamed: every frame stacked
into one array and handed to imageio (Pillow's ``save_all``), as most GIF writing code does. Peak
memory is Python's and numpy's allocations as ``tracemalloc`` sees them (Pillow's C buffers are
outside it, for both alike). Frames are made in numpy (no GL), so only the writing is measured.
Streaming should stay near one frame however many there are; the baseline grows with the count.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "src"))

from shaderlab.render._turntable import write_frames  # noqa: E402


def frames(count: int, size: int) -> Iterator[np.ndarray]:
    y, x = np.mgrid[0:size, 0:size]
    for i in range(count):
        frame = np.empty((size, size, 3), dtype=np.uint8)
        frame[..., 0] = (x + 3 * i) % 256
        frame[..., 1] = (y + 5 * i) % 256
        frame[..., 2] = (x ^ y) % 256
        yield frame


def measure(label: str, write) -> tuple[float, float]:
    tracemalloc.start()
    started = time.perf_counter()
    write()
    took = time.perf_counter() - started
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(f"{label:28s} peak {peak / 2**20:8.1f} MiB   {took:6.2f} s")
    return peak, took


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=48)
    parser.add_argument("--size", type=int, default=256)
    args = parser.parse_args()
    import imageio.v3 as iio

    one = args.size * args.size * 3 / 2**20
    print(f"{args.frames} frames of {args.size}x{args.size} RGB ({one:.1f} MiB each, {one * args.frames:.0f} MiB in all)")
    with tempfile.TemporaryDirectory() as tmp:
        streamed, _ = measure("shaderlab (streamed)", lambda: write_frames(
            frames(args.frames, args.size), Path(tmp) / "a.gif", count=args.frames, fps=30.0))
        gathered, _ = measure("baseline (all frames held)", lambda: iio.imwrite(
            Path(tmp) / "b.gif", np.stack(list(frames(args.frames, args.size))), extension=".gif",
            duration=1000 / 30, loop=0))
    print(f"streamed peak is {streamed / gathered * 100:.1f}% of the baseline's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
