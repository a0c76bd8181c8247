"""Watching shader files: watchdog events on their folders, debounced, by file.

Editors save in different ways: writing in place, writing a new file and renaming it over the old,
or deleting then recreating. Watching the *folders* and matching every event's source and
destination path catches all of them. Whether the content really changed is the program's
business (``Program.reload(only_if_changed=True)``); this only says which files were touched.

A folder can go too: moved away and recreated (``mv shaders old; cp -r new shaders``), or deleted
and written again by a tool. The operating system's watch follows the old folder (or ends with
it), so :meth:`FileWatcher.poll` looks at each folder's identity (device and inode) every
:attr:`FileWatcher.recheck` seconds; a folder that is gone is unwatched, and a new one at the same
path is watched, with its files reported as touched.

A save can also arrive in two steps: truncated (or deleted) first, written a moment later. A file
found empty or missing once its events are quiet is held, not reported, until it has stayed so
(same size and mtime) for :attr:`FileWatcher.settle` seconds; if it is written meanwhile, only the
written version is reported, so a half-done save never shows as an "empty file" error.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from watchdog.events import FileSystemEvent, FileSystemEventHandler
from watchdog.observers import Observer

from shaderlab import _log

__all__ = ["FileWatcher"]

log = _log.get(__name__)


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

    def __init__(self, debounce: float = 0.05, recheck: float = 0.25, settle: float = 0.5) -> None:
        self.debounce = debounce
        self.recheck = recheck
        self.settle = settle
        self._checked = time.monotonic()
        self._folders: set[Path] = set()
        self._identities: dict[Path, tuple[int, int] | None] = {}
        self._files: set[Path] = set()
        self._pending: dict[Path, float] = {}
        # Files seen empty or missing: their (size, mtime) then, and since when it has not changed.
        self._held: dict[Path, tuple[tuple[int, int] | None, float]] = {}
        self._lock = threading.Lock()
        # Called on watchdog's thread when a watched file has an event: a still viewer, waiting in
        # glfw, wakes at once instead of at its next time-out (Window.wake).
        self.wake: Callable[[], None] | None = None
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
        self._folders = folders
        for folder in folders - set(self._watches):
            if folder.is_dir():
                self._schedule(folder)
        for folder in set(self._watches) - folders:
            self._unschedule(folder)
        for folder in set(self._identities) - folders:
            del self._identities[folder]

    def _schedule(self, folder: Path) -> None:
        self._identities[folder] = _identity(folder)
        try:
            self._watches[folder] = self._observer.schedule(_Handler(self), str(folder), recursive=False)
        except OSError as exc:  # e.g. inotify watch limit reached
            log.warning("cannot watch %s for changes: %s", folder, exc)

    def _unschedule(self, folder: Path) -> None:
        watch = self._watches.pop(folder, None)
        if watch is not None:
            try:
                self._observer.unschedule(watch)  # type: ignore[arg-type]
            except (KeyError, OSError, ValueError):
                pass  # the folder, and with it the operating system's watch, is gone already

    def _check_folders(self) -> None:
        """Re-watch folders that were replaced (moved away, deleted, recreated) since the last look."""
        now = time.monotonic()
        if now - self._checked < self.recheck:
            return
        self._checked = now
        for folder in self._folders:
            identity = _identity(folder)
            if identity == self._identities.get(folder, ()):
                continue
            self._unschedule(folder)
            self._identities[folder] = identity
            if identity is None:
                continue
            log.debug("%s was replaced; watching the new folder", folder)
            self._schedule(folder)
            with self._lock:  # its files may have changed while nothing watched them
                for path in self._files:
                    if path.parent == folder:
                        self._pending[path] = now

    @property
    def files(self) -> set[Path]:
        with self._lock:
            return set(self._files)

    def pending(self) -> set[Path]:
        """Files with an event not yet reported (still within ``debounce``, or held as empty)."""
        with self._lock:
            return set(self._pending)

    def held(self) -> set[Path]:
        """Files last seen empty or missing, waiting for content (or for ``settle`` seconds)."""
        return set(self._held)

    def _touch(self, path: Path) -> None:
        try:
            path = path.resolve()
        except OSError:
            return
        with self._lock:
            watched = path in self._files
            if watched:
                self._pending[path] = time.monotonic()
        if watched and self.wake is not None:
            self.wake()

    def poll(self) -> set[Path]:
        """Files whose last event is at least ``debounce`` seconds old and that have content (or have
        stayed empty or missing for ``settle`` seconds); each reported once."""
        self._check_folders()
        now = time.monotonic()
        with self._lock:
            quiet = {p for p, t in self._pending.items() if now - t >= self.debounce}
        ready = {p for p in quiet if self._settled(p, now)}
        with self._lock:
            for p in ready:
                # An event that came in while this looked is newer than what was seen: keep it.
                if now - self._pending.get(p, now) >= self.debounce:
                    del self._pending[p]
        return ready

    def _settled(self, path: Path, now: float) -> bool:
        """Whether a quiet file is ready to report: it has content, or it has been empty (or gone)
        unchanged for ``settle`` seconds (a truncate-then-write save is still being written)."""
        seen = _signature(path)
        if seen is not None and seen[0] > 0:
            self._held.pop(path, None)
            return True
        held = self._held.get(path)
        if held is None or held[0] != seen:
            self._held[path] = (seen, now)
            return False
        if now - held[1] < self.settle:
            return False
        del self._held[path]
        return True

    def stop(self) -> None:
        self._observer.stop()
        self._observer.join(timeout=2.0)


def _signature(path: Path) -> tuple[int, int] | None:
    """(size, mtime in ns) of ``path``, or None when no file is there."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_size, st.st_mtime_ns


def _identity(folder: Path) -> tuple[int, int] | None:
    """(device, inode) of ``folder``, or None when no folder is there."""
    try:
        st = os.stat(folder)
    except OSError:
        return None
    return (st.st_dev, st.st_ino) if os.path.isdir(folder) else None
