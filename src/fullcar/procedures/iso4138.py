"""ISO 4138 steady-state circular driving, the constant-speed method with a continuous
quasi-steady steer ramp (docs/procedures.md): the steering-wheel angle,
understeer, sideslip and roll gradients over the lateral acceleration in the linear range, and
the largest lateral acceleration reached, both turn directions. ISO 4138 has no pass/fail: the
verdict reports the characteristic values (``pass`` is True when both directions were measured).
"""

from __future__ import annotations

import math

import numpy as np

from .. import maneuvers as M
from ..control import Path
from ..control import PreviewDriver
from ..control import SpeedControl
from ..control.protocol import describe_control
from ..errors import Bound
from ..errors import InputError
from ..params import Vehicle
from ..sim.runner import simulate
from ..tires import linearized
from .common import DT
from .common import LEAD_S
from .common import RunRecord
from .common import Verdict
from .fmvss126 import sis_runs
from .swd import RESPONSE_FILTER_HZ
from .swd import phaseless

SPEED_KPH = 100.0
"""The standard speed of the constant-speed method, km/h."""
RATE_DEG_S = 4.0
"""Steering-wheel rate of the quasi-steady ramp, deg/s ("a few deg/s")."""
RADIUS = 100.0
"""m: the constant-radius method's preferred radius (40 m the alternative)."""
ACCEL = 0.1
"""m/s^2: the constant-radius method's speed ramp (quasi-steady)."""
METHODS = ("constant-speed", "constant-radius")
LINEAR_RANGE = (1.0, 3.0)
"""m/s^2: the gradients are fitted over this a_y range (quoted at about 2 m/s^2)."""


def gradients(r, swa_deg, car: Vehicle, speed: float, window=LINEAR_RANGE) -> dict:
    """Characteristic values of one ramp run: linear fits over |a_y| in ``window`` (m/s^2, a_y
    through the 6 Hz phaseless filter, up to its first exit from the window's top) of |swa|
    (deg), |beta| and |roll| (deg) on |a_y|; the understeer gradient U = (1 / i_s)
    d(delta_H)/d(a_y) - L / v^2 (deg/(m/s^2) and deg/g; ``speed`` inf drops the L / v^2
    term); a_y,max (m/s^2) and what ended it."""
    ay = np.abs(phaseless(r["ay"], 1.0 / DT, RESPONSE_FILTER_HZ))
    lo, hi = window
    above = np.nonzero(ay >= hi)[0]
    if above.size == 0:
        raise InputError(f"iso4138: |a_y| never reaches {hi:g} m/s^2 (peak {ay.max():.3g})")
    sel = np.zeros(ay.size, bool)
    sel[: above[0] + 1] = ay[: above[0] + 1] >= lo

    def slope(y):
        return float(np.polyfit(ay[sel], np.abs(np.asarray(y)[sel]), 1)[0])

    swa_grad = slope(swa_deg)
    u_deg = swa_grad / car.steering_ratio - math.degrees(car.wheelbase / speed**2)
    if r.events:
        ended = str(r.events[0])
    elif int(np.argmax(ay)) < ay.size - round(1.0 / DT):
        ended = "the tires' limit (a_y peaks and falls back during the ramp)"
    else:
        ended = "the ramp end (a lower bound)"
    return {"steering_wheel_angle_gradient_deg_per_mps2": swa_grad,
            "understeer_gradient_deg_per_mps2": u_deg,
            "understeer_gradient_deg_per_g": u_deg * car.gravity,
            "sideslip_gradient_deg_per_mps2": slope(np.degrees(r["beta"])),
            "roll_gradient_deg_per_mps2": slope(np.degrees(r["roll"])),
            "ay_max_mps2": float(ay.max()), "ay_max_ended_by": ended,
            "speed_error_kph": float(np.abs(r["u"][: above[0] + 1] * 3.6 - speed * 3.6).max()),
            "fit_window_mps2": [lo, hi], "samples": int(sel.sum())}


