"""FMVSS 126 / UN GTR 8 / UN R140 in simulation (docs/procedures.md): the slowly
increasing steer (SIS) at 80 km/h with the speed held, A from a regression of the steering-wheel
angle on the lateral acceleration, then the sine-with-dwell series from 1.5 A in both directions,
coasting from 80 km/h, judged by the three criteria.

Steering is at the steering wheel: the road-wheel angle is the steering-wheel angle over the
vehicle's ``steering_ratio`` (docs/procedures.md). Choices the regulation leaves to the
laboratory are arguments, stated in the verdict: the SIS regression window, the speed control.
"""

from __future__ import annotations

import math

import numpy as np

from ..control.protocol import describe_control
from ..errors import Bound
from ..errors import InputError
from ..params import Vehicle
from ..sim.runner import simulate
from .common import DT
from .common import LEAD_S
from .common import SPEED_KPH
from .common import RunRecord
from .common import Verdict
from .common import held_speed_runs
from .common import road_wheel_table
from .swd import RESPONSE_FILTER_HZ
from .swd import SIGN
from .swd import T3
from .swd import amplitude_series
from .swd import judge_swd
from .swd import phaseless
from .swd import process_swd
from .swd import swd_profile

SIS_RATE_DEG_S = 13.5
"""The slowly increasing steer's steering-wheel rate, deg/s (the regulation's)."""
SIS_END_DEG = 162.0
"""Where the SIS ramp stops, deg (12 s at 13.5 deg/s: past 0.4 g, the regression window's top,
for every preset; the run ends there or at the window's top when ``end_g`` says so)."""
LIGHT_VEHICLE_MAX_KG = 3500.0
"""Vehicles up to this mass (GVWR) must also meet the lateral displacement of 1.83 m (1.52 m
above it), kg (S5.2.3)."""


def sis_run(car: Vehicle, direction: str, control, tire, end_g: float, iterations: int,
            rate_deg_s: float = SIS_RATE_DEG_S, speed_kph: float = SPEED_KPH,
            swa_end: float = SIS_END_DEG):
    """One SIS run at ``rate_deg_s`` (the regulation's 13.5 deg/s) to ``swa_end`` deg, the drive
    torque (equal on the four wheels) learnt over ``iterations`` passes so that the speed stays
    at ``speed_kph`` (80 km/h; ISO 4138's constant-speed method uses the same run), see
    :func:`held_speed_runs`. :func:`sis_runs` runs several directions as one batch."""
    return sis_runs(car, [direction], control, tire, end_g, iterations, rate_deg_s, speed_kph,
                    swa_end)[0]


def sis_runs(car: Vehicle, directions, control, tire, end_g: float, iterations: int,
             rate_deg_s: float = SIS_RATE_DEG_S, speed_kph: float = SPEED_KPH,
             swa_end: float = SIS_END_DEG) -> list:
    """:func:`sis_run` for each of ``directions`` ("ccw" / "cw"), one batch; [(result, swa)]."""
    t = np.arange(0.0, LEAD_S + swa_end / rate_deg_s + DT / 2, DT)
    swas = [SIGN[d] * rate_deg_s * np.clip(t - LEAD_S, 0.0, None) for d in directions]
    return held_speed_runs(car, t, swas, control, tire, speed_kph, iterations, end_g)


def sis_a(r, swa_deg, g: float, window_g=(0.2, 0.4)) -> dict:
    # the ramp's steering leads a_y by the car's response lag, so A is the steady-state angle
    # plus 13.5 deg/s times that lag (docs/procedures.md)
    """A (deg) of one SIS run: the steering-wheel angle at |a_y| = 0.3 g from the linear
    regression of |swa| on |a_y| (a_y filtered by the 6 Hz phaseless filter) over ``window_g``
    (g), up to the first time |a_y| reaches the window's top; rounded to 0.1 deg."""
    lo, hi = window_g
    ay = np.abs(phaseless(r["ay"], 1.0 / DT, RESPONSE_FILTER_HZ))
    top = int(np.argmax(ay >= hi * g)) if (ay >= hi * g).any() else None
    if top is None:
        raise InputError(f"SIS: |a_y| never reaches {hi:g} g (peak {ay.max() / g:.3f} g); the "
                         "vehicle cannot be tested at this window")
    sel = np.zeros(ay.size, bool)
    sel[:top + 1] = (ay[:top + 1] >= lo * g)
    x, y = ay[sel], np.abs(swa_deg[sel])
    slope, intercept = np.polyfit(x, y, 1)
    pred = slope * x + intercept
    r2 = 1.0 - np.sum((y - pred) ** 2) / np.sum((y - y.mean()) ** 2)
    a = slope * 0.3 * g + intercept
    return {"A_deg": round(float(a), 1), "slope_deg_per_mps2": float(slope),
            "intercept_deg": float(intercept), "r2": float(r2), "window_g": [lo, hi],
            "samples": int(sel.sum())}


