"""The ESC against independent computations: its design model of the sliding surface's rate
against the plant's right-hand side, its law against that model, the reaching rate, and its
wheel-slip control on the combined-slip tire."""

import math

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.control import ESC
from fullcar.control.esc_kernels import ESC_VARIABLE
from fullcar.control.esc_kernels import esc_step
from fullcar.control.esc_kernels import esc_surface_rate
from fullcar.control.esc_kernels import slip_control
from fullcar.layouts import control as LC
from fullcar.layouts import plant as L
from fullcar.layouts import signals as S
from fullcar.models.dispatch import MODEL_7H
from fullcar.models.dispatch import rhs_eval
from fullcar.params.packed import pack_vehicle
from fullcar.tires import TIRE_COMBINED
from fullcar.tires import TIRE_PACEJKA
from fullcar.tires import Pacejka89


def _random_state(rng, car):
    x = np.zeros(L.N_STATE_7H)
    u = rng.uniform(8.0, 35.0)
    x[L.H_U], x[L.H_V], x[L.H_YAW_RATE] = u, rng.uniform(-2.0, 2.0), rng.uniform(-0.6, 0.6)
    radius = car.tire_radius - car.static_tire_deflection
    x[L.H_OMEGA : L.H_OMEGA + 4] = u / radius * (1.0 + rng.uniform(-0.08, 0.05, 4))
    s = np.zeros(L.N_STAGE)
    s[L.S_STEER] = rng.uniform(-0.08, 0.08)
    s[L.S_MU : L.S_MU + 4] = 1.0
    return x, s


@pytest.mark.parametrize("tire", [TIRE_PACEJKA, TIRE_COMBINED])
def test_design_model_of_the_surface_rate_equals_the_plant(oversteer, tire):
    """For random states of the 7-DOF horizontal plant, the surface rate the ESC's design model
    gives from the tire forces (eqs. 59-62) equals rho_yaw (r' - r_d') + rho_s beta' computed
    from the plant's own right-hand side, beta taken at the composite c.g. (1e-9)."""
    car = oversteer
    esc = ESC(car, "variable")
    cp = esc.params()
    p = pack_vehicle(car)
    tc = Pacejka89().coefficients
    rng = np.random.default_rng(3)
    xg = car.composite_cg_x
    for _ in range(50):
        x, s = _random_state(rng, car)
        dx, aux = rhs_eval(MODEL_7H, tire, x, s, p, tc, np.zeros((1, 1)))
        u, v, r = x[L.H_U], x[L.H_V] + xg * x[L.H_YAW_RATE], x[L.H_YAW_RATE]
        ud, vd, rd = dx[L.H_U], dx[L.H_V] + xg * dx[L.H_YAW_RATE], dx[L.H_YAW_RATE]
        rd_dot = rng.uniform(-0.5, 0.5)
        want = esc.gains.rho_yaw * (rd - rd_dot) + esc.gains.rho_s * (vd * u - ud * v) \
            / (u * u + v * v)
        got = esc_surface_rate(ESC_VARIABLE, (u, v, r), rd_dot, s[L.S_STEER],
                               tuple(aux[L.A_FX : L.A_FX + 4]), tuple(aux[L.A_FY : L.A_FY + 4]),
                               cp)
        assert got == pytest.approx(want, rel=1e-9, abs=1e-9 * max(abs(want), 1.0))


