"""A self-contained HTML page of render comparisons: reference, render and diff side by side.

No GL here: the caller renders (``shaderlab report`` does it for scenes and programs) and hands
over pixels. Every image is embedded as a ``data:image/png;base64`` URI, so the page is one file
that opens anywhere (a CI artifact, an e-mail attachment) with nothing beside it. Each row shows the
figures of :mod:`shaderlab.compare` and a verdict: ``pass``, ``fail``, ``missing`` (no reference
image) or ``error`` (the render itself failed, or the images differ in size).
"""

from __future__ import annotations

import base64
import html
import io
import math
import os
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from PIL import Image

from shaderlab._atomic import atomic_file
from shaderlab.compare import Comparison, Tolerance, compare_images, diff_heatmap, format_psnr, load_rgb
from shaderlab.errors import ShaderlabError

__all__ = ["ReportRow", "Status", "compare_row", "error_row", "png_data_uri", "render_report", "write_report"]

Status = Literal["pass", "fail", "missing", "error"]
_STATUS_TEXT = {"pass": "pass", "fail": "FAIL", "missing": "missing", "error": "error"}


@dataclass(frozen=True, eq=False)
class ReportRow:
    """One comparison on the page. Pixels are (H, W, 3|4) uint8, top row first, or None."""

    name: str
    label: str
    status: Status
    render: NDArray[np.uint8] | None = None
    reference: NDArray[np.uint8] | None = None
    diff: NDArray[np.uint8] | None = None
    comparison: Comparison | None = None
    message: str = ""


def compare_row(name: str, label: str, render: NDArray[np.uint8], reference: Path, tolerance: Tolerance) -> ReportRow:
    """Compare ``render`` with the image file ``reference``: a pass, fail, missing or error row."""
    if not reference.is_file():
        return ReportRow(name, label, "missing", render=render, message=f"no reference image {reference}")
    try:
        expected = load_rgb(reference)
    except ShaderlabError as exc:
        return ReportRow(name, label, "error", render=render, message=str(exc))
    try:
        result = compare_images(render, expected, tolerance, names=("the render", str(reference)))
    except ShaderlabError as exc:  # different sizes: both pictures are still worth seeing
        return ReportRow(name, label, "error", render=render, reference=expected, message=str(exc))
    return ReportRow(name, label, "pass" if result.passed else "fail", render=render, reference=expected,
                     diff=diff_heatmap(render, expected), comparison=result)


def error_row(name: str, label: str, message: str) -> ReportRow:
    """A row for a render that could not be made (a scene or shader error)."""
    return ReportRow(name, label, "error", message=message)


def png_data_uri(pixels: NDArray[np.uint8]) -> str:
    """``data:image/png;base64,...`` of (H, W, 3|4) uint8 pixels."""
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(pixels)).save(buf, format="PNG", optimize=False)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def render_report(rows: Sequence[ReportRow], *, title: str = "shaderlab report", tolerance: Tolerance | None = None,
                  notes: Sequence[str] = ()) -> str:
    """The whole page as HTML text: a summary, then one table row per comparison."""
    counts: Counter[str] = Counter(row.status for row in rows)
    overall: Status = ("error" if counts["error"] else "fail" if counts["fail"]
                       else "missing" if counts["missing"] else "pass")
    words = {"pass": "passed", "fail": "failed", "missing": "missing", "error": "could not render"}
    summary = ", ".join(f"{counts[s]} {words[s]}" for s in words if counts[s]) or "nothing to compare"
    tol = (tolerance or Tolerance()).describe()
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_e(title)}</title>",
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{_e(title)}</h1>",
        f'<p id="summary" class="summary {overall}" data-status="{overall}">'
        f"<strong>{_e(_STATUS_TEXT[overall])}</strong>: {len(rows)} comparison{'s' if len(rows) != 1 else ''}: "
        f"{_e(summary)}. Tolerance: {_e(tol)}.</p>",
    ]
    parts += [f'<p class="note">{_e(note)}</p>' for note in notes]
    parts.append('<table id="results"><thead><tr><th>result</th><th>reference</th><th>render</th>'
                 "<th>difference</th><th>figures</th></tr></thead><tbody>")
    parts += [_row_html(row) for row in rows]
    parts.append("</tbody></table>")
    parts.append('<p class="legend">Difference: equal pixels show the reference at a quarter brightness; '
                 "differing ones run from blue (1 level) through red (15) and yellow (63) to white (255 levels).</p>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def write_report(rows: Sequence[ReportRow], path: str | os.PathLike[str], *, title: str = "shaderlab report",
                 tolerance: Tolerance | None = None, notes: Sequence[str] = ()) -> Path:
    """Write :func:`render_report`'s page to ``path`` (UTF-8), creating its folder; returns it."""
    out = Path(path)
    page = render_report(rows, title=title, tolerance=tolerance, notes=notes)
    with atomic_file(out, "w", encoding="utf-8") as fh:  # whole, or the earlier report stays
        fh.write(page)
    return out


