"""7-DOF nonlinear horizontal model (thesis section 2.1, eqs. 1-5): u, v, yaw rate and the four
wheel spins, plus yaw angle and global position.

Tire loads are the static loads (eqs. 31-34): the model has no load transfer, as in the thesis.
The planar equations are those of the 14-DOF model without roll and pitch: total mass m_T, and the
unsprung masses at their corners (which reduces to eqs. 1-3 with J_z + sum m_u (x_i^2 + y_i^2)
when the unsprung masses sit symmetrically about the c.g.). Slip and tire forces use the same
compiled corner function as the 14-DOF model.
"""

from __future__ import annotations

import math

from numba import njit

from .corner import rhs_corner_forces, store_corner, wheel_torque
from .layout import (
    A_AX,
    A_AY,
    A_MX,
    A_MY,
    A_STEER,
    H_OMEGA,
    H_U,
    H_V,
    H_X,
    H_Y,
    H_YAW,
    H_YAW_RATE,
    P_DRAG,
    P_FZS,
    P_HP,
    P_HR,
    P_JW,
    P_JZT,
    P_M,
    P_MT,
    P_RO,
    P_SX,
    P_SY,
    P_XI,
    P_XT0,
    P_YI,
    S_MU,
    S_STEER,
    S_TORQUE,
)


@njit(cache=True)
def rhs7h(x, s, p, tire, tc, dx, aux, reuse=False, full=False):
    """Time derivative of the 7-DOF horizontal state, shape (10,) (layout ``H_*``).

    Eqs. (1)-(5) with eq. (4) for ground forces; inputs as for :func:`rhs14` (steer, torques,
    friction). Writes dx and aux in place; ``reuse`` and ``full`` as for :func:`rhs14`.
    """
    u = x[H_U]
    v = x[H_V]
    r = x[H_YAW_RATE]
    delta = s[S_STEER]
    cdel = math.cos(delta)
    sdel = math.sin(delta)
    sum_fxg = 0.0
    sum_fyg = 0.0
    mz = 0.0
    for i in range(4):
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        fz = p[P_FZS + i]
        radius = p[P_RO] - p[P_XT0 + i]
        om = x[H_OMEGA + i]
        cd_i = cdel if i < 2 else 1.0
        sd_i = sdel if i < 2 else 0.0
        fx, fy, fxg, fyg, alpha, kappa = rhs_corner_forces(
            aux, reuse, full, i, tire, u, v, r, xi, yi, cd_i, sd_i, fz, radius, om, s[S_MU + i],
            p, tc
        )
        tau = wheel_torque(s[S_TORQUE + i], om, fz, radius, p)
        dx[H_OMEGA + i] = (-fx * radius + tau) / p[P_JW]  # eq. (5)
        sum_fxg += fxg
        sum_fyg += fyg
        mz += xi * fyg - yi * fxg  # eq. (3)
        store_corner(aux, i, fz, fx, fy, fxg, fyg, alpha, kappa, tau, 0.0)
    mt = p[P_MT]
    sx = p[P_SX]
    sy = p[P_SY]
    drag = -p[P_DRAG] * u * abs(u)
    rx = sum_fxg + drag + mt * r * v + r * r * sx
    ry = sum_fyg - mt * r * u + r * r * sy
    rz = mz - sx * r * u - sy * r * v
    r_dot = (rz + sy * rx / mt - sx * ry / mt) / (p[P_JZT] - (sy * sy + sx * sx) / mt)
    u_dot = (rx + sy * r_dot) / mt
    v_dot = (ry - sx * r_dot) / mt
    dx[H_U] = u_dot
    dx[H_V] = v_dot
    dx[H_YAW_RATE] = r_dot
    dx[H_YAW] = r
    c = math.cos(x[H_YAW])
    sn = math.sin(x[H_YAW])
    dx[H_X] = u * c - v * sn
    dx[H_Y] = u * sn + v * c
    m = p[P_M]
    aux[A_AX] = u_dot - r * v
    aux[A_AY] = v_dot + r * u
    aux[A_MX] = p[P_HR] * m * r * u
    aux[A_MY] = -p[P_HP] * m * aux[A_AX]
    aux[A_STEER] = delta
