"""The files of a test procedure (``fullcar test NAME``): ``verdict.json``, one CSV per run
(time, steering-wheel angle, yaw rate, a_y, speed), figures and an ``index.html`` in the style
of the reproduction report; every file written atomically."""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import numpy as np

from ..fileio import atomic_path
from ..fileio import write_text
from ..procedures.common import Verdict
from ..procedures.common import json_ready
from ..procedures.swd import DISPLACEMENT_MIN_M
from ..procedures.swd import RATIO_1_00_MAX
from ..procedures.swd import RATIO_1_75_MAX
from ..procedures.swd import SIGN
from .html import CSS


def write_procedure(out: Path, verdict: Verdict, vehicle_name: str) -> list[str]:
    """Write ``verdict`` (from a :data:`fullcar.procedures.PROCEDURES` function) into ``out``;
    returns the file names."""
    from ..plotting import course_figure
    from ..plotting import procedure_figure

    out = Path(out)
    runs = verdict.runs
    files = []
    for rec in runs:
        r = rec.result
        name = f"{rec.label}.csv"
        data = np.column_stack([r.time, rec.swa_deg, r["yaw_rate"], r["ay"], r["speed"]])
        with atomic_path(out / name) as tmp:
            np.savetxt(tmp, data, delimiter=",", comments="", fmt="%.10g",
                       header="time [s],steering_wheel_angle_deg [deg],yaw_rate [rad/s],"
                       "ay [m/s^2],speed [m/s]")
        files.append(name)
    for direction in ("ccw", "cw"):
        swd = [x for x in runs if x.label.startswith(f"swd_{direction}")]
        if swd:
            name = f"swd_{direction}_yaw_rate.png"
            procedure_figure({x.label: (x.result.time, np.degrees(x.result["yaw_rate"]))
                              for x in swd}, out / name, "time [s]", "yaw rate [deg/s]",
                             f"sine with dwell, {direction} first, every amplitude")
            files.append(name)
    for prefix, name, sig, label, title in (
            ("iso7401_step", "iso7401_step_yaw_rate.png", "yaw_rate", "yaw rate [deg/s]",
             "ISO 7401 step steer"),
            ("fishhook_", "fishhook_roll.png", "roll", "roll [deg]", "fishhook, every run")):
        sel = [x for x in runs if x.label.startswith(prefix)]
        if sel:
            procedure_figure({x.label: (x.result.time, np.degrees(x.result[sig])) for x in sel},
                             out / name, "time [s]", label, title)
            files.append(name)
    for prefix, name, title in (("iso4138_", "iso4138_swa_ay.png",
                                 "ISO 4138, quasi-steady ramp (steer or speed)"),
                                ("sis_", "sis_swa_ay.png", "slowly increasing steer at 80 km/h")):
        ramps = [x for x in runs if x.label.startswith(prefix)]
        if ramps:
            procedure_figure({x.label: (np.abs(x.result["ay"]), np.abs(x.swa_deg))
                              for x in ramps}, out / name, "|a_y| [m/s^2]",
                             "|steering-wheel angle| [deg]", title)
            files.append(name)
    if verdict.get("procedure") == "fmvss126":
        files += _fmvss126_figures(out, verdict)
    lanes = [x for x in runs if x.label.startswith("iso3888_")]
    if lanes:
        # the highest pass and the failures just above it (the speeds the search ended on)
        best = verdict.get("highest_speed_kph")
        above = sorted((x for x in lanes if not x.row.get("pass")
                        and best is not None and x.row["speed_kph"] > best),
                       key=lambda x: x.row["speed_kph"])[:1]
        shown = [x for x in lanes if best is not None and x.row["speed_kph"] == best] + above
        if shown:
            approach = verdict["approach_m"]
            name = "iso3888_course.png"
            traces = {
                f"{x.row['speed_kph']:.1f} km/h ({'pass' if x.row['pass'] else 'fail'})":
                (x.result["x"] - approach, x.result["y"]) for x in shown}
            if verdict.get("driver_path_m"):
                xy = np.asarray(verdict["driver_path_m"])
                traces["driver's path"] = (xy[:, 0], xy[:, 1])
            course_figure(verdict["lanes"], traces, out / name, verdict["course"])
            files.append(name)
    body = dict(verdict.data, vehicle=vehicle_name)
    write_text(out / "verdict.json", json.dumps(json_ready(body), indent=2))
    files.append("verdict.json")
    write_text(out / "index.html", _page(body, files))
    files.append("index.html")
    return files


