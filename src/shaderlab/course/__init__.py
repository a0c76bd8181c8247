"""Course mode: the assignment as a starter with TODOs, a self-check, and batch grading.

- :func:`exercise_files` / ``shaderlab init DIR --exercise``: the course's scene with the
  ``phong``, ``skybox`` and ``normal_mapping`` shaders left to write, and
  ``_render.write_references``: pictures of the reference solution (and of the known
  :data:`MISTAKES`) from the fixed :data:`VIEWS`.
- ``_grade.grade_folder`` / ``shaderlab grade DIR``: a submission's pictures against those.
- ``_batch.grade_batch`` / ``shaderlab grade SUBMISSIONS... --references REF``: a class, each
  submission in worker processes with time and memory limits; ``_results`` (JSON, CSV) and
  ``_html`` (the class page) report it.

What this package exports, and ``_results``, ``_html``, ``_grade`` and ``_batch``, import no GL;
``_render`` and the worker do.
"""

from __future__ import annotations

from shaderlab.course._exercise import REFERENCES, exercise_files, starter_shader_files, write_exercise_files
from shaderlab.course._mistakes import MISTAKES, Edit, Mistake, apply_edits, mistakes_of
from shaderlab.course._views import TECHNIQUES, VIEWS, View, exercise_scene_text, view_scene, views_of

__all__ = [
    "MISTAKES",
    "REFERENCES",
    "TECHNIQUES",
    "VIEWS",
    "Edit",
    "Mistake",
    "View",
    "apply_edits",
    "exercise_files",
    "exercise_scene_text",
    "mistakes_of",
    "starter_shader_files",
    "view_scene",
    "views_of",
    "write_exercise_files",
]
