"""ISO 4138 steady-state circular driving, the constant-speed method with a continuous
quasi-steady steer ramp (../shared/procedures.md section 3): the steering-wheel angle,
understeer, sideslip and roll gradients over the lateral acceleration in the linear range, and
the largest lateral acceleration reached, both turn directions. ISO 4138 has no pass/fail: the
verdict reports the characteristic values (``pass`` is True when both directions were measured).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..params import Vehicle
from .fmvss126 import DT
from .fmvss126 import LEAD_S
from .fmvss126 import RunRecord
from .fmvss126 import sis_run
from .swd import phaseless

SPEED_KPH = 100.0
"""The standard speed of the constant-speed method, km/h."""
RATE_DEG_S = 4.0
"""Steering-wheel rate of the quasi-steady ramp, deg/s ("a few deg/s")."""
LINEAR_RANGE = (1.0, 3.0)
"""m/s^2: the gradients are fitted over this a_y range (quoted at about 2 m/s^2)."""


def gradients(r, swa_deg, car: Vehicle, speed: float, window=LINEAR_RANGE) -> dict:
    """Characteristic values of one ramp run: linear fits over |a_y| in ``window`` (m/s^2, a_y
    through the 6 Hz phaseless filter, up to its first exit from the window's top) of |swa|
    (deg), |beta| and |roll| (deg) on |a_y|; the understeer gradient U = (1 / i_s)
    d(delta_H)/d(a_y) - L / v^2 (deg/(m/s^2) and deg/g); a_y,max (m/s^2) and what ended it."""
    ay = np.abs(phaseless(r["ay"], 1.0 / DT, 6.0))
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


def iso4138(car: Vehicle, *, control=None, tire: str = "combined", speed_kph: float = SPEED_KPH,
            rate_deg_s: float = RATE_DEG_S, iterations: int = 8) -> dict:
    """ISO 4138 constant-speed method on ``car`` with ``control``, left and right turns (one run
    each: the simulation is deterministic, the standard's repetitions add nothing), the speed
    held by the learnt drive torque of the SIS. Returns the verdict dict and ``"_runs"``."""
    if not isinstance(car, Vehicle):
        raise InputError(f"iso4138(): car must be a fullcar Vehicle, got {type(car).__name__}")
    speed_kph = Bound(20, 200, "km/h").check("speed_kph", speed_kph, "iso4138()")
    rate_deg_s = Bound(0.1, 20, "deg/s").check("rate_deg_s", rate_deg_s, "iso4138()")
    speed = speed_kph / 3.6
    rows, runs = [], []
    for direction in ("ccw", "cw"):
        r, swa = sis_run(car, direction, control, tire, LINEAR_RANGE[1] / car.gravity,
                         iterations, rate_deg_s=rate_deg_s, speed_kph=speed_kph,
                         swa_end=min(rate_deg_s * 90.0, 540.0))
        row = {"direction": direction, **gradients(r, swa, car, speed)}
        rows.append(row)
        runs.append(RunRecord(f"iso4138_{direction}", r, swa, row))
    k_lin = car.understeer_gradient
    v_crit = math.sqrt(-car.wheelbase / k_lin) * 3.6 if k_lin < 0 else math.inf
    note = ("" if speed_kph < v_crit else f"{speed_kph:g} km/h is above the linear critical speed "
            f"{v_crit:.0f} km/h of this oversteering car: no steady state exists there, the "
            "ramp measures a divergence; test below it")
    return {"procedure": "iso4138", "pass": True, "runs": rows, "note": note,
            "linear_understeer_gradient_deg_per_g": car.understeer_gradient_deg_per_g,
            "linear_critical_speed_kph": v_crit,
            "understeer_gradient_deg_per_g": float(np.mean(
                [x["understeer_gradient_deg_per_g"] for x in rows])),
            "ay_max_mps2": min(x["ay_max_mps2"] for x in rows),
            "choices": {"tire": tire, "control": str(control or "none"),
                        "method": f"constant speed {speed_kph:g} km/h, steering-wheel ramp "
                        f"{rate_deg_s:g} deg/s from {LEAD_S:g} s for 90 s (540 deg at most) or "
                        "to an event",
                        "fit_window_mps2": list(LINEAR_RANGE),
                        "steering_ratio": car.steering_ratio,
                        "speed_control": "drive torque on all four wheels learnt over up to "
                        f"{iterations} passes", "steering_torque": "not modelled (no steering "
                        "system): its gradient is not reported"},
            "_runs": runs}
