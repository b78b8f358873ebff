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


def _clean(v):
    """JSON-safe: non-finite floats become None."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_clean(x) for x in v]
    return v


def write_procedure(out: Path, verdict: dict, vehicle_name: str) -> list[str]:
    """Write ``verdict`` (from a :data:`fullcar.procedures.PROCEDURES` function) into ``out``;
    returns the file names."""
    from ..plotting import course_figure
    from ..plotting import procedure_figure

    out = Path(out)
    runs = verdict.get("_runs", [])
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
            course_figure(verdict["lanes"], {
                f"{x.row['speed_kph']:.1f} km/h ({'pass' if x.row['pass'] else 'fail'})":
                (x.result["x"] - approach, x.result["y"]) for x in shown}, out / name,
                verdict["course"])
            files.append(name)
    body = {k: v for k, v in verdict.items() if k != "_runs"}
    body["vehicle"] = vehicle_name
    write_text(out / "verdict.json", json.dumps(_clean(body), indent=2))
    files.append("verdict.json")
    write_text(out / "index.html", _page(body, files))
    files.append("index.html")
    return files


def _page(v: dict, files: list[str]) -> str:
    if v["procedure"] != "fmvss126":
        return _generic_page(v, files)
    e = html.escape
    rows = "".join(
        "<tr>" + "".join(f"<td>{e(_fmt(x.get(k)))}</td>" for k in
                         ("direction", "amplitude_deg", "ratio_cos_1_00", "ratio_cos_1_75",
                          "lateral_displacement_m", "responsiveness_applies", "event", "pass"))
        + "</tr>" for x in v["swd"])
    sis = "".join(f"<tr><td>{e(x['direction'])} {x['run']}</td><td>{x['A_deg']:.1f}</td>"
                  f"<td>{x['slope_deg_per_mps2']:.4g}</td><td>{x['r2']:.5f}</td>"
                  f"<td>{x['speed_error_kph']:.3f}</td></tr>" for x in v["sis"])
    choices = "".join(f"<li>{e(k)}: {e(str(c))}</li>" for k, c in v["choices"].items())
    figs = "".join(f"<img src='{e(f)}' style='max-width:49%'>" for f in files
                   if f.endswith(".png"))
    verdict = "pass" if v["pass"] else "fail"
    return (f"<!doctype html><meta charset='utf-8'><title>fullcar {e(v['procedure'])}</title>"
            f"<body style='font-family:system-ui;max-width:1100px;margin:2em auto'>"
            f"<h1>{e(v['procedure'].upper())}: {e(v['vehicle'])}, control "
            f"{e(v['choices']['control'])}</h1><p>Verdict: <b>{verdict}</b>; A = "
            f"{v['A_deg']:.1f} deg (mean of the six SIS runs).</p><h2>Choices</h2><ul>"
            f"{choices}</ul><h2>Slowly increasing steer</h2><table border=1><tr><th>run</th>"
            "<th>A [deg]</th><th>slope [deg/(m/s^2)]</th><th>R^2</th><th>speed error "
            f"[km/h]</th></tr>{sis}</table><h2>Sine with dwell</h2><table border=1><tr>"
            "<th>direction</th><th>amplitude [deg]</th><th>r(COS+1.00)</th><th>r(COS+1.75)</th>"
            "<th>Y(BOS+1.07) [m]</th><th>responsiveness applies</th><th>event</th><th>pass</th>"
            f"</tr>{rows}</table><div>{figs}</div></body>")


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
    figs = "".join(f"<img src='{e(f)}' style='max-width:49%'>" for f in files
                   if f.endswith(".png"))
    return (f"<!doctype html><meta charset='utf-8'><title>fullcar {e(v['procedure'])}</title>"
            "<body style='font-family:system-ui;max-width:1100px;margin:2em auto'>"
            f"<h1>{e(v['procedure'].upper())}: {e(v['vehicle'])}</h1><table border=1>{top}"
            f"</table><h2>Choices</h2><ul>{choices}</ul><h2>Runs</h2><table border=1><tr>{head}"
            f"</tr>{rows}</table><div>{figs}</div></body>")


def _fmt(x) -> str:
    if x is None:
        return ""
    if isinstance(x, float):
        return f"{x:.3f}"
    return str(x)
