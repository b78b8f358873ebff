"""14-DOF nonlinear full-vehicle model (thesis section 2.3, eqs. 14-25, Appendix A).

Formulation (docs/models.md derives it and lists where it departs from the printed equations):

* Planar motion (u, v, yaw rate r) is written in the yaw frame, i.e. the road plane rotating with
  the heading, for the whole vehicle: sprung mass at the body reference point plus the four
  unsprung masses at their corners (x_i, y_i). On a flat road gravity has no planar component, so
  the m g sin(theta) terms of eqs. (14)-(15), which belong to a body-fixed frame, do not appear.
* The sprung mass rolls about an axis h_r below its c.g. and pitches about an axis h_p below it
  (Table 4.1). Its c.g. therefore moves by (h_p sin(theta), -h_r sin(phi)) in the plane, and the
  horizontal force transmitted to it, F_s = m a_cg, acts at the roll and pitch centres: roll
  moment +h_r F_ys and pitch moment -h_p F_xs. These are the signs the geometry gives (left-turn
  force rolls the body right side down; braking pitches the nose down); eqs. (7)-(8) print them
  the other way (thesis-notes). The suspension forces act at the body corners, whose heights
  change with roll and pitch as y_i sin(phi) - x_i sin(theta) - h_r cos(phi) - h_p cos(theta),
  so the gravity moment m g h_r sin(phi) of eq. (79) arises from the geometry.
* The resulting equations have a symmetric mass matrix E (eq. 81) coupling (u, v, r, p, q); it is
  solved in closed form by block elimination. The model is energy consistent: with no inputs the
  mechanical energy (:func:`energy14`) can only decrease.
* Tire loads F_zg = k_t x_t for x_t > 0 and zero in the air (eq. 30); rolling radius r_o - x_t.
* Roll, pitch and yaw angles are measured from the yaw frame, so their rates are the states
  (eqs. 22-24 with body rates expressed in that frame).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..layouts.plant import FL
from ..layouts.plant import N_CORNERS
from ..layouts.plant import OMEGA
from ..layouts.plant import PITCH
from ..layouts.plant import PITCH_RATE
from ..layouts.plant import POS_X
from ..layouts.plant import POS_Y
from ..layouts.plant import ROLL
from ..layouts.plant import ROLL_RATE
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
from ..params.packed import P_BS
from ..params.packed import P_DRAG
from ..params.packed import P_G
from ..params.packed import P_HP
from ..params.packed import P_HR
from ..params.packed import P_JW
from ..params.packed import P_JX
from ..params.packed import P_JY
from ..params.packed import P_JZT
from ..params.packed import P_KS
from ..params.packed import P_KT
from ..params.packed import P_M
from ..params.packed import P_MT
from ..params.packed import P_MUS
from ..params.packed import P_RO
from ..params.packed import P_XI
from ..params.packed import P_YI
from .corner import corner_state
from .corner import corner_steer
from .corner import horizontal_corner
from .corner import loaded_radius
from .planar import global_velocity
from .planar import planar_forcing
from .planar import planar_solve
from .planar import store_planar


@njit(cache=True, inline="always")
def sprung_cg_velocity(u, v, pr, qr, cph, cth, p):
    """Planar velocity of the sprung c.g. (m/s): the reference point's (u, v) plus its swing on
    the pitch and roll pendulums, (u + h_p cos(theta) q, v - h_r cos(phi) p); pr, qr the roll and
    pitch rates (rad/s), cph, cth the cosines of roll and pitch."""
    return u + p[P_HP] * cth * qr, v - p[P_HR] * cph * pr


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
    sum_fxg = 0.0
    sum_fyg = 0.0
    mz = 0.0
    sum_fs = 0.0
    q_roll = 0.0
    q_pitch = 0.0
    for i in range(N_CORNERS):
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        xt = x[XT + i]
        fz = p[P_KT + i] * xt if xt > 0.0 else 0.0  # eq. (30)
        c = corner_state(i, vel, corner_steer(i, cdel, sdel), fz, loaded_radius(p[P_RO], xt),
                         x[OMEGA + i], s[S_MU + i], p)
        fxg, fyg, dx[OMEGA + i] = horizontal_corner(aux, reuse, full, c, tire, s[S_TORQUE + i],
                                                    s[S_FACT + i], p, tc)
        sum_fxg += fxg
        sum_fyg += fyg
        mz += xi * fyg - yi * fxg  # eq. (19)
        # suspension (eqs. 11-12, A14-A17): compression rate = wheel rate - body corner rate
        arm_r = yi * cph + hr * sph
        arm_p = -xi * cth + hp * sth
        zc_dot = x[W] + arm_r * pr + arm_p * qr
        xs_dot = x[WU + i] - zc_dot
        fs = p[P_KS + i] * x[XS + i] + p[P_BS + i] * xs_dot + s[S_FACT + i]
        dx[XS + i] = xs_dot
        dx[XT + i] = s[S_ROADV + i] - x[WU + i]  # eq. (A18), flat-road yaw frame
        dx[WU + i] = (fz - p[P_MUS + i] * g - fs) / p[P_MUS + i]  # eq. (A22)
        sum_fs += fs
        q_roll += fs * arm_r
        q_pitch += fs * arm_p

    drag = -p[P_DRAG] * u * abs(u)
    vx_cg, vy_cg = sprung_cg_velocity(u, v, pr, qr, cph, cth, p)
    # right-hand sides of the five coupled equations (x, y, yaw, roll, pitch)
    rx, ry, rz = planar_forcing((sum_fxg + drag, sum_fyg, mz), vel, m, (vx_cg, vy_cg),
                                (m * hp * sth * qr * qr, m * hr * sph * pr * pr), p)
    rphi = q_roll + m * hr * cph * (hr * sph * pr * pr + r * vx_cg)
    rth = q_pitch + m * hp * cth * (hp * sth * qr * qr + r * vy_cg)
    # block elimination of the symmetric mass matrix E (eq. 81): roll and pitch first
    cr_ = m * hr * cph
    cp_ = m * hp * cth
    jphi = p[P_JX] + cr_ * hr * cph
    jth = p[P_JY] + cp_ * hp * cth
    u_dot, v_dot, r_dot = planar_solve(rx - cp_ * rth / jth, ry + cr_ * rphi / jphi, rz,
                                       p[P_MT] - cp_ * cp_ / jth, p[P_MT] - cr_ * cr_ / jphi, p)
    p_dot = (rphi + cr_ * v_dot) / jphi
    q_dot = (rth - cp_ * u_dot) / jth

    dx[U] = u_dot
    dx[V] = v_dot
    dx[YAW_RATE] = r_dot
    dx[ROLL_RATE] = p_dot
    dx[PITCH_RATE] = q_dot
    dx[W] = (sum_fs - m * g) / m  # eq. (16) in the yaw frame
    dx[ROLL] = pr
    dx[PITCH] = qr
    dx[YAW] = r
    dx[POS_X], dx[POS_Y] = global_velocity(u, v, x[YAW])
    store_planar(aux, u_dot, v_dot, vel, delta, p)


@njit(cache=True)
def energy14(x, p):
    """Mechanical energy of the 14-DOF state, J, up to a constant (flat road).

    Kinetic energy of the sprung mass (c.g. velocity including the roll/pitch pendulum terms),
    unsprung masses and wheels, plus spring, tire and gravity potential. The sprung c.g. height is
    recovered from the front-left corner chain: z_cg = -x_t - x_s - dz(phi, theta).
    """
    ph = x[ROLL]
    th = x[PITCH]
    vx, vy = sprung_cg_velocity(x[U], x[V], x[ROLL_RATE], x[PITCH_RATE], math.cos(ph),
                                math.cos(th), p)
    m = p[P_M]
    g = p[P_G]
    u = x[U]
    v = x[V]
    r = x[YAW_RATE]
    e = 0.5 * m * (vx * vx + vy * vy + x[W] * x[W])
    e += 0.5 * (p[P_JX] * x[ROLL_RATE] ** 2 + p[P_JY] * x[PITCH_RATE] ** 2)
    jz_s = p[P_JZT]
    for i in range(N_CORNERS):
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        mu_ = p[P_MUS + i]
        jz_s -= mu_ * (xi * xi + yi * yi)
        e += 0.5 * mu_ * ((u - r * yi) ** 2 + (v + r * xi) ** 2 + x[WU + i] ** 2)
        e += 0.5 * p[P_JW] * x[OMEGA + i] ** 2
        e += 0.5 * p[P_KS + i] * x[XS + i] ** 2
        xt = x[XT + i]
        if xt > 0.0:
            e += 0.5 * p[P_KT + i] * xt * xt
        e += mu_ * g * (-xt)
    e += 0.5 * jz_s * r * r
    dz = (p[P_YI + FL] * math.sin(ph) - p[P_HR] * math.cos(ph) - p[P_XI + FL] * math.sin(th)
          - p[P_HP] * math.cos(th))
    z_cg = -x[XT + FL] - x[XS + FL] - dz
    e += m * g * z_cg
    return e


def energy14_series(states: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Energy of each row of a (n, 27) state history, J."""
    return np.array([energy14(np.ascontiguousarray(s), p) for s in states])
