"""``fullcar.simulate``: the single entry point for one run or a batch.

Python here configures and validates; all arithmetic runs in the compiled kernels of
:mod:`fullcar.sim.loop` and the layers below it.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _cache
from .._version import __version__
from ..control import deterministic_preview
from ..control import resolve_control
from ..control.protocol import bind_controllers
from ..control.protocol import split_control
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
from ..layouts.plant import STATE_7H
from ..layouts.plant import STATE_7V
from ..layouts.plant import STATE_14
from ..layouts.plant import XS
from ..layouts.plant import XT
from ..layouts.signals import INDEX
from ..layouts.signals import MODEL_SIGNALS
from ..layouts.signals import N_SIG
from ..maneuvers import Maneuver
from ..models.dispatch import MODEL_DOCS
from ..models.dispatch import MODELS
from ..models.equilibrium import initial_state
from ..models.vertical7 import pack_linear
from ..params import Vehicle
from ..params.packed import P_FRICTION
from ..params.packed import pack_vehicle
from ..progress import tick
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
from .integrators import solve_ivp_run
from .loop import pad_maneuvers
from .loop import run_batch
from .loop import run_single
from .record import MT_SLICE
from .results import BatchResult
from .results import Event
from .results import SimResult
from .userloop import run_compiled_threads
from .userloop import run_python

__all__ = ["MODELS", "MODEL_DOCS", "Limits", "max_stable_step", "simulate"]

_NX = NX
_STATE_NAMES = {"14dof": STATE_14.names, "7dof-h": STATE_7H.names, "7dof-v": STATE_7V.names}

_CHUNK = 512  # runs per chunk for metrics-only batches with controllers


def _choice(name: str, value, valid) -> None:
    choice(name, value, valid, "simulate()")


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
    X0 = np.empty((len(inits), _NX[model]))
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


def simulate(vehicle: Vehicle | list[Vehicle], maneuver: Maneuver | list[Maneuver], *,
             model: str = "14dof",
             tire=None, control=None, dt: float = 0.005, initial=None, log="full",
             method: str = "rk4", substeps: int | None = None, limits: Limits | None = None,
             slip_speed: float = 2.0):
    """Simulate ``vehicle`` through ``maneuver`` (its duration: ``maneuver.with_duration``).

    Parameters
    ----------
    vehicle : Vehicle or list of Vehicle
        One vehicle, or a list (a parameter batch, run in parallel).
    maneuver : Maneuver or list of Maneuver
        Inputs over time, duration and initial speed (:mod:`fullcar.maneuvers`); a list makes a
        batch (its maneuvers must share a duration).
    model : "14dof" | "7dof-h" | "7dof-v"
    tire : str or Pacejka89 or MagicFormula, optional
        "linear", "linear-fixed", "pacejka" (pure slip), "combined", a .tir file, "mf:NAME", or
        a :class:`fullcar.Pacejka89` or :class:`fullcar.MagicFormula` object. A name uses the
        shipped Pacejka '89 coefficients; an object its own coefficients, friction scale ``mu``
        (times the vehicle's friction) and slip model; a .tir file the Magic Formula 6.1 / 5.2
        (docs/tires.md). Default: the vehicle's ``tire_file``, else
        "pacejka".
    control : None | "none" | controller name | controller object or list (:mod:`fullcar.control`)
        fullcar's controllers by name or object, and users' own: any object with ``reads``,
        ``writes``, ``step(t, signals)`` (optionally ``dt``, ``reset()``), or a
        :class:`fullcar.CompiledController` (:mod:`fullcar.control.protocol`).
    dt : float
        Sample period, s: signals are logged and controllers sampled every ``dt`` (0, 0.05].
    initial : dict or list of dict, optional
        Initial ``speed`` (m/s), ``lateral_velocity`` (m/s), ``yaw_rate`` (rad/s) overriding the
        maneuver's, and per corner the wheel spin ``omega_fl`` ... (rad/s) or slip ratio
        ``kappa_fl`` ... (eq. 28; free rolling otherwise); a list makes a batch.
    log : "full" | int | "metrics"
        What to keep: every sample, every n-th sample (an int n >= 1), or only the per-run
        metrics (``res.metrics``: maxima, final values, RMS sideslip), which keeps memory bounded
        for huge batches. Metrics are always computed from every sample.

    Other Parameters
    ----------------
    method : "rk4" (compiled, default) or a :func:`scipy.integrate.solve_ivp` method name
        ("RK45", "DOP853", "Radau", "LSODA") on the same compiled right-hand side, for
        cross-checks (no controllers).
    substeps : int, optional
        RK4 steps per sample (the wheel spins take exponential RK4 steps in slip coordinates,
        docs/models.md). Default: scheduled per sample from the stability bound of the remaining
        modes (:func:`max_stable_step`); one step per 5 ms sample for the presets. A given count
        must respect that bound at the initial speed, otherwise a ValueError says the allowed
        range.
    limits : Limits, optional
        Roll, pitch and lift-off limits that stop a run with an event.
    slip_speed : float
        Low-speed slip regularisation v_low, m/s (docs/models.md), in (0, 10].

    Returns
    -------
    SimResult or BatchResult
        A :class:`SimResult` for a single run, a :class:`BatchResult` (a list of SimResult) for
        a batch.
    """
    _choice("model", model, MODELS)
    _choice("method", method, METHODS)
    if tire is None:
        files = {v.tire_file for v in (vehicle if isinstance(vehicle, (list, tuple))
                                       else [vehicle]) if isinstance(v, Vehicle)}
        if len(files) > 1:
            raise InputError("simulate(): the batch's vehicles name different tire_files; a "
                             "batch shares one tire (pass tire=)")
        tire = files.pop() if files and next(iter(files)) else "pacejka"
    tire_name, tcode, tm = resolve_tire(tire)
    dt = DT.check("dt", dt, "simulate()")
    mans = list(maneuver) if isinstance(maneuver, (list, tuple)) else [maneuver]
    if not mans:
        raise InputError("simulate(): the maneuver list is empty")
    for m in mans:
        if not isinstance(m, Maneuver):
            raise InputTypeError(f"maneuver must be a fullcar Maneuver, got {type(m).__name__}")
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
    vehicles = vehicle if isinstance(vehicle, (list, tuple)) else [vehicle]
    if not vehicles:
        raise InputError("simulate(): the vehicle list is empty")
    for v in vehicles:
        if not isinstance(v, Vehicle):
            raise InputTypeError(f"vehicle must be a fullcar Vehicle, got {type(v).__name__}")
    # absent linear-tire stiffnesses from the tire (each distinct vehicle once; complete ones
    # stay the same object)
    done: dict = {}
    vehicles = [done.setdefault(id(v), linearized(v, (tire_name, tcode, tm))) for v in vehicles]
    inits = initial if isinstance(initial, (list, tuple)) else [{} if initial is None else initial]
    if not inits:
        raise InputError("simulate(): the initial list is empty")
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
    maneuver = mans[0]
    kw = dict(model=model, tire=tire, control=control, dt=dt, log=log, method=method,
              substeps=substeps, limits=limits, slip_speed=slip_speed)

    if dec == 0 and nb > _CHUNK and method == "rk4" and control not in (None, "none"):
        # metrics-only huge batches run in chunks so that the AMC's preview passes (which need
        # logged moments) keep memory bounded
        parts = BatchResult()
        for a in range(0, nb, _CHUNK):
            parts.extend(simulate(vehicles[a : a + _CHUNK],
                                  run_mans[a : a + _CHUNK] if len(mans) > 1 else maneuver,
                                  initial=inits[a : a + _CHUNK], **kw))
        for i, r in enumerate(parts):
            r.meta["run"] = i
        return parts
    if model == "7dof-v" and len({id(v) for v in vehicles}) > 1:
        raise InputError("a 7dof-v batch over several vehicles is not supported; run them apart")
    tc = tm.coefficients
    nout = int(round(maneuver.duration / dt)) + 1
    check_budget(nb, nout, dec, model, control, limits)
    packed = {id(v): pack_vehicle(v, slip_speed) for v in distinct(vehicles)}
    P = np.stack([packed[id(v)] for v in vehicles])
    P[:, P_FRICTION] *= tm.mu
    X0, speeds = initial_states(model, P, tcode, tc, run_mans, inits)
    settings = run_settings(vehicles, model, tcode, tm, limits, dt)
    check_schedule(settings, model, dt, slip_speed, limits)
    nsub = _check_substeps(substeps, dt, vehicles, speeds, model, tire, slip_speed)
    statics = ([(X0[b, XS : XS + N_CORNERS].copy(), X0[b, XT : XT + N_CORNERS].copy())
                for b in range(nb)] if model == "14dof" else None)
    tire_spec = (tire_name, tcode, tm)
    builtin, users = split_control(control)
    ctrl_code, CP, ctrl_meta, amcs = resolve_control(builtin, vehicles, model=model, dt=dt,
                                                     maneuver=maneuver, statics=statics,
                                                     tire=tire_spec)
    bound = bind_controllers(users, model=model, dt=dt,
                             taken=written_by(builtin, vehicles[0]) if users else {})
    if bound:
        ctrl_meta = "+".join([b.name for b in bound] + ([] if builtin is None else [ctrl_meta]))
    lin = pack_linear(vehicles[0]) if model == "7dof-v" else np.zeros((1, 1))
    meta = {"vehicle": [v.name for v in vehicles] if batch else vehicles[0].name,
            "maneuver": [m.name for m in run_mans] if len(mans) > 1 else maneuver.name,
            "model": model, "tire": tire_name, "control": ctrl_meta,
            "dt": dt, "substeps": "auto" if nsub == 0 else nsub, "method": method,
            "slip_speed": slip_speed, "version": __version__}
    if method != "rk4":
        if ctrl_code != 0 or bound:
            raise InputError(f"method '{method}' runs the plant only; use method='rk4' with "
                             "controllers")
        results = [solve_ivp_run(MODELS[model], tcode, X0[b], P[b], tc, lin, run_mans[b], dt,
                                 nout, method) for b in range(nb)]
        out = np.stack([r[0] for r in results])
        xout = np.stack([r[1] for r in results])
        rec = np.full((nb, LR.N_RECORD), np.nan)
        rec[:, LR.E_KIND] = LR.EV_NONE
        rec[:, LR.E_NVALID] = nout
        dec = 1
    else:
        deterministic = any(a is not None and a.multipass for a in amcs)
        run_dec = dec if dec > 0 else (4 if deterministic else 0)
        nrec = 1 if run_dec == 0 else (nout - 1) // run_dec + 1
        out = np.empty((nb, nrec, N_SIG))
        xout = np.empty((nb, nrec, _NX[model]))
        rec = np.empty((nb, LR.N_RECORD))
        cfg = LR.RUN_CONFIG.pack({"model": MODELS[model], "tire": tcode, "ctrl": ctrl_code,
                                  "nsub": nsub, "nout": nout, "dec": run_dec}).astype(np.int64)

        man = (*pad_maneuvers(mans), mi)

        if bound and bound[0].compiled:
            user = bound[0]
            PAR = np.stack([user.ctrl.params_for(v) for v in vehicles])
            ST0 = np.tile(user.ctrl.state, (nb, 1))

            def run(cp):
                run_compiled_threads(cfg, settings, X0, P, tc, lin, man, cp, (out, xout, rec),
                                     user.ctrl.step,
                                     (user.ridx, user.widx, PAR, ST0, user.period))
        elif bound:
            def run(cp):
                run_python(bound, cfg, settings, X0, P, tc, lin, man, cp, out, xout, rec)
        elif nb == 1:  # run_batch's body: a first run compiles no parallel wrapper (~7 s)
            def run(cp, b=0):
                tt_all, tab_all, mi = man
                run_single(cfg, settings, X0[b], P[b], tc, lin, tt_all[mi[b]], tab_all[mi[b]],
                           cp[b], out[b], xout[b], rec[b])
        else:
            def run(cp):
                run_batch(cfg, settings, X0, P, tc, lin, man, cp, out, xout, rec)

        def rebuild(tables):
            return resolve_control(builtin, vehicles, model=model, dt=dt, maneuver=maneuver,
                                   statics=statics, tables=tables, tire=tire_spec)[1]

        if deterministic:
            roads = []
            for m in mans:
                road = np.empty((nout, N_CORNERS))
                road_velocity_samples(m.time, m.table, float(dt), road)
                roads.append(road)
            if any(not np.array_equal(r, roads[0]) for r in roads[1:]):
                raise InputError("simulate(): the AMC's deterministic preview needs one road "
                                 "for the whole batch; these maneuvers' roads differ (run them "
                                 "apart)")
        _cache.compile_notice()
        run(CP)
        if deterministic:
            meta["preview_passes"] = deterministic_preview(
                amcs, run, rebuild, out, rec[:, LR.E_NVALID], road=road, dt=dt, dec=run_dec)
    res = BatchResult(_make_result(model, out[b], xout[b], rec[b], dict(meta, run=b),
                                   vehicles[b].name, dec) for b in range(nb))
    tick(nb)
    return res if batch else res[0]


_METRIC_SIGNAL = {"max_abs_roll": "roll", "max_abs_pitch": "pitch",
                  "max_abs_yaw_rate": "yaw_rate", "max_speed": "u", "min_speed": "u",
                  "final_u": "u", "final_v": "v", "final_yaw_rate": "yaw_rate",
                  "max_abs_beta": "v", "beta_rms": "v", "max_abs_ay": "ay"}
"""The signal each metric is computed from (absent from a plant without it)."""


def _make_result(model, out, xout, rec, meta, vname, dec) -> SimResult:
    nsim = int(rec[LR.E_NVALID])
    names = MODEL_SIGNALS[model]
    if dec > 0:
        n = (nsim - 1) // dec + 1
        signals = {nm: out[:n, INDEX[nm]].copy() for nm in names}
        states = xout[:n].copy()
    else:
        signals = {nm: np.empty(0) for nm in names}
        states = np.empty((0, xout.shape[-1]))
    metrics = {}
    if rec[LR.MT_COUNT] > 0:
        metrics = {k: float(v) for k, v in zip(LR.METRIC_NAMES, rec[MT_SLICE], strict=True)}
        metrics["beta_rms"] = float(np.sqrt(metrics.pop("sum_beta2") / metrics["count"]))
        for k, sig in _METRIC_SIGNAL.items():  # metrics of signals the plant does not have
            if sig not in names:
                metrics.pop(k, None)
    meta["vehicle"] = vname
    meta["log"] = "metrics" if dec == 0 else ("full" if dec == 1 else f"every {dec}")
    state_names = _STATE_NAMES[model]
    return SimResult(signals, states, state_names, Event.from_record(rec, state_names), meta,
                     metrics)
