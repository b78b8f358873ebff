"""Stability maps (thesis section 4.5): from a forward speed, a grid of initial yaw rate and lateral
velocity at zero steer; a run is stable when it stays inside every threshold at all times and has
reached the equilibrium (yaw rate = 0, lateral velocity = 0) within the time limit."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import maneuvers as M
from ..errors import Bound
from ..errors import InputError
from ..errors import InputTypeError
from ..params.fields import param
from ..params.fields import validate_dataclass
from ..sim.runner import Limits
from ..sim.runner import simulate
from ..units import kph_to_mps


@dataclass(frozen=True, kw_only=True)
class StabilityCriterion:
    """Thresholds of section 4.5 (SI). Unstable if, at any time, the speed exceeds
    ``max_speed_factor`` times the initial speed, ``|yaw rate|`` > ``max_yaw_rate``, ``|roll|`` >
    ``max_roll`` or ``|pitch|`` > ``max_pitch`` (or the run stops with an event); or if at
    ``time_limit`` ``|yaw rate|`` > ``settle_yaw_rate`` or ``|v|`` > ``settle_lateral_velocity``."""

    time_limit: float = param(2.5, unit="s", doc="time allowed to reach the equilibrium", lo=0,
                              lo_open=True, hi=120)
    max_speed_factor: float = param(1.2, unit="-", doc="speed limit as a multiple of the "
                                    "initial speed", lo=1)
    max_yaw_rate: float = param(math.radians(150.0), unit="rad/s", doc="yaw-rate threshold",
                                lo=0, lo_open=True)
    max_roll: float = param(math.radians(25.0), unit="rad", doc="roll threshold (crash, 25 deg "
                            "in the thesis)", lo=0, lo_open=True, hi=1.5)
    max_pitch: float = param(math.radians(10.0), unit="rad", doc="pitch threshold", lo=0,
                             lo_open=True, hi=1.5)
    settle_yaw_rate: float = param(math.radians(2.0), unit="rad/s", doc="equilibrium tolerance "
                                   "on the yaw rate", lo=0, lo_open=True)
    settle_lateral_velocity: float = param(0.2, unit="m/s", doc="equilibrium tolerance on the "
                                           "lateral velocity", lo=0, lo_open=True)

    def __post_init__(self) -> None:
        validate_dataclass(self, "stability criterion")


def classify(time, speed, yaw_rate, lateral_velocity, roll, pitch, criterion=None,
             initial_speed=None) -> tuple[bool, str]:
    """Stable or not, and why, for one trajectory given as arrays (SI, shape (n,)).

    Returns (True, "stable") or (False, reason) with reason one of "speed", "yaw_rate", "roll",
    "pitch", "not_settled", "too_short".
    """
    c = criterion or StabilityCriterion()
    t = np.asarray(time, float)
    sp = np.asarray(speed, float)
    v0 = float(sp[0]) if initial_speed is None else float(initial_speed)
    if np.nanmax(sp) > c.max_speed_factor * max(v0, 1e-9):
        return False, "speed"
    for name, arr, lim in (("yaw_rate", yaw_rate, c.max_yaw_rate), ("roll", roll, c.max_roll),
                           ("pitch", pitch, c.max_pitch)):
        a = np.abs(np.asarray(arr, float))
        if not np.all(np.isfinite(a)) or a.max() > lim:
            return False, name
    if t[-1] < c.time_limit - 1e-9:
        return False, "too_short"
    k = int(np.searchsorted(t, c.time_limit - 1e-9))
    if abs(yaw_rate[k]) > c.settle_yaw_rate or abs(lateral_velocity[k]) > \
            c.settle_lateral_velocity:
        return False, "not_settled"
    return True, "stable"


def classify_metrics(metrics: dict, initial_speed: float, criterion=None,
                     event: bool = False) -> tuple[bool, str]:
    """The same criterion from a run's metrics (``SimResult.metrics``, computed from every
    sample) for a run simulated exactly to ``time_limit``."""
    c = criterion or StabilityCriterion()
    if event:
        return False, "event"
    if metrics["max_speed"] > c.max_speed_factor * max(initial_speed, 1e-9):
        return False, "speed"
    for key, lim, why in (("max_abs_yaw_rate", c.max_yaw_rate, "yaw_rate"),
                          ("max_abs_roll", c.max_roll, "roll"),
                          ("max_abs_pitch", c.max_pitch, "pitch")):
        if not math.isfinite(metrics[key]) or metrics[key] > lim:
            return False, why
    if metrics["final_time"] < c.time_limit - 1e-9:
        return False, "too_short"
    if abs(metrics["final_yaw_rate"]) > c.settle_yaw_rate or abs(metrics["final_v"]) > \
            c.settle_lateral_velocity:
        return False, "not_settled"
    return True, "stable"


@dataclass
class StabilityMap:
    """Result of :func:`stability_map`: the grid (rad/s, m/s), stable flags (ny, nx), reasons,
    decimated trajectories of lateral velocity and yaw rate for the phase portraits."""

    control: str
    yaw_rates: np.ndarray
    lateral_velocities: np.ndarray
    stable: np.ndarray
    reasons: np.ndarray
    trajectories: list
    criterion: StabilityCriterion

    @property
    def stable_fraction(self) -> float:
        """Share of the grid points that are stable."""
        return float(self.stable.mean())


_SPEED = Bound(0, 360, "km/h", lo_open=True)


def _grid_arg(grid) -> tuple[int, int]:
    """(n_r, n_v) from ``grid``: two integers >= 2 with at most 250,000 points."""
    try:
        nr, nv = grid
    except (TypeError, ValueError):
        raise InputTypeError(f"stability_map(): grid must be two integers (n_yaw_rates, "
                             f"n_lateral_velocities), got {grid!r}") from None
    side = Bound(2, 250_000, integer=True)
    nr = side.check("grid[0] (yaw rates)", nr, "stability_map()")
    nv = side.check("grid[1] (lateral velocities)", nv, "stability_map()")
    if nr * nv > 250_000:
        raise InputError(f"stability_map(): grid {nr} x {nv} = {nr * nv:,} points; allowed at "
                         "most 250,000")
    return nr, nv


def _axis(name: str, values, lim: float, unit: str) -> np.ndarray:
    """A 1-D, finite, non-empty axis of initial values within +-lim."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputTypeError(f"stability_map(): {name} must be an array of numbers") from None
    if a.ndim != 1 or a.size < 1 or not np.all(np.isfinite(a)) or np.abs(a).max() > lim:
        raise InputError(f"stability_map(): {name} must be a non-empty 1-D array of finite "
                         f"values in [-{lim:g}, {lim:g}] {unit}")
    return a