def constant_radius(car: Vehicle, *, control=None, tire: str = "combined",
                    radius: float = RADIUS, accel: float = ACCEL, start_kph: float = 20.0,
                    driver=None) -> dict:
    """ISO 4138 constant-radius method: the car follows a circle of ``radius`` (m; 100 m
    preferred, 40 m the alternative) left and right (one batch), driven by ``driver`` (default:
    MacAdam preview 1 s, 10 points) while the speed reference rises by ``accel`` (m/s^2, quasi-
    steady: "a few 0.1 m/s^2 at most") from ``start_kph``. Gradients as
    :func:`gradients` with U = (1 / i_s) d(delta_H)/d(a_y) (L / R is constant); a_y,max is the
    largest filtered a_y before the car leaves the circle by 1 m or an event stops it."""
    if not isinstance(car, Vehicle):
        raise InputError(f"iso4138(): car must be a fullcar Vehicle, got {type(car).__name__}")
    radius = Bound(10, 1000, "m").check("radius", radius, "iso4138()")
    accel = Bound(0.01, 1.0, "m/s^2").check("accel", accel, "iso4138()")
    start_kph = Bound(5, 100, "km/h").check("start_kph", start_kph, "iso4138()")
    v_end = math.sqrt(1.2 * car.friction * car.gravity * radius)  # past the friction limit
    duration = min(max((v_end - start_kph / 3.6) / accel, 10.0), 600.0)
    rows, runs = [], []
    extra = [] if control in (None, "none") else (
        list(control) if isinstance(control, (list, tuple)) else [control])
    for direction in ("left", "right"):
        path = Path.circle(radius, direction=direction,
                           laps=(start_kph / 3.6 * duration + 0.5 * accel * duration**2)
                           / (2 * math.pi * radius) + 0.5, lead=20.0)
        drv = driver(path) if callable(driver) else (driver or PreviewDriver(
            path=path, preview=1.0, points=10, speed=SpeedControl(accel=accel)))
        man = M.straight(speed_kph=start_kph, duration=duration)
        r = simulate(car, man, control=[drv] + extra, tire=tire, dt=DT,
                     initial={"speed": start_kph / 3.6})
        err = np.abs(path.lateral_error(r["x"][::20], r["y"][::20]))
        off = np.flatnonzero(err > 1.0)
        n = r.time.size if off.size == 0 else int(off[0] * 20)
        swa = np.degrees(r["steer"]) * car.steering_ratio
        sel = slice(int(25.0 / (start_kph / 3.6) / DT), n)  # on the circle, on the path
        row = {"direction": "ccw" if direction == "left" else "cw",
               **_radius_gradients(r, swa, car, sel)}
        row["left_circle"] = bool(off.size) or bool(r.events)
        rows.append(row)
        runs.append(RunRecord(f"iso4138_radius_{row['direction']}", r, swa, row))
    return {"rows": rows, "runs": runs, "driver": drv.describe(), "radius_m": radius,
            "accel_mps2": accel}


def _radius_gradients(r, swa, car, sel) -> dict:
    """:func:`gradients` over the samples ``sel`` of a constant-radius run (no L / v^2 term)."""
    sub = _Slice(r, sel)
    g = gradients(sub, swa[sel], car, math.inf)
    g["understeer_gradient_deg_per_mps2"] = g["steering_wheel_angle_gradient_deg_per_mps2"] \
        / car.steering_ratio
    g["understeer_gradient_deg_per_g"] = g["understeer_gradient_deg_per_mps2"] * car.gravity
    g.pop("speed_error_kph")
    return g


class _Slice:
    """The samples ``sel`` of a result, read by name (what :func:`gradients` needs)."""

    def __init__(self, r, sel):
        self._r, self._sel, self.events = r, sel, r.events

    def __getitem__(self, name):
        return self._r[name][self._sel]


