"""Compiled loop internals: the exponential wheel-spin integrator and the reuse of tire forces."""

from decimal import Decimal, getcontext

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.models import layout as L
from fullcar.models.equilibrium import initial_state
from fullcar.sim import kernel as KN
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
    got = KN._phis(z)
    want = _phis_exact(z)
    np.testing.assert_allclose(got, want, rtol=2e-15, atol=0)


def test_stiff_wheel_spin_is_stable_in_one_step(neutral):
    """At 10 km/h under braking the wheel-spin rate is C r^2 / (J u) ~ 2,500 1/s: a 5 ms step
    has h lambda ~ 13, far outside classic RK4's region (2.79). The exponential step stays
    stable there (within 3 % of the speed); the automatic schedule, which bounds h lambda to 10
    for accuracy, agrees with RK45 to 0.2 %."""
    c = Pacejka89().slip_stiffness(float(neutral.static_wheel_loads.max()))
    lam = c * neutral.tire_radius**2 / (neutral.wheel_inertia * 10 / 3.6)
    assert lam * 0.005 > 4 * 2.79
    t = np.array([0.0, 0.2, 0.3, 2.0])
    tq = np.zeros((4, 4))
    tq[2:] = -150.0
    man = M.from_table(t, np.zeros(4), torque_nm=tq, speed_kph=10)
    u0 = 10 / 3.6
    one = fullcar.simulate(neutral, man, tire="combined", substeps=1)
    auto = fullcar.simulate(neutral, man, tire="combined")
    ref = fullcar.simulate(neutral, man, tire="combined", method="RK45")
    assert one.ok and np.all(np.isfinite(one.states))
    assert np.abs(one["u"] - ref["u"]).max() < 0.03 * u0
    assert np.abs(auto["u"] - ref["u"]).max() < 2e-3 * u0
    for c_ in ("fl", "rl"):
        w = ref[f"omega_{c_}"]
        assert np.abs(auto[f"omega_{c_}"] - w).max() < 2e-3 * np.abs(w).max()
        fx = ref[f"fx_{c_}"]
        assert np.abs(auto[f"fx_{c_}"] - fx).max() < 0.02 * np.abs(fx).max()


def test_exponential_step_keeps_equilibria(neutral):
    """An equilibrium of the right-hand side is one of the step (ETDRK4 is exact for a constant
    nonlinear part): a car at rest stays at rest to rounding with one 10 ms step per sample,
    where h lambda of the wheel spin is about 40."""
    r = fullcar.simulate(neutral, M.straight(speed_kph=0, duration=2.0), dt=0.01, substeps=1,
                         tire="combined")
    assert np.abs(r.states - r.states[0]).max() < 1e-12


def test_automatic_schedule_is_one_step_at_speed(neutral):
    """With the wheel spin integrated exponentially, 5 ms samples need one RK4 step above
    walking pace: the automatic schedule then equals substeps=1 bit for bit."""
    man = M.step_steer(speed_kph=80, steer_deg=2, duration=1.0)
    a = fullcar.simulate(neutral, man, tire="combined")
    b = fullcar.simulate(neutral, man, tire="combined", substeps=1)
    assert np.array_equal(a.states, b.states)


@pytest.mark.parametrize("model", ["14dof", "7dof-h"])
def test_reused_tire_forces_equal_a_fresh_evaluation(neutral, model):
    """After a controller changes the commands, the loop re-evaluates the right-hand side with
    the stored tire forces (reuse=True); that must equal a full evaluation bit for bit."""
    code = KN.MODEL_14 if model == "14dof" else KN.MODEL_7H
    p = L.pack_vehicle(neutral, 2.0)
    tc = Pacejka89().coefficients
    x = initial_state(model, p, TIRE_COMBINED, tc, speed=20.0, lateral_velocity=0.4,
                      yaw_rate=0.2)
    omega = L.OMEGA if model == "14dof" else L.H_OMEGA
    x[omega : omega + 4] *= np.array([1.02, 0.97, 1.05, 0.9])
    s = np.zeros(L.N_STAGE)
    s[L.S_STEER] = 0.03
    s[L.S_MU : L.S_MU + 4] = 1.0
    lin = np.zeros((1, 1))
    dx0 = np.empty(x.size)
    aux = np.zeros(L.N_AUX)
    KN._rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx0, aux)
    s[L.S_TORQUE : L.S_TORQUE + 4] = [0.0, 0.0, -400.0, 250.0]
    s[L.S_FACT : L.S_FACT + 4] = [800.0, -800.0, 300.0, -300.0]
    dx_reuse = np.empty(x.size)
    KN._rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx_reuse, aux, True)
    dx_fresh = np.empty(x.size)
    aux2 = np.zeros(L.N_AUX)
    KN._rhs(code, x, s, p, TIRE_COMBINED, tc, lin, dx_fresh, aux2)
    assert np.array_equal(dx_reuse, dx_fresh)
    assert np.array_equal(aux, aux2)
    assert not np.array_equal(dx0, dx_fresh)