def _worst(rows: list[dict], mass_class: str):
    """The measured SWD run nearest to (or furthest beyond) a limit: the largest of r(COS+1.00)
    / 0.35, r(COS+1.75) / 0.20 and, where it applies, 1.83 m / |Y(BOS+1.07)|; None if no run
    was measured."""
    lim = DISPLACEMENT_MIN_M[mass_class]

    def load(x):
        y = SIGN[x["direction"]] * x["lateral_displacement_m"]
        disp = lim / max(y, 1e-9) if x["responsiveness_applies"] else 0.0
        return max(x["ratio_cos_1_00"] / RATIO_1_00_MAX, x["ratio_cos_1_75"] / RATIO_1_75_MAX,
                   disp)

    measured = [x for x in rows if "event" not in x]
    return max(measured, key=load) if measured else None


def _fmvss126_figures(out: Path, v: dict) -> list[str]:
    """The four figures an ESC engineer reads the verdict from: both yaw-rate ratios and the
    lateral displacement against the amplitude with their limits, and the deciding run's
    steer, yaw rate and a_y with BOS, COS and the instants of the criteria."""
    from ..plotting.procedures import criterion_figure
    from ..plotting.procedures import swd_run_figure

    rows = v["swd"]
    lim = DISPLACEMENT_MIN_M[v["mass_class"]]
    names = ["fmvss126_ratio_1_00.png", "fmvss126_ratio_1_75.png",
             "fmvss126_displacement.png"]
    criterion_figure(rows, "ratio_cos_1_00", RATIO_1_00_MAX, out / names[0],
                     ylabel="yaw-rate ratio at COS + 1.00 s [-]",
                     title="Lateral stability 1: yaw rate 1.00 s after COS / peak")
    criterion_figure(rows, "ratio_cos_1_75", RATIO_1_75_MAX, out / names[1],
                     ylabel="yaw-rate ratio at COS + 1.75 s [-]",
                     title="Lateral stability 2: yaw rate 1.75 s after COS / peak")
    criterion_figure(rows, "lateral_displacement_m", lim, out / names[2], sign=SIGN,
                     below=False, applies="responsiveness_applies",
                     ylabel="lateral displacement at BOS + 1.07 s [m]",
                     title=f"Responsiveness (amplitudes >= 5 A = {5 * v['A_deg']:.0f} deg)")
    worst = _worst(rows, v["mass_class"])
    if worst is not None:
        rec = next(x for x in v.runs if x.row is worst)
        r = rec.result
        b, c = worst["t_bos_s"], worst["t_cos_s"]
        swd_run_figure(r.time, rec.swa_deg, np.degrees(r["yaw_rate"]), r["ay"],
                       {"BOS": b, "COS": c, "COS + 1.00 s": c + 1.0, "COS + 1.75 s": c + 1.75,
                        "BOS + 1.07 s": b + 1.07}, out / "fmvss126_worst_run.png",
                       title=f"Deciding run: {worst['direction']}, {worst['amplitude_deg']:g} "
                             f"deg ({'pass' if worst['pass'] else 'fail'})")
        names.append("fmvss126_worst_run.png")
    return names


def _failing(rows: list[dict], ok: str) -> str:
    """Which runs fail criterion ``ok``, per direction: how many and from which amplitude."""
    parts = []
    for d in ("ccw", "cw"):
        sel = [x for x in rows if x["direction"] == d]
        bad = [x["amplitude_deg"] for x in sel if not x[ok]]
        if bad:
            parts.append(f"{len(bad)} of {len(sel)} {d} runs (the lowest {min(bad):g} deg)")
    return f", fails in {' and '.join(parts)}" if parts else ""


def _why(v: dict) -> str:
    """The verdict in words: each criterion, its worst value against its limit and the runs that
    fail it."""
    rows = [x for x in v["swd"] if "event" not in x]
    lim = DISPLACEMENT_MIN_M[v["mass_class"]]
    out = []
    for key, ok, limit, at in (("ratio_cos_1_00", "stability_1_pass", RATIO_1_00_MAX, "1.00"),
                               ("ratio_cos_1_75", "stability_2_pass", RATIO_1_75_MAX, "1.75")):
        worst = max((x[key] for x in rows), default=math.nan)
        out.append(f"yaw-rate ratio at COS + {at} s: worst {worst:.3f} (limit {limit:g})"
                   + _failing(rows, ok))
    app = [x for x in rows if x["responsiveness_applies"]]
    least = min((SIGN[x["direction"]] * x["lateral_displacement_m"] for x in app),
                default=math.nan)
    out.append(f"lateral displacement at BOS + 1.07 s: least {least:.2f} m (at least {lim:g} m)"
               + _failing(app, "responsiveness_pass"))
    stopped = v["runs_stopped_by_events"]
    if stopped:
        out.append(f"{stopped} run(s) stopped by an event or not measurable (a failure)")
    return "; ".join(out)