def _swd_runs(car, cases, control, tire) -> list:
    """The sine-with-dwell runs of ``cases`` [(amplitude deg, direction)], coasting from 80
    km/h, one batch; [(result, swa)]."""
    t = np.arange(0.0, LEAD_S + T3 + 2.5, DT)
    swas = [swd_profile(t - LEAD_S, amp, direction) for amp, direction in cases]
    res = simulate(car, [road_wheel_table(t, swa, car.steering_ratio) for swa in swas],
                   control=control, tire=tire, dt=DT)
    return [(r, swa[: r.time.size]) for r, swa in zip(res, swas, strict=True)]


def fmvss126(car: Vehicle, *, control=None, tire: str = "combined", window_g=(0.2, 0.4),
             iterations: int = 6, mass_class: str | None = None) -> Verdict:
    """Run FMVSS 126 on ``car`` with ``control`` (None: passive): 3 SIS runs each way (identical
    in a deterministic simulation; run as the regulation says), A, both SWD series, each run
    judged. Returns the :class:`Verdict` (``pass``, ``A_deg``, ``sis``, ``swd`` rows, the
    choices; the runs in ``verdict.runs``)."""
    if not isinstance(car, Vehicle):
        raise InputError(f"fmvss126(): car must be a fullcar Vehicle, got {type(car).__name__}")
    lo, hi = (Bound(0.01, 1.0, "g").check(f"window_g[{i}]", w, "fmvss126()")
              for i, w in enumerate(window_g))
    if not lo < 0.3 < hi:
        raise InputError(f"fmvss126(): window_g = {window_g!r} must contain 0.3 g")
    iterations = Bound(1, 50, integer=True).check("iterations", iterations, "fmvss126()")
    mass_class = mass_class or ("light" if car.total_mass <= LIGHT_VEHICLE_MAX_KG else "heavy")
    runs, sis = [], []
    cases = [(direction, rep) for direction in ("ccw", "cw") for rep in range(3)]
    for (direction, rep), (r, swa) in zip(cases, sis_runs(
            car, [c[0] for c in cases], control, tire, hi, iterations), strict=True):
        reg = sis_a(r, swa, car.gravity, (lo, hi))
        n = int(np.searchsorted(r.time, LEAD_S + reg["A_deg"] / SIS_RATE_DEG_S))
        reg.update(direction=direction, run=rep + 1,
                   speed_error_kph=float(np.abs(r["u"][:max(n, 1)] * 3.6 - SPEED_KPH).max()))
        sis.append(reg)
        runs.append(RunRecord(f"sis_{direction}_{rep + 1}", r, swa))
    a_deg = round(float(np.mean([abs(x["A_deg"]) for x in sis])), 1)
    rows = []
    cases = [(amp, direction) for direction in ("ccw", "cw") for amp in amplitude_series(a_deg)]
    for (amp, direction), (r, swa) in zip(cases, _swd_runs(car, cases, control, tire),
                                          strict=True):
        label = f"swd_{direction}_{amp:.1f}"
        if r.events:
            row = {"direction": direction, "amplitude_deg": amp, "pass": False,
                   "reason": "event", "event": str(r.events[0])}
        else:
            try:
                m = process_swd(r.time, swa, np.degrees(r["yaw_rate"]), r["ay"], direction)
                row = judge_swd(m, amp, a_deg, direction, mass_class)
            except InputError as e:  # e.g. the yaw rate never reverses: not a pass
                row = {"direction": direction, "amplitude_deg": amp, "pass": False,
                       "reason": "not_measurable", "event": f"not measurable: {e}"}
        rows.append(row)
        runs.append(RunRecord(label, r, swa, row))
    data = {"procedure": "fmvss126", "pass": all(x["pass"] for x in rows), "A_deg": a_deg,
            "sis": sis, "swd": rows, "mass_class": mass_class,
            "worst_ratio_cos_1_00": max((x["ratio_cos_1_00"] for x in rows if "event" not in x),
                                        default=math.nan),
            "worst_ratio_cos_1_75": max((x["ratio_cos_1_75"] for x in rows if "event" not in x),
                                        default=math.nan),
            "runs_stopped_by_events": sum("event" in x for x in rows),
            "choices": {"tire": tire, "control": describe_control(control),
                        "steering_ratio": car.steering_ratio,
                        "sis_regression_window_g": [lo, hi],
                        "sis_speed_control": "drive torque on all four wheels learnt over "
                        f"up to {iterations} passes (iterative learning), speed held to the "
                        "stated error", "swd_entry": "coasting from 80 km/h, no torque",
                        "a_y": "planar lateral acceleration of the body reference point (no "
                        "roll or sensor-position correction needed)"}}
    return Verdict("fmvss126", data, runs, headline=f"A = {a_deg:.1f} deg")
