"""The optimal preview driver's options (docs/drivers.md, "Options") against independent
references: the two-unknown (ramp) least squares from the single-track model's matrix
exponential, the saturating model's nonlinear least squares solved by scipy (solve_ivp +
least_squares), the linear model's steady state for the neutral point, the tire curve's
peak for the slip limit, and a run for the limit itself."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize

import fullcar
from fullcar import maneuvers as M
from fullcar.control import Path
from fullcar.control import PreviewDriver
from fullcar.control.driver import tire_saturation
from fullcar.control.driver_kernels import closest
from fullcar.control.driver_kernels import macadam_steer
from fullcar.control.driver_kernels import point_at
from fullcar.errors import InputError
from fullcar.layouts import control as LC
from fullcar.layouts.signals import G_U
from fullcar.layouts.signals import G_V
from fullcar.layouts.signals import G_X
from fullcar.layouts.signals import G_Y
from fullcar.layouts.signals import G_YAW
from fullcar.layouts.signals import G_YAW_RATE
from fullcar.layouts.signals import N_SIG
from fullcar.tires import resolve_tire

TIRE = resolve_tire("combined")


def _case(drv, car, u=25.0, vy=0.3, r=0.05):
    """(kernel steer, block, row, steered point's station, reference point) for ``drv`` on
    ``car`` at a fixed state."""
    tab = drv.path.table().ravel()
    blk = drv.params(car, TIRE)
    blk[LC.CD_PATH_AT] = 0
    cp = np.concatenate([tab, blk])
    base = cp.size - LC.N_CD
    row = np.zeros(N_SIG)
    row[G_X], row[G_Y], row[G_YAW], row[G_U], row[G_V], row[G_YAW_RATE] = 3.0, 0.4, 0.02, u, vy, r
    n = drv.path.x.size
    kc, fc = closest(cp, 0, n, row[G_X], row[G_Y], 0)
    got = macadam_steer(cp, base, 0, n, row, kc, point_at(cp, 0, n, kc, fc)[2])
    xr = blk[LC.CD_XREF]
    if not math.isfinite(xr):
        xr = drv.neutral_point(car, u, TIRE)
    c, s = math.cos(row[G_YAW]), math.sin(row[G_YAW])
    kq, fq = closest(cp, 0, n, row[G_X] + xr * c, row[G_Y] + xr * s, kc)
    return got, blk, row, point_at(cp, 0, n, kq, fq)[2], xr


def _targets(path, row, s0, u, etas):
    c, s = math.cos(row[G_YAW]), math.sin(row[G_YAW])
    qx = np.interp(s0 + u * etas, path.s, path.x)
    qy = np.interp(s0 + u * etas, path.s, path.y)
    return -s * (qx - row[G_X]) + c * (qy - row[G_Y])


def _matrices(b, u):
    m, iz, lf, lr, cf, cr = (b[LC.CD_MASS], b[LC.CD_IZ], b[LC.CD_LF], b[LC.CD_LR],
                             b[LC.CD_CF], b[LC.CD_CR])
    A = np.array([[0, u, 1, 0], [0, 0, 0, 1],
                  [0, 0, -(cf + cr) / (m * u), (lr * cr - lf * cf) / (m * u) - u],
                  [0, 0, (lr * cr - lf * cf) / (iz * u), -(lf**2 * cf + lr**2 * cr) / (iz * u)]])
    return A, np.array([0, 0, cf / m, lf * cf / iz])


@pytest.mark.parametrize("reference", [0.0, 1.3, "neutral"])
def test_ramp_law_is_the_two_unknown_least_squares(reference):
    """Steer ramp d0 + d1 t / T, linear model: the kernel's d0 equals the least squares over
    (d0, d1) of the steered point's lateral error, its responses from expm of the single-track
    model augmented with the ramp (states z, tau, 1), to 2e-5 (the kernel's RK4 error, 1e-7 in
    the responses, grows through the two-unknown solve; a ramp held constant over each RK4
    step is 3e-3 off)."""
    car = fullcar.vehicle("oversteer")
    x = np.arange(-10.0, 150.0, 0.25)
    path = Path(x, 2.0 * np.sin(x / 15.0))
    T, N, u = 0.9, 6, 25.0
    drv = PreviewDriver(path=path, preview=T, points=N, steer_profile="ramp",
                        reference_point=reference)
    got, b, row, s0, xr = _case(drv, car, u=u)
    A, B = _matrices(b, u)
    big = np.zeros((6, 6))  # z (4), tau, one: z' = A z + B (d0 one + d1 tau / T)
    big[:4, :4] = A
    etas = T * np.arange(1, N + 1) / N
    cols, free = [], []
    for d0, d1, z0 in ((1.0, 0.0, np.zeros(4)), (0.0, 1.0, np.zeros(4)),
                       (0.0, 0.0, np.array([0, 0, row[G_V], row[G_YAW_RATE]]))):
        big[:4, 4], big[:4, 5], big[4, 5] = B * d1 / T, B * d0, 1.0
        out = []
        for eta in etas:
            z = scipy.linalg.expm(big * eta) @ np.concatenate([z0, [0.0, 1.0]])
            out.append(z[0] + xr * z[1])
        (free if d0 == d1 == 0 else cols).append(np.array(out))
    J = np.column_stack(cols)
    want = np.linalg.lstsq(J, _targets(path, row, s0, u, etas) - free[0], rcond=None)[0]
    assert got == pytest.approx(want[0], rel=2e-5)
    assert abs(want[1]) > 1e-3  # the ramp is used: the check has teeth


@pytest.mark.parametrize("amplitude, length", [(1.0, 8.0), (3.0, 4.0)])
def test_saturating_law_minimises_the_nonlinear_least_squares(amplitude, length):
    """Saturating axle forces (F = Fmax tanh(c alpha / Fmax)), a lane change that asks for
    more than the linear range (the optimum inside the peak) or than the tires give (at it):
    the kernel's Gauss-Newton steer has a cost within 2 % of the
    optimum that scipy's least_squares finds on the same model integrated by solve_ivp
    (DOP853) with d0 within the front tire's peak slip, equals its d0 to 5 %, and differs from
    the linear law's."""
    car = fullcar.vehicle("sedan")
    x = np.arange(-10.0, 150.0, 0.25)
    path = Path(x, amplitude * np.tanh((x - 12.0) / length) + amplitude)
    u, T, N = 22.0, 0.6, 10
    kw = dict(path=path, preview=T, points=N, steer_profile="ramp")
    got, b, row, s0, xr = _case(PreviewDriver(model="saturating", **kw), car, u=u, vy=0.0,
                                r=0.0)
    lin = _case(PreviewDriver(**kw), car, u=u, vy=0.0, r=0.0)[0]
    m, iz, lf, lr, cf, cr, ff, fr = (b[k] for k in (LC.CD_MASS, LC.CD_IZ, LC.CD_LF, LC.CD_LR,
                                                    LC.CD_CF, LC.CD_CR, LC.CD_FMAX_F,
                                                    LC.CD_FMAX_R))
    etas = T * np.arange(1, N + 1) / N
    f = _targets(path, row, s0, u, etas)

    def predict(d):
        def rhs(t, z):
            _, psi, vy, r = z
            delta = d[0] + d[1] * t / T
            fyf = ff * math.tanh(cf * (delta - (vy + lf * r) / u) / ff)
            fyr = fr * math.tanh(cr * (-(vy - lr * r) / u) / fr)
            return [vy + u * psi, r, (fyf + fyr) / m - u * r, (lf * fyf - lr * fyr) / iz]
        sol = scipy.integrate.solve_ivp(rhs, (0, T), [0, 0, 0, 0], method="DOP853",
                                        t_eval=etas, rtol=1e-10, atol=1e-12)
        return sol.y[0] + xr * sol.y[1]

    kin, peak = 0.0, b[LC.CD_PEAK_SLIP]  # straight-running start: the box is +- the peak
    best = scipy.optimize.least_squares(lambda d: predict(d) - f, [lin * 0.5, 0.0],
                                        bounds=([kin - peak, -np.inf], [kin + peak, np.inf]))
    # the kernel's d1 is not returned: take the best d1 for its d0
    ours = scipy.optimize.minimize_scalar(lambda d1: np.sum((predict([got, d1]) - f) ** 2),
                                          bounds=(-1, 1), method="bounded")
    assert ours.fun <= 1.02 * 2 * best.cost + 1e-9
    assert kin - peak <= got <= kin + peak
    assert got == pytest.approx(best.x[0], rel=0.05)
    assert abs(got - lin) > 0.05 * abs(lin)  # saturation changes the answer


@pytest.mark.parametrize("speed", [8.0, 16.0, 20.0, 25.0])
def test_neutral_point_has_no_steady_state_sideslip(speed):
    """In the linear single-track model's steady state for a fixed steer, the body point at
    the neutral point moves along the body (v + x r = 0); it is the rear axle when the speed
    would put it behind, the front axle when ahead."""
    car = fullcar.vehicle("sedan")
    drv = PreviewDriver(path=Path.line(100.0))
    b = drv.params(car, TIRE)
    xp = drv.neutral_point(car, speed, TIRE)
    A, B = _matrices(b, speed)
    vy, r = np.linalg.solve(A[2:, 2:], -B[2:] * 0.02)
    if -b[LC.CD_LR] < xp < b[LC.CD_LF]:
        assert vy + xp * r == pytest.approx(0.0, abs=1e-9 * abs(speed * r))
    assert -b[LC.CD_LR] <= xp <= b[LC.CD_LF]
    assert drv.neutral_point(car, 1.0, TIRE) == pytest.approx(-b[LC.CD_LR], abs=0.01)
    assert drv.neutral_point(car, 200.0, TIRE) == pytest.approx(b[LC.CD_LF])


def test_peak_slip_is_the_tire_curve_maximum_and_the_limit_holds_in_a_run():
    """'peak': the front tire's pure lateral force at the static load is largest there (0.05
    deg either side gives less); a linear tire has none. In a run whose path asks for more
    (the sedan into a 20 m circle at 60 km/h), the steer never demands more front slip than a
    limit of 4 deg (from the logged v, r, u: delta - atan((v + lf r) / u)), and without the
    limit it does."""
    car = fullcar.vehicle("sedan")
    fmax_f, fmax_r, peak = tire_saturation(car, TIRE)
    fz = car.static_wheel_loads[0]
    fy = lambda a: abs(float(TIRE[2].fy_pure(fz, a)))  # noqa: E731
    step = math.radians(0.05)
    assert fy(peak) >= fy(peak - step) and fy(peak) >= fy(peak + step)
    assert fmax_f == pytest.approx(2 * TIRE[2].peak_y(fz))
    assert fmax_r > 0 and math.radians(5) < peak < math.radians(15)
    assert tire_saturation(car, resolve_tire("linear")) == (0.0, 0.0, 0.0)
    path = Path.circle(20.0, laps=0.5)
    for limit, within in ((4.0, True), (None, False)):
        drv = PreviewDriver(path=path, preview=0.4, front_slip_limit=limit)
        res = fullcar.simulate(car, M.straight(speed_kph=60, duration=2.0), control=drv,
                               tire="combined")
        lf = drv.params(car, TIRE)[LC.CD_LF]
        # a row logs the state of a sample and the steer the driver set from it
        demand = res["steer"] - np.arctan2(res["v"] + lf * res["yaw_rate"], res["u"])
        assert (np.degrees(np.abs(demand)).max() <= 4.0 + 1e-6) == within


def test_bad_options_are_refused_naming_the_field():
    path = Path.line(100.0)
    for kw, msg in ((dict(steer_profile="cubic"), "steer_profile = 'cubic'; valid: constant, "
                     "ramp"),
                    (dict(model="magic"), "model = 'magic'; valid: linear, saturating"),
                    (dict(reference_point=12.0), "reference_point"),
                    (dict(reference_point="front"), "reference_point"),
                    (dict(front_slip_limit=0.0), "front_slip_limit"),
                    (dict(front_slip_limit="max"), "front_slip_limit")):
        with pytest.raises(InputError, match=msg):
            PreviewDriver(path=path, **kw)
    d = PreviewDriver(path=path, steer_profile="ramp", model="saturating",
                      reference_point="neutral", front_slip_limit="peak")
    assert d.describe() == ("macadam(line) [steer ramp, saturating model, neutral point "
                            "steered, front slip limit peak]")
    assert PreviewDriver(path=path).describe() == "macadam(line)"
