"""The class report: one self-contained, sortable HTML page, a row per student, a column per
technique with its verdict, figures and thumbnails of each view's render and heat map, and below
it the similarity report (:mod:`shaderlab.course._similarity`). No GL.

Every picture is a ``data:`` URI and the sorting is a few lines of inline script, so the page is
one file that opens anywhere with nothing beside it. Clicking a column's header sorts by it
(again: the other way); each cell carries its sort key in ``data-sort``.
"""

from __future__ import annotations

import html
from collections.abc import Sequence

from shaderlab.course._results import SubmissionResult, TechniqueResult
from shaderlab.course._similarity import find_similar
from shaderlab.course._views import TECHNIQUES, PassRule

__all__ = ["class_report"]

_BADGE = {"pass": "PASS", "fail": "FAIL", "error": "ERROR", "timed out": "TIMED OUT"}
_RANK = {"pass": 3, "fail": 2, "timed out": 1, "error": 0}


def _e(text: str) -> str:
    return html.escape(text, quote=True)


def _psnr_text(r: TechniqueResult) -> str:
    if r.identical:
        return "&infin; dB (identical)"
    return "&ndash;" if r.psnr is None else f"{r.psnr:.2f} dB"


def _cell(r: TechniqueResult | None) -> str:
    if r is None:
        return '<td class="technique none" data-sort="-1">not graded</td>'
    # Sorts by verdict, then PSNR (identical highest), so the best work comes first, descending.
    psnr = 1000.0 if r.identical else (r.psnr if r.psnr is not None else -1.0)
    key = _RANK[r.status] * 10000 + psnr
    parts = [f'<span class="badge {r.status.replace(" ", "-")}">{_BADGE[r.status]}</span>']
    if r.status in ("pass", "fail"):
        share = "" if r.off_share is None else f", {r.off_share * 100:.2f}% off"
        parts.append(f'<span class="figures">PSNR {_psnr_text(r)}{share}</span>')
    if r.cause:
        parts.append(f'<span class="cause">likely: {_e(r.cause)}</span>')
    if r.error:
        parts.append(f'<pre class="error">{_e(r.error)}</pre>')
    thumbs = []
    for v in r.views:
        imgs = "".join(f'<img class="{what}" alt="{what} of {_e(v.view)}" src="{_e(uri)}">'
                       for what, uri in (("render", v.render), ("diff", v.diff)) if uri)
        if imgs:
            thumbs.append(f'<figure data-view="{_e(v.view)}">{imgs}<figcaption>{_e(v.view)}</figcaption></figure>')
    if thumbs:
        parts.append(f'<div class="thumbs">{"".join(thumbs)}</div>')
    return (f'<td class="technique {r.status.replace(" ", "-")}" data-technique="{_e(r.technique)}" '
            f'data-status="{_e(r.status)}" data-sort="{key:.3f}">{"".join(parts)}</td>')


def _similarity_section(submissions: Sequence[SubmissionResult]) -> str:
    """The identical shaders, by technique (:mod:`shaderlab.course._similarity`): a report to read,
    not a verdict, so it sits below the table and touches no grade."""
    findings = find_similar(submissions)
    head = ('<section id="similarity"><h2>Similarity</h2><p class="legend">Techniques handed in identical, after '
            "comments and whitespace, to the reference solution or to another submission: a report to look into, "
            "not a verdict.</p>")
    if not findings:
        return head + "<p>None found.</p></section>"
    items = "".join(f'<li data-technique="{_e(f.technique)}" data-kind="{f.kind}"><strong>{_e(f.technique)}</strong>: '
                    f"{_e(f.describe())}</li>" for f in findings)
    return head + f"<ul>{items}</ul></section>"


