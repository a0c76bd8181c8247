"""Render a built-in scene headless and save it: the shortest use of the API.

    python examples/render_default.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

import shaderlab


def main(out_dir: Path) -> Path:
    scene = shaderlab.load_scene("default")
    return shaderlab.render_to_png(scene, out_dir / "default.png", size=(320, 180))


if __name__ == "__main__":
    print(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("shaderlab-out")))
