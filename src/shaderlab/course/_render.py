"""Rendering the assignment's views: reference pictures, known mistakes, a submission's pictures.

Every picture, the references included, is drawn the one way: shader files in a folder's
``shaders/``, loaded confined to that folder, each technique alone (:func:`view_scene`). The
reference solution is the shaders plain ``shaderlab init`` writes, so a folder with those copied
over draws the references exactly.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import moderngl
import numpy as np

from shaderlab.course._exercise import REFERENCES, starter_shader_files
from shaderlab.course._mistakes import MISTAKES, MISTAKES_DIR, Mistake, apply_edits
from shaderlab.course._views import TECHNIQUES, View, view_scene, views_of
from shaderlab.errors import cannot_write
from shaderlab.render import render_image, save_png
from shaderlab.starter import InitResult, starter_files

__all__ = ["DEFAULT_REFERENCE_SIZE", "render_technique", "solution_shaders", "write_references"]

#: The size of the reference pictures ``init --exercise`` renders (width, height).
DEFAULT_REFERENCE_SIZE = (240, 180)


def solution_shaders(mistake: Mistake | None = None) -> dict[str, str]:
    """The files under ``shaders/`` (relative path -> text) of the reference solution, or of it
    with ``mistake`` made (the starter's TODO shaders for a ``starter`` mistake)."""
    if mistake is not None and mistake.starter:
        return starter_shader_files()
    files = {rel.removeprefix("shaders/"): text for rel, text in starter_files().items() if rel.startswith("shaders/")}
    return apply_edits(mistake, files) if mistake is not None else files


def render_technique(ctx: moderngl.Context, folder: Path, technique: str, size: tuple[int, int],
                     views: Sequence[View] | None = None) -> list[tuple[View, np.ndarray]]:
    """``technique`` drawn from each of its views with ``folder``'s shaders: (view, (H, W, 3) uint8).

    Raises ShaderlabError: a missing file, a path leaving ``folder``, a compile error.
    """
    return [(view, render_image(view_scene(folder, view, size), ctx=ctx))
            for view in (views if views is not None else views_of(technique))]


def write_references(folder: str | os.PathLike[str], ctx: moderngl.Context, size: tuple[int, int] = DEFAULT_REFERENCE_SIZE
                     ) -> InitResult:
    """Render the reference solution's views into ``folder/references/`` and each known mistake's
    into ``references/mistakes/``, never overwriting a picture that is there."""
    dest = Path(folder) / REFERENCES
    result = InitResult(Path(folder))
    variants: list[tuple[Mistake | None, str]] = [(None, t) for t in TECHNIQUES] + [(m, m.technique) for m in MISTAKES]
    with tempfile.TemporaryDirectory(prefix="shaderlab-references-") as tmp:
        for i, (mistake, technique) in enumerate(variants):
            views = views_of(technique)
            targets = [dest / (v.file if mistake is None else f"{MISTAKES_DIR}/{mistake.file(v.name)}") for v in views]
            if all(t.exists() for t in targets):
                result.skipped.extend(targets)
                continue
            work = Path(tmp) / str(i)
            for rel, text in solution_shaders(mistake).items():
                (work / "shaders" / rel).parent.mkdir(parents=True, exist_ok=True)
                (work / "shaders" / rel).write_text(text, encoding="utf-8")
            for (_, pixels), target in zip(render_technique(ctx, work, technique, size, views), targets):
                if target.exists():
                    result.skipped.append(target)
                    continue
                try:
                    save_png(pixels, target)
                except (OSError, ValueError) as exc:
                    raise cannot_write(target, exc) from None
                result.written.append(target)
    return result
