"""Quick scans of large model text for the rare lines a check needs.

A million-face OBJ is some 70 MB: a regex or a Python loop over its lines costs a second or more,
and ``bytes.find`` about 60 ms per pattern. numpy marks the candidate bytes instead, a chunk at a
time (the temporaries stay in the CPU's caches), in some 20 ms; the caller then checks only the
candidates, exactly.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

__all__ = ["marked"]

# Bytes per chunk: a few temporaries of this size stay in the L2 cache.
_CHUNK = 1 << 16
_NEWLINE = 10


def marked(data: bytes, mark: Callable[[NDArray[np.uint8]], NDArray[np.bool_]]) -> Iterator[NDArray[np.intp]]:
    """Per chunk of ``data``, in order, the positions where ``mark`` holds (ascending; chunks
    without any are skipped).

    ``mark`` gets the chunk's bytes with one more on either side (a newline stands in beyond the
    ends of ``data``), so window ``w`` holds byte ``i`` of the chunk at ``w[i + 1]``; it returns one
    flag per chunk byte (``len(w) - 2``).
    """
    a = np.frombuffer(data, dtype=np.uint8)
    for start in range(0, len(a), _CHUNK):
        end = min(start + _CHUNK, len(a))
        window = a[max(start - 1, 0):end + 1]
        if start == 0 or end == len(a):
            window = np.concatenate([[_NEWLINE] if start == 0 else [], window, [_NEWLINE] if end == len(a) else []])
            window = window.astype(np.uint8)
        hits = np.flatnonzero(mark(window))
        if len(hits):
            yield hits + start

