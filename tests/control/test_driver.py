"""Path-following drivers and their speed control (docs/drivers.md) against independent
references: the bicycle model's steady-state steer on a circle, the MacAdam preview law
evaluated with matrix exponentials, dense path geometry, rolling-resistance deceleration."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

import fullcar
from fullcar import maneuvers as M
from fullcar.control import Path
from fullcar.control import PointFollower
from fullcar.control import PreviewDriver
from fullcar.control import SpeedControl
from fullcar.control.driver_kernels import at_station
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


def _packed(driver, car, tire=None):
    """The controller vector the simulation builds for a driver alone: path table, block."""
    tab = driver.path.table().ravel()
    blk = driver.params(car, tire)
    blk[LC.CD_PATH_AT] = 0
    return np.concatenate([tab, blk]), 0


def test_path_projection_matches_a_dense_search():
    """closest / point_at / at_station against a brute-force projection on a curved path."""
    th = np.linspace(0, 1.5 * math.pi, 400)
    path = Path(30 * np.sin(th), 30 * (1 - np.cos(th)))
    cp, at = _packed(PointFollower(path=path), fullcar.vehicle("neutral"))
    n = path.x.size
    rng = np.random.default_rng(1)
    k = 0
    for s_true in np.sort(rng.uniform(0, path.s[-1] * 0.99, 50)):
        i = int(np.searchsorted(path.s, s_true)) - 1
        f = (s_true - path.s[i]) / (path.s[i + 1] - path.s[i])
        qx = path.x[i] + f * (path.x[i + 1] - path.x[i])
        qy = path.y[i] + f * (path.y[i + 1] - path.y[i])
        x, y, k2 = at_station(cp, at, n, s_true, k)
        assert (x, y) == pytest.approx((qx, qy), abs=1e-9)
        # a point 0.7 m off the path along the segment's normal projects back onto (qx, qy)
        tx, ty = path.x[i + 1] - path.x[i], path.y[i + 1] - path.y[i]
        nrm = math.hypot(tx, ty)
        px, py = qx - 0.7 * ty / nrm, qy + 0.7 * tx / nrm
        kc, fc = closest(cp, at, n, px, py, k)
        assert point_at(cp, at, n, kc, fc)[:2] == pytest.approx((qx, qy), abs=1e-6)
        assert path.lateral_error(px, py)[0] == pytest.approx(0.7, abs=1e-6)
        k = k2


def test_macadam_law_equals_the_matrix_exponential_evaluation():
    """The kernel's preview steer (RK4 predictions) against the same least-squares law with
    the free and forced responses of the linear single-track model from scipy's expm."""
    car = fullcar.vehicle("oversteer")
    x = np.arange(-10.0, 150.0, 0.25)
    path = Path(x, 2.0 * np.sin(x / 15.0))
    drv = PreviewDriver(path=path, preview=0.9, points=6)
    cp, at = _packed(drv, car)
    b = cp[cp.size - LC.N_CD:]
    u, vy, r = 25.0, 0.3, 0.05
    row = np.zeros(N_SIG)
    row[G_X], row[G_Y], row[G_YAW], row[G_U], row[G_V], row[G_YAW_RATE] = 3.0, 0.4, 0.02, u, vy, r
    kc, fc = closest(cp, at, path.x.size, row[G_X], row[G_Y], 0)
    s_car = point_at(cp, at, path.x.size, kc, fc)[2]
    got = macadam_steer(cp, cp.size - LC.N_CD, at, path.x.size, row, kc, s_car)

    m, iz, lf, lr = (b[LC.CD_MASS], b[LC.CD_IZ], b[LC.CD_LF], b[LC.CD_LR])
    cf, cr = b[LC.CD_CF], b[LC.CD_CR]
    A = np.array([[0, u, 1, 0], [0, 0, 0, 1],
                  [0, 0, -(cf + cr) / (m * u), (lr * cr - lf * cf) / (m * u) - u],
                  [0, 0, (lr * cr - lf * cf) / (iz * u), -(lf**2 * cf + lr**2 * cr) / (iz * u)]])
    B = np.array([0, 0, cf / m, lf * cf / iz])
    M8 = np.zeros((5, 5))
    M8[:4, :4], M8[:4, 4] = A, B
    z0 = np.array([0, 0, vy, r])
    num = den = 0.0
    c, s = math.cos(row[G_YAW]), math.sin(row[G_YAW])
    for i in range(1, 7):
        eta = 0.9 * i / 6
        E = scipy.linalg.expm(M8 * eta)
        free, forced = (E[:4, :4] @ z0)[0], E[0, 4]
        st = s_car + u * eta
        qx, qy = np.interp(st, path.s, path.x), np.interp(st, path.s, path.y)
        f = -s * (qx - row[G_X]) + c * (qy - row[G_Y])
        num += forced * (f - free)
        den += forced**2
    assert got == pytest.approx(num / den, rel=1e-6)


