"""Reports a course platform imports: Gradescope's ``results.json``, and a points CSV per student
(joined to a roster of student ids) for Canvas and Moodle. No GL.

Gradescope runs its autograder once per submission and reads ``{"score", "output", "tests":
[{"name", "score", "max_score", "status", "output", "visibility"}]}``; each technique is one test.
The heat maps are not embedded: the output is plain text (``--diff`` writes them as files).
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from shaderlab import _log
from shaderlab._csv import csv_text
from shaderlab.course._points import DEFAULT_POINTS, Points, format_points
from shaderlab.course._results import SubmissionResult, TechniqueResult
from shaderlab.errors import ShaderlabError

__all__ = ["gradescope_json", "points_csv", "read_roster"]

log = _log.get(__name__)

ROSTER_COLUMNS = ("folder", "student_id")


def gradescope_json(sub: SubmissionResult, line: Callable[[TechniqueResult], str],
                    points: Points = DEFAULT_POINTS) -> str:
    """One submission as Gradescope's ``results.json``; ``line`` says a technique's verdict in words."""
    tests = [{"name": r.technique, "score": points.of(r), "max_score": points.max_of(r.technique),
              "status": "passed" if r.status == "pass" else "failed", "output": line(r), "visibility": "visible"}
             for r in sub.results]
    passed = sum(1 for r in sub.results if r.status == "pass")
    output = f"{passed} of {len(sub.results)} techniques pass"
    if sub.found_in is not None:
        output = f"graded the submission found in {sub.found_in}; {output}"
    data: dict[str, Any] = {"score": sum(float(t["score"]) for t in tests), "output": output,
                            "visibility": "visible", "stdout_visibility": "hidden", "tests": tests}
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


def read_roster(path: Path) -> dict[str, str]:
    """A roster CSV (a header row naming ``folder`` and ``student_id``): folder name -> student id."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")  # a spreadsheet's export may start with a BOM
    except FileNotFoundError:
        raise ShaderlabError(f"--roster {path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ShaderlabError(f"--roster {path}: cannot read it: {exc}") from None
    reader = csv.reader(io.StringIO(text))
    header = [h.strip() for h in next(reader, [])]
    missing = [c for c in ROSTER_COLUMNS if c not in header]
    if missing:
        raise ShaderlabError(f"{path}:1: the header row must name the columns folder,student_id; got "
                             f"{','.join(header) or 'nothing'} (missing {', '.join(missing)})")
    at = {c: header.index(c) for c in ROSTER_COLUMNS}
    roster: dict[str, str] = {}
    seen: dict[str, int] = {}
    for row in reader:
        lineno = reader.line_num
        if not any(cell.strip() for cell in row):
            continue
        cells = {c: row[i].strip() if i < len(row) else "" for c, i in at.items()}
        for column in ROSTER_COLUMNS:
            if not cells[column]:
                raise ShaderlabError(f"{path}:{lineno}: the row {','.join(row)!r} has no {column}; give each "
                                     "student a row folder,student_id")
        folder = cells["folder"]
        if folder in seen:
            raise ShaderlabError(f"{path}:{lineno}: the folder {folder!r} is on line {seen[folder]} too; "
                                 "give each folder one row")
        seen[folder] = lineno
        roster[folder] = cells["student_id"]
    return roster


def points_csv(subs: Sequence[SubmissionResult], points: Points = DEFAULT_POINTS,
               roster: Mapping[str, str] | None = None) -> str:
    """A row per submission: its folder, student id (from ``roster``), points per technique, total."""
    techniques: list[str] = []
    for sub in subs:
        techniques += [r.technique for r in sub.results if r.technique not in techniques]
    rows = []
    for sub in subs:
        student = ""
        if roster is not None:
            student = roster.get(sub.name, "")
            if not student:
                log.warning("%s: the folder %r is not in the roster; its student_id is left empty", sub.path, sub.name)
        got = {r.technique: points.of(r) for r in sub.results}
        cells = [format_points(got[t]) if t in got else "" for t in techniques]
        rows.append([sub.name, student, *cells, format_points(sum(got.values()))])
    return csv_text(["folder", "student_id", *techniques, "total"], rows)
