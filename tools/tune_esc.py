"""Choose the production ESC's gains by the procedure of docs/control.md ("How the gains were
chosen"): a grid over the gains the results depend on most, each point scored with the batch
engine on

* FMVSS 126 (sine with dwell, combined-slip tires) on the sedan and on the thesis's neutral set:
  verdict, runs not judged, the smallest margin to the criteria over the judged runs;
* quietness: the lateral acceleration at which the ESC first brakes on the FMVSS SIS ramps of
  both cars (a production ESC leaves normal driving alone);
* the 21 x 21 stability map of section 4.5 ('oversteer' set, 50 km/h), the ESC and ESC + AMC;
* the integrated maneuver of section 4.4: RMS sideslip with the ESC and with ESC + AMC against
  passive, and the speed lost.

The rule (fixed before the grid was run): keep the points that pass FMVSS 126 on both cars and
brake no earlier than 0.5 g on either ramp; among them take the largest mean of (map share,
ESC's sideslip reduction, ESC + AMC's sideslip reduction); ties go to the larger FMVSS margin.

Run: python tools/tune_esc.py [--out out/tune_esc] [--quick] [--sensitivity]. Writes grid.csv
(one row per point) and prints the chosen point, about 25 min on 2 cores; --sensitivity writes
sensitivity.csv: the defaults with each gain fixed before the search halved and doubled.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import math
import time
from pathlib import Path

import numpy as np

import fullcar
from fullcar.analysis import rms
from fullcar.analysis import stability_map
from fullcar.control import AMC
from fullcar.control import ESC
from fullcar.procedures import fmvss126

GRID = {
    "slip_target": [0.106, 0.15, 0.2, 0.3],
    "beta_threshold": [math.radians(d) for d in (1.0, 1.5, 2.0, 3.0)],
    "rho_s": [1.0, 2.0, 4.0],
    "beta_rate_weight": [0.0, 0.26],
}
"""The swept gains: the ABS target |kappa*| (0.106 is the default tire's force peak), the
sideslip threshold (rad), the sideslip weight (1/s) and the phase-plane weight (s; 0.26 s is the
slope of the beta / beta-rate stability line of He et al., 2006). Everything else at
fullcar.control.esc.PRODUCTION_DEFAULTS."""
QUIET_G = 0.5
CARS = ("sedan", "neutral")


def _fmvss(car, gains) -> dict:
    v = fmvss126(car, control=[ESC(car, **gains)])
    judged = [r for r in v["swd"] if "event" not in r]
    margins = []
    for r in judged:
        margins += [1.0 - r["ratio_cos_1_00"] / 0.35, 1.0 - r["ratio_cos_1_75"] / 0.20]
        if r["responsiveness_applies"]:
            margins.append(abs(r["lateral_displacement_m"]) / 1.83 - 1.0)
    first_g = math.inf
    for rec in v.runs:
        if rec.label.startswith("sis"):
            res = rec.result
            on = np.flatnonzero(np.abs(res.corners("torque_cmd")).max(axis=1) > 1.0)
            if on.size:
                first_g = min(first_g, abs(float(res["ay"][on[0]])) / car.gravity)
    return {"pass": v["pass"], "not_judged": len(v["swd"]) - len(judged),
            "margin": min(margins) if margins else -math.inf, "first_brake_g": first_g}


def _integrated(gains) -> dict:
    car = fullcar.vehicle("oversteer")
    m = fullcar.maneuvers.get("integrated")
    out = {}
    for k, c in (("passive", None), ("esc", [ESC(car, **gains)]),
                 ("esc+amc", [ESC(car, **gains), AMC(car)])):
        r = fullcar.simulate(car, m, control=c, tire="combined")
        out[k] = (math.degrees(rms(r["beta"])), float(r["speed"][-1]))
    return {"beta_passive_deg": out["passive"][0], "beta_esc_deg": out["esc"][0],
            "beta_esc_amc_deg": out["esc+amc"][0],
            "speed_lost_esc_kph": 3.6 * (out["passive"][1] - out["esc"][1])}


def _maps(gains, n) -> dict:
    car = fullcar.vehicle("oversteer")
    return {f"map_{k}": stability_map(car, control=c, tire="combined", grid=(n, n)
                                      ).stable_fraction
            for k, c in (("esc", [ESC(car, **gains)]),
                         ("esc_amc", [ESC(car, **gains), AMC(car)]))}


def score(row: dict) -> tuple:
    """(admissible, objective, tie-break) of a grid point, by the rule in the docstring."""
    ok = all(row[f"{c}_pass"] and row[f"{c}_first_brake_g"] >= QUIET_G for c in CARS)
    bp = row["beta_passive_deg"]
    obj = (row["map_esc"] + (1.0 - row["beta_esc_deg"] / bp)
           + (1.0 - row["beta_esc_amc_deg"] / bp)) / 3.0
    return ok, obj, min(row[f"{c}_margin"] for c in CARS)


SENSITIVITY = ("k_esc", "yaw_deadband", "yaw_deadband_ay", "release", "brake_lag",
               "brake_build_rate", "brake_release_rate")
"""The gains fixed before the search: each is halved and doubled around the chosen point."""


def _sensitivity_points() -> list[dict]:
    from fullcar.control.esc import PRODUCTION_DEFAULTS as D

    pts = [{}]
    for k in SENSITIVITY:
        pts += [{k: 0.5 * D[k]}, {k: 2.0 * D[k]}]
    pts += [{"reference_lag": 0.1}, {"secondary_share": 0.3}, {"sideslip_reference": 1.0},
            {"sideslip_reference": 1.0, "beta_threshold": math.radians(1.0)}]
    return pts


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/tune_esc")
    ap.add_argument("--quick", action="store_true", help="a 2-point smoke run")
    ap.add_argument("--sensitivity", action="store_true", help="instead of the grid: the "
                    "chosen defaults with each fixed gain halved and doubled")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    points = [dict(zip(GRID, p, strict=True)) for p in itertools.product(*GRID.values())]
    if args.sensitivity:
        points = _sensitivity_points()
    if args.quick:
        points = points[:2]
    cars = {c: fullcar.vehicle(c) for c in CARS}
    rows = []
    t0 = time.time()
    for i, gains in enumerate(points):
        row = dict(gains)
        for c, car in cars.items():
            row.update({f"{c}_{k}": v for k, v in _fmvss(car, gains).items()})
        row.update(_integrated(gains))
        row.update(_maps(gains, 21))
        row["admissible"], row["objective"], row["tie"] = score(row)
        rows.append(row)
        print(f"[{i + 1}/{len(points)} {time.time() - t0:.0f} s] {gains} -> admissible "
              f"{row['admissible']} objective {row['objective']:.4f}", flush=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(out / ("sensitivity.csv" if args.sensitivity else "grid.csv"), "w",
              newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    if args.sensitivity:
        return
    good = [r for r in rows if r["admissible"]]
    if not good:
        print("no admissible point")
        return
    best = max(good, key=lambda r: (r["objective"], r["tie"]))
    print("chosen:", {k: best[k] for k in GRID}, {k: best[k] for k in best if k not in GRID})


if __name__ == "__main__":
    main()
