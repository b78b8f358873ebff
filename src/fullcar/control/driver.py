"""Path-following drivers with a speed control (docs/drivers.md): a path as data
(:class:`Path`), a PI speed control that can release at a station (:class:`SpeedControl`),
and two lateral laws with their gains exposed: a point follower on a sentinel ahead of the car
(:class:`PointFollower`, the PID law of Chrono::Vehicle's path follower) and MacAdam's optimal
preview with a linear single-track model (:class:`PreviewDriver`). A driver is a controller:
``simulate(..., control=driver)`` or ``control=[driver, "esc"]``; its steer adds to the
maneuver's (use a straight maneuver)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..errors import InputTypeError
from ..layouts import control as LC
from ..params import Vehicle
from ..params.fields import param
from ..params.fields import validate_dataclass
from .builtin import DRIVES
from .builtin import BuiltinController
from .builtin import PackContext
from .driver_kernels import DRV_MACADAM
from .driver_kernels import DRV_POINT
from .driver_kernels import model_tuple
from .driver_kernels import neutral_point
from .esc import plant_stiffnesses
from .step import CTRL_DRIVER

MAX_PATH_POINTS = 200_000
STEER_PROFILES = ("constant", "ramp")
"""The optimal preview's steer over its window."""
MODELS = ("linear", "saturating")
"""The optimal preview's single-track model."""


class Path:
    """A planar path: points ``x``, ``y`` (m, global ISO 8855 axes, shape (n,), n >= 2) joined by
    straight segments, with the station ``s`` (arc length from the first point, m). The car
    starts wherever the simulation puts it (the origin, heading along X): a path for a test
    begins at or behind the origin."""

    def __init__(self, x, y, *, name: str = "path"):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.ndim != 1 or x.shape != y.shape or x.size < 2:
            raise InputError(f"Path '{name}': x and y must be 1-D arrays of the same length >= 2,"
                             f" got shapes {x.shape} and {y.shape}")
        if x.size > MAX_PATH_POINTS:
            raise InputError(f"Path '{name}': {x.size} points; allowed [2, {MAX_PATH_POINTS}]")
        if not (np.isfinite(x).all() and np.isfinite(y).all()):
            raise InputError(f"Path '{name}': x and y must be finite")
        ds = np.hypot(np.diff(x), np.diff(y))
        if (ds <= 0).any():
            i = int(np.argmax(ds <= 0))
            raise InputError(f"Path '{name}': points {i} and {i + 1} coincide; a path needs "
                             "distinct consecutive points")
        self.name = name
        self.x = x
        self.y = y
        self.s = np.concatenate([[0.0], np.cumsum(ds)])

    @classmethod
    def line(cls, length: float, *, start: float = 0.0, ds: float = 0.5) -> Path:
        """A straight path along X from ``start`` (m) over ``length`` (m)."""
        length = Bound(0, 1e5, "m", lo_open=True).check("length", length, "Path.line()")
        n = max(int(math.ceil(length / ds)), 1) + 1
        return cls(np.linspace(start, start + length, n), np.zeros(n), name="line")

    @classmethod
    def circle(cls, radius: float, *, direction: str = "left", laps: float = 3.0,
               lead: float = 20.0, ds: float = 0.25) -> Path:
        """A straight lead-in along X from the origin over ``lead`` m, then a circle of
        ``radius`` (m) turning ``direction`` ("left" / "right") ``laps`` times: the constant-
        radius path of ISO 4138."""
        radius = Bound(1, 1e4, "m").check("radius", radius, "Path.circle()")
        laps = Bound(0, 1000, "", lo_open=True).check("laps", laps, "Path.circle()")
        lead = Bound(0, 1e4, "m", lo_open=True).check("lead", lead, "Path.circle()")
        if direction not in ("left", "right"):
            raise InputError(f"Path.circle(): direction must be 'left' or 'right', got "
                             f"{direction!r}")
        side = 1.0 if direction == "left" else -1.0
        nl = max(int(lead / ds), 1)
        xl = np.linspace(0.0, lead, nl + 1)[:-1]
        th = np.arange(0.0, 2 * math.pi * laps + 1e-12, ds / radius)
        xc = lead + radius * np.sin(th)
        yc = side * radius * (1.0 - np.cos(th))
        return cls(np.concatenate([xl, xc]), np.concatenate([np.zeros(nl), yc]),
                   name=f"circle R{radius:g} {direction}")

    def lateral_error(self, x, y) -> np.ndarray:
        """Signed distance (m, left of the path positive) of the points (x, y) from the path's
        nearest segment: a dense evaluation for checking a run (not used by the kernel)."""
        x = np.atleast_1d(np.asarray(x, float))
        y = np.atleast_1d(np.asarray(y, float))
        ax, ay = self.x[:-1], self.y[:-1]
        dx, dy = np.diff(self.x), np.diff(self.y)
        ll = dx * dx + dy * dy
        out = np.empty(x.size)
        for i in range(x.size):
            f = np.clip(((x[i] - ax) * dx + (y[i] - ay) * dy) / ll, 0.0, 1.0)
            ex, ey = x[i] - (ax + f * dx), y[i] - (ay + f * dy)
            k = int(np.argmin(ex * ex + ey * ey))
            out[i] = (dx[k] * ey[k] - dy[k] * ex[k]) / math.sqrt(ll[k])
        return out

    def table(self) -> np.ndarray:
        """The packed path table (n, N_PATH): x, y, station."""
        t = np.empty((self.x.size, LC.N_PATH))
        t[:, LC.PT_X] = self.x
        t[:, LC.PT_Y] = self.y
        t[:, LC.PT_S] = self.s
        return t


