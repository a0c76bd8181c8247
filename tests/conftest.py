"""Shared fixtures: one headless GL context for the session, and image comparison that saves
the actual and a diff image when it fails, so a person can look."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

OUTPUT = Path(__file__).parent / "_output"

pytest_plugins = ["xvfb"]  # the `display` fixture: a private Xvfb for viewer tests


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-references", action="store_true",
                     help="rewrite tests/references/*.png from the current renders")


@pytest.fixture(scope="session")
def _session_context():
    from shaderlab.gl import create_headless_context

    context = create_headless_context()
    yield context
    context.release()


@pytest.fixture
def ctx(_session_context):
    # Made current for each test: a test that renders with a context of its own (the CLI, say)
    # leaves that one current, released, after it.
    with _session_context:
        yield _session_context


@pytest.fixture
def update_references(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-references"))


def save_failure(name: str, actual: np.ndarray, expected: np.ndarray | None) -> Path:
    """Write ``name``.actual.png (and .expected.png, .diff.png) under tests/_output/."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.ascontiguousarray(actual)).save(OUTPUT / f"{name}.actual.png")
    if expected is not None and expected.shape == actual.shape:
        Image.fromarray(np.ascontiguousarray(expected)).save(OUTPUT / f"{name}.expected.png")
        diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16)).max(axis=-1)
        # Amplified so one-level differences show: 0 black, >= 32 levels white.
        heat = np.clip(diff * 8, 0, 255).astype(np.uint8)
        Image.fromarray(heat).save(OUTPUT / f"{name}.diff.png")
    return OUTPUT / f"{name}.actual.png"


def assert_close(name: str, actual: np.ndarray, expected: np.ndarray, *, atol: int,
                 mask: np.ndarray | None = None, mean_atol: float | None = None) -> None:
    """Pixels equal within ``atol`` levels (of 255) where ``mask`` is true; on failure, save images."""
    assert actual.shape == expected.shape, f"{name}: shape {actual.shape} != {expected.shape}"
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    if mask is not None:
        diff = diff[mask]
    worst = int(diff.max()) if diff.size else 0
    mean = float(diff.mean()) if diff.size else 0.0
    ok = worst <= atol and (mean_atol is None or mean <= mean_atol)
    if not ok:
        where = save_failure(name, actual, expected)
        pytest.fail(f"{name}: max difference {worst} (allowed {atol}), mean {mean:.3f}"
                    f"{'' if mean_atol is None else f' (allowed {mean_atol})'}; images in {where.parent}")
