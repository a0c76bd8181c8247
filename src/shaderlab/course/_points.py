"""What each verdict is worth: the one place the points live until ``exercise.toml`` supplies them.

:data:`DEFAULT_POINTS` gives each technique 1 point for a PASS and 0 for a FAIL; a technique that
could not be graded (ERROR, TIMED OUT) gets what the exercise says for those, 0 by default, so a
course that forgives a broken driver can say so in one place. No GL.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from shaderlab.course._results import TechniqueResult
from shaderlab.course._views import TECHNIQUES

__all__ = ["DEFAULT_POINTS", "Points", "format_points"]


@dataclass(frozen=True)
class Points:
    """``technique``: a PASS's points per technique (one not named gets ``default``); ``error`` and
    ``timed_out``: what a technique graded ERROR or TIMED OUT gets (a FAIL gets 0)."""

    technique: Mapping[str, float] = field(default_factory=lambda: dict.fromkeys(TECHNIQUES, 1.0))
    default: float = 1.0
    error: float = 0.0
    timed_out: float = 0.0

    def max_of(self, technique: str) -> float:
        return self.technique.get(technique, self.default)

    def of(self, result: TechniqueResult) -> float:
        if result.status == "pass":
            return self.max_of(result.technique)
        if result.status == "error":
            return self.error
        if result.status == "timed out":
            return self.timed_out
        return 0.0


DEFAULT_POINTS = Points()


def format_points(value: float) -> str:
    """``1`` rather than ``1.0``; fractions as Python writes them shortest (``0.5``)."""
    return str(int(value)) if float(value).is_integer() else repr(float(value))