def _row_html(row: ReportRow) -> str:
    label = f'<br><span class="label">{_e(row.label)}</span>' if row.label and row.label != row.name else ""
    # The verdict leads the row, so it stays in view however wide the pictures make the page.
    badge = f'<span class="badge {row.status}">{_STATUS_TEXT[row.status]}</span>'
    cells = [f'<td class="name">{badge}<br><strong>{_e(row.name)}</strong>{label}</td>']
    for pixels, what in ((row.reference, "reference"), (row.render, "render"), (row.diff, "difference")):
        if pixels is not None:
            h, w = pixels.shape[:2]
            cells.append(f'<td class="image"><img class="{what}" alt="{what} of {_e(row.name)}" width="{w}" '
                         f'height="{h}" src="{png_data_uri(pixels)}"></td>')
        else:
            cells.append(f'<td class="image empty">{_empty_text(row, what)}</td>')
    cells.append(f'<td class="figures">{_figures(row)}</td>')
    return f'<tr class="row {row.status}" data-name="{_e(row.name)}" data-status="{row.status}">{"".join(cells)}</tr>'


def _empty_text(row: ReportRow, what: str) -> str:
    if what == "reference" and row.status == "missing":
        return "no reference"
    if what == "render" and row.status == "error":
        return "no render"
    return "&ndash;"


def _figures(row: ReportRow) -> str:
    c = row.comparison
    if c is None:
        return f'<pre class="message {row.status}">{_e(row.message)}</pre>' if row.message else ""
    psnr = format_psnr(c.psnr) if not math.isinf(c.psnr) else "&infin; dB (identical)"
    items = [
        ("size", f"{c.size[0]}&times;{c.size[1]}"),
        ("max difference", f"{c.max_diff} levels"),
        ("mean difference", f"{c.mean_diff:.4f} levels"),
        ("PSNR", psnr),
        (f"over {c.tolerance.threshold} level{'s' if c.tolerance.threshold != 1 else ''}",
         f"{c.over_share * 100:.3f}% of pixels"),
    ]
    rows = "".join(f"<tr><th>{k}</th><td>{v}</td></tr>" for k, v in items)
    return f'<table class="metrics">{rows}</table>'


def _e(text: str) -> str:
    return html.escape(text, quote=True)


_CSS = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fafafa; }
h1 { font-size: 1.4em; margin: 0 0 .5em; }
.summary { padding: .6em .9em; border-radius: 6px; display: inline-block; }
.summary.pass { background: #e3f4e1; } .summary.fail, .summary.error { background: #fbe3e1; }
.summary.missing { background: #fdf3d8; }
.note, .legend { color: #555; }
table#results { border-collapse: collapse; margin-top: 1em; }
#results > thead th { text-align: left; padding: .4em .6em; border-bottom: 2px solid #bbb; }
#results > tbody > tr > td { padding: .5em .6em; border-bottom: 1px solid #ddd; vertical-align: top; }
td.name .badge { display: inline-block; margin-bottom: .3em; }
td.image img { display: block; max-width: min(320px, 18vw); height: auto; image-rendering: pixelated; background: #000; }
td.image.empty { color: #999; font-style: italic; min-width: 6em; }
.label { color: #666; font-size: .9em; }
table.metrics th { text-align: left; font-weight: normal; color: #555; padding: 0 .8em 0 0; white-space: nowrap; }
table.metrics td { font-variant-numeric: tabular-nums; padding: 0; white-space: nowrap; }
pre.message { white-space: pre-wrap; max-width: 32em; margin: 0; font-size: .9em; color: #a00; }
pre.message.missing { color: #7a5200; }
.badge { font-weight: bold; padding: .15em .5em; border-radius: 4px; color: #fff; }
.badge.pass { background: #2e7d32; } .badge.fail, .badge.error { background: #c62828; }
.badge.missing { background: #b7791f; }
"""
