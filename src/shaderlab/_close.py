"""Did-you-mean: the known names nearest a mistyped one.

Every "did you mean" in shaderlab goes through :func:`close_matches`, which imports difflib on its
first call: it is needed only once a name is wrong, and its import (with heapq) costs a command
that finds nothing wrong about 3 ms, a tenth of what ``check`` of one pair may spend beside the
compiler.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["close_matches"]


def close_matches(word: str, possibilities: Iterable[str], n: int = 1, cutoff: float = 0.6) -> list[str]:
    """:func:`difflib.get_close_matches` (its ratio, its order: nearest first), at most ``n`` of them."""
    import difflib

    return difflib.get_close_matches(word, list(possibilities), n=n, cutoff=cutoff)