@dataclass(frozen=True, kw_only=True)
class SpeedControl:
    """PI speed control on the wheel torques, equal on the four wheels (drive positive, brake
    negative), with anti-windup; ``speed_kph`` None holds the speed of the first sample. Gains
    default to a critically damped loop of ``bandwidth`` on a rigid car (u' = T / (m_T r_o)):
    kp = 2 m_T r_o bandwidth, ki = m_T r_o bandwidth^2 (total torque)."""

    speed_kph: float | None = param(unit="km/h", doc="held speed (None: the speed at the start)",
                                    lo=0, hi=360, optional=True)
    accel: float = param(0.0, unit="m/s^2", doc="ramp of the speed reference from the start "
                         "(ISO 4138's quasi-steady speed ramp)", lo=-10, hi=10)
    bandwidth: float = param(2.0, unit="rad/s", doc="speed loop bandwidth for the default gains",
                             lo=0, lo_open=True, hi=50)
    kp: float | None = param(unit="N m s/m", doc="total torque per m/s of speed error (default "
                             "from bandwidth)", lo=0, optional=True)
    ki: float | None = param(unit="N m/m", doc="total torque per m of integrated speed error "
                             "(default from bandwidth)", lo=0, optional=True)
    release_station: float | None = param(unit="m", doc="path station where the control "
                                          "releases and the car coasts (None: never)",
                                          lo=-1e6, hi=1e6, optional=True)

    def __post_init__(self) -> None:
        validate_dataclass(self, "SpeedControl")

    def gains(self, vehicle: Vehicle) -> tuple[float, float]:
        """(kp, ki) for ``vehicle``."""
        k = vehicle.total_mass * vehicle.tire_radius
        kp = 2.0 * k * self.bandwidth if self.kp is None else self.kp
        ki = k * self.bandwidth**2 if self.ki is None else self.ki
        return kp, ki


