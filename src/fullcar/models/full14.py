"""14-DOF nonlinear full-vehicle model (thesis section 2.3, eqs. 14-25, Appendix A).

Formulation (docs/models.md derives it and lists where it departs from the printed equations):

* Planar motion (u, v, yaw rate r) is written in the yaw frame, i.e. the road plane rotating with
  the heading, for the whole vehicle. On a flat road gravity has no planar component, so the
  m g sin(theta) terms of eqs. (14)-(15), which belong to a body-fixed frame, do not appear.
* The sprung mass rolls about an axis h_r below its c.g. and pitches about an axis h_p below it
  (Table 4.1): its c.g. swings by (h_p sin(theta), -h_r sin(phi)) in the plane. The suspension
  forces act at the body corners, whose heights change with roll and pitch as y_i sin(phi) -
  x_i sin(theta) - h_r cos(phi) - h_p cos(theta), so the gravity moment m g h_r sin(phi) of
  eq. (79) arises from the geometry.
* Link forces (the thesis's F_dz,i, never defined there): each axle is located laterally at its
  roll centre and rolls as a rigid unit in the lateral plane (the roll-centre model), so its
  contact patches move laterally by h_rc phi_a and its wheel centres by -(r_w - h_rc) phi_a with
  the axle roll phi_a; the contact patches move longitudinally by lambda_i x_s,i - h_pc
  sin(theta) with the suspension compression (the pitch centre: anti-dive / anti-squat), and the
  wheel centres swing with the body's pitch about the pitch centre. The tire forces do work
  through these motions: that work is the vertical link force on each wheel. With it the whole
  vehicle obeys its momentum balances about the ground (tested against the rigid-body
  requirement) and stays energy consistent (tested: the power balance).
* Equations of motion by Kane's method on the speeds (u, v, r, p, q, axle roll rates): a
  symmetric 7x7 mass matrix, solved by eliminating the rotational speeds (they couple only to
  the planar ones) and then the planar 3x3 block (:mod:`.planar`).
* Tire loads F_zg = k_t x_t for x_t > 0 and zero in the air (eq. 30); rolling radius r_o - x_t.
* Roll, pitch and yaw angles are measured from the yaw frame, so their rates are the states
  (eqs. 22-24 with body rates expressed in that frame).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..layouts.plant import A_SF_X
from ..layouts.plant import A_SF_Y
from ..layouts.plant import A_SF_Z
from ..layouts.plant import FL
from ..layouts.plant import FR
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_FRONT
from ..layouts.plant import OMEGA
from ..layouts.plant import PITCH
from ..layouts.plant import PITCH_RATE
from ..layouts.plant import POS_X
from ..layouts.plant import POS_Y
from ..layouts.plant import RL
from ..layouts.plant import ROLL
from ..layouts.plant import ROLL_RATE
from ..layouts.plant import RR
from ..layouts.plant import S_FACT
from ..layouts.plant import S_MU
from ..layouts.plant import S_ROADV
from ..layouts.plant import S_STEER
from ..layouts.plant import S_TORQUE
from ..layouts.plant import WU
from ..layouts.plant import XS
from ..layouts.plant import XT
from ..layouts.plant import YAW
from ..layouts.plant import YAW_RATE
from ..layouts.plant import U
from ..layouts.plant import V
from ..layouts.plant import W
from ..params.packed import P_AP
from ..params.packed import P_BS
from ..params.packed import P_DRA
from ..params.packed import P_DRAG
from ..params.packed import P_ER
from ..params.packed import P_G
from ..params.packed import P_HP
from ..params.packed import P_HPC
from ..params.packed import P_HR
from ..params.packed import P_HRC
from ..params.packed import P_HT
from ..params.packed import P_JW
from ..params.packed import P_JX
from ..params.packed import P_JY
from ..params.packed import P_JZT
from ..params.packed import P_KARB
from ..params.packed import P_KS
from ..params.packed import P_KT
from ..params.packed import P_LAM
from ..params.packed import P_M
from ..params.packed import P_MUS
from ..params.packed import P_RO
from ..params.packed import P_XI
from ..params.packed import P_XS0
from ..params.packed import P_YI
from .corner import corner_outputs
from .corner import corner_state
from .corner import corner_steer
from .corner import corner_tires
from .corner import loaded_radius
from .corner import store_slips
from .planar import global_velocity
from .planar import planar_mass
from .planar import point_bias
from .planar import solve3_sym
from .planar import store_planar
from .stops import stop_energy
from .stops import stop_force


@njit(cache=True, inline="always")
def sprung_cg_velocity(u, v, pr, qr, cph, cth, p):
    """Planar velocity of the sprung c.g. (m/s): the reference point's (u, v) plus its swing on
    the pitch and roll pendulums, (u + h_p cos(theta) q, v - h_r cos(phi) p); pr, qr the roll and
    pitch rates (rad/s), cph, cth the cosines of roll and pitch."""
    return u + p[P_HP] * cth * qr, v - p[P_HR] * cph * pr


@njit(cache=True, inline="always")
def unsprung_velocity(i, vel, pr, qr, cph, cth, omega_a, p):
    """Yaw-frame velocity of the unsprung mass of corner i (m/s): the corner point
    (u - r y_i, v + r x_i) plus its pitch swing with the body about the pitch centre
    (a_p,i cos(theta) q), the lateral travel of its axle's roll centre with the body's roll
    (Delta_a cos(phi) p, zero for a horizontal roll axis) and the axle's own roll about its roll
    centre (-e_a omega_a)."""
    u, v, r = vel
    return (u - r * p[P_YI + i] + p[P_AP + i] * cth * qr,
            v + r * p[P_XI + i] + p[P_DRA + i] * cph * pr - p[P_ER + i] * omega_a)


@njit(cache=True, inline="always")
def axle_roll_rates(x, p):
    """Roll rates of the front and rear axle (rad/s, positive right side down): the difference
    of the wheels' vertical speeds over the axle's track."""
    return ((x[WU + FL] - x[WU + FR]) / (2.0 * p[P_HT + FL]),
            (x[WU + RL] - x[WU + RR]) / (2.0 * p[P_HT + RL]))


@njit(cache=True, inline="always")
def partner(i):
    """The other corner of corner i's axle (fl <-> fr, rl <-> rr)."""
    return FR if i == FL else (FL if i == FR else (RR if i == RL else RL))


