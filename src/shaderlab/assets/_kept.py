"""Values decoded from files, kept for the next read of the same bytes.

A scene's textures are loaded again by every Renderer made for it: each view ``grade`` and
``init --exercise`` draw, each scene reload in the viewer, each render in a test suite. Decoding a
512x512 PNG costs about 9 ms and its mipmap chain about 5 ms more; reading the file's bytes again
and comparing them with the kept ones costs about 0.1 ms. An entry is used only when the file
holds exactly the bytes it was decoded from, so an edited file is never served stale, however
quickly it is rewritten (a modification time can miss a rewrite within its granularity).

Files larger than ``max_file_bytes`` are not kept (nor read twice); past ``max_bytes`` (the
files' bytes plus what ``cost`` says each value holds) the least recently used entries go.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

__all__ = ["KeptFiles"]

T = TypeVar("T")


class KeptFiles(Generic[T]):
    """A least-recently-used store of values made from files, each checked against the file's bytes."""

    def __init__(self, max_bytes: int, max_file_bytes: int) -> None:
        self.max_bytes = max_bytes
        self.max_file_bytes = max_file_bytes
        self._entries: OrderedDict[Hashable, tuple[bytes, T, int]] = OrderedDict()
        self._held = 0
        self._lock = threading.Lock()

    def load(self, key: Hashable, path: str, make: Callable[[], T], cost: Callable[[T], int]) -> T:
        """The value kept under ``key`` if ``path`` still holds the bytes it was made from, else
        ``make()`` (kept when the file did not change while it ran). What ``make`` raises is raised
        and nothing is kept."""
        data = self._read(path)
        if data is not None:
            with self._lock:
                entry = self._entries.get(key)
                if entry is not None and entry[0] == data:
                    self._entries.move_to_end(key)
                    return entry[1]
        value = make()
        # Read again: bytes that changed while ``make`` read the file might not be what it decoded.
        if data is not None and self._read(path) == data:
            self._keep(key, data, value, len(data) + cost(value))
        return value

    def clear(self) -> None:
        with self._lock:
            self._entries.clear()
            self._held = 0

    def _read(self, path: str) -> bytes | None:
        try:
            with open(path, "rb") as fh:
                data = fh.read(self.max_file_bytes + 1)
        except OSError:  # the caller's ``make`` says what is wrong with the file
            return None
        return data if len(data) <= self.max_file_bytes else None

    def _keep(self, key: Hashable, data: bytes, value: T, size: int) -> None:
        if size > self.max_bytes:
            return
        with self._lock:
            old = self._entries.pop(key, None)
            if old is not None:
                self._held -= old[2]
            self._entries[key] = (data, value, size)
            self._held += size
            while self._held > self.max_bytes:
                _, (_, _, dropped) = self._entries.popitem(last=False)
                self._held -= dropped
