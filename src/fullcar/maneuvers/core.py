"""Maneuvers as data: a time table of inputs plus initial conditions.

A :class:`Maneuver` holds an increasing time vector (s; a time given twice is a step) and a
table of inputs with the columns of :data:`fullcar.layouts.plant.INPUTS` (SI: steer in rad,
torques in N m, road heights in m, friction multipliers, disturbance moments in N m). The
runner interpolates the table linearly at every integration stage. Factories take edge units
in their argument names (``speed_kph``, ``steer_deg``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field
from dataclasses import replace

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..errors import InputTypeError
from ..errors import choice
from ..errors import text_arg
from ..errors import validated
from ..layouts.core import CORNERS
from ..layouts.plant import FL
from ..layouts.plant import FR
from ..layouts.plant import IN_MU
from ..layouts.plant import IN_MX
from ..layouts.plant import IN_ROAD
from ..layouts.plant import IN_STEER
from ..layouts.plant import IN_TORQUE
from ..layouts.plant import INPUT_NAMES
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_INPUT
from ..layouts.plant import RL
from ..layouts.plant import RR
from ..units import kph_to_mps
from ..units import mps_to_kph

MAX_STEER = math.radians(45.0)
MAX_DURATION = 3600.0
"""Longest maneuver, s (one hour: 720,000 samples of 5 ms)."""
MAX_SPEED = 100.0
"""Highest initial speed, m/s (360 km/h)."""

SPEED_KPH = Bound(0, 360, "km/h")
STEER_DEG = Bound(-45, 45, "deg")
DURATION = Bound(0, MAX_DURATION, "s", lo_open=True)
T_START = Bound(0, MAX_DURATION, "s")
RISE_TIME = Bound(0, 100, "s", lo_open=True)
RATE_DEG_S = Bound(0, 1000, "deg/s", lo_open=True)
FREQUENCY_HZ = Bound(0, 20, "Hz", lo_open=True)
"""Up to 20 Hz: at least 10 samples per period on the 5 ms table grid (the Nyquist limit of
that grid is 100 Hz; a car's response has faded long before 20 Hz)."""
PERIOD = Bound(0.05, 1000, "s")
CYCLES = Bound(0, 1e4, "", lo_open=True, optional=True)
HEIGHT = Bound(-0.5, 0.5, "m")
MU = Bound(0, 3, "", lo_open=True)


class ManeuverError(InputError):
    """A maneuver definition is invalid (the message names the field, value and allowed range)."""


class ManeuverTypeError(ManeuverError, InputTypeError):
    """A maneuver argument of the wrong type."""


ERR = (ManeuverError, ManeuverTypeError)
"""The errors a maneuver's checks raise (value, type), for :class:`fullcar.errors.Bound`."""


@dataclass(frozen=True)
class Maneuver:
    """Inputs over time and initial conditions of one simulation.

    Attributes: ``name``; ``duration`` (s); ``speed`` initial forward speed (m/s);
    ``lateral_velocity`` (m/s) and ``yaw_rate`` (rad/s) initial values; ``time`` (nk,) s;
    ``table`` (nk, N_INPUT); ``description``; ``vehicle`` the preset the thesis uses with it.
    """

    name: str
    duration: float
    speed: float
    time: np.ndarray
    table: np.ndarray
    lateral_velocity: float = 0.0
    yaw_rate: float = 0.0
    description: str = ""
    vehicle: str | None = None
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.ascontiguousarray(float_array("time", self.time))
        tab = np.ascontiguousarray(float_array("table", self.table))
        text_arg("name", self.name, "Maneuver")
        where = f"maneuver '{self.name}'"
        object.__setattr__(self, "duration", DURATION.check("duration", self.duration, where, ERR))
        for nm in ("speed", "lateral_velocity", "yaw_rate"):
            object.__setattr__(self, nm, Bound().check(nm, getattr(self, nm), where, ERR))
        if not (math.isfinite(self.speed) and 0.0 <= self.speed <= MAX_SPEED):
            raise ManeuverError(
                f"maneuver '{self.name}': speed = {mps_to_kph(self.speed):g} km/h is out of range; "
                "allowed [0, 360] km/h"
            )
        for nm, val, unit in (("lateral_velocity", self.lateral_velocity, "m/s"),
                              ("yaw_rate", self.yaw_rate, "rad/s")):
            if not math.isfinite(val) or abs(val) > 50:
                raise ManeuverError(
                    f"maneuver '{self.name}': {nm} = {val!r} {unit} must be finite, |.| <= 50"
                )
        if t.ndim != 1 or t.size < 2:
            raise ManeuverError(f"maneuver '{self.name}': time needs at least 2 samples")
        if tab.shape != (t.size, N_INPUT):
            raise ManeuverError(
                f"maneuver '{self.name}': table shape {tab.shape} != ({t.size}, {N_INPUT})"
            )
        check_time("time", t)
        bad = ~np.isfinite(tab)
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise ManeuverError(
                f"maneuver '{self.name}': input '{INPUT_NAMES[c]}' is not finite at t = {t[r]:g} s"
            )
        steer = tab[:, IN_STEER]
        if np.abs(steer).max() > MAX_STEER:
            raise ManeuverError(
                f"maneuver '{self.name}': steer {math.degrees(np.abs(steer).max()):g} deg exceeds "
                "the allowed range [-45, 45] deg (road-wheel angle)"
            )
        mu = tab[:, IN_MU : IN_MU + N_CORNERS]
        if (mu <= 0).any() or (mu > 3).any():
            raise ManeuverError(
                f"maneuver '{self.name}': friction multiplier {mu.min():g}..{mu.max():g} outside "
                "the allowed range (0, 3]"
            )
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "table", tab)

    @property
    def speed_kph(self) -> float:
        """Initial speed, km/h."""
        return mps_to_kph(self.speed)

    def with_duration(self, duration: float) -> Maneuver:
        """Same inputs over a new duration (s); the table is held beyond its last row."""
        return replace(self, duration=DURATION.check("duration", duration, "with_duration()", ERR))

    def with_initial(self, *, speed_kph: float | None = None, lateral_velocity: float | None = None,
                     yaw_rate: float | None = None) -> Maneuver:
        """Copy with new initial speed (km/h), lateral velocity (m/s) or yaw rate (rad/s)."""
        kw = {}
        if speed_kph is not None:
            kw["speed"] = checked_speed(speed_kph)
        if lateral_velocity is not None:
            kw["lateral_velocity"] = Bound(-50, 50, "m/s").check(
                "lateral_velocity", lateral_velocity, "with_initial()", ERR)
        if yaw_rate is not None:
            kw["yaw_rate"] = Bound(-50, 50, "rad/s").check("yaw_rate", yaw_rate, "with_initial()",
                                                             ERR)
        return replace(self, **kw)

    def mirrored(self) -> Maneuver:
        """Left-right mirror: steer, yaw rate, lateral velocity and the disturbance roll moment
        change sign; left and right corner inputs swap."""
        tab = self.table.copy()
        tab[:, IN_STEER] *= -1
        tab[:, IN_MX] *= -1
        swap = np.array([FR, FL, RR, RL])  # left <-> right
        for base in (IN_TORQUE, IN_ROAD, IN_MU):
            tab[:, base : base + N_CORNERS] = tab[:, base + swap]
        return replace(self, table=tab, lateral_velocity=-self.lateral_velocity,
                       yaw_rate=-self.yaw_rate, name=self.name + "-mirrored")

    def inputs(self, t) -> dict[str, np.ndarray]:
        """Input channels interpolated at times t (s), keyed by input name (SI)."""
        tt = np.asarray(t, dtype=float)
        return {n: np.interp(tt, self.time, self.table[:, j]) for j, n in enumerate(INPUT_NAMES)}