def test_law_sets_the_model_rate_to_the_reaching_law(oversteer):
    """Where the torque is not clipped, the ESC's command makes its model's surface rate, with
    F_x = (tau - J_w omega') / R from the wheel equation, equal to -K_ESC s (eq. 50): the
    equivalent control plus the reaching term."""
    car = oversteer
    cp = ESC(car, "variable", slip_control=0.0, friction_limit=0.0).params()
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(200):
        row = np.full(S.N_SIG, np.nan)
        u = rng.uniform(8.0, 30.0)
        row[S.G_U], row[S.G_V], row[S.G_YAW_RATE] = u, rng.uniform(-1, 1), rng.uniform(-.4, .4)
        row[S.G_STEER] = rng.uniform(-0.05, 0.05)
        row[S.G_FY : S.G_FY + 4] = rng.uniform(-3000, 3000, 4)
        row[S.G_TIRE : S.G_TIRE + 4] = car.static_tire_deflection
        row[S.G_TORQUE : S.G_TORQUE + 4] = 0.0
        w0 = u / 0.26 * (1 + rng.uniform(-0.02, 0.02, 4))
        w1 = w0 + rng.uniform(-2.0, 2.0, 4)
        cs, cout = np.zeros(LC.N_CSTATE), np.zeros(LC.N_COUT)
        row[S.G_OMEGA : S.G_OMEGA + 4] = w0
        esc_step(0.005, row.copy(), cp, cs, cout)  # the previous sample: r_d and omega
        rd_prev = cout[LC.O_YAW_RATE_REF]
        row[S.G_OMEGA : S.G_OMEGA + 4] = w1
        cout[:] = 0.0
        esc_step(0.005, row.copy(), cp, cs, cout)
        tau = cout[LC.O_TORQUE : LC.O_TORQUE + 4]
        if not (0 < np.abs(tau).max() < car.max_brake_torque - 1):
            continue
        radius = car.tire_radius - car.static_tire_deflection
        fx = tuple((tau - car.wheel_inertia * (w1 - w0) / 0.005) / radius)
        rd_dot = (cout[LC.O_YAW_RATE_REF] - rd_prev) / 0.005
        v_cg = row[S.G_V] + car.composite_cg_x * row[S.G_YAW_RATE]
        got = esc_surface_rate(ESC_VARIABLE, (u, v_cg, row[S.G_YAW_RATE]), rd_dot,
                               row[S.G_STEER], fx, tuple(row[S.G_FY : S.G_FY + 4]), cp)
        want = -cp[LC.CE_K] * cout[LC.O_SURFACE]
        assert got == pytest.approx(want, rel=1e-9, abs=1e-9)
        checked += 1
    assert checked > 50


@pytest.mark.parametrize("model", ["7dof-h", "14dof"])
@pytest.mark.parametrize("k_esc", [5.0, 10.0])
def test_reaching_rate_measured_from_the_surface_is_k_esc(oversteer, model, k_esc):
    """Driving straight at 60 km/h from a yaw rate of 0.1 rad/s (r_d = 0), the surface decays as
    exp(-K_ESC t) (eq. 50): the rate fitted to log|s| over 0.02-0.25 s is K_ESC within 2 % on
    the design model's plant (measured 0.2-0.9 %) and within 5 % on the 14-DOF one, which is not
    the design model (measured 0.6-3.4 %): a law with K off by 8 % fails."""
    m = M.straight(speed_kph=60, duration=0.5)
    r = fullcar.simulate(oversteer, m, model=model, tire="pacejka", initial={"yaw_rate": 0.1},
                         control=[ESC(oversteer, "variable", k_esc=k_esc, slip_control=0.0)])
    assert np.abs(r.corners("torque_cmd")).max() < oversteer.max_brake_torque
    s = r["sliding_surface"]
    k = (r.time > 0.02) & (r.time < 0.25)
    rate = -np.polyfit(r.time[k], np.log(np.abs(s[k])), 1)[0]
    assert rate == pytest.approx(k_esc, rel=0.02 if model == "7dof-h" else 0.05)


def test_slip_control_keeps_braked_wheels_near_the_force_peak(oversteer):
    """Integrated maneuver (3 deg at 80 km/h) on the combined-slip tire: with slip control no
    configuration spins out or stops at a limit, and every commanded wheel's |slip ratio| stays
    within the target + 0.05; the thesis's unlimited ESC+AMC locks a wheel and spins."""
    m = M.get("integrated")
    tire = ("combined", TIRE_COMBINED, Pacejka89(combined=True))
    target = ESC(oversteer, "variable").slip_target(tire)
    assert 0.05 < target < 0.2
    prod = ESC(oversteer).slip_target(tire)  # the production ESC's ABS target (a gain)
    for control in ("esc-smc", "esc-cv", "esc-tv", "esc-smc+amc", "esc-tv+amc", "esc",
                    "esc+amc"):
        r = fullcar.simulate(oversteer, m, tire="combined", control=control)
        assert r.ok, (control, r.events)
        assert np.abs(r["yaw_rate"]).max() < math.radians(30.0), control
        braked = np.abs(r.corners("torque_cmd")) > 1.0
        limit = (prod if control.startswith("esc+") or control == "esc" else target) + 0.05
        assert braked.any() and np.abs(r.corners("kappa"))[braked].max() <= limit, control
    thesis = fullcar.simulate(oversteer, m, tire="combined", control="esc-thesis+amc-thesis")
    assert not thesis.ok or np.abs(thesis.corners("kappa")).max() > 0.5


