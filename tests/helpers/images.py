"""Image comparison for GPU tests: a failing comparison saves the actual, expected and diff
images under tests/_output/ so a person can look at them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

__all__ = ["OUTPUT", "assert_close", "save_failure"]

OUTPUT = Path(__file__).resolve().parent.parent / "_output"


def save_failure(name: str, actual: np.ndarray, expected: np.ndarray | None, output: Path | None = None) -> Path:
    """Write ``name``.actual.png (and .expected.png, .diff.png) under ``output`` (tests/_output/)."""
    folder = OUTPUT if output is None else output
    folder.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.ascontiguousarray(actual)).save(folder / f"{name}.actual.png")
    if expected is not None and expected.shape == actual.shape:
        Image.fromarray(np.ascontiguousarray(expected)).save(folder / f"{name}.expected.png")
        diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16)).max(axis=-1)
        # Amplified so one-level differences show: 0 black, >= 32 levels white.
        heat = np.clip(diff * 8, 0, 255).astype(np.uint8)
        Image.fromarray(heat).save(folder / f"{name}.diff.png")
    return folder / f"{name}.actual.png"


def assert_close(name: str, actual: np.ndarray, expected: np.ndarray, *, atol: int,
                 mask: np.ndarray | None = None, mean_atol: float | None = None,
                 output: Path | None = None) -> None:
    """Pixels equal within ``atol`` levels (of 255) where ``mask`` is true; on failure, save images."""
    assert actual.shape == expected.shape, f"{name}: shape {actual.shape} != {expected.shape}"
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    if mask is not None:
        diff = diff[mask]
    worst = int(diff.max()) if diff.size else 0
    mean = float(diff.mean()) if diff.size else 0.0
    ok = worst <= atol and (mean_atol is None or mean <= mean_atol)
    if not ok:
        where = save_failure(name, actual, expected, output)
        pytest.fail(f"{name}: max difference {worst} (allowed {atol}), mean {mean:.3f}"
                    f"{'' if mean_atol is None else f' (allowed {mean_atol})'}; images in {where.parent}")