def check_time(name, t):
    if not np.all(np.isfinite(t)):
        raise ManeuverError(f"{name}: contains NaN or infinite values")
    d = np.diff(t)
    # a time given twice is a step in the inputs (the value after it applies from that time);
    # not in the first or last interval, and not three times
    bad = (d < 0) | ((d == 0) & ((np.arange(d.size) == 0) | (np.arange(d.size) == d.size - 1)))
    bad[1:] |= (d[1:] == 0) & (d[:-1] == 0)
    if bad.any():
        i = int(np.argmax(bad))
        raise ManeuverError(
            f"{name}: must be increasing (a time may repeat once, inside the table, for a "
            f"step); t[{i}] = {t[i]:g} s, t[{i + 1}] = {t[i + 1]:g} s"
        )


def empty_table(time: np.ndarray) -> np.ndarray:
    tab = np.zeros((time.size, N_INPUT))
    tab[:, IN_MU : IN_MU + N_CORNERS] = 1.0
    return tab


def checked_speed(speed_kph: float) -> float:
    return kph_to_mps(SPEED_KPH.check("speed_kph", speed_kph, errors=ERR))


def _starts_before(fn: str, t_start: float, duration: float) -> None:
    """A maneuver whose input starts at or after its end would silently do nothing."""
    if t_start >= duration:
        raise ManeuverError(f"{fn}(): t_start = {t_start:g} s is not before the end, duration = "
                            f"{duration:g} s; allowed t_start in [0, duration) s")


def _grid(duration: float, step: float = 0.005) -> np.ndarray:
    n = max(int(round(duration / step)), 1)
    return np.linspace(0.0, duration, n + 1)


