"""7-DOF linear vertical model: A, B, D against the printed Appendix C (with the erratum)."""

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.models.vertical7 import linear_matrices

# thesis corner i (1 = fr, 2 = fl, 3 = rl, 4 = rr) -> fullcar index (fl, fr, rl, rr)
T2F = {1: 1, 2: 0, 3: 2, 4: 3}


def _printed(v, extra_fl_damping=0.0):
    """Appendix C as printed (1-based, thesis corner order), erratum rows fixed."""
    m, mu, jx, jy = v.sprung_mass, v.unsprung_mass_front, v.roll_inertia, v.pitch_inertia
    a, b, c, d = v.half_track_right, v.half_track_left, v.cg_to_front_axle, v.cg_to_rear_axle
    k = {1: v.spring_front, 2: v.spring_front, 3: v.spring_rear, 4: v.spring_rear}
    bb = {1: v.damper_front, 2: v.damper_front + extra_fl_damping, 3: v.damper_rear,
          4: v.damper_rear}
    kt = v.tire_stiffness_front
    A = np.zeros((18, 18))
    b1, b2, b3, b4 = bb[1], bb[2], bb[3], bb[4]
    A[1, 1] = -(b1 + b2 + b3 + b4) / m
    A[1, 4] = (b1 * c + b2 * c - b3 * d - b4 * d) / m
    A[1, 5] = (b1 * a - b2 * b - b3 * b + b4 * a) / m
    for i in range(1, 5):
        A[1, 5 + i] = k[i] / m
        A[1, 13 + i] = bb[i] / m
    A[2, 4] = A[3, 5] = 1
    A[4, 1] = (c * (b1 + b2) - d * (b3 + b4)) / jy
    A[4, 4] = (-c * (b1 * c + b2 * c) - d * (b3 * d + b4 * d)) / jy
    A[4, 5] = (-c * (b1 * a - b2 * b) + d * (b4 * a - b3 * b)) / jy
    A[4, 6:10] = np.array([-c * k[1], -c * k[2], d * k[3], d * k[4]]) / jy
    A[4, 14:18] = np.array([-b1 * c, -b2 * c, b3 * d, b4 * d]) / jy
    A[5, 1] = (a * (b1 + b4) - b * (b2 + b3)) / jx
    A[5, 4] = (-a * (b1 * c - b4 * d) + b * (b2 * c - b3 * d)) / jx
    A[5, 5] = (-a * (b1 * a + b4 * a) - b * (b2 * b + b3 * b)) / jx
    A[5, 6:10] = np.array([-a * k[1], b * k[2], b * k[3], -a * k[4]]) / jx
    A[5, 14:18] = np.array([-b1 * a, b2 * b, b3 * b, -b4 * a]) / jx
    rows = {6: (c, a), 7: (c, -b), 8: (-d, -b), 9: (-d, a)}
    for r, (x4, x5) in rows.items():
        A[r, 1], A[r, 4], A[r, 5], A[r, 8 + r] = -1, x4, x5, 1
    for i in range(1, 5):
        A[9 + i, 13 + i] = -1.0  # erratum: printed +1
    sgn5 = {1: -a, 2: b, 3: b, 4: -a}
    sgn4 = {1: -c, 2: -c, 3: d, 4: d}
    for i in range(1, 5):
        r = 13 + i
        A[r, 1] = bb[i] / mu
        A[r, 4] = sgn4[i] * bb[i] / mu
        A[r, 5] = sgn5[i] * bb[i] / mu
        A[r, 5 + i] = -k[i] / mu
        A[r, 9 + i] = kt / mu  # erratum: printed -k_t/m_u
        A[r, 13 + i] = -bb[i] / mu
    B = np.zeros((18, 5))
    B[1, 1:] = 1 / m
    B[4, 1:] = np.array([-c, -c, d, d]) / jy
    B[5, 1:] = np.array([-a, b, b, -a]) / jx
    for i in range(1, 5):
        B[13 + i, i] = -1 / mu
    D = np.zeros((18, 7))
    D[4, 6], D[5, 5] = 1 / jy, 1 / jx
    for i in range(1, 5):
        D[9 + i, i] = 1.0
    return A[1:, 1:], B[1:, 1:], D[1:, 1:]


def _perm():
    """Index map thesis (0-based) -> fullcar state index."""
    p = list(range(5))
    for base in (5, 9, 13):
        p += [base + T2F[i] for i in range(1, 5)]
    return np.array(p)


def test_matrices_match_appendix_c():
    v = fullcar.vehicle("oversteer", half_track_left=0.7, half_track_right=0.8)
    A, B, D = _printed(v)
    Af, Bf, Df = linear_matrices(v)
    p = _perm()
    cp = [T2F[i] for i in range(1, 5)]
    assert np.allclose(Af[np.ix_(p, p)], A, rtol=1e-12, atol=1e-12)
    assert np.allclose(Bf[np.ix_(p, cp)], B, rtol=1e-12, atol=1e-12)
    assert np.allclose(Df[np.ix_(p, cp + [4, 5])], D, rtol=1e-12, atol=1e-12)
    # the comparison has teeth: a 100 N s/m change on one damper shows up
    A2, _, _ = _printed(v, extra_fl_damping=100.0)
    assert not np.allclose(Af[np.ix_(p, p)], A2, rtol=1e-6)


def test_static_state_is_rest_and_road_pushes_wheel_up(neutral):
    """The 7-DOF vertical model's states are deviations from the static equilibrium: on a flat
    road with no actuator force it stays at rest (gravity is balanced by the static
    compressions, not by a state), and a rising road pushes the wheel up."""
    A, B, D = linear_matrices(neutral)
    r = fullcar.simulate(neutral, M.straight(speed_kph=60, duration=2.0), model="7dof-v")
    assert np.abs(r.states).max() < 1e-12
    x_dot = D @ np.array([0.1, 0, 0, 0, 0, 0])
    assert x_dot[9] == pytest.approx(0.1)  # z_t of fl grows when the road rises
    # after a short time the wheel accelerates upward
    x = np.zeros(17)
    x[9] = 0.01
    assert (A @ x)[13] > 0


def test_closed_form_eigenvalues_are_stable(oversteer):
    A, _, _ = linear_matrices(oversteer)
    assert np.all(np.linalg.eigvals(A).real <= 1e-9)


def test_anti_roll_bar_adds_its_roll_stiffness():
    """The sedan's front axle: a relative roll phi_a = 2 d / t_f of the body against the axle
    (compressions +d left, -d right) gives the roll moment (k_f t_f^2 / 2 + K_arb,f) phi_a, the
    springs' roll stiffness plus the bar's, in the linear model's roll row."""
    from fullcar.layouts import plant as L

    car = fullcar.vehicle("sedan")
    A, _, _ = linear_matrices(car)
    x = np.zeros(A.shape[0])
    d = 0.01
    x[L.L_ZS + L.FL], x[L.L_ZS + L.FR] = d, -d
    t = car.axle_tracks[0]
    want = (car.spring_front * t**2 / 2 + car.anti_roll_front) * 2 * d / t
    assert A[L.L_ROLL_RATE] @ x * car.roll_inertia == pytest.approx(want, rel=1e-12)
    # the bar does not load the heave (its forces cancel across the axle)
    x[L.L_ZS + L.FR] = d
    assert A[L.L_ZC_DOT] @ x * car.sprung_mass == pytest.approx(2 * car.spring_front * d)
