"""Checks of ``simulate``'s inputs before anything runs: validity limits and work budget
(:class:`Limits`), the ``initial`` keys and ranges, the maneuver's wheel torques against the
vehicle's limits, the memory of the logged signals and the sub-step count of a stiff vehicle.
Each refusal is an :class:`~fullcar.errors.InputError` naming the field, value and range."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..errors import InputTypeError
from ..layouts import run as LR
from ..layouts.core import CORNERS
from ..layouts.plant import IN_TORQUE
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_STATE_7H
from ..layouts.plant import N_STATE_7V
from ..layouts.plant import N_STATE_14
from ..layouts.signals import N_SIG
from ..maneuvers import Maneuver
from ..maneuvers.core import MAX_SPEED
from ..models.dispatch import MODELS
from ..params import Vehicle
from .expstep import stiff_rate

MAX_DT = 0.05
"""Largest sample period, s."""
STABILITY_LIMIT = 2.5
"""|h lambda| allowed for RK4 (real-axis limit 2.785)."""
NX = {"14dof": N_STATE_14, "7dof-h": N_STATE_7H, "7dof-v": N_STATE_7V}
"""State size of each model."""


_LIMIT_BOUNDS = {
    "roll": Bound(0, math.pi / 2, "rad", lo_open=True),
    "pitch": Bound(0, math.pi / 2, "rad", lo_open=True),
    "liftoff_time": Bound(0, math.inf, "s", hi_open=True),
    "wheel_speed": Bound(0, 1000, "m/s", lo_open=True),
    "suspension_travel": Bound(0, 10, "m", lo_open=True, optional=True),
    "max_substeps": Bound(1, 1e6, "", integer=True),
    "max_memory": Bound(1e6, math.inf, "bytes", hi_open=True, optional=True),
}


@dataclass(frozen=True)
class Limits:
    """Validity limits that stop a run with an event, and the work a call may take (SI).

    ``roll``, ``pitch``: largest ``|angle|``, rad. ``liftoff_time``: how long a wheel may stay
    off the ground (14-DOF), s. ``wheel_speed``: largest wheel circumferential speed ``r_o
    |omega|``, m/s (360 km/h). ``suspension_travel``: largest suspension deflection from the
    static position, m. None (default): through a stop, i.e. beyond the vehicle's travel to its
    bump or rebound stop plus the stop's compressible length (beyond it the stop is solid;
    docs/models.md, "Bump stops"), or 0.5 m from static for a vehicle without stops (``stop_rate
    = 0``, as the thesis), which bounds the validity of the linearised suspension geometry.
    ``max_substeps``: most RK4 steps per sample the sub-step schedule may need (a stiffer
    vehicle is refused before the run). ``max_memory``: bytes the logged signals may take (None:
    half the machine's memory). ``allow_negative_load``: the linear vertical plant (7dof-v) has
    a linear tire that pulls the wheel down once its load goes negative, so by default a
    negative load stops the run; True lets it go on (to study the linear system itself, e.g. a
    controller design check)."""

    roll: float = math.radians(25.0)
    pitch: float = math.radians(15.0)
    liftoff_time: float = 0.5
    wheel_speed: float = 100.0
    suspension_travel: float | None = None
    max_substeps: int = 1000
    max_memory: float | None = None
    allow_negative_load: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.allow_negative_load, bool):
            raise InputTypeError(f"Limits: allow_negative_load must be True or False, got "
                                 f"{self.allow_negative_load!r}")
        for name, b in _LIMIT_BOUNDS.items():
            object.__setattr__(self, name, b.check(name, getattr(self, name), "Limits"))


def memory_budget(limits: Limits) -> float:
    """Bytes the logged signals may take: ``limits.max_memory`` or half the physical memory."""
    if limits.max_memory is not None:
        return float(limits.max_memory)
    try:
        return 0.5 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 4.0 * 2**30


def log_decimation(log) -> int:
    if log == "full":
        return 1
    if log == "metrics":
        return 0
    if isinstance(log, int) and not isinstance(log, bool) and log >= 1:
        return log
    raise InputError(f"log = {log!r} is not valid; use 'full', 'metrics' or an int >= 1")


INITIAL_BOUNDS = {
    "speed": Bound(0, MAX_SPEED, "m/s"),
    "lateral_velocity": Bound(-50, 50, "m/s"),
    "yaw_rate": Bound(-50, 50, "rad/s"),
    **{f"omega_{c}": Bound(-1000, 1000, "rad/s") for c in CORNERS},
    **{f"kappa_{c}": Bound(-1, 1, "", hi_open=True) for c in CORNERS},
}
INITIAL_KEYS = tuple(INITIAL_BOUNDS)
"""Keys of ``simulate(initial=...)``."""
DT = Bound(0, MAX_DT, "s", lo_open=True)
SLIP_SPEED = Bound(0, 10, "m/s", lo_open=True)


def check_initial(ini) -> None:
    """``initial`` is a dict of known keys with values in range (:data:`INITIAL_BOUNDS`)."""
    if not isinstance(ini, dict):
        raise InputTypeError(f"initial must be a dict (or a list of dicts), got "
                             f"{type(ini).__name__} {ini!r}")
    unknown = sorted(map(str, set(ini) - set(INITIAL_KEYS)))
    if unknown:
        raise InputError(f"unknown initial keys {unknown}; valid: {', '.join(INITIAL_KEYS)}")
    for k, v in ini.items():
        INITIAL_BOUNDS[k].check(k, v, "simulate(initial=...)")


def check_torques(v: Vehicle, maneuver: Maneuver) -> None:
    """The maneuver's wheel torques lie within the vehicle's [-max_brake_torque,
    max_drive_torque] N m."""
    tq = maneuver.table[:, IN_TORQUE : IN_TORQUE + N_CORNERS]
    lo, hi = -v.max_brake_torque, v.max_drive_torque
    bad = (tq < lo) | (tq > hi)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise InputError(
            f"maneuver '{maneuver.name}': torque_{CORNERS[c]} = {tq[r, c]:g} N m at t = "
            f"{maneuver.time[r]:g} s is beyond vehicle '{v.name}''s limits; allowed [{lo:g}, "
            f"{hi:g}] N m (-max_brake_torque, max_drive_torque)")


def check_budget(nb, nout, dec, model, control, limits) -> None:
    """Refuse, before allocating, a call whose logged signals exceed the memory budget."""
    nrec = nout if dec == 1 else ((nout - 1) // dec + 1 if dec > 0 else 1)
    if dec == 0 and control not in (None, "none"):
        nrec = (nout - 1) // 4 + 1  # a deterministic preview logs every 4th sample
    need = 2.0 * nb * nrec * (N_SIG + NX[model]) * 8  # the kernel's arrays and the results
    budget = memory_budget(limits)
    if need > budget:
        raise InputError(
            f"simulate(): {nb} run(s) of {nout:,} samples logged with log={dec or 'metrics'!r} "
            f"need {need / 2**30:.3g} GiB; allowed {budget / 2**30:.3g} GiB (Limits.max_memory): "
            "shorten the maneuver, raise dt, log every n-th sample (log=n) or log='metrics'")


def check_schedule(settings, model, dt, slip_speed, limits) -> None:
    """Refuse a vehicle so stiff that a sample needs more than ``limits.max_substeps`` RK4
    steps at the slowest speed (a hang in the making)."""
    n = math.ceil(dt * stiff_rate(MODELS[model], 0.0, slip_speed, settings) / STABILITY_LIMIT)
    if n > limits.max_substeps:
        raise InputError(
            f"simulate(): the stiffest mode (wheel hop sqrt((k + k_t) / m_u) + b / m_u = "
            f"{settings[LR.SET_RATE0]:.3g} 1/s; slip modes {settings[LR.SET_LAT_COEF]:.3g} "
            f"m/s^2 over v_low = {slip_speed:g} m/s) needs {n:,} RK4 steps per {dt:g} s sample; "
            f"allowed up to {limits.max_substeps:,} (Limits.max_substeps): check the vehicle's "
            "tire_stiffness, spring, damper and unsprung_mass fields")


def distinct(vehicles) -> list:
    """Each distinct vehicle object of a batch once, in order (what is computed per vehicle)."""
    return list({id(v): v for v in vehicles}.values())
