"""Transforms and projections as numpy arrays (pure; no GL)."""

from __future__ import annotations

from shaderlab.math._transforms import (
    compose,
    look_at,
    normal_matrix,
    perspective,
    rotation,
    scaling,
    translation,
)

__all__ = [
    "compose",
    "look_at",
    "normal_matrix",
    "perspective",
    "rotation",
    "scaling",
    "translation",
]
