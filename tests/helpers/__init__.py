"""Test helpers for shaderlab's suite, importable as ``helpers`` (pytest puts tests/ on the path:
``pythonpath`` in pyproject.toml). The fixtures live in ``helpers.plugin``, which pytest loads.

- ``helpers.images``: image comparison that saves actual/expected/diff images on failure.
- ``helpers.scenes``: small scenes built in code and analytic ray casts to compare renders with.
- ``helpers.xvfb``: a private Xvfb and xdotool, with waits on real conditions.
- ``helpers.gpu``: whether a headless OpenGL context can be made here, and why not.
- ``helpers.browser``: headless Chromium (the ``browser`` fixture, one for the session).
"""