@pytest.mark.parametrize("control", ["esc", "esc-smc", "esc-cv", "esc-tv", "amc", "esc+amc",
                                     "esc-thesis", "amc-thesis"])
def test_every_controller_runs_closed_loop_on_the_combined_tire(oversteer, control):
    """Each controller on the S-turn with the combined-slip tire: no event, the ESCs track the
    reference yaw rate better than the passive car, the AMC tilts into the turns."""
    m = M.get("s-turn")
    r = fullcar.simulate(oversteer, m, tire="combined", control=control)
    assert r.ok, r.events
    if control == "esc":
        # the production ESC leaves this curve alone: the passive car's yaw-rate error stays
        # below its activation threshold and its sideslip below the sideslip threshold
        p = fullcar.simulate(oversteer, m, tire="combined")
        g = ESC(oversteer).gains
        th = g.yaw_deadband + g.yaw_deadband_ay / p["u"]
        assert np.all(np.abs(p["yaw_rate"] - r["yaw_rate_ref"]) < th)
        assert np.abs(p["beta"]).max() < g.beta_threshold
        assert np.all(r.corners("torque_cmd") == 0.0)
    elif "esc" in control and control != "esc+amc":
        p = fullcar.simulate(oversteer, m, tire="combined")
        esc = ESC.thesis(oversteer) if "thesis" in control else ESC(
            oversteer, "variable" if control == "esc-smc" else "production")
        ref = fullcar.control.esc.reference_yaw_rate(oversteer, p, esc)
        ref_c = fullcar.control.esc.reference_yaw_rate(oversteer, r, esc)
        assert np.sqrt(np.mean((r["yaw_rate"] - ref_c) ** 2)) < \
            np.sqrt(np.mean((p["yaw_rate"] - ref) ** 2))
    if "amc" in control:
        k = np.argmax(np.abs(r["roll_ref"]))
        assert r["roll"][k] * r["roll_ref"][k] > 0


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_slip_control_law_returns_the_slip_at_its_bandwidth(oversteer, sign):
    """Where a wheel's slip passes the target, the capped torque makes the plant's own wheel-spin
    equation (7-DOF horizontal right-hand side) return the excess e = sign kappa - kappa_t at
    de/dt = -omega_c e (u held), for braking (sign -1) and driving (+1), kappa_t shrunk by the
    lateral slip as the combined-slip model shares it; below the target the command passes."""
    car = oversteer
    esc = ESC(car, "variable")
    tire = ("combined", TIRE_COMBINED, Pacejka89(combined=True))
    cp = esc.params(tire)
    p = pack_vehicle(car)
    tc = Pacejka89(combined=True).coefficients
    radii = car.tire_radius - car.static_tire_deflection  # the 7-DOF plant's rolling radii
    target = esc.slip_target(tire)
    wc = esc.gains.slip_bandwidth
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        x, s = _random_state(rng, car)
        u = x[L.H_U]
        i = int(rng.integers(2, 4))
        radius = float(radii[i])
        kappa = sign * rng.uniform(target + 0.02, 0.4)
        x[L.H_OMEGA + i] = u * (1.0 + kappa) / radius
        _, aux = rhs_eval(MODEL_7H, TIRE_COMBINED, x, s, p, tc, np.zeros((1, 1)))
        k_i, a_i, fx_i = aux[L.A_KAPPA + i], aux[L.A_ALPHA + i], aux[L.A_FX + i]
        cmd = sign * 3000.0
        tau = slip_control(cmd, k_i, a_i, fx_i, u, radius, cp)
        kt = math.sqrt(max(target**2 - math.tan(a_i) ** 2, 0.0))
        e = sign * k_i - kt
        assert e > 0
        s[L.S_TORQUE + i] = tau
        dx, _ = rhs_eval(MODEL_7H, TIRE_COMBINED, x, s, p, tc, np.zeros((1, 1)))
        de = sign * radius * dx[L.H_OMEGA + i] / u
        if abs(tau) > 0.0:  # a cap above zero: the law's rate holds exactly
            assert de == pytest.approx(-wc * e, rel=1e-9), (kappa, tau)
            checked += 1
        else:  # the cap would need the opposite torque: released, the slip returns as fast
            assert -wc * e <= de < 0.0  # as the tire alone pulls it back
        assert abs(tau) <= abs(cmd) and tau * cmd >= 0.0
        # below the target the command is untouched
        assert slip_control(cmd, sign * 0.5 * kt, a_i, fx_i, u, radius, cp) == cmd
    assert checked >= 20