@dataclass(frozen=True, kw_only=True)
class _Driver(BuiltinController):
    """What every driver has: the path, the speed control (None: no torques), a first-order
    steering lag, and steering-wheel angle and rate limits (converted once with the vehicle's
    ``steering_ratio``)."""

    path: Path = field(metadata={"doc": "the path to follow"})
    speed: SpeedControl | None = field(default=None, metadata={"doc": "speed control (None: "
                                       "no torque from the driver)"})
    lag: float = param(0.0, unit="s", doc="first-order lag of the steer command "
                       "(neuromuscular delay; 0: none)", lo=0, hi=2)
    max_swa_deg: float = param(720.0, unit="deg", doc="steering-wheel angle limit", lo=0,
                               lo_open=True, hi=3600)
    max_swa_rate_deg_s: float | None = param(unit="deg/s", doc="steering-wheel rate limit of "
                                             "the robot (None: unlimited)", lo=0, lo_open=True,
                                             optional=True)

    def __post_init__(self) -> None:
        if not isinstance(self.path, Path):
            raise InputTypeError(f"{type(self).__name__}: path must be a fullcar Path, got "
                                 f"{type(self.path).__name__}")
        if self.speed is not None and not isinstance(self.speed, SpeedControl):
            raise InputTypeError(f"{type(self).__name__}: speed must be a SpeedControl or None, "
                                 f"got {type(self.speed).__name__}")
        validate_dataclass(self, type(self).__name__)

    # the controller protocol (.builtin): position, heading and velocities; the steer and the
    # speed-control torques
    reads = ("x", "y", "yaw", "u", "v", "yaw_rate")
    writes = ("steer",) + DRIVES
    kernel = CTRL_DRIVER
    slot = "driver"
    kind = "driver"
    plants = ("14dof", "7dof-h")
    needs = "a horizontal plant (14dof or 7dof-h)"

    def pack(self, ctx: PackContext) -> tuple[np.ndarray, np.ndarray]:
        """(path table (n, N_PATH), block (N_CD,)) for a run; the block's ``CD_PATH_AT`` is
        set where the path lands in the run's vector."""
        return self.path.table(), self.params(ctx.vehicle, ctx.tire)

    def _block(self, vehicle: Vehicle, law: int) -> np.ndarray:
        b = np.zeros(LC.N_CD)
        ratio = vehicle.steering_ratio
        b[LC.CD_LAW] = law
        b[LC.CD_LAG] = self.lag
        b[LC.CD_MAX_STEER] = math.radians(self.max_swa_deg) / ratio
        rate = self.max_swa_rate_deg_s
        b[LC.CD_MAX_RATE] = 0.0 if rate is None else math.radians(rate) / ratio
        sp = self.speed
        b[LC.CD_SPEED_ON] = 0.0 if sp is None else 1.0
        if sp is not None:
            b[LC.CD_V_REF] = math.nan if sp.speed_kph is None else sp.speed_kph / 3.6
            b[LC.CD_ACCEL] = sp.accel
            b[LC.CD_KPV], b[LC.CD_KIV] = sp.gains(vehicle)
            b[LC.CD_RELEASE] = math.inf if sp.release_station is None else sp.release_station
            b[LC.CD_MAX_DRIVE] = vehicle.max_drive_torque
            b[LC.CD_MAX_BRAKE] = vehicle.max_brake_torque
        b[LC.CD_NPATH] = self.path.x.size
        return b

    def describe(self) -> str:
        return f"{self.name}({self.path.name})"


@dataclass(frozen=True, kw_only=True)
class PointFollower(_Driver):
    """Point follower (the PID law of Chrono::Vehicle's ChPathSteeringControllerPID): a sentinel
    l_d = max(``lookahead``, ``lookahead_time`` u) ahead of the reference point along the car's
    heading; road-wheel steer delta = kp e + ki int(e) + kd de/dt, e the lateral distance (m,
    left positive, in the car's frame) from the sentinel to the path's closest point. Default
    kp = 2 L / l_d^2 (rad/m): the pure-pursuit curvature 2 e / l_d^2 times the wheelbase L,
    scheduled with the speed. ``lookahead_time`` = 0 is Chrono's fixed sentinel."""

    name = "point-follower"
    lookahead: float = param(5.0, unit="m", doc="least sentinel distance ahead", lo=0,
                             lo_open=True, hi=200)
    lookahead_time: float = param(0.8, unit="s", doc="sentinel distance per m/s of speed "
                                  "(0: fixed at lookahead)", lo=0, hi=5)
    kp: float | None = param(unit="rad/m", doc="proportional gain (default 2 L / l_d^2)",
                             lo=0, optional=True)
    ki: float = param(0.0, unit="rad/(m s)", doc="integral gain", lo=0)
    kd: float = param(0.0, unit="rad s/m", doc="derivative gain", lo=0)

    def params(self, vehicle: Vehicle, tire=None) -> np.ndarray:
        """The driver's block (N_CD,), layout ``CD_*``."""
        b = self._block(vehicle, DRV_POINT)
        b[LC.CD_LOOKAHEAD] = self.lookahead
        b[LC.CD_LOOKAHEAD_TIME] = self.lookahead_time
        b[LC.CD_WHEELBASE] = vehicle.wheelbase
        b[LC.CD_KP] = math.nan if self.kp is None else self.kp
        b[LC.CD_KI] = self.ki
        b[LC.CD_KD] = self.kd
        return b


