"""The report page: one section per experiment with the claim, figures, numbers and verdict."""

from __future__ import annotations

import html
import platform
from datetime import UTC
from datetime import datetime

from .._version import __version__
from ..fileio import write_text
from .configs import MAIN

CSS = """
body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{margin-bottom:.2em} section{border-top:1px solid #ccc;margin-top:2em;padding-top:1em}
.verdict{display:inline-block;padding:.15em .6em;border-radius:.3em;font-weight:bold}
.reproduced{background:#d4f4d4}.partly{background:#fff1c2}.not{background:#f8d0d0}
.failed{background:#f8d0d0}.measured{background:#dde8f8}
table{border-collapse:collapse;margin:.8em 0}
td,th{border:1px solid #bbb;padding:.3em .6em;text-align:left;font-size:.92em}
.figs{display:grid;grid-template-columns:1fr 1fr;gap:.4em;margin:.6em 0}
.figs img{width:100%;border:1px solid #eee}
.figs img:last-child:nth-child(odd){grid-column:1 / -1;width:60%;justify-self:center}
pre{background:#f6f6f6;padding:.6em}
.claim{font-style:italic} .yes{background:#d4f4d4} .no{background:#f8d0d0}
"""


def _cls(verdict: str) -> str:
    return {"reproduced": "reproduced", "partly": "partly", "failed": "failed",
            "measured": "measured"}.get(verdict,
                                                                                "not")


def write_index(path, outcomes, *, wall_s: float, quick: bool) -> None:
    e = html.escape
    rows = []
    for o in outcomes:
        rows.append(f"<tr><td><a href='#{e(o.name)}'>{e(o.title)}</a></td><td><span "
                    f"class='verdict {_cls(o.verdict)}'>{e(o.verdict)}</span></td></tr>")
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<title>fullcar: reproduction of thesis section 4</title>",
        f"<style>{CSS}</style></head><body>",
        "<h1>fullcar reproduction report</h1>",
        f"<p>Integrated Effect of Attitude Motion Control and Electronic Stability Control based "
        f"on 14-DOF Nonlinear Full Vehicle Model: every experiment of section 4, regenerated. "
        f"fullcar {e(__version__)}, {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, "
        f"Python {platform.python_version()}, wall time {wall_s:.1f} s"
        f"{' (quick mode: shortened maneuvers and grid)' if quick else ''}.</p>",
        "<h2>Summary</h2><table id='summary'><tr><th>experiment</th><th>verdict</th></tr>",
        *rows, "</table>",
        "<p>Every experiment states its configuration (tire model, ESC law and reference, slip "
        "control, AMC moment estimate). A verdict holds for the main configuration: "
        f"{e(MAIN.label())}. Each claim is also measured with pure-slip tires, the thesis's "
        "C_alpha, no slip control and the thesis's AMC estimate; the robustness tables show "
        "where it breaks, and a sentence about a cause quotes those ablations.</p>",
        "<p>Numbers: <a href='metrics.json'>metrics.json</a>. Time histories: one CSV per run "
        "(links in each section).</p>",
    ]
    metric_rows = []
    for o in outcomes:
        for q, thesis, ours in o.table:
            metric_rows.append(f"<tr><td>{e(o.name)}</td><td>{e(q)}</td><td>{e(str(thesis))}</td>"
                               f"<td>{e(str(ours))}</td></tr>")
    parts += ["<h2>Our numbers beside the thesis's</h2><table id='metrics'><tr><th>experiment"
              "</th><th>quantity</th><th>thesis</th><th>fullcar</th></tr>", *metric_rows,
              "</table>"]
    for o in outcomes:
        parts.append(f"<section id='{e(o.name)}'><h2>{e(o.title)}</h2>")
        if o.claim:
            parts.append(f"<p class='claim'>Thesis: {e(o.claim)}</p>")
        parts.append(f"<p>Verdict: <span class='verdict {_cls(o.verdict)}'>{e(o.verdict)}"
                     f"</span></p>")
        if o.error:
            parts.append(f"<p>Error: {e(o.error)}</p><pre>{e(o.reason)}</pre>")
        elif o.reason:
            parts.append(f"<p>{e(o.reason)}</p>")
        if o.config:
            parts.append("<h3>Configuration</h3><table class='config'>")
            parts += [f"<tr><th>{e(k)}</th><td>{e(str(v))}</td></tr>"
                      for k, v in o.config.items()]
            parts.append("</table>")
        if o.table:
            parts.append("<table><tr><th>quantity</th><th>thesis</th><th>fullcar</th></tr>")
            parts += [f"<tr><td>{e(q)}</td><td>{e(str(t))}</td><td>{e(str(f))}</td></tr>"
                      for q, t, f in o.table]
            parts.append("</table>")
        for rob in o.robustness:
            parts.append(f"<h3>Robustness</h3><p>{e(rob.claim)}</p><table class='robustness'>"
                         "<tr><th>configuration</th><th>claim holds</th><th>parts that fail"
                         "</th><th>numbers</th></tr>")
            parts += [f"<tr><td>{e(label)}</td><td class='{'yes' if h else 'no'}'>"
                      f"{'yes' if h else 'no'}</td><td>{e(', '.join(f))}</td><td>{e(t)}</td>"
                      "</tr>" for label, t, h, f in rob.rows]
            parts.append("</table>")
        if o.figures:
            parts.append("<div class='figs'>")
            parts += [f"<img src='{e(f)}' alt='{e(f)}'>" for f in o.figures]
            parts.append("</div>")
        if o.csvs:
            parts.append("<p>Data: " + ", ".join(f"<a href='{e(c)}'>{e(c)}</a>" for c in o.csvs)
                         + "</p>")
        parts.append("</section>")
    parts.append("</body></html>")
    write_text(path, "\n".join(parts))
