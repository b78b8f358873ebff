"""Per-component cost of one sample (`make bench` section 1c): each compiled piece of the loop
called in a compiled loop on a mid-maneuver state of a real run, ns per call, from one process.
Not a test: figures for docs/performance.md (where the time of a sample goes)."""

from __future__ import annotations

import time

import numpy as np
from numba import njit

import fullcar
from fullcar.control import PointFollower
from fullcar.control.amc_kernels import amc_step
from fullcar.control.driver import Path
from fullcar.control.driver_kernels import driver_step
from fullcar.control.esc_kernels import esc_step
from fullcar.control.esc_production import esc_production_step
from fullcar.layouts import run as LR
from fullcar.layouts.control import CS_ACTIVE
from fullcar.models.dispatch import rhs
from fullcar.sim.expstep import exp_rk4_step
from fullcar.sim.inputs import stage_inputs
from fullcar.sim.record import accumulate
from fullcar.sim.record import fill_row
from fullcar.sim.record import validity
from fullcar.sim.stepper import Stepper


@njit
def _rhs(n, model, x, s, p, tire, tc, lin, dx, aux, reuse):
    for _ in range(n):
        rhs(model, x, s, p, tire, tc, lin, dx, aux, reuse, True)


@njit
def _step(n, model, tire, x0, h, man, cout, p, tc, lin, wk):
    x = x0.copy()
    for _ in range(n):
        x[:] = x0
        exp_rk4_step(model, tire, x, 1.0, h, man, cout, p, tc, lin, wk)


@njit
def _stage(n, tt, tab, cout, s):
    for _ in range(n):
        stage_inputs(1.0, tt, tab, 0, cout, s)


@njit
def _fill(n, model, x, dx, aux, cout, p, row):
    for _ in range(n):
        fill_row(model, 1.0, x, dx, aux, cout, p, row)


@njit
def _acc(n, row, rec):
    for k in range(n):
        accumulate(k, row, rec)


@njit
def _valid(n, model, x, row, ref, p, settings, dt):
    for _ in range(n):
        validity(model, x, row, ref, p, settings, 0, dt)


RESTORE = 100
"""The controllers' memory is restored from the run's every RESTORE calls: called on one row
10^5 times, their filter states decay to subnormal numbers, whose arithmetic is ~10x slower
than in a run (measured: the AMC step 1,000 ns instead of 310 ns)."""


@njit
def _restore(cs, cs0, k):
    if k % RESTORE == 0:
        for j in range(cs.size):
            cs[j] = cs0[j]


@njit
def _esc(n, dt, row, cp, cs0, cout, tire, tc, production):
    cs = cs0.copy()
    for k in range(n):
        _restore(cs, cs0, k)
        if production:
            esc_production_step(dt, row, cp, cs, cout, tire, tc)
        else:
            esc_step(dt, row, cp, cs, cout)


@njit
def _amc(n, row, s, cp, cs0, cout):
    cs = cs0.copy()
    for k in range(n):
        _restore(cs, cs0, k)
        amc_step(400 + k % RESTORE, row, s, cp, cs, cout)


@njit
def _driver(n, dt, row, cp, cs0, cout):
    cs = cs0.copy()
    for k in range(n):
        _restore(cs, cs0, k)
        driver_step(400 + k % RESTORE, dt, row, cp, cs, cout)


def _mid_run(control, steer_deg=3.0, samples=400):
    """A Stepper 2 s into a 3 deg curve at 72 km/h, combined slip: its state and memory."""
    st = Stepper(fullcar.vehicle("oversteer"), tire="combined", control=control)
    st.set_inputs(steer=np.radians(steer_deg))
    st.step(samples)
    st.signals()
    return st


def _ns(fn, *args, n=20000):
    fn(10, *args)  # compile
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        fn(n, *args)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e9


def components(line) -> None:
    """Print ns per call of each piece: ``line(label, value)`` prints a row."""
    esc = _mid_run("esc+amc")
    smc = _mid_run("esc-smc")
    lq = _mid_run("esc+amc-lq")
    hard = _mid_run("esc", steer_deg=5.0, samples=120)
    x = esc.x
    p, tc, lin, cp = esc._data
    wk, cs, cout, row, ref, ist = esc._mem
    model = int(esc._cfg[LR.RC_MODEL])
    tire = int(esc._cfg[LR.RC_TIRE])
    man = esc._table(1)
    dt = esc.dt
    dx = wk.k[0].copy()
    aux = wk.aux.copy()
    s = wk.s.copy()
    rec = np.zeros(LR.N_RECORD)
    cases = [
        ("plant right-hand side, 14-DOF with 4 combined-slip tires",
         _rhs, (model, x, s, p, tire, tc, lin, dx, aux, False)),
        ("same, torque-only re-evaluation (wheels only)",
         _rhs, (model, x, s, p, tire, tc, lin, dx, aux, True)),
        ("one integration step (exponential RK4, 4 evaluations)",
         _step, (model, tire, x, dt, man, cout, p, tc, lin, wk)),
        ("maneuver inputs at a stage (table interpolation)", _stage, (*man, cout, s)),
        ("record: the signal row (fill_row)", _fill, (model, x, dx, aux, cout, p, row)),
        ("record: running metrics (accumulate)", _acc, (row, rec)),
        ("events: validity checks", _valid, (model, x, row, ref, p, esc._settings, dt)),
        (f"production ESC step ({'intervening' if cs[CS_ACTIVE] else 'quiet'}: 3 deg curve)",
         _esc, (dt, row, cp, cs.copy(), cout.copy(), tire, tc, True)),
        (f"production ESC step ({'intervening' if hard._mem[1][CS_ACTIVE] else 'quiet'}: "
         "5 deg step, 0.6 s in)",
         _esc, (dt, hard._mem[3], hard._data[3], hard._mem[1].copy(), hard._mem[2].copy(), tire,
                tc, True)),
        ("thesis sliding-mode ESC step (esc-smc)",
         _esc, (dt, smc._mem[3], smc._data[3], smc._mem[1].copy(), smc._mem[2].copy(), tire, tc,
                False)),
        ("AMC step within the travel (control='amc': governor, actuator)", _amc,
         (row, s, cp, cs.copy(), cout.copy())),
        ("thesis LQ AMC step (control='amc-lq')", _amc,
         (lq._mem[3], lq._mem[0].s.copy(), lq._data[3], lq._mem[1].copy(), lq._mem[2].copy())),
    ]
    x_path = np.linspace(0.0, 400.0, 401)
    drv = _mid_run(PointFollower(path=Path(x_path, 2.0 * np.sin(x_path / 40.0))))
    cases.append(("path-following driver step (point follower)", _driver,
                  (dt, drv._mem[3], drv._data[3], drv._mem[1].copy(), drv._mem[2].copy())))
    for label, fn, args in cases:
        line(label, f"{_ns(fn, *args):8.0f} ns per call")


if __name__ == "__main__":
    components(lambda a, b: print(f"  {a:<62s} {b}"))