@dataclass(frozen=True, kw_only=True)
class PreviewDriver(_Driver):
    """MacAdam's optimal preview driver (IEEE Trans. SMC-11(6), 1981): the steer over the
    preview window that minimises the squared lateral path error of the steered point at
    ``points`` instants evenly spaced over (0, ``preview``] s, predicted with a single-track
    model of the vehicle (total mass, yaw inertia and axle distances about the composite c.g.,
    axle cornering stiffness = twice the simulation tire's cornering stiffness at the static
    loads unless given) at the current speed. The defaults are MacAdam's driver: a constant
    steer over the window, a linear model, the c.g. steered, no slip limit; ``points`` = 1 is
    the single-point preview driver. The options (docs/drivers.md): a steer ramp over the
    window (``steer_profile="ramp"``: it can plan a steering reversal inside a long window
    without cutting the corner before it), axle forces that saturate at the tire's peak
    (``model="saturating"``: the driver knows more steer gives no more force), the point of no
    steady-state sideslip steered (``reference_point="neutral"``: the rear axle at low speed,
    so the body's heading is the path's there), and a front slip angle limit (``"peak"``: no
    steer beyond the front tire's peak, as a skilled driver does)."""

    name = "macadam"
    preview: float = param(0.8, unit="s", doc="preview time T", lo=0.05, hi=5)
    points: int = param(10, unit="-", doc="error points over (0, T] (an integer)", lo=1, hi=100)
    cornering_stiffness_front: float | None = param(unit="N/rad", doc="front axle cornering "
                                                    "stiffness of the model (default: the "
                                                    "plant tire's, both tires)",
                                                    lo=0, lo_open=True, optional=True)
    cornering_stiffness_rear: float | None = param(unit="N/rad", doc="rear axle cornering "
                                                   "stiffness of the model (default: the "
                                                   "plant tire's, both tires)",
                                                   lo=0, lo_open=True, optional=True)
    steer_profile: str = field(default="constant", metadata={
        "doc": "the steer over the window: 'constant' (MacAdam's) or 'ramp' (d0 + d1 t / T)"})
    model: str = field(default="linear", metadata={
        "doc": "'linear' or 'saturating' (each axle's force saturates at the simulation "
               "tire's peak at the static load)"})
    reference_point: float | str = field(default=0.0, metadata={
        "doc": "the steered point: m ahead of the c.g. (within [-10, 10]), or 'neutral' (the "
               "point of no steady-state sideslip at the current speed)"})
    front_slip_limit: float | str | None = field(default=None, metadata={
        "doc": "largest front slip angle the steer may demand: None (no limit), deg (0, 30], "
               "or 'peak' (the simulation tire's peak at the static front load)"})

    def __post_init__(self) -> None:
        super().__post_init__()
        for name, ok in (("steer_profile", STEER_PROFILES), ("model", MODELS)):
            if getattr(self, name) not in ok:
                raise InputError(f"PreviewDriver: {name} = {getattr(self, name)!r}; valid: "
                                 f"{', '.join(ok)}")
        ref = self.reference_point
        if ref != "neutral":
            object.__setattr__(self, "reference_point", Bound(-10, 10, "m").check(
                "reference_point", ref, "PreviewDriver (or 'neutral')"))
        lim = self.front_slip_limit
        if lim is not None and lim != "peak":
            object.__setattr__(self, "front_slip_limit", Bound(0, 30, "deg", lo_open=True).check(
                "front_slip_limit", lim, "PreviewDriver (or None, 'peak')"))

    def describe(self) -> str:
        opts = [o for o, on in (
            ("steer ramp", self.steer_profile == "ramp"),
            ("saturating model", self.model == "saturating"),
            ("neutral point steered" if self.reference_point == "neutral" else
             f"point {self.reference_point:g} m ahead of the c.g. steered",
             self.reference_point != 0.0),
            (f"front slip limit {self.front_slip_limit}"
             + ("" if self.front_slip_limit == "peak" else " deg"),
             self.front_slip_limit is not None)) if on]
        return super().describe() + (f" [{', '.join(opts)}]" if opts else "")

    def neutral_point(self, vehicle: Vehicle, speed: float, tire=None) -> float:
        """The model's point of no steady-state sideslip at ``speed`` (m/s): m ahead of the
        c.g. (negative behind), within [-lr, lf] (:func:`.driver_kernels.neutral_point`)."""
        b = self.params(vehicle, tire)
        return float(neutral_point(max(speed, 1.0), model_tuple(b, max(speed, 1.0))))

    def params(self, vehicle: Vehicle, tire=None) -> np.ndarray:
        """The driver's block (N_CD,), layout ``CD_*``; ``tire`` the simulation's (name, code,
        Pacejka89), whose cornering stiffness at the static loads the model takes by default
        (and its peak force and slip angle, for the saturating model and the 'peak' limit)."""
        b = self._block(vehicle, DRV_MACADAM)
        b[LC.CD_PREVIEW] = self.preview
        if not float(self.points).is_integer():
            raise InputError(f"PreviewDriver: points = {self.points!r} must be an integer in "
                             "[1, 100]")
        b[LC.CD_NPOINTS] = self.points
        b[LC.CD_RAMP] = 1.0 if self.steer_profile == "ramp" else 0.0
        ref = self.reference_point
        b[LC.CD_XREF] = math.nan if ref == "neutral" else ref
        xg = vehicle.composite_cg_x
        b[LC.CD_MASS] = vehicle.total_mass
        b[LC.CD_IZ] = vehicle.yaw_inertia_total - vehicle.total_mass * xg**2
        b[LC.CD_LF] = vehicle.cg_to_front_axle - xg
        b[LC.CD_LR] = vehicle.cg_to_rear_axle + xg
        cf, cr = self.cornering_stiffness_front, self.cornering_stiffness_rear
        pf, pr = plant_stiffnesses(vehicle, tire)
        b[LC.CD_CF] = 2.0 * pf if cf is None else cf
        b[LC.CD_CR] = 2.0 * pr if cr is None else cr
        lim = self.front_slip_limit
        sat = (tire_saturation(vehicle, tire) if self.model == "saturating" or lim == "peak"
               else (0.0, 0.0, 0.0))  # the tire's peak only where an option reads it
        b[LC.CD_FMAX_F], b[LC.CD_FMAX_R] = sat[:2] if self.model == "saturating" else (0, 0)
        b[LC.CD_PEAK_SLIP] = sat[2]
        b[LC.CD_MAX_SLIP] = (0.0 if lim is None else sat[2] if lim == "peak"
                             else math.radians(lim))
        return b