@njit(cache=True, inline="always")
def anti_roll_force(i, x, p):
    """Anti-roll bar force on wheel i (N, compressing its suspension like a spring force):
    K_arb / t^2 times the compression difference across the axle from the static ride height,
    (x_s,i - x_s0,i) - (x_s,j - x_s0,j), j the axle's other corner (docs/models.md)."""
    j = partner(i)
    return p[P_KARB + i] * ((x[XS + i] - p[P_XS0 + i]) - (x[XS + j] - p[P_XS0 + j]))


@njit(cache=True, inline="always")
def _eliminate(mm, rr, c, jm, rm):
    """Schur step: remove a mode with inertia jm, coupling c = (c_u, c_v, c_r, c_p) and right-hand
    side rm from the symmetric 4x4 system (u, v, r, p) mm (10-tuple, row-major upper triangle)
    and rr (4-tuple): mm - c c^T / jm, rr - c rm / jm."""
    c1, c2, c3, c4 = c
    f1 = c1 / jm
    f2 = c2 / jm
    f3 = c3 / jm
    f4 = c4 / jm
    m11, m12, m13, m14, m22, m23, m24, m33, m34, m44 = mm
    r1, r2, r3, r4 = rr
    return ((m11 - c1 * f1, m12 - c1 * f2, m13 - c1 * f3, m14 - c1 * f4, m22 - c2 * f2,
             m23 - c2 * f3, m24 - c2 * f4, m33 - c3 * f3, m34 - c3 * f4, m44 - c4 * f4),
            (r1 - f1 * rm, r2 - f2 * rm, r3 - f3 * rm, r4 - f4 * rm))


@njit(cache=True, inline="always")
def _contact(i, x, p, vel, trig, rates, mu_road):
    """Corner i of the 14-DOF state x: its :data:`~.corner.CornerState` (the contact patch moves
    with the link geometry: anti-dive travel, axle roll; load eq. 30), the suspension
    compression rate (m/s; eqs. 11-12, A14-A17: wheel rate minus body corner rate) and the
    suspension's roll and pitch arms (m). vel = (u, v, r); trig = cos/sin of roll, pitch and the
    steer angle; rates = (roll rate, pitch rate, front and rear axle roll rates), rad/s."""
    cph, sph, cth, sth, cdel, sdel = trig
    pr, qr, om_f, om_r = rates
    xi = p[P_XI + i]
    yi = p[P_YI + i]
    om_a = om_f if i < N_FRONT else om_r
    arm_r = yi * cph + p[P_HR] * sph
    arm_p = -xi * cth + p[P_HP] * sth
    xs_dot = x[WU + i] - (x[W] + arm_r * pr + arm_p * qr)
    xt = x[XT + i]
    fz = p[P_KT + i] * xt if xt > 0.0 else 0.0  # eq. (30)
    scrub = (p[P_LAM + i] * xs_dot - p[P_HPC] * cth * qr,
             p[P_DRA + i] * cph * pr + p[P_HRC + i] * om_a)
    c = corner_state(i, vel, scrub, corner_steer(i, cdel, sdel), fz,
                     loaded_radius(p[P_RO], xt), x[OMEGA + i], mu_road, p)
    return c, xs_dot, arm_r, arm_p


