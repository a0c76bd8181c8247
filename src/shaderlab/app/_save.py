"""Ctrl+S and the Esc guard: the GUI's edits measured against the scene file, written back into it.

Saving keeps the file's comments and formatting (:func:`shaderlab.scene.save_scene`); a built-in
scene (or one made in code) is saved as a new file in the working directory, which is the scene
from then on. Quitting with unsaved changes asks first: the first Esc (or close) says so, the second quits. Flying
the camera or switching a node's program is looking, not changing: Ctrl+S saves them, but the Esc
guard does not ask about them.

:class:`Saver` owns what saving and quitting remember (the text Ctrl+S last wrote, whether one Esc
has asked already, whether quitting is decided); the edits themselves are measured on the
viewer's core (:meth:`~shaderlab.app._core.ViewerCore.unsaved_edits`).
"""

from __future__ import annotations

import copy
from pathlib import Path

from shaderlab.app._core import ViewerCore
from shaderlab.errors import ShaderlabError
from shaderlab.scene import builtin_scenes, load_scene, save_scene, scene_edits
from shaderlab.scene._save import Key

__all__ = ["Saver", "is_looking"]


def is_looking(key: Key) -> bool:
    """Whether an edit is a way of looking at the scene rather than a change to it: the camera
    flown elsewhere, a node drawn with another program from the Scene panel's combo. Ctrl+S saves
    these too (as a document saves its view), but quitting without them loses nothing."""
    return key[0] == "camera" or (key[0] == "node" and key[2:] == ("program",))


class Saver:
    """Saving the scene file, and quitting only once the edits are saved or given up."""

    def __init__(self, core: ViewerCore) -> None:
        self._core = core
        self._saved_text: str | None = None  # what Ctrl+S last wrote: its reload is a no-op
        self._quit_armed = False
        self._closing = False  # set once quitting is decided (Esc, or a second close)

    def wrote(self, text: str | None) -> bool:
        """Whether ``text`` (the scene file as read now) is what Ctrl+S last wrote."""
        return self._saved_text is not None and text == self._saved_text

    def save_target(self) -> Path:
        """Where Ctrl+S writes: the scene file, or for a built-in scene (or one made in code) a new
        file in the working directory."""
        scene = self._core.scene
        path = scene.path
        builtin = path is not None and path.parent == _builtin_scenes_dir()
        if path is not None and not builtin:
            return path
        candidate = Path(f"{scene.name}.toml")
        n = 1
        while candidate.exists():
            candidate = Path(f"{scene.name}-{n}.toml")
            n += 1
        return candidate.resolve()

    def save(self) -> Path | None:
        """Ctrl+S: write the GUI's edits into the scene file (comments and formatting kept)."""
        core = self._core
        edited = core.edited_scene()
        target = self.save_target()
        try:
            written = save_scene(edited, target, base=core.file_scene)
        except ShaderlabError as exc:
            core.log.note("error", f"not saved: {exc}")
            return None
        changed = len(scene_edits(edited, core.file_scene))
        self._saved_text = written.read_text(encoding="utf-8-sig")
        core.scene.camera = edited.camera  # Home now returns to the saved camera
        core.camera.home = edited.camera
        core.file_scene = copy.deepcopy(edited)
        if written != core.scene.path:  # a built-in scene saved as a new file: that file is the scene now
            core.scene.path = written
            core.read_scene = lambda: load_scene(written)
            core.watch_program_files()
        self._quit_armed = False
        core.state.notice = None
        core.log.note("info", f"saved {changed} edit(s) to {written}")
        return written

    def confirm_close(self) -> bool:
        """The window's close button with unsaved edits: asked like Esc (a second close quits)."""
        if self._closing:
            return True
        self._core.window.cancel_close()
        self.request_quit()
        return self._closing

    def unsaved_changes(self) -> dict[Key, object]:
        """The unsaved edits that change the scene (not the camera or a program switch): what
        quitting would lose, so what the Esc guard asks about."""
        return {k: v for k, v in self._core.unsaved_edits().items() if not is_looking(k)}

    def request_quit(self) -> None:
        """Esc: quit; with unsaved changes, only at the second Esc."""
        core = self._core
        edits = self.unsaved_changes()
        if edits and not self._quit_armed:
            self._quit_armed = True
            core.state.notice = "unsaved edits: Ctrl+S saves them, Esc again quits without saving"
            names = sorted({k[1] if k[0] == "node" else k[0] for k in edits})
            core.log.note("warning", f"unsaved edits ({', '.join(names)}): Ctrl+S saves them to "
                                    f"{self.save_target()}; press Esc again to quit without saving")
            return
        self._closing = True
        core.window.close()


def _builtin_scenes_dir() -> Path | None:
    from shaderlab.scene import builtin_scene_path

    names = builtin_scenes()
    path = builtin_scene_path(names[0]) if names else None
    return path.parent if path is not None else None

