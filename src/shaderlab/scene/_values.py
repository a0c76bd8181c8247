"""How a scene value is shown in a message, and the check every number of a scene gets.

The lowest module of the scene package (it imports nothing of it), so that the shape table
(``_shapes``), the scene-file parser and the code API word a bad value the same way.
"""

from __future__ import annotations

import datetime
import math
from typing import Any

__all__ = ["FLOAT32_MAX", "number_problem", "show"]

# Vertex data, uniforms and matrices are 32-bit floats: a larger value would become infinity.
FLOAT32_MAX = 3.4028234663852886e38


def show(value: Any) -> str:
    """``value`` as TOML writes it (``'big'``, ``true``, ``[1, 'a']``, ``a table``), for a message."""
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, datetime.datetime | datetime.date | datetime.time):  # as TOML writes it, not datetime.date(...)
        kind = ("a date-time" if isinstance(value, datetime.datetime)
                else "a date" if isinstance(value, datetime.date) else "a time")
        return f"{kind} {value.isoformat()}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):  # as TOML writes it: [true, 'a'], not Python's [True, 'a']
        return "[" + ", ".join(show(v) for v in value) + "]"
    return repr(value)


def number_problem(value: Any, *, positive: bool = False) -> str | None:
    """What is wrong with ``value`` as a finite 32-bit number (``> 0`` where ``positive``), or None."""
    # An int is never NaN; math.isfinite would overflow on a 400-digit one (the range check takes it).
    if isinstance(value, bool) or not isinstance(value, int | float) or (isinstance(value, float) and not math.isfinite(value)):
        return f"must be a number, got {show(value)}"
    if abs(value) > FLOAT32_MAX:
        return f"must be between -3.4e38 and 3.4e38 (a 32-bit float), got {show(value)}"
    if positive and value <= 0:
        return f"must be > 0, got {value}"
    return None