def _page(v: dict, files: list[str]) -> str:
    if v["procedure"] != "fmvss126":
        return _generic_page(v, files)
    e = html.escape
    measured = [x for x in v["swd"] if "event" not in x]
    stopped = [x for x in v["swd"] if "event" in x]
    rows = "".join(
        "<tr>" + "".join(f"<td>{e(_fmt(x.get(k)))}</td>" for k in
                         ("direction", "amplitude_deg", "ratio_cos_1_00", "ratio_cos_1_75",
                          "lateral_displacement_m", "responsiveness_applies", "pass",
                          "reason"))
        + "</tr>" for x in measured)
    events = "".join(f"<tr><td>{e(x['direction'])}</td><td>{x['amplitude_deg']:g}</td>"
                     f"<td>{e(x['event'])}</td></tr>" for x in stopped)
    sis = "".join(f"<tr><td>{e(x['direction'])} {x['run']}</td><td>{x['A_deg']:.1f}</td>"
                  f"<td>{x['slope_deg_per_mps2']:.4g}</td><td>{x['r2']:.5f}</td>"
                  f"<td>{x['speed_error_kph']:.3f}</td></tr>" for x in v["sis"])
    choices = "".join(f"<li>{e(k)}: {e(str(c))}</li>" for k, c in v["choices"].items())
    main = [f for f in files if f.startswith("fmvss126_")]
    more = [f for f in files if f.endswith(".png") and f not in main]
    verdict = "pass" if v["pass"] else "fail"
    stopped_part = (f"<h2>Runs stopped by events ({len(stopped)})</h2><table><tr><th>direction"
                    f"</th><th>amplitude [deg]</th><th>event</th></tr>{events}</table>"
                    if stopped else "<p>No run was stopped by an event.</p>")
    return (f"<!doctype html><meta charset='utf-8'><title>fullcar {e(v['procedure'])}</title>"
            f"<style>{CSS}</style><body>"
            f"<h1>{e(v['procedure'].upper())}: {e(v['vehicle'])}, control "
            f"{e(v['choices']['control'])}</h1><p>Verdict: <span class='verdict "
            f"{'reproduced' if v['pass'] else 'not'}'>{verdict}</span> A = {v['A_deg']:.1f} deg "
            f"(mean of the six SIS runs), {len(v['swd'])} sine-with-dwell runs.</p>"
            f"<p id='why'>{e(_why(v))}.</p>{_figs(main)}{stopped_part}"
            "<h2>Sine with dwell, measured runs</h2><table><tr><th>direction</th>"
            "<th>amplitude [deg]</th><th>r(COS+1.00)</th><th>r(COS+1.75)</th>"
            "<th>Y(BOS+1.07) [m]</th><th>responsiveness applies</th><th>pass</th>"
            "<th>failed criterion</th>"
            f"</tr>{rows}</table><h2>Slowly increasing steer</h2><table><tr><th>run</th>"
            "<th>A [deg]</th><th>slope [deg/(m/s^2)]</th><th>R^2</th><th>speed error "
            f"[km/h]</th></tr>{sis}</table><h2>Choices</h2><ul>{choices}</ul>"
            f"<h2>Every run</h2>{_figs(more)}</body>")


def _figs(files: list[str]) -> str:
    e = html.escape
    return ("<div class='figs'>" + "".join(f"<img src='{e(f)}' alt='{e(f)}'>" for f in files)
            + "</div>")


def _generic_page(v: dict, files: list[str]) -> str:
    """A page of the verdict's top-level values, its choices and one table row per run."""
    e = html.escape
    flat = {k: x for k, x in v.items() if not isinstance(x, (dict, list))}
    for k, x in v.items():
        if isinstance(x, dict) and k != "choices":
            flat.update({f"{k}: {kk}": xx for kk, xx in x.items()})
    top = "".join(f"<tr><td>{e(k)}</td><td>{e(_fmt(x))}</td></tr>" for k, x in flat.items())
    choices = "".join(f"<li>{e(k)}: {e(str(c))}</li>" for k, c in v["choices"].items())
    keys = list(v["runs"][0]) if v.get("runs") else []
    head = "".join(f"<th>{e(k)}</th>" for k in keys)
    rows = "".join("<tr>" + "".join(f"<td>{e(_fmt(x.get(k)))}</td>" for k in keys) + "</tr>"
                   for x in v.get("runs", []))
    figs = _figs([f for f in files if f.endswith(".png")])
    verdict = ""
    if isinstance(v.get("pass"), bool):
        verdict = (f"<p>Verdict: <span class='verdict {'reproduced' if v['pass'] else 'not'}'>"
                   f"{'pass' if v['pass'] else 'fail'}</span></p>")
    return (f"<!doctype html><meta charset='utf-8'><title>fullcar {e(v['procedure'])}</title>"
            f"<style>{CSS}</style><body>"
            f"<h1>{e(v['procedure'].upper())}: {e(v['vehicle'])}</h1>{verdict}{figs}"
            f"<table>{top}</table><h2>Choices</h2><ul>{choices}</ul><h2>Runs</h2><table><tr>"
            f"{head}</tr>{rows}</table></body>")


def _fmt(x) -> str:
    if x is None:
        return ""
    if isinstance(x, float):
        return f"{x:.3f}"
    return str(x)
