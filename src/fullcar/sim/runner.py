"""``fullcar.simulate``: the single entry point for one run or a batch.

Python here configures and validates; all arithmetic runs in the compiled kernels of
:mod:`fullcar.sim.loop` and the layers below it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _cache
from ..errors import InputError
from ..layouts import run as LR
from ..layouts.plant import STATE_7H
from ..layouts.plant import STATE_7V
from ..layouts.plant import STATE_14
from ..layouts.signals import INDEX
from ..layouts.signals import MODEL_SIGNALS
from ..layouts.signals import N_SIG
from ..maneuvers import Maneuver
from ..models.dispatch import MODEL_DOCS
from ..models.dispatch import MODELS
from ..params import Vehicle
from ..progress import tick
from .checks import NX
from .checks import Limits
from .integrators import solve_ivp_run
from .loop import Tables
from .loop import pad_maneuvers
from .loop import run_batch
from .loop import run_single
from .plan import CHUNK
from .plan import RunPlan
from .plan import max_stable_step
from .plan import plan
from .plan import request
from .record import MT_SLICE
from .results import BatchResult
from .results import Event
from .results import SimResult
from .userloop import run_compiled_threads
from .userloop import run_python

__all__ = ["MODELS", "MODEL_DOCS", "Limits", "max_stable_step", "simulate"]

_NX = NX
_STATE_NAMES = {"14dof": STATE_14.names, "7dof-h": STATE_7H.names, "7dof-v": STATE_7V.names}



def simulate(vehicle: Vehicle | list[Vehicle], maneuver: Maneuver | list[Maneuver], *,
             model: str = "14dof", tire=None, control=None, dt: float = 0.005, initial=None,
             log="full", method: str = "rk4", substeps: int | None = None,
             limits: Limits | None = None, slip_speed: float = 2.0):
    """Simulate ``vehicle`` through ``maneuver`` (for its duration): a :class:`SimResult`, or a
    :class:`BatchResult` when a list of vehicles, maneuvers or initial states makes a batch.

    Parameters
    ----------
    vehicle : Vehicle or list of Vehicle
        One vehicle, or a list (a parameter batch, run in parallel).
    maneuver : Maneuver or list of Maneuver
        Inputs over time, duration, initial speed (:mod:`fullcar.maneuvers`); a list makes a
        batch (its maneuvers share a duration).
    model : {"14dof", "7dof-h", "7dof-v"}
    tire : str or Pacejka89 or MagicFormula, optional
        "linear", "linear-fixed", "pacejka" (pure slip), "combined" (the shipped Pacejka '89
        coefficients), a .tir file or "mf:NAME" (Magic Formula 6.1 / 5.2), or a tire object
        (its coefficients, friction scale ``mu`` and slip model). Default: the vehicle's
        ``tire_file``, else "pacejka" (docs/tires.md).
    control : str, controller object or list of them, optional
        fullcar's controllers by name (``fullcar list``) or object, and users' own (``reads``,
        ``writes``, ``step(t, signals)``, or a :class:`fullcar.CompiledController`).
    dt : float
        Sample period, s, in (0, 0.05]: signals are logged and controllers sampled every dt.
    initial : dict or list of dict, optional
        ``speed`` (m/s), ``lateral_velocity`` (m/s), ``yaw_rate`` (rad/s) overriding the
        maneuver's, per corner ``omega_fl`` ... (rad/s) or ``kappa_fl`` ... (slip ratio, eq.
        28; free rolling otherwise); a list makes a batch.
    log : "full", int or "metrics"
        Keep every sample, every n-th, or only ``res.metrics`` (computed from every sample).

    Other Parameters
    ----------------
    method : str
        "rk4" (compiled) or a :func:`scipy.integrate.solve_ivp` method on the same right-hand
        side ("RK45", "DOP853", "Radau", "LSODA"; no controllers), for cross-checks.
    substeps : int, optional
        RK4 steps per sample; default scheduled from the stability bound
        (:func:`max_stable_step`; docs/models.md).
    limits : Limits, optional
        The validity limits that stop a run with an event.
    slip_speed : float
        Low-speed slip regularisation v_low, m/s, in (0, 10] (docs/models.md).
    """
    req = request(vehicle, maneuver, initial, model=model, tire=tire, control=control, dt=dt,
                  log=log, method=method, substeps=substeps, limits=limits,
                  slip_speed=slip_speed)
    if req.chunked:
        return _in_chunks(req)
    if model == "7dof-v" and len({id(v) for v in req.vehicles}) > 1:
        raise InputError("a 7dof-v batch over several vehicles is not supported; run them apart")
    p = plan(req)
    out, xout, rec, dec = _integrate(p) if method != "rk4" else _run(p)
    res = BatchResult(_make_result(model, out[b], xout[b], rec[b], dict(p.meta, run=b),
                                   req.vehicles[b].name, dec) for b in range(req.nb))
    tick(req.nb)
    return res if req.batch else res[0]


def _in_chunks(req) -> BatchResult:
    """A metrics-only batch with controllers, run :data:`CHUNK` runs at a time (the AMC's
    preview passes need logged moments; chunks keep the memory bounded)."""
    parts = BatchResult()
    for a in range(0, req.nb, CHUNK):
        parts.extend(simulate(req.vehicles[a : a + CHUNK],
                              req.run_mans[a : a + CHUNK] if len(req.mans) > 1 else req.maneuver,
                              initial=req.inits[a : a + CHUNK], **req.keywords()))
    for i, r in enumerate(parts):
        r.meta["run"] = i
    return parts


def _integrate(p: RunPlan):
    """The plant alone by :func:`scipy.integrate.solve_ivp` (a cross-check method)."""
    req = p.req
    if p.ctrl_code != 0 or p.bound:
        raise InputError(f"method '{req.method}' runs the plant only; use method='rk4' with "
                         "controllers")
    tc = req.tire_spec[2].coefficients
    results = [solve_ivp_run(MODELS[req.model], req.tire_spec[1], p.X0[b], p.P[b], tc, p.lin,
                             req.run_mans[b], req.dt, p.nout, req.method) for b in range(req.nb)]
    rec = np.full((req.nb, LR.N_RECORD), np.nan)
    rec[:, LR.E_KIND] = LR.EV_NONE
    rec[:, LR.E_NVALID] = p.nout
    return np.stack([r[0] for r in results]), np.stack([r[1] for r in results]), rec, 1


def _run(p: RunPlan):
    """The compiled loop over the plan, then the passes its controllers ask for."""
    req = p.req
    run_dec = req.dec if req.dec > 0 else (4 if p.deterministic else 0)
    run, (out, xout, rec) = _pass(p, run_dec)
    _cache.compile_notice()
    k = p.preliminary_steps
    if k > 1:  # the deterministic preview's preliminary pass at its own, coarser sample
        first = _preliminary(p, k)
    else:
        run(p.CP)
        first = None
    p.further_passes(run, out, rec[:, LR.E_NVALID], run_dec, first=first)
    return out, xout, rec, req.dec


def _pass(p: RunPlan, dec: int):
    """run(CP) for the plan's runs logged every ``dec`` samples (0: metrics only) and the arrays
    it fills: signals (nb, nrec, N_SIG), states (nb, nrec, nx), records (nb, N_RECORD)."""
    req = p.req
    nrec = 1 if dec == 0 else (p.nout - 1) // dec + 1
    outputs = (np.empty((req.nb, nrec, N_SIG)), np.empty((req.nb, nrec, _NX[req.model])),
               np.empty((req.nb, LR.N_RECORD)))
    cfg = LR.RUN_CONFIG.pack({"model": MODELS[req.model], "tire": req.tire_spec[1],
                              "ctrl": p.ctrl_code, "nsub": p.nsub, "nout": p.nout,
                              "dec": dec}).astype(np.int64)
    return _runner(p, cfg, Tables(*pad_maneuvers(req.mans), req.mi), outputs), outputs


def _preliminary(p: RunPlan, k: int):
    """The deterministic preview's preliminary pass with ``k`` run samples per sample
    (:attr:`.DeterministicPreview.preliminary_sample_s`: plant step and controllers at k dt,
    the AMC holding its preview), logged every sample: its signals, valid samples counted in
    run samples, and ``k`` (the run samples per logged row)."""
    q = plan(dataclasses.replace(p.req, dt=p.req.dt * k, dec=1, substeps=None))
    run, (out, _, rec) = _pass(q, 1)
    run(q.CP)
    return out, (rec[:, LR.E_NVALID] - 1) * k + 1, k


def _runner(p: RunPlan, cfg, man, outputs):
    """run(CP): one pass of the plan's runs with the controllers' packed parameters CP, in
    the loop that fits (a compiled or Python user controller, one run, a parallel batch)."""
    req, tc = p.req, p.req.tire_spec[2].coefficients
    X0, P, settings, lin, bound = p.X0, p.P, p.settings, p.lin, p.bound
    out, xout, rec = outputs
    if bound and bound[0].compiled:
        user = bound[0]
        PAR = np.stack([user.ctrl.params_for(v) for v in req.vehicles])
        ST0 = np.tile(user.ctrl.state, (req.nb, 1))

        def run(cp):
            run_compiled_threads(cfg, settings, X0, P, tc, lin, man, cp, outputs,
                                 user.ctrl.step, (user.ridx, user.widx, PAR, ST0, user.period))
    elif bound:
        def run(cp):
            run_python(bound, cfg, settings, X0, P, tc, lin, man, cp, out, xout, rec)
    elif req.nb == 1:  # run_batch's body: a first run compiles no parallel wrapper (~7 s)
        def run(cp, b=0):
            tt_all, tab_all, mi = man.time, man.rows, man.index
            run_single(cfg, settings, X0[b], P[b], tc, lin, tt_all[mi[b]], tab_all[mi[b]],
                       cp[b], out[b], xout[b], rec[b])
    else:
        def run(cp):
            run_batch(cfg, settings, X0, P, tc, lin, man, cp, out, xout, rec)
    return run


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
