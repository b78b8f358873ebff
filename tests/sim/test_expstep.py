"""Compiled loop internals: the exponential wheel-spin integrator and the reuse of tire forces."""

from decimal import Decimal
from decimal import getcontext

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.layouts import plant as L
from fullcar.layouts.run import N_SPIN
from fullcar.layouts.run import SC_LAM
from fullcar.models.dispatch import MODEL_7H
from fullcar.models.dispatch import MODEL_14
from fullcar.models.dispatch import rhs
from fullcar.models.dispatch import spin_modes
from fullcar.models.equilibrium import initial_state
from fullcar.params.packed import pack_vehicle
from fullcar.sim.expstep import phis
from fullcar.tires import Pacejka89
from fullcar.tires.kernels import TIRE_COMBINED


def _phis_exact(z: float):
    """phi_1..3 and exp at z in 60-digit decimal arithmetic."""
    getcontext().prec = 60
    d = Decimal(z)
    if d == 0:
        return 1.0, 0.5, 1.0 / 6.0, 1.0
    e = d.exp()
    p1 = (e - 1) / d
    p2 = (e - 1 - d) / d**2
    p3 = (e - 1 - d - d**2 / 2) / d**3
    return float(p1), float(p2), float(p3), float(e)


@pytest.mark.parametrize("z", [-60.0, -7.5, -1.0, -0.999, -0.3, -1e-4, -1e-12, 0.0, 1e-6,
                               0.5, 1.0, 2.0])
def test_phi_functions_to_rounding(z):
    got = phis(z)
    want = _phis_exact(z)
    np.testing.assert_allclose(got, want, rtol=2e-15, atol=0)


def _braking(torque, speed_kph, steer_deg=0.0):
    t = np.array([0.0, 0.2, 0.3, 2.5])
    tq = np.zeros((4, 4))
    tq[2:] = torque
    return M.from_table(t, np.array([0.0, 0.0, steer_deg, steer_deg]), torque_nm=tq,
                        speed_kph=speed_kph)


@pytest.mark.parametrize(("torque", "speed_kph", "steer_deg"),
                         [(-150.0, 10.0, 0.0), (-800.0, 10.0, 0.0), (-1500.0, 30.0, 0.0),
                          (-2500.0, 40.0, 3.0), (1200.0, 0.0, 0.0)])
def test_stiff_wheel_spin_in_one_step(neutral, torque, speed_kph, steer_deg):
    """At 10 km/h under braking the wheel-spin rate is C r^2 / (J u) ~ 2,500 1/s: a 5 ms step
    has h lambda ~ 13, far outside classic RK4's region (2.79). One exponential step per sample
    stays within 0.05 % of RK45 (rtol 1e-9) in speed and 0.2 % of the peak braking force, also
    when the wheel locks (-1,500 N m rear at 30 km/h, -2,500 N m in a turn at 40 km/h) or spins
    up from rest (+1,200 N m)."""
    c = Pacejka89().slip_stiffness(float(neutral.static_wheel_loads.max()))
    lam = c * neutral.tire_radius**2 / (neutral.wheel_inertia * 10 / 3.6)
    assert lam * 0.005 > 4 * 2.79
    man = _braking(torque, speed_kph, steer_deg)
    # +1,200 N m from rest spins the wheel past the default 100 m/s over-speed limit in 0.7 s;
    # this test is about the integration step, so the limit is raised
    lim = fullcar.Limits(wheel_speed=1000.0)
    one = fullcar.simulate(neutral, man, tire="combined", substeps=1, limits=lim)
    ref = fullcar.simulate(neutral, man, tire="combined", method="RK45")
    assert one.ok and np.all(np.isfinite(one.states))
    scale = max(speed_kph / 3.6, 1.0)
    assert np.abs(one["u"] - ref["u"]).max() < 5e-4 * scale
    fx = ref["fx_rl"]
    assert np.abs(one["fx_rl"] - fx).max() < 2e-3 * np.abs(fx).max()


