"""A notebook's loop: one Session, the same scene rendered again and again while it changes.

The first render compiles the programs and uploads meshes and textures; every later one only
draws. In Jupyter, a render's result shows itself as a picture (``_repr_png_``).

    python examples/notebook_loop.py [OUT_DIR]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import shaderlab


def main(out_dir: Path) -> list[Path]:
    written = []
    with shaderlab.Session() as session:
        scene = session.scene("shapes")
        for step, angle in enumerate(range(0, 360, 90)):
            start = time.perf_counter()
            for node in scene.nodes:
                if node.program != "skybox":
                    node.rotate = (0.0, float(angle), 0.0)
            result = session.render(scene, size=(240, 135), at=step / 4)
            written.append(result.save(out_dir / f"shapes_{angle:03d}.png"))
            print(f"angle {angle:3d}: {result} in {time.perf_counter() - start:.3f} s")
    return written


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("shaderlab-out"))
