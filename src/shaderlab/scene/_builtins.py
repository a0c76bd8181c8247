"""The programs and scenes that ship inside the package."""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from shaderlab.scene._model import ProgramSpec
from shaderlab.shaders import library_dir

__all__ = ["builtin_program", "builtin_programs", "builtin_scene_path", "builtin_scenes", "glsl_dir"]


def glsl_dir() -> Path:
    """The folder of the built-in ``.vert``/``.frag`` files (the shader library's folder too)."""
    return library_dir()


def _scenes_dir() -> Path:
    return Path(str(resources.files("shaderlab") / "scenes"))


def builtin_programs() -> dict[str, ProgramSpec]:
    """Every built-in program: a NAME.vert beside a NAME.frag in the package, by name."""
    return dict(_builtin_programs())


@functools.cache
def _builtin_programs() -> tuple[tuple[str, ProgramSpec], ...]:
    # Read once: the package's files do not change while it runs, and the viewer's Scene panel
    # asks for the list every frame.
    out = []
    for vert in sorted(glsl_dir().glob("*.vert")):
        frag = vert.with_suffix(".frag")
        if frag.is_file():
            out.append((vert.stem, ProgramSpec(vert.stem, vert, frag, builtin=True)))
    return tuple(out)


def builtin_program(name: str) -> ProgramSpec | None:
    return builtin_programs().get(name)


def builtin_scenes() -> list[str]:
    return sorted(p.stem for p in _scenes_dir().glob("*.toml"))


def builtin_scene_path(name: str) -> Path | None:
    path = _scenes_dir() / f"{name}.toml"
    return path if path.is_file() else None