@njit(cache=True)
def rhs14(x, s, p, tire, tc, dx, aux, reuse=False, full=False):
    """Time derivative of the 14-DOF state.

    x: state, shape (27,) (layout ``U ... POS_Y``); s: stage inputs, shape (N_STAGE,);
    p: packed vehicle, shape (N_PARAM,); tire: tire model code; tc: Pacejka coefficients (22,).
    Writes dx (27,) and aux (N_AUX,) in place. ``reuse``: the state and maneuver inputs are
    those of the previous call and only the commands (torques, active forces) changed, so the
    tire forces stored in aux by that call are reused. ``full``: a sample or first-stage
    evaluation, which also computes what only the logged signals and the exponential wheel-spin
    step use (the slip angle with the combined tire, each tire's R dFx/domega in A_DFXW); the
    inner stages skip it.
    """
    m = p[P_M]
    g = p[P_G]
    hr = p[P_HR]
    hp = p[P_HP]
    u = x[U]
    v = x[V]
    r = x[YAW_RATE]
    pr = x[ROLL_RATE]
    qr = x[PITCH_RATE]
    ph = x[ROLL]
    th = x[PITCH]
    cph = math.cos(ph)
    sph = math.sin(ph)
    cth = math.cos(th)
    sth = math.sin(th)
    delta = s[S_STEER]
    cdel = math.cos(delta)
    sdel = math.sin(delta)

    vel = (u, v, r)
    om_f, om_r = axle_roll_rates(x, p)
    # generalized forces (Kane): planar, body roll and pitch, body heave, axle roll; and the
    # vertical force on each wheel (stored in dx[WU] until the axle accelerations are known)
    q_u = -p[P_DRAG] * u * abs(u)
    q_v = 0.0
    q_r = 0.0
    q_p = 0.0
    q_q = 0.0
    q_z = -m * g
    q_af = 0.0
    q_ar = 0.0
    trig = (cph, sph, cth, sth, cdel, sdel)
    rates = (pr, qr, om_f, om_r)
    # every corner's kinematics and slips, then the four tires in one lane loop
    # (corner_tires), then their forces on the body and wheels
    for i in range(N_CORNERS):
        c, xs_dot, _, _ = _contact(i, x, p, vel, trig, rates, s[S_MU + i])
        dx[XS + i] = xs_dot
        dx[XT + i] = s[S_ROADV + i] - x[WU + i]  # eq. (A18), flat-road yaw frame
        if not reuse:
            store_slips(aux, c, tire, p, full)
    if not reuse:
        corner_tires(tire, int(N_CORNERS), aux, p, tc, full)
    for i in range(N_CORNERS):
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        c, xs_dot, arm_r, arm_p = _contact(i, x, p, vel, trig, rates, s[S_MU + i])
        fs = (p[P_KS + i] * x[XS + i] + p[P_BS + i] * xs_dot + s[S_FACT + i]
              + anti_roll_force(i, x, p) + stop_force(i, x[XS + i], xs_dot, p))
        fxg, fyg, dx[OMEGA + i] = corner_outputs(aux, reuse, full, c, tire, s[S_TORQUE + i],
                                                 s[S_FACT + i], p)
        lfx = p[P_LAM + i] * fxg
        q_u += fxg
        q_v += fyg
        q_r += xi * fyg - yi * fxg  # eq. (19)
        q_p += fs * arm_r + fyg * p[P_DRA + i] * cph - lfx * arm_r
        q_q += fs * arm_p - fxg * p[P_HPC] * cth - lfx * arm_p
        q_z += fs - lfx
        g_i = c.fz - p[P_MUS + i] * g - fs + lfx  # eq. (A22) with the link force
        dx[WU + i] = g_i
        side = 1.0 if yi > 0.0 else -1.0
        if i < N_FRONT:
            q_af += side * p[P_HT + i] * g_i + p[P_HRC + i] * fyg
        else:
            q_ar += side * p[P_HT + i] * g_i + p[P_HRC + i] * fyg

    # mass matrix and velocity terms (Kane): sprung mass, then the unsprung masses
    vx_cg, vy_cg = sprung_cg_velocity(u, v, pr, qr, cph, cth, p)
    bxs, bys, bu, bv, br = point_bias(m, (vx_cg, vy_cg), (-hp * sth * qr * qr,
                                                          hr * sph * pr * pr), r, 0.0, 0.0)
    rhs_u = q_u - bu
    rhs_v = q_v - bv
    rhs_r = q_r - br
    rhs_p = q_p + m * hr * cph * bys
    rhs_q = q_q - m * hp * cth * bxs
    m_uq = m * hp * cth
    m_vp = -m * hr * cph
    m_pp = p[P_JX] + m * hr * hr * cph * cph
    m_qq = p[P_JY] + m * hp * hp * cth * cth
    m_rp = 0.0
    m_rq = 0.0
    # each axle's roll row, summed over its wheels: its couplings to v, r and p, its inertia,
    # its velocity-dependent force (front ..._f, rear ..._r)
    cv_f = cr_f = cp_f = j_f = q_f = 0.0
    cv_r = cr_r = cp_r = j_r = q_r = 0.0
    for i in range(N_CORNERS):
        mu_ = p[P_MUS + i]
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        om_a = om_f if i < N_FRONT else om_r
        ap = p[P_AP + i] * cth
        dr = p[P_DRA + i] * cph
        er = p[P_ER + i]
        bxi, byi, bu, bv, br = point_bias(
            mu_, unsprung_velocity(i, vel, pr, qr, cph, cth, om_a, p),
            (-p[P_AP + i] * sth * qr * qr, -p[P_DRA + i] * sph * pr * pr), r, xi, yi)
        rhs_u -= bu
        rhs_v -= bv
        rhs_r -= br
        rhs_p -= mu_ * dr * byi
        rhs_q -= mu_ * ap * bxi
        m_uq += mu_ * ap
        m_qq += mu_ * ap * ap
        m_rq -= mu_ * yi * ap
        m_vp += mu_ * dr
        m_rp += mu_ * xi * dr
        m_pp += mu_ * dr * dr
        c_v = -mu_ * er
        c_r = -mu_ * xi * er
        c_p = -mu_ * dr * er
        j_ax = mu_ * (er * er + p[P_HT + i] ** 2)
        q_ax = mu_ * er * byi
        if i < N_FRONT:
            cv_f += c_v
            cr_f += c_r
            cp_f += c_p
            j_f += j_ax
            q_f += q_ax
        else:
            cv_r += c_v
            cr_r += c_r
            cp_r += c_p
            j_r += j_ax
            q_r += q_ax
    a11, a12, a13, a22, a23, a33 = planar_mass(p)
    mm = (a11, a12, a13, 0.0, a22, a23, m_vp, a33, m_rp, m_pp)
    rr = (rhs_u, rhs_v, rhs_r, rhs_p)
    # eliminate the axle rolls and the body pitch (each couples only to u, v, r, p), then the
    # body roll, and solve the planar block
    mm, rr = _eliminate(mm, rr, (0.0, cv_f, cr_f, cp_f), j_f, q_af + q_f)
    mm, rr = _eliminate(mm, rr, (0.0, cv_r, cr_r, cp_r), j_r, q_ar + q_r)
    mm, rr = _eliminate(mm, rr, (m_uq, 0.0, m_rq, 0.0), m_qq, rhs_q)
    m11, m12, m13, m14, m22, m23, m24, m33, m34, m44 = mm
    r1, r2, r3, r4 = rr
    f1 = m14 / m44
    f2 = m24 / m44
    f3 = m34 / m44
    u_dot, v_dot, r_dot = solve3_sym(
        (m11 - m14 * f1, m12 - m14 * f2, m13 - m14 * f3, m22 - m24 * f2, m23 - m24 * f3,
         m33 - m34 * f3), (r1 - f1 * r4, r2 - f2 * r4, r3 - f3 * r4))
    p_dot = (r4 - m14 * u_dot - m24 * v_dot - m34 * r_dot) / m44
    q_dot = (rhs_q - m_uq * u_dot - m_rq * r_dot) / m_qq
    omf_dot = (q_af + q_f - cv_f * v_dot - cr_f * r_dot - cp_f * p_dot) / j_f
    omr_dot = (q_ar + q_r - cv_r * v_dot - cr_r * r_dot - cp_r * p_dot) / j_r
    # wheels: axle heave from the sum of the vertical forces, axle roll from the solve
    heave_f = (dx[WU + FL] + dx[WU + FR]) / (p[P_MUS + FL] + p[P_MUS + FR])
    heave_r = (dx[WU + RL] + dx[WU + RR]) / (p[P_MUS + RL] + p[P_MUS + RR])
    dx[WU + FL] = heave_f + p[P_HT + FL] * omf_dot
    dx[WU + FR] = heave_f - p[P_HT + FR] * omf_dot
    dx[WU + RL] = heave_r + p[P_HT + RL] * omr_dot
    dx[WU + RR] = heave_r - p[P_HT + RR] * omr_dot

    dx[U] = u_dot
    dx[V] = v_dot
    dx[YAW_RATE] = r_dot
    dx[ROLL_RATE] = p_dot
    dx[PITCH_RATE] = q_dot
    dx[W] = q_z / m  # eq. (16) in the yaw frame, with the link forces
    dx[ROLL] = pr
    dx[PITCH] = qr
    dx[YAW] = r
    dx[POS_X], dx[POS_Y] = global_velocity(u, v, x[YAW])
    store_planar(aux, u_dot, v_dot, vel, delta, p)
    aux[A_SF_X] = u_dot + hp * cth * q_dot + bxs
    aux[A_SF_Y] = v_dot - hr * cph * p_dot + bys
    aux[A_SF_Z] = dx[W] + g


