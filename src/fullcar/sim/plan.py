"""The plan of a run: :func:`fullcar.simulate`'s arguments checked, broadcast to the batch and
packed once, for every entry point that runs the compiled loop (``simulate`` and its SciPy
methods, :class:`fullcar.Stepper`).

:func:`request` checks and broadcasts the arguments (nothing is packed); :func:`plan` packs the
vehicles, the initial states, the run settings and the controllers for the compiled loop. The
runner executes a plan; the stepper advances one.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from dataclasses import field

import numpy as np

from .._version import __version__
from ..control import deterministic_preview
from ..control import resolve_control
from ..control.protocol import bind_controllers
from ..control.protocol import split_control
from ..control.resolve import controllers_for
from ..control.resolve import written_by
from ..errors import Bound
from ..errors import InputError
from ..errors import InputTypeError
from ..errors import choice
from ..layouts import run as LR
from ..layouts.core import CORNERS
from ..layouts.plant import H_OMEGA
from ..layouts.plant import N_CORNERS
from ..layouts.plant import OMEGA
from ..layouts.plant import XS
from ..layouts.plant import XT
from ..maneuvers import Maneuver
from ..models.dispatch import MODELS
from ..models.equilibrium import initial_state
from ..models.vertical7 import pack_linear
from ..params import Vehicle
from ..params.packed import P_FRICTION
from ..params.packed import pack_vehicle
from ..tires import TIRE_LINEAR
from ..tires import TIRE_LINEAR_FIXED
from ..tires import linearized
from ..tires import resolve_tire
from .checks import DT
from .checks import NX
from .checks import SLIP_SPEED
from .checks import STABILITY_LIMIT
from .checks import Limits
from .checks import check_budget
from .checks import check_initial
from .checks import check_schedule
from .checks import check_torques
from .checks import distinct
from .checks import log_decimation
from .expstep import stiff_rate
from .inputs import road_velocity_samples
from .integrators import METHODS

CHUNK = 512
"""Runs per chunk of a metrics-only batch with controllers (the AMC's preview passes need
logged moments; chunks keep the memory bounded)."""


def _lateral_coef(vehicle: Vehicle, tire_code: int, tire_model) -> float:
    """Rate times speed of the stiffest slip mode left to RK4, m/s^2: the lateral and yaw slip
    modes, sum_i C_y,i (1/m_T + x_i^2 / J_z,total), with each cornering stiffness taken at twice
    the largest static load (room for load transfer). The wheel-spin modes are integrated
    exponentially and set no step limit (docs/models.md)."""
    fz = 2.0 * float(vehicle.static_wheel_loads.max())
    if tire_code in (TIRE_LINEAR, TIRE_LINEAR_FIXED):
        cy = 2.0 * vehicle.cornering_stiffnesses
    else:
        cy = np.full(N_CORNERS, tire_model.cornering_stiffness(fz))
    xi = vehicle.corner_x
    return float(np.sum(cy * (1.0 / vehicle.total_mass + xi**2 / vehicle.yaw_inertia_total)))


def _vertical_rate(vehicle: Vehicle) -> float:
    """Wheel-hop rate sqrt((k + k_t)/m_u) + b/m_u of the stiffest corner, 1/s."""
    ks = vehicle.springs + vehicle.tire_stiffnesses
    mu = vehicle.unsprung_masses
    return float(np.max(np.sqrt(ks / mu) + vehicle.dampers / mu))


def run_settings(vehicles, model: str, tire_code: int, tire_model, limits: Limits,
              dt: float) -> np.ndarray:
    """The run settings vector (``SET_*``): sample period, validity limits and the stiffness
    figures of the sub-step schedule (the largest over the batch's vehicles)."""
    vehicles = distinct(vehicles)
    return LR.RUN_SETTINGS.pack({
        "dt": float(dt), "roll": limits.roll, "pitch": limits.pitch,
        "liftoff_time": limits.liftoff_time, "wheel_speed": limits.wheel_speed,
        # 0: each vehicle's own stop range (sim.record.beyond_travel)
        "travel": 0.0 if limits.suspension_travel is None else limits.suspension_travel,
        "neg_load": 0.0 if limits.allow_negative_load else 1.0,
        "lat_coef": 0.0 if model == "7dof-v" else max(
            _lateral_coef(v, tire_code, tire_model) for v in vehicles),
        "rate0": 0.0 if model == "7dof-h" else max(_vertical_rate(v) for v in vehicles),
        "stab": STABILITY_LIMIT,
    })


def max_stable_step(vehicle: Vehicle, *, model: str = "14dof", tire="pacejka",
                    speed: float = 20.0, slip_speed: float = 2.0) -> float:
    """Largest RK4 step (s) that keeps the slip and wheel-hop modes stable at ``speed`` (m/s),
    from ``|h lambda| <= 2.5`` with lambda = lateral coefficient / max(speed, v_low) + hop (the
    wheel-spin modes are integrated exponentially and do not limit the step)."""
    name, code, tm = resolve_tire(tire)
    st = run_settings([linearized(vehicle, (name, code, tm))], model, code, tm, Limits(), 1.0)
    return STABILITY_LIMIT / stiff_rate(MODELS[model], float(speed), float(slip_speed), st)


def _initial_wheels(model, x, p, ini) -> None:
    """Apply ``omega_<corner>`` (rad/s) or ``kappa_<corner>`` (slip ratio, eq. 28, in [-1, 1)) of
    ``initial`` to the free-rolling initial wheel spins of x, in place."""
    if model == "7dof-v":
        bad = [k for k in ini if k.startswith(("omega_", "kappa_"))]
        if bad:
            raise InputError(f"initial {bad}: the 7dof-v model has no wheel spins")
        return
    io = OMEGA if model == "14dof" else H_OMEGA
    for i, c in enumerate(CORNERS):
        if f"omega_{c}" in ini and f"kappa_{c}" in ini:
            raise InputError(f"initial: give omega_{c} or kappa_{c}, not both")
        if f"omega_{c}" in ini:
            x[io + i] = float(ini[f"omega_{c}"])
        elif f"kappa_{c}" in ini:
            k = float(ini[f"kappa_{c}"])
            # free rolling gives R omega = u_w; kappa = (R omega - u_w) / max(|R omega|, |u_w|)
            x[io + i] *= 1.0 / (1.0 - k) if k >= 0.0 else 1.0 + k


def initial_states(model, P, tcode, tc, maneuvers, inits) -> tuple[np.ndarray, list]:
    """Initial state per run (static equilibrium, the run's maneuver's or ``initial``'s speed,
    lateral velocity and yaw rate, free-rolling wheels unless ``omega_<corner>`` or
    ``kappa_<corner>`` is given) and the initial speeds."""
    X0 = np.empty((len(inits), NX[model]))
    speeds = []
    for b, ini in enumerate(inits):
        maneuver = maneuvers[b]
        sp = float(ini.get("speed", maneuver.speed))
        speeds.append(sp)
        X0[b] = initial_state(model, P[b], tcode, tc, speed=sp,
                              lateral_velocity=float(ini.get("lateral_velocity",
                                                             maneuver.lateral_velocity)),
                              yaw_rate=float(ini.get("yaw_rate", maneuver.yaw_rate)))
        _initial_wheels(model, X0[b], P[b], ini)
    return X0, speeds


def _check_substeps(substeps, dt, vehicles, speeds, model, tire, slip_speed) -> int:
    """The sub-step count for the kernel (0: scheduled), refusing a count that is unstable at
    the initial speed."""
    if substeps is None:
        return 0
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise InputError(f"substeps = {substeps!r} must be an integer >= 1")
    Bound(1, 1e6, integer=True).check("substeps", substeps, "simulate()")
    h = dt / substeps
    hmax = min(max_stable_step(v, model=model, tire=tire, speed=sp, slip_speed=slip_speed)
               for v, sp in zip(vehicles, speeds, strict=True))
    if h > hmax:
        raise InputError(
            f"dt / substeps = {h:g} s is too large for stability at the initial speed; "
            f"allowed (0, {hmax:.3g}] s (raise substeps to >= {math.ceil(dt / hmax)} or "
            "leave substeps=None for automatic sub-stepping)")
    return substeps




@dataclass
class Request:
    """:func:`fullcar.simulate`'s arguments, checked and broadcast to the batch's ``nb`` runs
    (nothing packed yet). Per run: ``vehicles`` (with the tire's linear stiffnesses filled in),
    ``run_mans``, ``inits``; ``mans`` the distinct maneuvers in order of first use, run b
    reading ``mans[mi[b]]``; ``batch``: a list was given (the result is a BatchResult)."""

    vehicles: list
    run_mans: list
    mans: list
    mi: np.ndarray
    inits: list
    batch: bool
    model: str
    tire: object
    tire_spec: tuple
    control: object
    dt: float
    log: object
    dec: int
    method: str
    substeps: int | None
    limits: Limits
    slip_speed: float

    @property
    def nb(self) -> int:
        return len(self.vehicles)

    @property
    def maneuver(self) -> Maneuver:
        return self.mans[0]

    @property
    def chunked(self) -> bool:
        """A metrics-only batch with controllers larger than :data:`CHUNK` runs in chunks."""
        return (self.dec == 0 and self.nb > CHUNK and self.method == "rk4"
                and self.control not in (None, "none"))

    def keywords(self) -> dict:
        """The keywords that give this request again for a part of the batch."""
        return dict(model=self.model, tire=self.tire, control=self.control, dt=self.dt,
                    log=self.log, method=self.method, substeps=self.substeps,
                    limits=self.limits, slip_speed=self.slip_speed)


def _listed(name: str, value, kind, default=None) -> list:
    values = list(value) if isinstance(value, (list, tuple)) else [
        default if value is None else value]
    if not values:
        raise InputError(f"simulate(): the {name} list is empty")
    if kind is not None:
        for v in values:
            if not isinstance(v, kind):
                raise InputTypeError(f"{name} must be a fullcar {kind.__name__}, got "
                                     f"{type(v).__name__}")
    return values


def _tire_of(vehicle, tire):
    """The tire argument, or the vehicles' own ``tire_file`` (one for the whole batch), else
    the Pacejka '89 default."""
    if tire is not None:
        return tire
    files = {v.tire_file for v in (vehicle if isinstance(vehicle, (list, tuple))
                                   else [vehicle]) if isinstance(v, Vehicle)}
    if len(files) > 1:
        raise InputError("simulate(): the batch's vehicles name different tire_files; a "
                         "batch shares one tire (pass tire=)")
    return files.pop() if files and next(iter(files)) else "pacejka"


def request(vehicle, maneuver, initial, *, model, tire, control, dt, log, method, substeps,
            limits, slip_speed) -> Request:
    """Check :func:`fullcar.simulate`'s arguments and broadcast them to the batch; every refusal
    names the argument, its value and what is allowed."""
    choice("model", model, MODELS, "simulate()")
    choice("method", method, METHODS, "simulate()")
    tire = _tire_of(vehicle, tire)
    tire_spec = resolve_tire(tire)
    dt = DT.check("dt", dt, "simulate()")
    mans = _listed("maneuver", maneuver, Maneuver)
    for m in mans[1:]:
        if abs(m.duration - mans[0].duration) > 0.5 * dt:
            raise InputError(f"simulate(): a batch's maneuvers must share a duration; "
                             f"'{m.name}' lasts {m.duration:g} s, '{mans[0].name}' "
                             f"{mans[0].duration:g} s (maneuver.with_duration)")
    slip_speed = SLIP_SPEED.check("slip_speed", slip_speed, "simulate()")
    if limits is not None and not isinstance(limits, Limits):
        raise InputTypeError(f"limits must be a fullcar Limits, got {type(limits).__name__}")
    limits = limits or Limits()
    dec = log_decimation(log)
    vehicles = _listed("vehicle", vehicle, Vehicle)
    # absent linear-tire stiffnesses from the tire (each distinct vehicle once; complete ones
    # stay the same object)
    done: dict = {}
    vehicles = [done.setdefault(id(v), linearized(v, tire_spec)) for v in vehicles]
    inits = _listed("initial", initial, None, default={})
    for ini in inits:
        check_initial(ini)
    nb = max(len(vehicles), len(inits), len(mans))
    if len(vehicles) not in (1, nb) or len(inits) not in (1, nb) or len(mans) not in (1, nb):
        raise InputError("vehicle, maneuver and initial lists must have the same length (or "
                         "length 1)")
    batch = any(isinstance(a, (list, tuple)) for a in (vehicle, initial, maneuver))
    vehicles = vehicles * (nb // len(vehicles))
    inits = inits * (nb // len(inits))
    run_mans = mans * (nb // len(mans))
    # each distinct maneuver object is packed once; run b reads table mi[b]
    first: dict = {}
    mi = np.array([first.setdefault(id(m), len(first)) for m in run_mans], dtype=np.int64)
    mans = list({id(m): m for m in run_mans}.values())
    for pair in {(id(v), int(mi[b])): (v, mans[mi[b]]) for b, v in enumerate(vehicles)}.values():
        check_torques(*pair)
    return Request(vehicles, run_mans, mans, mi, inits, batch, model, tire, tire_spec, control,
                   dt, log, dec, method, substeps, limits, slip_speed)


@dataclass
class RunPlan:
    """What the compiled loop needs for a request, packed once: per run the packed vehicle
    ``P`` (nb, N_P), the initial state ``X0`` (nb, nx) and its speed (m/s); the run settings
    (``SET_*``); the sub-step count (0: scheduled); the static compressions the AMC measures
    from (14-DOF); the built-in controllers' code, packed parameters ``CP`` (nb, N_CP), the
    AMCs among them and the bound user controllers; the linear vertical plant's matrices
    (7dof-v); the result's metadata."""

    req: Request
    nout: int
    P: np.ndarray
    X0: np.ndarray
    speeds: list
    settings: np.ndarray
    nsub: int
    statics: list | None
    builtin: object
    ctrl_code: int
    CP: np.ndarray
    amcs: list
    bound: list
    lin: np.ndarray
    meta: dict = field(default_factory=dict)
    preview_road: np.ndarray | None = None

    @property
    def deterministic(self) -> bool:
        """An AMC previews deterministically: the run needs its preliminary pass."""
        return any(a is not None and a.multipass for a in self.amcs)

    @property
    def preliminary_steps(self) -> int:
        """Run samples per sample of the deterministic preview's preliminary pass (1: the run's
        own sample; :class:`fullcar.control.DeterministicPreview`)."""
        a = next((a for a in self.amcs if a is not None and a.multipass), None)
        return 1 if a is None else a.preview_settings.preliminary_steps(self.req.dt)

    def further_passes(self, run, out, nvalid, dec: int, first=None) -> None:
        """After the first pass: the passes the controllers plan for themselves, i.e. the AMC's
        deterministic preview (:func:`fullcar.control.deterministic_preview`: tables from the
        preliminary pass's logged moments, the final pass), none otherwise. ``run(CP)`` a pass
        into ``out`` (the logged signals, every ``dec``-th sample; ``nvalid`` each run's valid
        samples); ``first`` (signals, valid samples, rows per sample) of a preliminary pass run
        apart at a coarser sample, None when ``run(CP)`` was it."""
        if self.deterministic:
            self.meta["preview_passes"] = deterministic_preview(
                self.amcs, run, self.rebuild, out, nvalid, road=self.preview_road,
                dt=self.req.dt, dec=dec, first=first)

    def rebuild(self, tables) -> np.ndarray:
        """The controllers' packed parameters with the AMC's deterministic preview tables."""
        r = self.req
        return resolve_control(self.builtin, r.vehicles, model=r.model, dt=r.dt,
                               maneuver=r.maneuver, statics=self.statics, tables=tables,
                               tire=r.tire_spec)[1]


def stepped_controllers(control, vehicle):
    """The controllers of a name for a stepped run, as :func:`fullcar.simulate` reads the name,
    except that an AMC with the deterministic preview (which needs the whole maneuver in
    advance) previews by the rate of change instead."""
    if control in (None, "none"):
        return None
    if isinstance(control, str) and "amc" in control:
        return [_rate_preview(c) if c.multipass else c for c in controllers_for(control, vehicle)]
    return control


def _rate_preview(amc):
    """The same AMC previewing by the rate of change."""
    c = copy.copy(amc)
    c.preview = "rate"
    return c


def plan(req: Request, *, stepped: bool = False) -> RunPlan:
    """Pack ``req`` for the compiled loop. ``stepped``: for :class:`fullcar.Stepper` (no
    maneuver to preview: a deterministic AMC previews by the rate of change)."""
    vehicles, model, dt, nb = req.vehicles, req.model, req.dt, req.nb
    _, tcode, tm = req.tire_spec
    nout = int(round(req.maneuver.duration / dt)) + 1
    check_budget(nb, nout, req.dec, model, req.control, req.limits)
    packed = {id(v): pack_vehicle(v, req.slip_speed) for v in distinct(vehicles)}
    P = np.stack([packed[id(v)] for v in vehicles])
    P[:, P_FRICTION] *= tm.mu
    X0, speeds = initial_states(model, P, tcode, tm.coefficients, req.run_mans, req.inits)
    settings = run_settings(vehicles, model, tcode, tm, req.limits, dt)
    check_schedule(settings, model, dt, req.slip_speed, req.limits)
    nsub = _check_substeps(req.substeps, dt, vehicles, speeds, model, req.tire, req.slip_speed)
    statics = ([(X0[b, XS : XS + N_CORNERS].copy(), X0[b, XT : XT + N_CORNERS].copy())
                for b in range(nb)] if model == "14dof" else None)
    builtin, users = split_control(req.control)
    if stepped:
        builtin = stepped_controllers(builtin, vehicles[0])
    ctrl_code, CP, ctrl_meta, amcs = resolve_control(
        builtin, vehicles, model=model, dt=dt, maneuver=None if stepped else req.maneuver,
        statics=statics, tire=req.tire_spec)
    bound = bind_controllers(users, model=model, dt=dt,
                             taken=written_by(builtin, vehicles[0]) if users else {})
    if bound:
        ctrl_meta = "+".join([b.name for b in bound] + ([] if builtin is None else [ctrl_meta]))
    lin = pack_linear(vehicles[0]) if model == "7dof-v" else np.zeros((1, 1))
    meta = {"vehicle": [v.name for v in vehicles] if req.batch else vehicles[0].name,
            "maneuver": ([m.name for m in req.run_mans] if len(req.mans) > 1
                         else req.maneuver.name),
            "model": model, "tire": req.tire_spec[0], "control": ctrl_meta,
            "dt": dt, "substeps": "auto" if nsub == 0 else nsub, "method": req.method,
            "slip_speed": req.slip_speed, "version": __version__}
    p = RunPlan(req, nout, P, X0, speeds, settings, nsub, statics, builtin, ctrl_code, CP,
                amcs, bound, lin, meta)
    if p.deterministic and not stepped and req.method == "rk4":
        p.preview_road = _preview_road(req, nout)
        p.preliminary_steps  # noqa: B018 (a sample that is no multiple of dt fails here)
    return p


def _preview_road(req: Request, nout: int) -> np.ndarray:
    """The road velocity (nout, 4) m/s the deterministic preview sees: one road for the whole
    batch."""
    roads = []
    for m in req.mans:
        road = np.empty((nout, N_CORNERS))
        road_velocity_samples(m.time, m.table, float(req.dt), road)
        roads.append(road)
    if any(not np.array_equal(r, roads[0]) for r in roads[1:]):
        raise InputError("simulate(): the AMC's deterministic preview needs one road for the "
                         "whole batch; these maneuvers' roads differ (run them apart)")
    return roads[-1]