def _breakpoints(duration: float, *points: float) -> np.ndarray:
    pts = sorted({0.0, float(duration), *[float(p) for p in points if 0 < p < duration]})
    return np.array(pts)


@validated(ERR, speed_kph=SPEED_KPH, duration=DURATION)
def straight(speed_kph: float = 60.0, duration: float = 10.0) -> Maneuver:
    """No inputs: coast straight ahead from ``speed_kph`` (km/h) for ``duration`` (s)."""
    t = _breakpoints(duration)
    return Maneuver("straight", float(duration), checked_speed(speed_kph), t, empty_table(t),
                    description=f"coast straight at {speed_kph:g} km/h")


@validated(ERR, speed_kph=SPEED_KPH, steer_deg=STEER_DEG, t_start=T_START, duration=DURATION,
           rise_time=RISE_TIME)
def step_steer(speed_kph: float = 60.0, steer_deg: float = 0.5, t_start: float = 0.5,
               duration: float = 8.0, rise_time: float = 0.1) -> Maneuver:
    """Steer step of ``steer_deg`` (road-wheel angle, deg) at ``t_start`` s, reached linearly
    in ``rise_time`` s and held until ``duration`` s, from ``speed_kph`` (km/h)."""
    _starts_before("step_steer", t_start, duration)
    t = _breakpoints(duration, t_start, t_start + rise_time)
    tab = empty_table(t)
    tab[:, IN_STEER] = np.interp(t, [t_start, t_start + rise_time], [0.0, math.radians(steer_deg)])
    return Maneuver("step-steer", float(duration), checked_speed(speed_kph), t, tab,
                    description=f"{steer_deg:g} deg step steer at {speed_kph:g} km/h")


@validated(ERR, speed_kph=SPEED_KPH, rate_deg_s=RATE_DEG_S, t_start=T_START, duration=DURATION,
           max_deg=STEER_DEG)
def ramp_steer(speed_kph: float = 80.0, rate_deg_s: float = 1.0, t_start: float = 0.5,
               duration: float = 10.0, max_deg: float = 10.0) -> Maneuver:
    """Steer ramp at ``rate_deg_s`` (deg/s) from ``t_start`` (s) up to ``max_deg`` (deg), then
    held until ``duration`` (s), from ``speed_kph`` (km/h): quasi-steady cornering (ISO 4138
    style)."""
    _starts_before("ramp_steer", t_start, duration)
    t_end = t_start + abs(max_deg / rate_deg_s)
    t = _breakpoints(duration, t_start, t_end)
    tab = empty_table(t)
    tab[:, IN_STEER] = np.interp(t, [t_start, t_end], [0.0, math.radians(max_deg)])
    return Maneuver("ramp-steer", float(duration), checked_speed(speed_kph), t, tab,
                    description=f"steer ramp {rate_deg_s:g} deg/s to {max_deg:g} deg")


@validated(ERR, speed_kph=SPEED_KPH, amplitude_deg=STEER_DEG, frequency_hz=FREQUENCY_HZ,
           t_start=T_START, duration=DURATION, cycles=CYCLES)
def sine_steer(speed_kph: float = 80.0, amplitude_deg: float = 2.0, frequency_hz: float = 0.5,
               t_start: float = 0.5, duration: float = 8.0,
               cycles: float | None = None) -> Maneuver:
    """Sinusoidal steer of ``amplitude_deg`` (deg) at ``frequency_hz`` (Hz) from ``t_start``
    (s) until ``duration`` (s), from ``speed_kph`` (km/h); ``cycles`` limits it to that many
    periods (then zero)."""
    _starts_before("sine_steer", t_start, duration)
    t = _grid(duration)
    ph = 2 * math.pi * frequency_hz * (t - t_start)
    on = t >= t_start
    if cycles is not None:
        on &= ph <= 2 * math.pi * cycles
    tab = empty_table(t)
    tab[:, IN_STEER] = np.where(on, math.radians(amplitude_deg) * np.sin(ph), 0.0)
    return Maneuver("sine-steer", float(duration), checked_speed(speed_kph), t, tab,
                    description=f"{amplitude_deg:g} deg sine steer at {frequency_hz:g} Hz")


@validated(ERR, speed_kph=SPEED_KPH, amplitude_deg=STEER_DEG, period=PERIOD, t_start=T_START,
           duration=DURATION)
def lane_change(speed_kph: float = 80.0, amplitude_deg: float = 2.0, period: float = 2.5,
                t_start: float = 0.5, duration: float = 6.0) -> Maneuver:
    """Single lane change: one sine ``period`` (s) of steer, ``amplitude_deg`` (deg) left then
    right, from ``t_start`` (s), at ``speed_kph`` (km/h), lasting ``duration`` (s)."""
    m = sine_steer(speed_kph, amplitude_deg, 1.0 / period, t_start, duration, cycles=1)
    return replace(m, name="lane-change", description=f"single lane change, {amplitude_deg:g} deg")


