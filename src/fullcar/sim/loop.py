"""The compiled simulation loop over any plant, tire and controller: a single run is a batch of
one (:func:`run_batch`). The loop composes the pieces below it: the maneuver inputs
(:mod:`.inputs`), the plant's right-hand side (:mod:`fullcar.models.dispatch`), the sampled
controllers (:mod:`fullcar.control.step`), the integration step (:mod:`.expstep`) and the record
of each sample (:mod:`.record`)."""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .._jit import njit
from .._jit import prange
from ..control.step import control_step
from ..layouts.control import N_COUT
from ..layouts.control import N_CSTATE
from ..layouts.plant import N_CORNERS
from ..layouts.plant import S_STEER
from ..layouts.run import RC_CTRL
from ..layouts.run import RC_DEC
from ..layouts.run import RC_MODEL
from ..layouts.run import RC_NOUT
from ..layouts.run import RC_NSUB
from ..layouts.run import RC_TIRE
from ..layouts.run import SET_DT
from ..layouts.signals import G_SUSP
from ..layouts.signals import N_SIG
from ..models.dispatch import rhs
from .expstep import auto_substeps
from .expstep import exp_rk4_step
from .expstep import make_work
from .inputs import Table
from .inputs import stage_inputs
from .record import EV_NONE
from .record import accumulate
from .record import fill_row
from .record import init_record
from .record import stop
from .record import validity


@njit(cache=True, inline="always")
def _copy_row(a, i, v):
    """a[i, :] = v element by element (a (n, m), v (m,)): the sliced assignment would compile
    numba's shape-broadcasting code with its error messages, ~2 s of every cold start."""
    for j in range(v.size):
        a[i, j] = v[j]


RunData = namedtuple("RunData", ["p", "tc", "lin", "cp"])
"""What a run reads besides its state: the packed vehicle ``p`` (N_PARAM,), the tire
coefficients ``tc``, the linear vertical plant ``lin`` (7dof-v) and the controllers' packed
parameters ``cp``."""
Tables = namedtuple("Tables", ["time", "rows", "index"])
"""A batch's maneuvers for :func:`run_batch`: the padded times (nm, nk) and input rows
(nm, nk, N_INPUT) of :func:`pad_maneuvers`, and ``index`` (nb,) int64, the maneuver of each
run."""
Memory = namedtuple("Memory", ["work", "cs", "cout", "row", "ref", "flags"])
"""The loop's memory that persists from sample to sample: the integrator scratch ``work``
(:data:`~.expstep.Work`), the controllers' memory ``cs`` (N_CSTATE,), their held outputs
``cout`` (N_COUT,), the signal row ``row`` (N_SIG,), the static suspension deflections ``ref``
(4,) and ``flags`` (2,) int64 (:data:`FLAG_LIFT`, :data:`FLAG_STOPPED`)."""
FLAG_LIFT = 0
"""``flags[FLAG_LIFT]``: samples the wheels have been off the ground (the lift-off check)."""
FLAG_STOPPED = 1
"""``flags[FLAG_STOPPED]``: 1 once an event stopped the run."""


@njit(cache=True)
def new_memory(nx):
    """A fresh :data:`Memory` for a state of nx elements."""
    return Memory(make_work(nx), np.zeros(N_CSTATE), np.zeros(N_COUT), np.empty(N_SIG),
                  np.zeros(N_CORNERS), np.zeros(2, np.int64))


