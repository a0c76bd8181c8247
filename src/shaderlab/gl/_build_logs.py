"""What compiling and linking a program said: a record with no GL and no ctypes, so the side of
the compile worker that only reads answers (``check``'s own process) imports neither."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["BuildLogs"]


class BuildLogs(NamedTuple):
    """The info log of every stage (by stage name) and of the link; ``ok`` whether all succeeded."""

    stages: dict[str, str]
    link: str
    ok: bool
    # The active uniforms, name -> GLSL type, where the compile worker was asked for them (reflect).
    uniforms: dict[str, str] | None = None
    # The active vertex inputs as (name, location, numbers per element, integer), asked the same way.
    inputs: tuple[tuple[str, int, int, bool], ...] | None = None