@pytest.mark.parametrize("direction", ["left", "right"])
def test_preview_driver_on_a_circle_settles_on_the_bicycle_model_steer(direction):
    """Fixed linear tires, 60 km/h on R = 100 m: the driver's steady steer is the bicycle
    model's L / R + K a_y (a_y = v^2 / R) within 1 %, the car within 5 cm of the circle."""
    car = fullcar.vehicle("oversteer")
    v, R = 60 / 3.6, 100.0
    path = Path.circle(R, direction=direction, laps=1.0)
    drv = PreviewDriver(path=path, speed=SpeedControl())
    r = fullcar.simulate(car, M.straight(speed_kph=60, duration=25.0), control=drv,
                         tire="linear-fixed")
    assert not r.events
    tail = r.time > 20.0
    sign = 1 if direction == "left" else -1
    expect = sign * (car.wheelbase / R + car.understeer_gradient * v**2 / R)
    assert np.mean(r["steer"][tail]) == pytest.approx(expect, rel=0.01)
    assert np.abs(path.lateral_error(r["x"][tail][::50], r["y"][tail][::50])).max() < 0.05
    assert np.abs(r["u"][tail] - v).max() < 0.01


@pytest.mark.parametrize("make", [PointFollower, PreviewDriver])
def test_both_drivers_converge_to_an_offset_line(make):
    """From 0.5 m beside a straight path, both laws bring the car onto it (< 1 cm at 10 s) with
    no overshoot beyond 20 % of the offset."""
    path = Path(np.array([0.0, 400.0]), np.array([0.5, 0.5]))
    r = fullcar.simulate(fullcar.vehicle("neutral"), M.straight(speed_kph=60, duration=10.0),
                         control=make(path=path, speed=SpeedControl()))
    assert abs(r["y"][-1] - 0.5) < 0.01
    assert r["y"].max() < 0.5 + 0.1


def test_speed_control_holds_ramps_and_releases():
    """Rolling resistance 0.015: the PI holds 72 km/h (integral action), follows a 0.5 m/s^2
    ramp, and after the release station the car coasts at the rolling-resistance deceleration
    crr g m_T / (m_T + 4 J_w / r_o^2) (no driver torque)."""
    car = dataclasses.replace(fullcar.vehicle("neutral"), rolling_resistance=0.015)
    line = Path.line(1000.0)
    man = M.straight(speed_kph=72, duration=20.0)
    r = fullcar.simulate(car, man, control=PointFollower(path=line, speed=SpeedControl()))
    # a proportional law alone would leave 4 crr Fz r_o / kp = 0.04 m/s
    assert abs(r["u"][-1] - 20.0) < 0.002
    assert fullcar.simulate(car, man).metrics["final_u"] < 17.5  # what it holds against
    ramp = PointFollower(path=line, speed=SpeedControl(accel=0.5))
    r = fullcar.simulate(car, man, control=ramp)
    late = r.time > 5
    assert np.abs(r["u"][late] - (20.0 + 0.5 * r.time[late])).max() < 0.05
    rel = PointFollower(path=line, speed=SpeedControl(release_station=100.0))
    r = fullcar.simulate(car, man, control=rel)
    after = r["x"] > 110.0
    assert r["torque_fl"][after].max() < 0.0  # only the rolling resistance at the hubs
    decel = -np.polyfit(r.time[after], r["u"][after], 1)[0]
    m = car.total_mass
    m_eff = m + 4 * car.wheel_inertia / car.tire_radius**2  # the wheels' spin inertia
    assert decel == pytest.approx(0.015 * car.gravity * m / m_eff, rel=0.01)


