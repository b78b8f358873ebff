"""``fullcar.simulate``: the single entry point for one run or a batch.

Python here configures and validates; all arithmetic runs in the compiled kernels of
:mod:`fullcar.sim.kernel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import __version__
from ..control import resolve_control
from ..maneuvers import Maneuver
from ..models.equilibrium import initial_state
from ..models.layout import (
    IN_ROAD,
    N_STATE_7H,
    N_STATE_7V,
    N_STATE_14,
    STATE_NAMES_7H,
    STATE_NAMES_7V,
    STATE_NAMES_14,
    XS,
    XT,
    pack_vehicle,
)
from ..models.vertical7 import pack_linear
from ..params import Vehicle
from ..tires import TIRE_MODELS, Pacejka89
from . import kernel as KN
from . import signals as S
from .results import BatchResult, Event, SimResult

MODELS = {"14dof": KN.MODEL_14, "7dof-h": KN.MODEL_7H, "7dof-v": KN.MODEL_7V}
"""Plant names and kernel codes."""

MODEL_DOCS = {
    "14dof": "14-DOF nonlinear full vehicle (section 2.3, Appendix A)",
    "7dof-h": "7-DOF nonlinear horizontal model: u, v, yaw rate, wheel spins (section 2.1)",
    "7dof-v": "7-DOF linear vertical model: heave, roll, pitch, wheel hop (section 2.2, App. C)",
}
_NX = {"14dof": N_STATE_14, "7dof-h": N_STATE_7H, "7dof-v": N_STATE_7V}
_STATE_NAMES = {"14dof": STATE_NAMES_14, "7dof-h": STATE_NAMES_7H, "7dof-v": STATE_NAMES_7V}

MAX_DT = 0.05
_CHUNK = 512  # runs per chunk for metrics-only batches with controllers
STABILITY_LIMIT = 2.5  # |h lambda| allowed for RK4 (real-axis limit 2.785)


@dataclass(frozen=True)
class Limits:
    """Validity limits that stop a run with an event (SI): roll and pitch magnitude (rad) and how
    long a wheel may stay off the ground (s)."""

    roll: float = math.radians(25.0)
    pitch: float = math.radians(15.0)
    liftoff_time: float = 0.5


def _choice(name: str, value, valid) -> None:
    if value not in valid:
        raise ValueError(f"unknown {name} '{value}'; valid: {', '.join(map(str, valid))}")


def _lateral_coef(vehicle: Vehicle, tire: str, tire_model: Pacejka89) -> float:
    """Rate times speed of the stiffest slip mode left to RK4, m/s^2: the lateral and yaw slip
    modes, sum_i C_y,i (1/m_T + x_i^2 / J_z,total), with each cornering stiffness taken at twice
    the largest static load (room for load transfer). The wheel-spin modes are integrated
    exponentially and set no step limit (docs/models.md)."""
    fz = 2.0 * float(vehicle.static_wheel_loads.max())
    if tire == "linear":
        cy = 2.0 * vehicle.cornering_stiffnesses
    else:
        cy = np.full(4, tire_model.cornering_stiffness(fz))
    xi = vehicle.corner_x
    mus = vehicle.unsprung_masses
    jz = vehicle.yaw_inertia + float((mus * (xi**2 + vehicle.corner_y**2)).sum())
    return float(np.sum(cy * (1.0 / vehicle.total_mass + xi**2 / jz)))


def _vertical_rate(vehicle: Vehicle) -> float:
    ks = vehicle.springs + vehicle.tire_stiffnesses
    mu = vehicle.unsprung_masses
    return float(np.max(np.sqrt(ks / mu) + vehicle.dampers / mu))


def max_stable_step(vehicle: Vehicle, *, model: str = "14dof", tire: str = "pacejka",
                    speed: float = 20.0, slip_speed: float = 2.0) -> float:
    """Largest RK4 step (s) that keeps the slip and wheel-hop modes stable at ``speed`` (m/s),
    from |h lambda| <= 2.5 with lambda = lateral coefficient / max(speed, v_low) + hop (the
    wheel-spin modes are integrated exponentially and do not limit the step)."""
    if model == "7dof-v":
        return STABILITY_LIMIT / _vertical_rate(vehicle)
    coef = _lateral_coef(vehicle, tire, Pacejka89())
    lam = coef / max(speed, slip_speed) + (_vertical_rate(vehicle) if model == "14dof" else 0.0)
    return STABILITY_LIMIT / lam


def simulate(vehicle: Vehicle | list[Vehicle], maneuver: Maneuver, *, model: str = "14dof",
             tire: str = "pacejka", control=None, dt: float = 0.005, substeps: int | None = None,
             duration: float | None = None, method: str = "rk4", initial=None,
             limits: Limits | None = None, slip_speed: float = 2.0,
             tire_model: Pacejka89 | None = None, log="full"):
    """Simulate ``vehicle`` through ``maneuver``.

    Parameters (keyword-only after the first two)
    ----------
    vehicle : Vehicle or list of Vehicle
        One vehicle, or a list (a parameter batch, run in parallel with the same maneuver).
    maneuver : Maneuver
        Inputs over time and initial speed (:mod:`fullcar.maneuvers`).
    model : "14dof" | "7dof-h" | "7dof-v"
    tire : "linear" | "pacejka" (pure slip) | "combined"
    control : None | "none" | controller name | controller object (:mod:`fullcar.control`)
    dt : float
        Sample period, s: signals are logged and controllers sampled every ``dt`` (0, 0.05].
    substeps : int, optional
        RK4 steps per sample (the wheel spins take exponential RK4 steps in slip coordinates,
        docs/models.md). Default: scheduled per sample from the stability bound of the remaining
        modes (:func:`max_stable_step`); one step per 5 ms sample for the presets. A given count
        must respect that bound at the initial speed, otherwise a ValueError says the allowed
        range.
    duration : float, optional
        Override the maneuver's duration, s.
    method : "rk4" (compiled, default) or a :func:`scipy.integrate.solve_ivp` method name
        ("RK45", "DOP853", "Radau", "LSODA") on the same compiled right-hand side, for
        cross-checks (no controllers).
    initial : dict or list of dict, optional
        Initial ``speed`` (m/s), ``lateral_velocity`` (m/s), ``yaw_rate`` (rad/s) overriding the
        maneuver's; a list makes a batch of initial states.
    limits : Limits, optional
        Roll, pitch and lift-off limits that stop a run with an event.
    slip_speed : float
        Low-speed slip regularisation v_low, m/s (docs/models.md), in (0, 10].
    tire_model : Pacejka89, optional
        Coefficients for the Pacejka tire (default: the classic 1987 set).
    log : "full" | int | "metrics"
        What to keep: every sample, every n-th sample (an int n >= 1), or only the per-run
        metrics (``res.metrics``: maxima, final values, RMS sideslip), which keeps memory bounded
        for huge batches. Metrics are always computed from every sample.

    Returns
    -------
    SimResult for a single run, BatchResult (list of SimResult) for a batch.
    """
    from .integrators import METHODS, solve_ivp_run

    _choice("model", model, MODELS)
    _choice("tire", tire, TIRE_MODELS)
    _choice("method", method, METHODS)
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not math.isfinite(dt) \
            or not (0 < dt <= MAX_DT):
        raise ValueError(f"dt = {dt!r} s is out of range; allowed (0, {MAX_DT}] s")
    if not isinstance(maneuver, Maneuver):
        raise TypeError(f"maneuver must be a fullcar Maneuver, got {type(maneuver).__name__}")
    dur = maneuver.duration if duration is None else duration
    if isinstance(dur, bool) or not isinstance(dur, (int, float)) or not math.isfinite(dur) \
            or dur <= 0:
        raise ValueError(f"duration = {dur!r} s is out of range; allowed (0, inf) s")
    if not (0 < slip_speed <= 10):
        raise ValueError(f"slip_speed = {slip_speed!r} m/s is out of range; allowed (0, 10] m/s")
    limits = limits or Limits()
    if log == "full":
        dec = 1
    elif log == "metrics":
        dec = 0
    elif isinstance(log, int) and not isinstance(log, bool) and log >= 1:
        dec = log
    else:
        raise ValueError(f"log = {log!r} is not valid; use 'full', 'metrics' or an int >= 1")
    vehicles = vehicle if isinstance(vehicle, (list, tuple)) else [vehicle]
    for v in vehicles:
        if not isinstance(v, Vehicle):
            raise TypeError(f"vehicle must be a fullcar Vehicle, got {type(v).__name__}")
    inits = initial if isinstance(initial, (list, tuple)) else [initial or {}]
    for ini in inits:
        unknown = set(ini) - {"speed", "lateral_velocity", "yaw_rate"}
        if unknown:
            raise ValueError(f"unknown initial keys {sorted(unknown)}; valid: speed, "
                             "lateral_velocity, yaw_rate")
    nb = max(len(vehicles), len(inits))
    if len(vehicles) not in (1, nb) or len(inits) not in (1, nb):
        raise ValueError("vehicle and initial lists must have the same length (or length 1)")
    batch = isinstance(vehicle, (list, tuple)) or isinstance(initial, (list, tuple))
    vehicles = vehicles * (nb // len(vehicles))
    inits = inits * (nb // len(inits))

    if dec == 0 and nb > _CHUNK and method == "rk4" and control not in (None, "none"):
        # metrics-only huge batches run in chunks so that the AMC's preview passes (which need
        # logged moments) keep memory bounded
        parts = BatchResult()
        for a in range(0, nb, _CHUNK):
            parts.extend(simulate(vehicles[a : a + _CHUNK], maneuver, model=model, tire=tire,
                                  control=control, dt=dt, substeps=substeps, duration=duration,
                                  method=method, initial=inits[a : a + _CHUNK], limits=limits,
                                  slip_speed=slip_speed, tire_model=tire_model, log=log))
        for i, r in enumerate(parts):
            r.meta["run"] = i
        return parts
    tm = tire_model or Pacejka89()
    tc = tm.coefficients
    tcode = TIRE_MODELS[tire]
    nout = int(round(dur / dt)) + 1
    P = np.stack([pack_vehicle(v, slip_speed) for v in vehicles])
    X0 = np.empty((nb, _NX[model]))
    speeds = []
    for b in range(nb):
        ini = inits[b]
        sp = float(ini.get("speed", maneuver.speed))
        if not (math.isfinite(sp) and sp >= 0):
            raise ValueError(f"initial speed = {sp!r} m/s must be >= 0")
        speeds.append(sp)
        for key, lim in (("lateral_velocity", 50.0), ("yaw_rate", 50.0)):
            val = float(ini.get(key, 0.0))
            if not (math.isfinite(val) and abs(val) <= lim):
                raise ValueError(f"initial {key} = {val!r} is out of range; allowed "
                                 f"[-{lim:g}, {lim:g}]")
        X0[b] = initial_state(model, P[b], tcode, tc, speed=sp,
                              lateral_velocity=float(ini.get("lateral_velocity",
                                                             maneuver.lateral_velocity)),
                              yaw_rate=float(ini.get("yaw_rate", maneuver.yaw_rate)))
    lim = np.zeros(KN.N_LIMITS)
    lim[KN.LIM_ROLL] = limits.roll
    lim[KN.LIM_PITCH] = limits.pitch
    lim[KN.LIM_LIFTOFF_TIME] = limits.liftoff_time
    v0 = vehicles[0]
    lim[KN.LIM_LAT_COEF] = 0.0 if model == "7dof-v" else max(
        _lateral_coef(v, tire, tm) for v in vehicles)
    lim[KN.LIM_RATE0] = max(_vertical_rate(v) for v in vehicles) if model != "7dof-h" else 0.0
    lim[KN.LIM_STAB] = STABILITY_LIMIT
    if substeps is None:
        nsub = 0
    else:
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise ValueError(f"substeps = {substeps!r} must be an integer >= 1")
        nsub = substeps
        h = dt / nsub
        hmax = min(max_stable_step(v, model=model, tire=tire, speed=sp, slip_speed=slip_speed)
                   for v, sp in zip(vehicles, speeds, strict=True))
        if h > hmax:
            raise ValueError(
                f"dt / substeps = {h:g} s is too large for stability at the initial speed; "
                f"allowed (0, {hmax:.3g}] s (raise substeps to >= {math.ceil(dt / hmax)} or "
                "leave substeps=None for automatic sub-stepping)"
            )
    if model == "14dof":
        statics = [(X0[b, XS : XS + 4].copy(), X0[b, XT : XT + 4].copy()) for b in range(nb)]
    else:
        statics = None
    ctrl_code, CP, ctrl_meta, amcs = resolve_control(control, vehicles, model=model, dt=dt,
                                                     maneuver=maneuver, statics=statics)
    lin = pack_linear(v0) if model == "7dof-v" else np.zeros((1, 1))
    if model == "7dof-v" and len({id(v) for v in vehicles}) > 1:
        raise ValueError("a 7dof-v batch over several vehicles is not supported; run them apart")

    meta = {
        "vehicle": [v.name for v in vehicles] if batch else v0.name,
        "maneuver": maneuver.name,
        "model": model,
        "tire": tire,
        "control": ctrl_meta,
        "dt": dt,
        "substeps": "auto" if nsub == 0 else nsub,
        "method": method,
        "slip_speed": slip_speed,
        "version": __version__,
    }
    if method != "rk4":
        if ctrl_code != 0:
            raise ValueError(f"method '{method}' runs the plant only; use method='rk4' with "
                             "controllers")
        results = [solve_ivp_run(MODELS[model], tcode, X0[b], P[b], tc, lin, maneuver, dt, nout,
                                 method) for b in range(nb)]
        out = np.stack([r[0] for r in results])
        xout = np.stack([r[1] for r in results])
        ev = np.zeros((nb, KN.N_EVENT))
        ev[:, KN.E_NVALID] = nout
        mt = np.full((nb, KN.N_METRIC), np.nan)
        dec = 1
    else:
        deterministic = any(a is not None and a.preview == "deterministic" for a in amcs)
        run_dec = dec if dec > 0 else (4 if deterministic else 0)
        nrec = 1 if run_dec == 0 else (nout - 1) // run_dec + 1
        out = np.empty((nb, nrec, S.N_SIG))
        xout = np.empty((nb, nrec, _NX[model]))
        ev = np.empty((nb, KN.N_EVENT))
        mt = np.empty((nb, KN.N_METRIC))

        def run(cp):
            KN.run_batch(MODELS[model], tcode, ctrl_code, X0, P, tc, lin, maneuver.time,
                         maneuver.table, float(dt), nsub, nout, cp, lim, out, xout, ev, mt,
                         run_dec)

        run(CP)
        iters = _deterministic_preview(amcs, run, out, ev, maneuver, dt, nout, control, vehicles,
                                       model, statics, run_dec)
        if iters:
            meta["preview_passes"] = iters
    res = BatchResult(_make_result(model, out[b], xout[b], ev[b], mt[b], dict(meta, run=b),
                                   vehicles[b].name, dec) for b in range(nb))
    return res if batch else res[0]


def _road_velocity(maneuver, dt, nout):
    """Road vertical velocities at the samples, (nout, 4), m/s (difference quotient of the
    interpolated road heights; 0 in the last row)."""
    t = np.arange(nout) * dt
    road = np.column_stack([np.interp(t, maneuver.time, maneuver.table[:, IN_ROAD + i])
                            for i in range(4)])
    out = np.zeros((nout, 4))
    out[:-1] = np.diff(road, axis=0) / dt
    return out


def _deterministic_preview(amcs, run, out, ev, maneuver, dt, nout, control, vehicles, model,
                           statics, dec):
    """Passes of the maneuver that give the AMC the disturbances it will meet (section 3.2.2):
    a preliminary pass with the preview held, then a pass that previews its moments; with
    ``iterations`` > 1 further passes preview the (under-relaxed) moments of the pass before
    until they change by less than ``tolerance`` x their peak. Returns the pass count."""
    if not any(a is not None and a.preview == "deterministic" for a in amcs):
        return 0
    amc0 = next(a for a in amcs if a is not None)
    nb = len(amcs)
    road = _road_velocity(maneuver, dt, nout)
    prev_tables: list = [None] * nb
    done = [a is None for a in amcs]
    passes = np.ones(nb, dtype=int)
    current: list = [None] * nb  # the table each run was last simulated with
    for _ in range(amc0.iterations):
        # each run iterates on its own, so a batch gives the same result as single runs; the
        # tables of all pending runs of one AMC come from one compiled call
        new: list = [None] * nb
        groups: dict = {}
        for b in range(nb):
            if not done[b]:
                groups.setdefault(id(amcs[b]), (amcs[b], []))[1].append(b)
        for amc_g, idx in groups.values():
            Z = amc_g.preview_tables(out, ev[:, KN.E_NVALID], idx, dt=dt, dec=dec,
                                     road_velocity=road)
            for q, b in enumerate(idx):
                new[b] = Z[q]
        for b in range(nb):
            if done[b]:
                continue
            t_new = new[b]
            t_old = prev_tables[b]
            if t_old is not None:
                peak = max(np.abs(t_new[:, 4:6]).max(), 1.0)
                change = float(np.sqrt(np.mean((t_new[:, 4:6] - t_old[:, 4:6]) ** 2)) / peak)
                mixed = 0.5 * (t_new + t_old)  # under-relaxed fixed-point iteration
                mixed[:, 6], mixed[:, 7] = _attitude(amcs[b], vehicles[b], mixed[:, 4],
                                                     mixed[:, 5])
                t_new = mixed
                if change < amc0.tolerance:
                    done[b] = True
                    continue
            prev_tables[b] = t_new
            current[b] = t_new
            passes[b] += 1
        if all(done) or all(c is None for c in current):
            break
        if not any(not d for d in done):
            break
        _, cp, _, _ = resolve_control(control, vehicles, model=model, dt=dt, maneuver=maneuver,
                                      statics=statics, tables=current)
        run(cp)
    return int(passes.max())


def _attitude(amc, vehicle, mx, my):
    from ..control.amc import desired_attitude

    return desired_attitude(vehicle, mx, my, math.degrees(amc.roll_limit),
                            math.degrees(amc.pitch_limit))


def _make_result(model, out, xout, ev, mt, meta, vname, dec) -> SimResult:
    nsim = int(ev[KN.E_NVALID])
    names = S.MODEL_SIGNALS[model]
    if dec > 0:
        n = (nsim - 1) // dec + 1
        signals = {nm: out[:n, S.INDEX[nm]].copy() for nm in names}
        states = xout[:n].copy()
    else:
        signals = {nm: np.empty(0) for nm in names}
        states = np.empty((0, xout.shape[-1]))
    metrics = {}
    if np.all(np.isfinite(mt[: KN.MT_COUNT])) or mt[KN.MT_COUNT] > 0:
        metrics = {k: float(v) for k, v in zip(KN.METRIC_NAMES, mt, strict=True)}
        cnt = max(metrics["count"], 1.0)
        metrics["beta_rms"] = float(np.sqrt(metrics.pop("sum_beta2") / cnt))
    events = []
    kind = int(ev[KN.E_KIND])
    if kind != KN.EV_NONE:
        vals: dict = {}
        if kind == KN.EV_NAN:
            vals["state"] = _STATE_NAMES[model][int(ev[KN.E_VALUE])]
        elif kind in (KN.EV_ROLL, KN.EV_PITCH):
            vals["angle_deg"] = math.degrees(ev[KN.E_VALUE])
        elif kind == KN.EV_LIFTOFF:
            vals["corner"] = S.CORNERS[int(ev[KN.E_VALUE])]
        events.append(Event(float(ev[KN.E_TIME]), KN.EVENT_KINDS[kind], vals))
    meta["vehicle"] = vname
    meta["log"] = "metrics" if dec == 0 else ("full" if dec == 1 else f"every {dec}")
    return SimResult(signals, states, _STATE_NAMES[model], events, meta, metrics)