def class_report(submissions: Sequence[SubmissionResult], *, title: str = "shaderlab class report",
                 rule: PassRule | None = None) -> str:
    """The page as HTML text; ``rule``, where known, is stated under the title."""
    techniques = list(TECHNIQUES)
    for sub in submissions:  # a merged JSON may hold techniques of another version: show them too
        techniques += [r.technique for r in sub.results if r.technique not in techniques]
    full = sum(1 for s in submissions if s.passed)
    head = ['<th data-type="text">student</th>', '<th data-type="number">passed</th>']
    head += [f'<th data-type="number" data-technique="{_e(t)}">{_e(t)}</th>' for t in techniques]
    rows = []
    for sub in submissions:
        by = {r.technique: r for r in sub.results}
        score = sum(1 for r in sub.results if r.status == "pass")
        cells = [f'<td class="student" data-sort="{_e(sub.name.lower())}"><strong>{_e(sub.name)}</strong>'
                 f'<br><span class="path">{_e(sub.path)}</span>'
                 + (f'<br><span class="path">graded: {_e(sub.found_in)}</span>' if sub.found_in else "") + '</td>',
                 f'<td class="score" data-sort="{score}">{score}/{len(techniques)}</td>']
        cells += [_cell(by.get(t)) for t in techniques]
        rows.append(f'<tr class="student-row" data-path="{_e(sub.path)}">{"".join(cells)}</tr>')
    return "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{_e(title)}</h1>",
        f'<p id="summary">{len(submissions)} submission{"s" if len(submissions) != 1 else ""}, {full} passing every '
        f"technique.{' ' + _e(rule.describe().capitalize()) + '.' if rule else ''} Click a column's header to sort.</p>",
        '<table id="class"><thead><tr>' + "".join(head) + "</tr></thead><tbody>",
        *rows,
        "</tbody></table>",
        '<p class="legend">Each view shows the render, then its heat map: equal pixels show the render darkened; '
        "differing ones run from blue (1 level) through red (15) and yellow (63) to white (255).</p>",
        _similarity_section(submissions),
        f"<script>{_SCRIPT}</script>",
        "</body></html>",
    ]) + "\n"


_SCRIPT = """
document.querySelectorAll('#class thead th').forEach(function (th, column) {
  th.addEventListener('click', function () {
    var body = document.querySelector('#class tbody');
    var rows = Array.prototype.slice.call(body.rows);
    var number = th.dataset.type === 'number';
    // First click: numbers best first, names A to Z; a second click turns the order round.
    var order = th.dataset.order ? (th.dataset.order === 'ascending' ? 'descending' : 'ascending')
                                 : (number ? 'descending' : 'ascending');
    rows.sort(function (a, b) {
      var x = a.cells[column].dataset.sort, y = b.cells[column].dataset.sort;
      var c = number ? parseFloat(x) - parseFloat(y) : x.localeCompare(y);
      return order === 'ascending' ? c : -c;
    });
    rows.forEach(function (row) { body.appendChild(row); });
    document.querySelectorAll('#class thead th').forEach(function (h) { delete h.dataset.order; });
    th.dataset.order = order;
  });
});
"""

_CSS = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fafafa; }
h1 { font-size: 1.4em; margin: 0 0 .5em; } h2 { font-size: 1.15em; margin: 1.5em 0 .3em; }
#summary, .legend { color: #444; max-width: 60em; }
table#class { border-collapse: collapse; margin-top: 1em; }
#class th { text-align: left; padding: .4em .6em; border-bottom: 2px solid #bbb; cursor: pointer; user-select: none;
  white-space: nowrap; }
#class th[data-order="ascending"]::after { content: " \\25B2"; } #class th[data-order="descending"]::after { content: " \\25BC"; }
#class td { padding: .5em .6em; border-bottom: 1px solid #ddd; vertical-align: top; }
td.technique span { display: block; } .path { color: #777; font-size: .85em; }
.figures { font-variant-numeric: tabular-nums; color: #444; } .cause { color: #7a3b00; max-width: 22em; }
pre.error { white-space: pre-wrap; max-width: 26em; margin: .3em 0 0; font-size: .85em; color: #a00; }
.thumbs { display: flex; gap: .4em; margin-top: .3em; }
figure { margin: 0; } figure img { display: inline-block; width: 90px; height: auto; image-rendering: pixelated;
  background: #000; margin-right: 1px; }
figcaption { font-size: .75em; color: #777; }
.badge { display: inline-block; font-weight: bold; padding: .1em .45em; border-radius: 4px; color: #fff; }
.badge.pass { background: #2e7d32; } .badge.fail { background: #c62828; }
.badge.error { background: #6d4c41; } .badge.timed-out { background: #b7791f; }
"""
