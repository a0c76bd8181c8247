"""Watching shader files: watchdog events on their folders, debounced, by file.

Editors save in different ways: writing in place, writing a new file and renaming it over the old,
or deleting then recreating. Watching the *folders* and matching every event's source and
destination path catches all of them. Whether the content really changed is the program's
business (``Program.reload(only_if_changed=True)``); this only says which files were touched.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections.abc import Iterable
from pathlib import Path

from watchdog.events import FileSystemEvent, FileSystemEventHandler
from watchdog.observers import Observer

__all__ = ["FileWatcher"]

log = logging.getLogger(__name__)


class _Handler(FileSystemEventHandler):
    def __init__(self, watcher: FileWatcher) -> None:
        self.watcher = watcher

    def on_any_event(self, event: FileSystemEvent) -> None:
        if event.event_type in ("opened", "closed_no_write"):
            return  # reads, not changes
        for raw in (event.src_path, getattr(event, "dest_path", "")):
            if raw:
                self.watcher._touch(Path(os.fsdecode(raw)))


class FileWatcher:
    """Reports files under watch that changed, once a burst of events has been quiet for
    ``debounce`` seconds. ``poll()`` is called from the render loop; events arrive on
    watchdog's thread."""

    def __init__(self, debounce: float = 0.05) -> None:
        self.debounce = debounce
        self._files: set[Path] = set()
        self._pending: dict[Path, float] = {}
        self._lock = threading.Lock()
        self._observer = Observer()
        self._watches: dict[Path, object] = {}
        self._observer.daemon = True
        self._observer.start()

    def watch(self, files: Iterable[Path]) -> None:
        """Watch exactly these files (replacing the previous set); their folders get observers."""
        wanted = {Path(f).resolve() for f in files}
        folders = {f.parent for f in wanted}
        with self._lock:
            self._files = wanted
        for folder in folders - set(self._watches):
            if folder.is_dir():
                try:
                    self._watches[folder] = self._observer.schedule(_Handler(self), str(folder), recursive=False)
                except OSError as exc:  # e.g. inotify watch limit reached
                    log.warning("cannot watch %s for changes: %s", folder, exc)
        for folder in set(self._watches) - folders:
            self._observer.unschedule(self._watches.pop(folder))  # type: ignore[arg-type]

    @property
    def files(self) -> set[Path]:
        with self._lock:
            return set(self._files)

    def _touch(self, path: Path) -> None:
        try:
            path = path.resolve()
        except OSError:
            return
        with self._lock:
            if path in self._files:
                self._pending[path] = time.monotonic()

    def poll(self) -> set[Path]:
        """Files whose last event is at least ``debounce`` seconds old; each reported once."""
        now = time.monotonic()
        with self._lock:
            ready = {p for p, t in self._pending.items() if now - t >= self.debounce}
            for p in ready:
                del self._pending[p]
        return ready

    def stop(self) -> None:
        self._observer.stop()
        self._observer.join(timeout=2.0)