def iso4138(car: Vehicle, *, control=None, tire: str = "combined", speed_kph: float = SPEED_KPH,
            rate_deg_s: float = RATE_DEG_S, iterations: int = 8,
            method: str = "constant-speed", radius: float = RADIUS) -> Verdict:
    """ISO 4138 constant-speed method on ``car`` with ``control``, left and right turns (one run
    each: the simulation is deterministic, the standard's repetitions add nothing), the speed
    held by the learnt drive torque of the SIS; ``method`` "constant-radius" runs
    :func:`constant_radius` at ``radius`` instead. Returns the :class:`Verdict`."""
    if not isinstance(car, Vehicle):
        raise InputError(f"iso4138(): car must be a fullcar Vehicle, got {type(car).__name__}")
    if method not in METHODS:
        raise InputError(f"iso4138(): method must be one of {', '.join(METHODS)}, got "
                         f"{method!r}")
    lin = linearized(car, tire)
    if method == "constant-radius":
        cr = constant_radius(car, control=control, tire=tire, radius=radius)
        rows = cr["rows"]
        data = {"procedure": "iso4138", "pass": True, "method": method, "runs": rows,
                "note": "", "radius_m": cr["radius_m"],
                "linear_understeer_gradient_deg_per_g": lin.understeer_gradient_deg_per_g,
                "understeer_gradient_deg_per_g": float(np.mean(
                    [x["understeer_gradient_deg_per_g"] for x in rows])),
                "ay_max_mps2": min(x["ay_max_mps2"] for x in rows),
                "choices": {"tire": tire, "control": describe_control(control),
                            "method": f"constant radius {cr['radius_m']:g} m, speed reference "
                            f"ramp {cr['accel_mps2']:g} m/s^2 from 20 km/h",
                            "driver": cr["driver"], "fit_window_mps2": list(LINEAR_RANGE),
                            "steering_ratio": car.steering_ratio,
                            "steering_torque": "not modelled (no steering system)"}}
        return Verdict("iso4138", data, cr["runs"], headline=_headline(data))
    speed_kph = Bound(20, 200, "km/h").check("speed_kph", speed_kph, "iso4138()")
    rate_deg_s = Bound(0.1, 20, "deg/s").check("rate_deg_s", rate_deg_s, "iso4138()")
    speed = speed_kph / 3.6
    rows, runs = [], []
    for direction, (r, swa) in zip(("ccw", "cw"), sis_runs(
            car, ("ccw", "cw"), control, tire, LINEAR_RANGE[1] / car.gravity, iterations,
            rate_deg_s=rate_deg_s, speed_kph=speed_kph, swa_end=min(rate_deg_s * 90.0, 540.0)),
            strict=True):
        row = {"direction": direction, **gradients(r, swa, car, speed)}
        rows.append(row)
        runs.append(RunRecord(f"iso4138_{direction}", r, swa, row))
    k_lin = lin.understeer_gradient
    v_crit = math.sqrt(-car.wheelbase / k_lin) * 3.6 if k_lin < 0 else math.inf
    note = ("" if speed_kph < v_crit else f"{speed_kph:g} km/h is above the linear critical speed "
            f"{v_crit:.0f} km/h of this oversteering car: no steady state exists there, the "
            "ramp measures a divergence; test below it")
    data = {"procedure": "iso4138", "pass": True, "runs": rows, "note": note,
            "linear_understeer_gradient_deg_per_g": lin.understeer_gradient_deg_per_g,
            "linear_critical_speed_kph": v_crit,
            "understeer_gradient_deg_per_g": float(np.mean(
                [x["understeer_gradient_deg_per_g"] for x in rows])),
            "ay_max_mps2": min(x["ay_max_mps2"] for x in rows),
            "choices": {"tire": tire, "control": describe_control(control),
                        "method": f"constant speed {speed_kph:g} km/h, steering-wheel ramp "
                        f"{rate_deg_s:g} deg/s from {LEAD_S:g} s for 90 s (540 deg at most) or "
                        "to an event",
                        "fit_window_mps2": list(LINEAR_RANGE),
                        "steering_ratio": car.steering_ratio,
                        "speed_control": "drive torque on all four wheels learnt over up to "
                        f"{iterations} passes", "steering_torque": "not modelled (no steering "
                        "system): its gradient is not reported"}}
    return Verdict("iso4138", data, runs, headline=_headline(data))


def _headline(data: dict) -> str:
    return f"understeer gradient {data['understeer_gradient_deg_per_g']:.3f} deg/g"