@njit(cache=True)
def energy14(x, p):
    """Mechanical energy of the 14-DOF state, J, up to a constant (flat road).

    Kinetic energy of the sprung mass (c.g. velocity with the roll/pitch pendulum terms, the
    rotations), the unsprung masses (:func:`unsprung_velocity`, vertical speed) and the wheel
    spins, plus spring, anti-roll bar, stop (:func:`~.stops.stop_energy`), tire and gravity
    potential. The sprung c.g. height is recovered from the
    front-left corner chain: z_cg = -x_t - x_s - dz(phi, theta).
    """
    ph = x[ROLL]
    th = x[PITCH]
    cph = math.cos(ph)
    cth = math.cos(th)
    pr = x[ROLL_RATE]
    qr = x[PITCH_RATE]
    vel = (x[U], x[V], x[YAW_RATE])
    vx, vy = sprung_cg_velocity(x[U], x[V], pr, qr, cph, cth, p)
    om_f, om_r = axle_roll_rates(x, p)
    m = p[P_M]
    g = p[P_G]
    e = 0.5 * m * (vx * vx + vy * vy + x[W] * x[W])
    e += 0.5 * (p[P_JX] * pr * pr + p[P_JY] * qr * qr)
    jz_s = p[P_JZT]
    for i in range(N_CORNERS):
        mu_ = p[P_MUS + i]
        jz_s -= mu_ * (p[P_XI + i] ** 2 + p[P_YI + i] ** 2)
        ux, uy = unsprung_velocity(i, vel, pr, qr, cph, cth, om_f if i < N_FRONT else om_r, p)
        e += 0.5 * mu_ * (ux * ux + uy * uy + x[WU + i] ** 2)
        e += 0.5 * p[P_JW] * x[OMEGA + i] ** 2
        e += 0.5 * p[P_KS + i] * x[XS + i] ** 2
        # the anti-roll bar's energy, half of it at each wheel of its axle
        dj = (x[XS + i] - p[P_XS0 + i]) - (x[XS + partner(i)] - p[P_XS0 + partner(i)])
        e += 0.25 * p[P_KARB + i] * dj * dj
        e += stop_energy(i, x[XS + i], p)
        xt = x[XT + i]
        if xt > 0.0:
            e += 0.5 * p[P_KT + i] * xt * xt
        e += mu_ * g * (-xt)
    e += 0.5 * jz_s * vel[2] ** 2
    dz = (p[P_YI + FL] * math.sin(ph) - p[P_HR] * cph - p[P_XI + FL] * math.sin(th)
          - p[P_HP] * cth)
    z_cg = -x[XT + FL] - x[XS + FL] - dz
    e += m * g * z_cg
    return e


def energy14_series(states: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Energy of each row of a (n, 27) state history, J."""
    return np.array([energy14(np.ascontiguousarray(s), p) for s in states])
