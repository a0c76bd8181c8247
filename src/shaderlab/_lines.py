"""A child's output read line by line, each line waited for with a deadline, alike on every platform.

Its own module, apart from :mod:`shaderlab._child`'s policies, so that the compile worker's caller
(``check`` of one pair, on every save) reads its forked worker's answers without importing
``subprocess`` or defining the platform table it does not use.
"""

from __future__ import annotations

import queue
import threading
import time
from typing import IO

__all__ = ["LineReader"]


class LineReader:
    """Lines from a child's pipe, each waited for with a deadline, the same way on every platform.

    A daemon thread reads the pipe line by line into a queue (``select`` on a pipe is POSIX only)
    and closes it at its end; so the reader is done when the child and everything holding the
    pipe's other end are gone, which killing the tree ensures."""

    def __init__(self, stream: IO[bytes]) -> None:
        self._lines: queue.Queue[str] = queue.Queue()
        self._ended = False
        self._thread = threading.Thread(target=self._pump, args=(stream,), name="shaderlab-child-lines", daemon=True)
        self._thread.start()

    def _pump(self, stream: IO[bytes]) -> None:
        try:
            for line in iter(stream.readline, b""):
                self._lines.put(line.decode("utf-8", "replace"))
        except (OSError, ValueError):  # the pipe broke or was closed: the stream ends here
            pass
        finally:
            self._lines.put("")
            try:
                stream.close()
            except OSError:
                pass

    def next(self, deadline: float) -> str | None:
        """The next line (with its ``\\n``, but for a last one without); None once ``deadline``
        (:func:`time.monotonic`) passes first; ``""`` at the end of the stream, and after it."""
        if self._ended:
            return ""
        try:
            line = self._lines.get(timeout=max(0.0, deadline - time.monotonic()))
        except queue.Empty:
            return None
        self._ended = line == ""
        return line

    def join(self, timeout: float | None = None) -> bool:
        """Wait for the pipe's end (up to ``timeout`` seconds); whether it came."""
        self._thread.join(timeout)
        return not self._thread.is_alive()