@pytest.mark.parametrize("tire", ["linear", "pacejka", "combined"])
@pytest.mark.parametrize("omega_factor", [0.3, 0.97, 1.0, 1.04, 1.6])
def test_spin_stiffness_is_the_local_derivative(neutral, tire, omega_factor):
    """lambda of the exponential step equals -d(omega')/d(omega) of the right-hand side (central
    difference), from locked-ish to spinning wheels and with brake torque applied."""
    from fullcar.tires import TIRE_MODELS

    code = TIRE_MODELS[tire]
    p = pack_vehicle(neutral, 2.0)
    tc = Pacejka89().coefficients
    x = initial_state("14dof", p, code, tc, speed=15.0, lateral_velocity=0.3, yaw_rate=0.1)
    x[L.OMEGA : L.OMEGA + 4] *= omega_factor
    s = np.zeros(L.N_STAGE)
    s[L.S_STEER] = 0.02
    s[L.S_MU : L.S_MU + 4] = 1.0
    s[L.S_TORQUE : L.S_TORQUE + 4] = -300.0
    lin = np.zeros((1, 1))
    aux = np.zeros(L.N_AUX)
    dx = np.empty(x.size)
    rhs(MODEL_14, x, s, p, code, tc, lin, dx, aux, False, True)
    sc = np.zeros((4, N_SPIN))
    spin_modes(MODEL_14, x, s, p, aux, sc)
    lam = sc[:, SC_LAM]
    for i in range(4):
        j = L.OMEGA + i
        e = 1e-5 * max(abs(x[j]), 1.0)
        d = []
        for sign in (1.0, -1.0):
            y = x.copy()
            y[j] += sign * e
            dy = np.empty(x.size)
            rhs(MODEL_14, y, s, p, code, tc, lin, dy, np.zeros(L.N_AUX))
            d.append(dy[j])
        fd = -(d[0] - d[1]) / (2 * e)
        assert lam[i] == pytest.approx(fd, rel=1e-5, abs=1e-3), (i, lam[i], fd)


def test_exponential_step_keeps_equilibria(neutral):
    """An equilibrium of the right-hand side is one of the step (ETDRK4 is exact for a constant
    nonlinear part): a car at rest stays at rest to rounding with one 10 ms step per sample,
    where h lambda of the wheel spin is about 40."""
    r = fullcar.simulate(neutral, M.straight(speed_kph=0, duration=2.0), dt=0.01, substeps=1,
                         tire="combined")
    assert np.abs(r.states - r.states[0]).max() < 1e-12


@pytest.mark.parametrize("speed_kph", [0.0, 20.0, 80.0])
def test_automatic_schedule_is_one_step(neutral, speed_kph):
    """With the wheel spins integrated exponentially, 5 ms samples need one RK4 step at any
    speed: the automatic schedule equals substeps=1 bit for bit."""
    man = M.step_steer(speed_kph=speed_kph, steer_deg=2, duration=1.0)
    a = fullcar.simulate(neutral, man, tire="combined")
    b = fullcar.simulate(neutral, man, tire="combined", substeps=1)
    assert np.array_equal(a.states, b.states)


@pytest.mark.parametrize("model,active", [("14dof", True), ("14dof", False), ("7dof-h", False)])
def test_reused_tire_forces_equal_a_fresh_evaluation(neutral, model, active):
    """After a controller changes the commands, the loop re-evaluates the right-hand side with
    the stored tire forces (reuse=True, dx and aux holding the previous call's outputs, as in
    the loop); that must equal a fresh evaluation bit for bit, with new active forces (the whole
    body again) or with new torques only (only the wheels are updated), and so must an
    inner-stage evaluation that skips the logged-only outputs."""
    code = MODEL_14 if model == "14dof" else MODEL_7H
    p = pack_vehicle(neutral, 2.0)
    tc = Pacejka89().coefficients
    x = initial_state(model, p, TIRE_COMBINED, tc, speed=20.0, lateral_velocity=0.4,
                      yaw_rate=0.2)
    omega = L.OMEGA if model == "14dof" else L.H_OMEGA
    x[omega : omega + 4] *= np.array([1.02, 0.97, 1.05, 0.9])
    if model == "14dof":  # off the static deflections, so loaded and static radii differ
        x[L.XT : L.XT + 4] *= np.array([1.1, 0.9, 1.05, 0.95])
    s = np.zeros(L.N_STAGE)
    s[L.S_STEER] = 0.03
    s[L.S_MU : L.S_MU + 4] = 1.0
    lin = np.zeros((1, 1))
    dx0 = np.empty(x.size)
    aux = np.zeros(L.N_AUX)
    rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx0, aux, False, True)
    s[L.S_TORQUE : L.S_TORQUE + 4] = [0.0, 0.0, -400.0, 250.0]
    if active:
        s[L.S_FACT : L.S_FACT + 4] = [800.0, -800.0, 300.0, -300.0]
    dx_reuse = dx0.copy()
    rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx_reuse, aux, True, True)
    dx_fresh = np.empty(x.size)
    aux2 = np.zeros(L.N_AUX)
    rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx_fresh, aux2, False, True)
    assert np.array_equal(dx_reuse, dx_fresh)
    assert np.array_equal(aux, aux2)
    assert not np.array_equal(dx0, dx_fresh)
    # an inner-stage evaluation (full=False) skips outputs only, never dynamics
    dx_stage = np.empty(x.size)
    rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx_stage, np.zeros(L.N_AUX))
    assert np.array_equal(dx_stage, dx_fresh)