@njit(cache=True)
def advance(k0, k1, cfg, settings, x, data, man, mem, out, xout, rec):
    """Samples k0 .. k1 - 1 of a run: at each, the stage inputs, the controllers, the record
    (every ``dec``-th row into out / xout, the metrics into rec) and the validity checks; then
    the state x (in place) is integrated to the next sample (not after the run's last sample,
    ``nout`` - 1). ``data`` a :data:`RunData`, ``man`` a :data:`~.inputs.Table`, ``mem`` from
    :func:`new_memory`. Returns False once an event stopped the run (recorded in rec)."""
    model = cfg[RC_MODEL]
    tire = cfg[RC_TIRE]
    ctrl = cfg[RC_CTRL]
    nsub = cfg[RC_NSUB]
    nout = cfg[RC_NOUT]
    dec = cfg[RC_DEC]
    dt = settings[SET_DT]
    p, tc, lin, cp = data.p, data.tc, data.lin, data.cp
    tt, tab = man.time, man.rows
    wk = mem.work
    cs = mem.cs
    cout = mem.cout
    row = mem.row
    ref = mem.ref
    flags = mem.flags
    k1_ = wk.k[0]
    aux = wk.aux
    s = wk.s
    hint = wk.hint
    lift = flags[FLAG_LIFT]
    for k in range(k0, k1):
        t = k * dt
        hint[0] = stage_inputs(t, tt, tab, hint[0], cout, s)
        rhs(model, x, s, p, tire, tc, lin, k1_, aux, reuse=False, full=True)
        if ctrl != 0:
            fill_row(model, t, x, k1_, aux, cout, p, row)
            control_step(ctrl, k, dt, row, s, cp, cs, cout, tire, tc)
            steer = s[S_STEER]
            hint[0] = stage_inputs(t, tt, tab, hint[0], cout, s)
            # the tire forces stand unless the steer moved (a driver's command)
            rhs(model, x, s, p, tire, tc, lin, k1_, aux, reuse=s[S_STEER] == steer, full=True)
        fill_row(model, t, x, k1_, aux, cout, p, row)
        if dec > 0 and k % dec == 0:
            _copy_row(out, k // dec, row)
            _copy_row(xout, k // dec, x)
        accumulate(k, row, rec)
        if k == 0:
            for i in range(N_CORNERS):
                ref[i] = row[G_SUSP + i]
        kind, value, lift = validity(model, x, row, ref, p, settings, lift, dt)
        if kind != EV_NONE:
            stop(rec, kind, t, value, k)
            flags[FLAG_LIFT] = lift
            flags[FLAG_STOPPED] = 1
            return False
        if k == nout - 1:
            break
        ns = nsub if nsub > 0 else auto_substeps(dt, x, model, p, settings)
        h = dt / ns
        for jsub in range(ns):
            ts = t + jsub * h
            if jsub > 0:
                hint[0] = stage_inputs(ts, tt, tab, hint[0], cout, s)
                rhs(model, x, s, p, tire, tc, lin, k1_, aux, reuse=False, full=True)
            exp_rk4_step(model, tire, x, ts, h, man, cout, p, tc, lin, wk)
    flags[FLAG_LIFT] = lift
    return True


@njit(cache=True)
def peek_row(cfg, t, x, data, man, mem):
    """The signal row at time t (s) of state x with the held controller outputs, without
    advancing anything (the outputs a co-simulation reports between steps); in mem's row."""
    model = cfg[RC_MODEL]
    p, tc, lin = data.p, data.tc, data.lin
    tt, tab = man.time, man.rows
    wk = mem.work
    stage_inputs(t, tt, tab, 0, mem.cout, wk.s)
    rhs(model, x, wk.s, p, cfg[RC_TIRE], tc, lin, wk.k[0], wk.aux, reuse=False, full=True)
    fill_row(model, t, x, wk.k[0], wk.aux, mem.cout, p, mem.row)
    return mem.row


@njit(cache=True)
def run_single(cfg, settings, x0, p, tc, lin, tt, tab, cp, out, xout, rec):
    """Integrate one run; cfg (N_RC,) int64: model, tire, controller codes, sub-steps per sample
    (0: :func:`~.expstep.auto_substeps`), samples nout, log decimation dec (``RC_*``);
    settings (N_SET,): sample period dt and the validity limits (``SET_*``).

    x0 (nx,) initial state, p (N_PARAM,) packed vehicle, tc tire coefficients, lin the packed
    linear model (7-DOF vertical plant), tt (nk,) and tab (nk, N_INPUT) the maneuver, cp the
    packed controller parameters. Every ``dec``-th sample is logged into out (nrec, N_SIG) and
    xout (nrec, nx) (``dec`` = 0: nothing, metrics only); rec (N_RECORD,) receives the stopping
    event and the metrics of every sample. Rows after an event stay NaN. Controller commands are
    computed at each sample and held; the maneuver is interpolated at every stage
    (:func:`advance` over all samples).
    """
    x = x0.copy()
    init_record(rec, cfg[RC_NOUT])
    out[:] = np.nan
    advance(0, cfg[RC_NOUT], cfg, settings, x, RunData(p, tc, lin, cp), Table(tt, tab),
            new_memory(x0.size), out, xout, rec)


@njit(cache=True, parallel=True)
def run_batch(cfg, settings, X0, P, tc, lin, man, CP, OUT, XOUT, REC):
    """:func:`run_single` for every row of X0 (nb, nx) with parameters P (nb, N_PARAM) and
    controller parameters CP (nb, ncp), in parallel; outputs OUT (nb, nrec, N_SIG), XOUT (nb,
    nrec, nx), REC (nb, N_RECORD). ``man``: the :data:`Tables` of the batch's maneuvers, padded
    to a common row count (:func:`pad_maneuvers`), and the maneuver of each run. Each run is
    independent and deterministic, so the results do not depend on the thread count."""
    tt_all, tab_all, mi = man.time, man.rows, man.index
    for b in prange(X0.shape[0]):
        m = mi[b]
        run_single(cfg, settings, X0[b], P[b], tc, lin, tt_all[m], tab_all[m], CP[b], OUT[b],
                   XOUT[b], REC[b])


def pad_maneuvers(maneuvers) -> tuple[np.ndarray, np.ndarray]:
    """(TT (nm, nk), TAB (nm, nk, N_INPUT)) of the maneuvers' tables, each padded to the
    longest by rows 1 s, 2 s, ... after its last time holding its last row (never reached:
    the batch's runs share a duration), C-contiguous for :func:`run_batch`."""
    nk = max(m.time.size for m in maneuvers)
    tt = np.empty((len(maneuvers), nk))
    tab = np.empty((len(maneuvers), nk, maneuvers[0].table.shape[1]))
    for i, m in enumerate(maneuvers):
        n = m.time.size
        tt[i, :n] = m.time
        tt[i, n:] = m.time[-1] + np.arange(1, nk - n + 1)
        tab[i, :n] = m.table
        tab[i, n:] = m.table[-1]
    return tt, tab