def tire_saturation(vehicle: Vehicle, tire=None) -> tuple[float, float, float]:
    """(front, rear) axle peak lateral force (N, both tires) and the front tire's slip angle
    at its peak (rad), of the simulation's tire (name, code, tire object; default pacejka) at
    the static loads, pure slip, zero camber; (0, 0, 0) for a linear tire (no peak)."""
    name, _, model = tire if tire is not None else ("pacejka", None, None)
    if name in ("linear", "linear-fixed"):
        return 0.0, 0.0, 0.0
    from ..tires import Pacejka89

    model = model or Pacejka89()
    fz = vehicle.static_wheel_loads
    alpha = np.linspace(0.0, 0.6, 1201)
    fy = np.abs(np.asarray(model.fy_pure(np.full(alpha.size, fz[0]), alpha)))
    return 2.0 * model.peak_y(fz[0]), 2.0 * model.peak_y(fz[2]), float(alpha[np.argmax(fy)])


DRIVERS = (PointFollower, PreviewDriver)


def pack_driver(driver, vehicle: Vehicle, width: int, tire=None) -> tuple[np.ndarray,
                                                                        np.ndarray]:
    """(path table padded to ``width`` rows, flattened; the block) of ``driver`` on
    ``vehicle``; the caller sets ``CD_PATH_AT``."""
    tab = driver.path.table()
    pad = np.zeros((width, LC.N_PATH))
    pad[: tab.shape[0]] = tab
    return pad.ravel(), driver.params(vehicle, tire)