def stability_map(vehicle, *, control=None, speed_kph: float = 50.0, yaw_rates=None,
                  lateral_velocities=None, grid=(41, 41), criterion=None, model: str = "14dof",
                  tire: str = "pacejka", dt: float = 0.005, chunk: int = 512,
                  progress=None) -> StabilityMap:
    """Phase-portrait stability test of section 4.5 for one controller.

    ``yaw_rates`` (rad/s) and ``lateral_velocities`` (m/s) default to grids of ``grid`` = (n_r,
    n_v) points over +-100 deg/s and +-8 m/s. Every point starts at ``speed_kph`` with zero steer
    and runs to ``criterion.time_limit`` in one compiled batch (in chunks of ``chunk`` runs);
    ``progress(done, total)`` is called after each chunk.
    """
    if criterion is not None and not isinstance(criterion, StabilityCriterion):
        raise InputTypeError(f"stability_map(): criterion must be a StabilityCriterion, got "
                             f"{type(criterion).__name__}")
    c = criterion or StabilityCriterion()
    nr, nv = _grid_arg(grid)
    _SPEED.check("speed_kph", speed_kph, "stability_map()")
    chunk = Bound(1, 1e6, integer=True).check("chunk", chunk, "stability_map()")
    if progress is not None and not callable(progress):
        raise InputTypeError("stability_map(): progress must be a function(done, total) or None")
    yr = np.radians(np.linspace(-100, 100, nr)) if yaw_rates is None else _axis(
        "yaw_rates", yaw_rates, 50.0, "rad/s")
    lv = np.linspace(-8, 8, nv) if lateral_velocities is None else _axis(
        "lateral_velocities", lateral_velocities, 50.0, "m/s")
    R, Vv = np.meshgrid(yr, lv, indexing="ij")
    inits = [{"yaw_rate": float(r), "lateral_velocity": float(v)}
             for r, v in zip(R.ravel(), Vv.ravel(), strict=True)]
    man = M.straight(speed_kph=speed_kph, duration=c.time_limit)
    # the thesis judges by thresholds only: a wheel briefly in the air is not a failure here
    lim = Limits(roll=c.max_roll * 1.0001, pitch=c.max_pitch * 1.0001,
                 liftoff_time=c.time_limit + 1.0)
    stable = np.zeros(len(inits), bool)
    reasons = np.empty(len(inits), dtype=object)
    traj = []
    u0 = kph_to_mps(speed_kph)
    for start in range(0, len(inits), chunk):
        part = inits[start : start + chunk]
        res = simulate(vehicle, man, model=model, tire=tire, control=control, dt=dt,
                       initial=part, limits=lim, log=10)
        for j, r in enumerate(res):
            ok, why = classify_metrics(r.metrics, u0, c, event=bool(r.events))
            stable[start + j] = ok
            reasons[start + j] = why
            traj.append((r["v"].copy(), r["yaw_rate"].copy()))
        if progress is not None:
            progress(min(start + chunk, len(inits)), len(inits))
    name = control if isinstance(control, str) or control is None else type(control).__name__
    return StabilityMap(str(name or "none"), yr, lv, stable.reshape(nr, nv),
                        reasons.reshape(nr, nv), traj, c)
