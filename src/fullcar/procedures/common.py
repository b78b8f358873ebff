"""What every test procedure shares (docs/procedures.md): the sample period, the straight lead
before a steer, the record of a simulated run, the steering-wheel table, the speed held by a
learnt drive torque, and the typed verdict each procedure returns."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from dataclasses import field

import numpy as np

from .. import maneuvers as M
from ..params import Vehicle
from ..sim.runner import simulate
from ..units import KPH_PER_MPS

DT = 0.005
"""Sample period of every procedure's simulation, s (200 Hz, above the regulations' minimum
data rates)."""
LEAD_S = 1.0
"""s of straight driving before a steer (the SWD's zeroing range needs 1 s of static data)."""
SPEED_KPH = 80.0
"""Test speed of FMVSS 126 / R140 (and the default of ISO 4138's and 7401's held speed), km/h."""
LEARNING_GAIN = 0.8
"""Gain of the held speed's iterative-learning update tau += gain m_T r_o / 4 de/dt (|1 - P L|
= 1 - gain for a rigid car, whose speed slope is 4 tau / (m_T r_o))."""
LEARNING_SMOOTHING = 20
"""Samples (0.1 s at DT) of the moving average over each torque correction."""
SPEED_TOLERANCE_KPH = 0.1
"""A run's learnt torque is frozen once its speed error stays below this, km/h."""


@dataclass
class RunRecord:
    """One simulated run of the procedure: its label, result and, for SWD, its judged row."""

    label: str
    result: object
    swa_deg: np.ndarray
    row: dict = field(default_factory=dict)


def road_wheel_table(t, swa_deg, ratio, torque=None, speed_kph=SPEED_KPH):
    """A maneuver of a steering-wheel angle (deg over ``t``, s) through the steering ratio,
    with optional wheel torques (N m, (len(t), 4)), from ``speed_kph``."""
    return M.from_table(t, swa_deg / ratio, torque_nm=torque, speed_kph=speed_kph)


def held_speed_run(car: Vehicle, t, swa, control, tire, speed_kph: float, iterations: int,
                   end_g: float = math.inf):
    """:func:`held_speed_runs` for one steering-wheel angle ``swa``; (result, swa)."""
    return held_speed_runs(car, t, [swa], control, tire, speed_kph, iterations, end_g)[0]


def held_speed_runs(car: Vehicle, t, swas, control, tire, speed_kph: float, iterations: int,
                    end_g: float = math.inf) -> list:
    """Simulate each steering-wheel angle of ``swas`` (deg over ``t``, s) at ``speed_kph``, one
    batch, held by a drive torque, equal on the four wheels, learnt over up to ``iterations``
    passes: tau += :data:`LEARNING_GAIN` m_T r_o / 4 de/dt (an iterative-learning update that
    converges for a rigid car, where the speed's slope is 4 tau / (m_T r_o)), each run's torque
    frozen once its speed error stays under :data:`SPEED_TOLERANCE_KPH` where |a_y| <=
    ``end_g`` (so a batch gives what single runs give). Returns [(result, swa up to the
    result's end)]."""
    g = car.gravity
    tq = [np.zeros((t.size, 4)) for _ in swas]
    done = [False] * len(swas)
    u_ref = speed_kph / KPH_PER_MPS
    k = car.total_mass * car.tire_radius / 4.0
    lim = min(car.max_drive_torque, car.max_brake_torque)
    smoothing = np.ones(LEARNING_SMOOTHING) / LEARNING_SMOOTHING

    def batch():
        mans = [road_wheel_table(t, swa, car.steering_ratio, q, speed_kph)
                for swa, q in zip(swas, tq, strict=True)]
        return simulate(car, mans, control=control, tire=tire, dt=DT)

    for _ in range(iterations):
        res = batch()
        for i, r in enumerate(res):
            if done[i]:
                continue
            n = r.time.size
            e = np.zeros(t.size)
            e[:n] = u_ref - r["u"]
            e[n:] = e[n - 1] if n else 0.0
            corr = LEARNING_GAIN * k * np.gradient(e, t)  # the speed's slope learnt
            corr = np.convolve(corr, smoothing, mode="same")
            tq[i] = np.clip(tq[i] + corr[:, None], -lim, lim)
            if (np.abs(e[:n][np.abs(r["ay"]) <= end_g * g]).max()
                    < SPEED_TOLERANCE_KPH / KPH_PER_MPS):
                done[i] = True
        if all(done):
            break
    return [(r, swa[: r.time.size]) for r, swa in zip(batch(), swas, strict=True)]


def json_ready(v):
    """JSON-safe: non-finite floats become None (JSON has no NaN or infinity)."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, Mapping):
        return {k: json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_ready(x) for x in v]
    return v


@dataclass(frozen=True)
class Verdict(Mapping):
    """What a test procedure returns. ``passed``: the verdict; ``data``: the standard's
    quantities, every run's row and the choices the result rests on (what ``verdict.json``
    holds; read them as ``verdict["A_deg"]``, a verdict is a read-only mapping of ``data``);
    ``runs``: the simulated runs (:class:`RunRecord`: label, :class:`fullcar.SimResult`,
    steering-wheel angle, row), kept out of the JSON; ``headline``: the one-line result
    ``fullcar test`` prints (e.g. "A = 18.4 deg", "highest entry speed passed 56.9 km/h");
    ``note``: a caveat, empty when there is none."""

    procedure: str
    data: dict
    runs: list = field(default_factory=list, repr=False)
    headline: str = ""

    @property
    def passed(self) -> bool:
        return bool(self.data["pass"])

    @property
    def note(self) -> str:
        return str(self.data.get("note", ""))

    def __getitem__(self, key):
        return self.data[key]

    def __iter__(self):
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)

    def to_dict(self) -> dict:
        """The JSON-safe data (non-finite numbers as None), a new dict."""
        return json_ready(self.data)

    def to_json(self, **kwargs) -> str:
        """``verdict.json``'s text: :meth:`to_dict` as JSON (``json.dumps`` keywords)."""
        return json.dumps(self.to_dict(), **kwargs)
