"""shaderlab's pytest plugin: the ``ctx``, ``display`` and ``browser`` fixtures, the ``gpu`` marker
applied to every test that needs an OpenGL context, and ``--update-references``.

A test needs a GL context when it uses ``ctx`` or ``display`` (marked here automatically) or when
it renders in some other way (the CLI, a subprocess): those carry ``@pytest.mark.gpu`` themselves.
``pytest -m "not gpu"`` then runs only tests that need no context, and each ``gpu`` test skips,
saying why, where no headless context can be made.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from helpers.browser import browser  # noqa: F401  (the `browser` fixture: headless Chromium)
from helpers.gpu import release_session_context, require_gpu, session_context
from helpers.xvfb import display  # noqa: F401  (the `display` fixture: a private Xvfb)

# Fixtures that make or use an OpenGL context (display: the viewer's window).
GPU_FIXTURES = frozenset({"ctx", "display"})


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--update-references", action="store_true",
                     help="rewrite tests/references/*.png from the current renders")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "gpu: needs an OpenGL 4.1 context (Mesa llvmpipe through EGL)")


@pytest.hookimpl(tryfirst=True)  # before -m deselects: the marks added here must count
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if GPU_FIXTURES & set(getattr(item, "fixturenames", ())) and item.get_closest_marker("gpu") is None:
            item.add_marker(pytest.mark.gpu)


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("gpu") is not None:
        require_gpu()


def pytest_sessionfinish(session: pytest.Session) -> None:
    release_session_context()


@pytest.fixture
def ctx() -> Iterator[Any]:
    context = session_context()
    # Made current for each test: a test that renders with a context of its own (the CLI, say)
    # leaves that one current, released, after it.
    with context:
        yield context


@pytest.fixture
def update_references(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-references"))