@validated(ERR, speed_kph=SPEED_KPH, amplitude_deg=STEER_DEG, period=PERIOD, t_start=T_START,
           duration=DURATION)
def s_turn(speed_kph: float = 50.0, amplitude_deg: float = 3.0, period: float = 4.0,
           t_start: float = 0.5, duration: float = 8.0) -> Maneuver:
    """S-turn of thesis Fig. 17: one steer ``period`` (s), left then right, of
    ``amplitude_deg`` (deg, road wheel) from ``t_start`` (s), at ``speed_kph`` (km/h), lasting
    ``duration`` (s). The thesis only draws it; docs/maneuvers.md records the choice."""
    m = sine_steer(speed_kph, amplitude_deg, 1.0 / period, t_start, duration, cycles=1)
    return replace(m, name="s-turn", description=f"S-turn, {amplitude_deg:g} deg, {period:g} s")


@validated(ERR, speed_kph=SPEED_KPH, steer_deg=STEER_DEG, t_start=T_START, ramp_time=RISE_TIME,
           duration=DURATION)
def steady_curve(speed_kph: float = 80.0, steer_deg: float = 2.0, t_start: float = 0.5,
                 ramp_time: float = 1.0, duration: float = 6.0) -> Maneuver:
    """Steady curve of thesis Fig. 26: steer ramps to ``steer_deg`` (deg) over ``ramp_time``
    (s) from ``t_start`` (s) and is held until ``duration`` (s), at ``speed_kph`` (km/h)."""
    m = step_steer(speed_kph, steer_deg, t_start, duration, rise_time=ramp_time)
    return replace(m, name="steady-curve",
                   description=f"steady curve, {steer_deg:g} deg at {speed_kph:g} km/h")


@validated(ERR, height=HEIGHT, t_start=T_START, length_s=RISE_TIME)
def road_bump(maneuver: Maneuver, corners=("fl", "fr"), height: float = 0.05,
              t_start: float = 1.0, length_s: float = 0.1) -> Maneuver:
    """Copy of ``maneuver`` with a triangular road bump of ``height`` (m) from ``t_start`` (s)
    lasting ``length_s`` (s) under the given ``corners`` (names from fl, fr, rl, rr; call again
    with a later t_start for the rear wheels)."""
    _check_maneuver("road_bump", maneuver)
    _starts_before("road_bump", t_start, maneuver.duration)
    idx = [_corner_index(c) for c in ((corners,) if isinstance(corners, str) else corners)]
    t = np.union1d(maneuver.time, [t_start, t_start + length_s / 2, t_start + length_s])
    t = t[t <= max(maneuver.time[-1], t_start + length_s)]
    tab = np.column_stack([np.interp(t, maneuver.time, maneuver.table[:, j])
                           for j in range(N_INPUT)])
    bump = np.interp(t, [t_start, t_start + length_s / 2, t_start + length_s], [0, height, 0])
    for i in idx:
        tab[:, IN_ROAD + i] += bump
    return replace(maneuver, time=t, table=tab, name=maneuver.name + "+bump")


@validated(ERR, mu_left=MU, mu_right=MU)
def split_friction(maneuver: Maneuver, mu_left: float = 1.0, mu_right: float = 0.3) -> Maneuver:
    """Copy of ``maneuver`` on a split-friction surface: multipliers ``mu_left`` and
    ``mu_right`` for the left and right wheels."""
    _check_maneuver("split_friction", maneuver)
    tab = maneuver.table.copy()
    tab[:, IN_MU + FL] = mu_left
    tab[:, IN_MU + RL] = mu_left
    tab[:, IN_MU + FR] = mu_right
    tab[:, IN_MU + RR] = mu_right
    return replace(maneuver, table=tab, name=maneuver.name + "+split-mu")


def _corner_index(c: str) -> int:
    try:
        return CORNERS.index(choice("corner", c, CORNERS))
    except InputError as e:
        raise ManeuverError(str(e)) from None


def _check_maneuver(fn: str, maneuver) -> None:
    if not isinstance(maneuver, Maneuver):
        raise ManeuverTypeError(f"{fn}(): maneuver must be a fullcar Maneuver, got "
                             f"{type(maneuver).__name__}")


def float_array(label: str, values) -> np.ndarray:
    """``values`` as a float array, or a ManeuverError naming ``label``."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError) as e:
        raise ManeuverError(f"{label} must be an array of numbers: {e}") from None
