"""The simulation loop with users' controllers (:mod:`fullcar.control.protocol`): the same
resumable compiled :func:`~.loop.advance` as every run, one sample at a time, with the user's
step between samples; in Python for Python controllers (:func:`run_python`), compiled for a
:class:`~fullcar.control.protocol.CompiledController` (:func:`run_compiled_threads`).

At a controller sample k the signal row is the plant's at t = k dt with the commands held from
the previous sample (:func:`~.loop.peek_row`, the row the built-in controllers read), the
controller writes its commands into the held outputs, and :func:`~.loop.advance` then records
sample k with them and integrates to k + 1."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np

from .._jit import njit
from ..layouts.run import RC_NOUT
from ..layouts.run import SET_DT
from .inputs import Table
from .loop import RunData
from .loop import advance
from .loop import new_memory
from .loop import peek_row
from .record import init_record


@njit(cache=True)
def start_run(b, X0, P, tc, lin, man, CP, OUT, REC, nout):
    """Run b of a batch made ready: (its state x, a fresh loop memory
    (:func:`~.loop.new_memory`), its :data:`~.loop.RunData`, its maneuver
    :data:`~.inputs.Table`), its record initialised and its log rows NaN."""
    tt_all, tab_all, mi = man.time, man.rows, man.index
    x = X0[b].copy()
    init_record(REC[b], nout)
    OUT[b][:] = np.nan
    return (x, new_memory(x.size), RunData(P[b], tc, lin, CP[b]),
            Table(tt_all[mi[b]], tab_all[mi[b]]))


def run_python(bound, cfg, settings, X0, P, tc, lin, man, CP, OUT, XOUT, REC) -> None:
    """:func:`~.loop.run_batch`'s arguments and outputs with the Python controllers ``bound``
    (:class:`~fullcar.control.protocol.Bound` each) sampled between compiled samples; the runs
    one after the other (each controller reset before each)."""
    nout = int(cfg[RC_NOUT])
    dt = float(settings[SET_DT])
    for b in range(X0.shape[0]):
        x, mem, data, mn = start_run(b, X0, P, tc, lin, man, CP, OUT, REC, nout)
        cout = mem.cout
        for c in bound:
            c.reset()
        periods = [c.period for c in bound]
        for k in range(nout):
            t = k * dt
            due = [c for c, n in zip(bound, periods, strict=True) if k % n == 0]
            if due:
                row = peek_row(cfg, t, x, data, mn, mem)
                for c in due:
                    c.sample(t, row, cout)
            if not advance(k, k + 1, cfg, settings, x, data, mn, mem, OUT[b], XOUT[b], REC[b]):
                break


@njit(nogil=True)
def run_compiled(cfg, settings, X0, P, tc, lin, man, CP, outs, step, user):
    """:func:`~.loop.run_batch` (its outputs OUT, XOUT, REC as ``outs``) for the runs b0 .. b1 - 1
    with a compiled user controller: ``step(t, sig, par, st, out)`` every ``period`` samples;
    ``user`` = (ridx (nr,) the signals it reads (row indices), widx (nw,) the controller
    outputs it writes, PAR (nb, npar) each run's parameters, ST0 (nb, nst) its initial state,
    period, b0, b1). Serial and free of the GIL: :func:`run_compiled_threads` runs chunks of a
    batch on threads. numba compiles it once per step function and process (about 3 s on the
    2-core development machine; a function-typed argument cannot be cached on disk); the loop
    it calls is the cached one."""
    OUT, XOUT, REC = outs
    ridx, widx, PAR, ST0, period, b0, b1 = user
    nout = cfg[RC_NOUT]
    dt = settings[SET_DT]
    for b in range(b0, b1):
        x, mem, data, mn = start_run(b, X0, P, tc, lin, man, CP, OUT, REC, nout)
        cout = mem.cout
        st = ST0[b].copy()
        sig = np.empty(ridx.size)
        o = np.zeros(widx.size)
        for k in range(nout):
            if k % period == 0:
                t = k * dt
                row = peek_row(cfg, t, x, data, mn, mem)
                for j in range(ridx.size):
                    sig[j] = row[ridx[j]]
                step(t, sig, PAR[b], st, o)
                for j in range(widx.size):
                    cout[widx[j]] = o[j]
            if not advance(k, k + 1, cfg, settings, x, data, mn, mem, OUT[b], XOUT[b], REC[b]):
                break


def run_compiled_threads(cfg, settings, X0, P, tc, lin, man, CP, outs, step, user) -> None:
    """:func:`run_compiled` over the whole batch, in chunks on numba's thread count of Python
    threads (the kernel releases the GIL; chunks of about a quarter of a thread's share keep
    the threads busy when runs stop early). Each run is independent and deterministic, so the
    results do not depend on the thread count. ``user`` without (b0, b1)."""
    nb = X0.shape[0]
    nt = min(numba.get_num_threads(), nb)
    if nt <= 1:
        run_compiled(cfg, settings, X0, P, tc, lin, man, CP, outs, step, (*user, 0, nb))
        return
    size = max(1, -(-nb // (4 * nt)))
    chunks = [(a, min(a + size, nb)) for a in range(0, nb, size)]
    with ThreadPoolExecutor(max_workers=nt) as pool:
        list(pool.map(lambda c: run_compiled(cfg, settings, X0, P, tc, lin, man, CP, outs,
                                             step, (*user, c[0], c[1])), chunks))