def test_steering_limits_hold():
    """A 2 m step in the path: the steering-wheel rate stays at or under the robot's 200 deg/s
    and the angle under 40 deg (converted with the steering ratio)."""
    car = fullcar.vehicle("neutral")
    x = np.array([0.0, 30.0, 30.25, 300.0])
    path = Path(x, np.array([0.0, 0.0, 2.0, 2.0]))
    drv = PreviewDriver(path=path, max_swa_deg=40.0, max_swa_rate_deg_s=200.0)
    r = fullcar.simulate(car, M.straight(speed_kph=50, duration=6.0), control=drv)
    swa = np.degrees(r["steer"]) * car.steering_ratio
    assert np.abs(swa).max() <= 40.0 + 1e-9
    assert np.abs(np.diff(swa)).max() / 0.005 <= 200.0 + 1e-6
    assert np.abs(swa).max() > 39.0  # the limit was reached: the check has teeth


def test_driver_runs_beside_the_esc_and_bad_input_is_refused():
    car = fullcar.vehicle("neutral")
    path = Path.line(200.0)
    drv = PreviewDriver(path=path, speed=SpeedControl())
    r = fullcar.simulate(car, M.straight(speed_kph=80, duration=2.0), control=[drv, "esc"])
    assert r.meta["control"].startswith("macadam(line)+esc (")
    with pytest.raises(InputError, match="horizontal plant"):
        fullcar.simulate(car, M.straight(speed_kph=80, duration=1.0), control=drv,
                         model="7dof-v")
    with pytest.raises(InputError, match="only one driver"):
        fullcar.simulate(car, M.straight(speed_kph=80, duration=1.0), control=[drv, drv])
    with pytest.raises(InputError, match="points 1 and 2 coincide"):
        Path([0, 1, 1, 2], [0, 0, 0, 0])
    with pytest.raises(InputError, match="preview"):
        PreviewDriver(path=path, preview=0.0)
    with pytest.raises(InputError, match="speed_kph"):
        SpeedControl(speed_kph=-5)
    with pytest.raises(InputError, match="lookahead"):
        PointFollower(path=path, lookahead=0)


def test_the_step_after_a_driver_sample_uses_the_new_steer():
    """At a sample the driver moves the steer; the loop must then evaluate the tires afresh
    for the step's first stage (not reuse those of the old steer). One integration step
    rebuilt here from the logged state, steer and torque commands, with a fresh first-stage
    evaluation, lands on the next logged state bit for bit, at every sample."""
    from fullcar.layouts import control as LCo
    from fullcar.layouts import plant as LP
    from fullcar.models.dispatch import rhs
    from fullcar.params.packed import pack_vehicle
    from fullcar.sim.expstep import exp_rk4_step
    from fullcar.sim.expstep import make_work
    from fullcar.sim.inputs import Table
    from fullcar.sim.inputs import stage_inputs
    from fullcar.sim.loop import pad_maneuvers
    from fullcar.tires.kernels import TIRE_COMBINED
    from fullcar.tires.models import Pacejka89

    car = fullcar.vehicle("neutral")
    path = Path(np.array([0.0, 400.0]), np.array([0.5, 0.5]))
    man = M.straight(speed_kph=60, duration=1.0)
    r = fullcar.simulate(car, man, tire="combined", substeps=1,
                         control=PreviewDriver(path=path, speed=SpeedControl()))
    steer = r["steer"]
    assert np.ptp(np.diff(steer[1:40])) > 1e-5  # the driver moves the steer every sample
    p = pack_vehicle(car, 2.0)
    tc = Pacejka89().coefficients
    tt, tab = pad_maneuvers([man])
    lin = np.zeros((1, 1))
    dt = float(r.time[1] - r.time[0])
    for k in range(1, 40):
        cout = np.zeros(LCo.N_COUT)
        cout[LCo.O_STEER] = steer[k]  # the straight maneuver steers 0
        for i, c in enumerate(("fl", "fr", "rl", "rr")):
            cout[LCo.O_DRIVE + i] = r[f"torque_{c}"][k]  # applied = commanded here (no c_rr)
        wk = make_work(27)
        x = np.ascontiguousarray(r.states[k]).copy()
        stage_inputs(k * dt, tt[0], tab[0], 0, cout, wk.s)
        rhs(LP.MODEL_14, x, wk.s, p, TIRE_COMBINED, tc, lin, wk.k[0], wk.aux, reuse=False,
            full=True)
        exp_rk4_step(LP.MODEL_14, TIRE_COMBINED, x, k * dt, dt, Table(tt[0], tab[0]), cout, p,
                     tc, lin, wk)
        assert np.array_equal(x, r.states[k + 1]), k
