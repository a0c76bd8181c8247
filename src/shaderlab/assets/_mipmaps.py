"""Mipmap chains built on the CPU: a 2x2 box filter, level by level, down to 1x1.

Why not ``glGenerateMipmap``: on llvmpipe its first call for each texture target JIT-compiles a blit
shader (about 60 ms for 2D textures and 75 ms more for cube maps, in every cold process), while the
whole chain of a 512x512 RGB image costs about 3 ms in numpy. The filter is the one llvmpipe's own
generator applies, rounded the same way (``(a + b + 1) >> 1`` across, then down), so the levels are
bit for bit what the driver would have made there; other drivers may round their own levels
differently, which the GL spec allows (it names no filter).

Only chains that halve exactly are built: every level's width and height even, or 1 (power-of-two
sides, square or not). A side that turns odd on the way down would need weights the driver picks
for itself, so :func:`mip_chain` returns None and the caller lets the driver build them.
"""

from __future__ import annotations

import numpy as np

__all__ = ["mip_chain"]


def mip_chain(pixels: np.ndarray) -> list[np.ndarray] | None:
    """Levels 1..n below ``pixels`` ((H, W, C) uint8, level 0), each (H', W', C) uint8 C-contiguous,
    the last 1x1; None when the sides do not halve exactly down to 1 (see the module docstring)."""
    if pixels.dtype != np.uint8 or pixels.ndim != 3:
        return None
    height, width = pixels.shape[:2]
    if not (_halves_to_one(height) and _halves_to_one(width)):
        return None
    levels: list[np.ndarray] = []
    level = pixels
    while level.shape[0] > 1 or level.shape[1] > 1:
        level = _halve(level)
        levels.append(level)
    return levels


def _halves_to_one(side: int) -> bool:
    return side >= 1 and side & (side - 1) == 0


def _halve(level: np.ndarray) -> np.ndarray:
    # uint16 holds a + b + 1 <= 511. Sums are made in place on the first of each pair (half the
    # passes and temporaries of whole-array arithmetic); a side already 1 is kept, as GL keeps it.
    height, width = level.shape[:2]
    x: np.ndarray = level[:, 0::2].astype(np.uint16) if width > 1 else level.astype(np.uint16)
    if width > 1:
        x += level[:, 1::2]
        x += 1
        x >>= 1
    if height > 1:
        even = x[0::2]
        even += x[1::2]
        even += 1
        even >>= 1
        x = even
    return np.ascontiguousarray(x, dtype=np.uint8)
