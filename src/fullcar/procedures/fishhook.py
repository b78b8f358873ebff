"""NHTSA fishhook with roll-rate feedback (docs/procedures.md): from the SIS
angle at 0.3 g (A, as in FMVSS 126), a 720 deg/s ramp to s 6.5 A, a dwell until the body roll
rate falls to 1.5 deg/s, a 720 deg/s counter-steer to -s 6.5 A held 3 s, then back to zero;
coasting from 56, 64, 72 and 80 km/h, both directions. Tip-up: both inside wheels off the road
by 50.8 mm (2 in) at once, or a rollover beyond the roll limit.

The roll-rate trigger is closed loop; a run is simulated with a long dwell, the trigger found
on it, and the run simulated again with the counter-steer at that instant (deterministic and
causal, so both runs agree up to the trigger)."""

from __future__ import annotations

import math

import numpy as np

from ..control.protocol import describe_control
from ..errors import InputError
from ..params import Vehicle
from ..sim.runner import Limits
from ..sim.runner import simulate
from .common import DT
from .common import LEAD_S
from .common import RunRecord
from .common import Verdict
from .common import road_wheel_table
from .fmvss126 import sis_a
from .fmvss126 import sis_runs
from .swd import SIGN

RATE_DEG_S = 720.0
ROLL_RATE_TRIGGER = math.radians(1.5)
DWELL_TIMEOUT_S = 1.5
LIFT_M = 0.0508
SPEEDS_KPH = (56.0, 64.0, 72.0, 80.0)
INSIDE = {"ccw": ("fr", "rr"), "cw": ("fl", "rl")}
"""The wheels inside the counter-steer's turn (the second, severe one) lift: a ccw first turn
counter-steers to the right, whose inside is the right side."""


def fishhook_profile(t, amp_deg: float, direction: str, t_counter: float) -> np.ndarray:
    """Steering-wheel angle (deg) at t (s): ramp at 720 deg/s from LEAD_S to s amp, hold, at
    ``t_counter`` ramp to -s amp, hold 3 s, ramp back to zero."""
    s = SIGN[direction]
    ramp = amp_deg / RATE_DEG_S
    up = np.clip((t - LEAD_S) / ramp, 0.0, 1.0)
    down = np.clip((t - t_counter) / ramp, 0.0, 2.0)
    back = np.clip((t - t_counter - 2 * ramp - 3.0) / ramp, 0.0, 1.0)
    return s * amp_deg * (up - down + back)


def _runs(car, amp, cases, control, tire, t_counters) -> list:
    """The fishhooks of ``cases`` [(direction, speed km/h)] with counter-steer times
    ``t_counters`` (s), one batch over the longest; [(result, swa)]."""
    t = np.arange(0.0, max(t_counters) + 2 * amp / RATE_DEG_S + 3.0 + 1.0, DT)
    swas = [fishhook_profile(t, amp, d, tc) for (d, _), tc in zip(cases, t_counters,
                                                                  strict=True)]
    lim = Limits(liftoff_time=10.0)  # tip-up is judged here, a flying wheel does not stop it
    res = simulate(car, [road_wheel_table(t, swa, car.steering_ratio, None, v)
                         for swa, (_, v) in zip(swas, cases, strict=True)],
                   control=control, tire=tire, dt=DT, limits=lim)
    return [(r, swa[: r.time.size]) for r, swa in zip(res, swas, strict=True)]


def _tip_up(r, direction: str) -> tuple[bool, float]:
    """(tip-up?, largest simultaneous lift of the inside wheels, m): lift = -tire compression."""
    a, b = INSIDE[direction]
    both = np.minimum(-r[f"tire_defl_{a}"], -r[f"tire_defl_{b}"])
    rolled = any(e.kind == "roll_limit" for e in r.events)
    return bool(rolled or both.max() >= LIFT_M), float(max(both.max(), 0.0))


def fishhook(car: Vehicle, *, control=None, tire: str = "combined", iterations: int = 6) -> Verdict:
    """The fishhook series on ``car`` with ``control``: A from one SIS run each way (mean,
    rounded to 0.1 deg), then each entry speed and direction until the first tip-up per
    direction. ``pass`` = no tip-up."""
    if not isinstance(car, Vehicle):
        raise InputError(f"fishhook(): car must be a fullcar Vehicle, got {type(car).__name__}")
    a_runs = [sis_a(r, swa, car.gravity)["A_deg"]
              for r, swa in sis_runs(car, ("ccw", "cw"), control, tire, 0.4, iterations)]
    a_deg = round(float(np.mean(a_runs)), 1)
    amp = min(6.5 * a_deg, 540.0)
    t_hold = LEAD_S + amp / RATE_DEG_S
    cases = [(d, v) for d in ("ccw", "cw") for v in SPEEDS_KPH]
    probes = _runs(car, amp, cases, control, tire, [t_hold + DWELL_TIMEOUT_S] * len(cases))
    t_counters, timed_out = [], []
    for probe, _ in probes:
        p = np.abs(probe["roll_rate_body"])
        ok = (probe.time >= t_hold) & (p <= ROLL_RATE_TRIGGER)
        t_counters.append(float(probe.time[np.argmax(ok)]) if ok.any() else
                          t_hold + DWELL_TIMEOUT_S)
        timed_out.append(not ok.any())
    rows, runs = [], []
    tipped = set()
    for (direction, speed), (r, swa), tc, late in zip(
            cases, _runs(car, amp, cases, control, tire, t_counters), t_counters, timed_out,
            strict=True):
        if direction in tipped:
            continue  # the series stops at the first tip-up per direction
        tip, lift = _tip_up(r, direction)
        row = {"direction": direction, "speed_kph": speed, "amplitude_deg": amp,
               "pass": not tip, "reason": "tip_up" if tip else None,
               "dwell_s": tc - t_hold, "dwell_timed_out": late,
               "tip_up": tip, "inside_lift_max_m": lift,
               "roll_max_deg": float(np.degrees(np.abs(r["roll"]).max())),
               "event": str(r.events[0]) if r.events else ""}
        rows.append(row)
        runs.append(RunRecord(f"fishhook_{direction}_{speed:.0f}", r, swa, row))
        if tip:
            tipped.add(direction)
    data = {"procedure": "fishhook", "pass": not any(x["tip_up"] for x in rows),
            "A_deg": a_deg, "runs": rows,
            "choices": {"tire": tire, "control": describe_control(control),
                        "A": "one SIS run each way at 80 km/h, 13.5 deg/s (as FMVSS 126), mean",
                        "dwell": "until |body roll rate| <= 1.5 deg/s after reaching 6.5 A "
                        f"(timeout {DWELL_TIMEOUT_S:g} s)", "entry": "coasting, no torque",
                        "tip_up": "both inside wheels (of the counter-steer) lifted >= 50.8 mm "
                        "at once (lift = -tire compression), or roll beyond 25 deg",
                        "steering_ratio": car.steering_ratio}}
    return Verdict("fishhook", data, runs, headline=f"A = {a_deg:.1f} deg")
