"""The whole vehicle's planar motion in the yaw frame, shared by the 14-DOF and the 7-DOF
horizontal models (thesis eqs. 1-3 and 17-19; the formulation is derived in docs/models.md).

The momentum balance of the sprung mass (which may swing on its roll/pitch pendulum) and the four
unsprung masses (points at the corners (x_i, y_i)) in the road plane rotating with the heading:
the 7-DOF horizontal model is the case of no pendulum (rigid body, zero pendulum mass).
"""

from __future__ import annotations

import math

from numba import njit

from ..layouts.plant import A_AX
from ..layouts.plant import A_AY
from ..layouts.plant import A_MX
from ..layouts.plant import A_MY
from ..layouts.plant import A_STEER
from ..params.packed import P_HP
from ..params.packed import P_HR
from ..params.packed import P_JZT
from ..params.packed import P_M
from ..params.packed import P_MT
from ..params.packed import P_SX
from ..params.packed import P_SY


@njit(cache=True, inline="always")
def planar_forcing(fsum, vel, m_p, vcg, pend, p):
    """Right-hand sides (x, y, yaw) of the planar momentum balance, without the mass matrix.

    fsum = (sum F_xg + drag, sum F_yg, M_z): yaw-frame tire forces plus drag (N) and their yaw
    moment about the body reference point (N m, eq. 19); vel = (u, v, r) of the reference point;
    m_p the mass on the pendulum (the sprung mass, kg; 0 for a rigid vehicle); vcg = (vx, vy) the
    velocity of its c.g. (m/s); pend = (m h_p sin(theta) q^2, m h_r sin(phi) p^2) its pendulum's
    centripetal forces (N). The rest of the mass, m_T - m_p, moves with the reference point;
    sum m_u x_i and sum m_u y_i put the unsprung masses at their corners.
    Returns (rx, ry, rz) in N, N and N m.
    """
    fx, fy, mz = fsum
    u, v, r = vel
    vx_cg, vy_cg = vcg
    pend_x, pend_y = pend
    rest = p[P_MT] - m_p
    sx = p[P_SX]
    sy = p[P_SY]
    rx = fx + pend_x + m_p * r * vy_cg + rest * r * v + r * r * sx
    ry = fy - pend_y - m_p * r * vx_cg - rest * r * u + r * r * sy
    rz = mz - sx * r * u - sy * r * v
    return rx, ry, rz


@njit(cache=True, inline="always")
def planar_solve(bx, by, rz, a11, a22, p):
    """Solve the planar block of the mass matrix (eq. 81) for (u', v', r'):

        a11 u' - sy r' = bx,   a22 v' + sx r' = by,   -sy u' + sx v' + J_zT r' = rz

    with sx, sy = sum m_u x_i, sum m_u y_i and J_zT the total yaw inertia. a11, a22 are the
    effective masses (m_T for a rigid vehicle; less where the sprung mass's roll or pitch takes
    part of the force, after eliminating p' and q'), bx, by the reduced forcing (N)."""
    sx = p[P_SX]
    sy = p[P_SY]
    r_dot = (rz + sy * bx / a11 - sx * by / a22) / (p[P_JZT] - sy * sy / a11 - sx * sx / a22)
    u_dot = (bx + sy * r_dot) / a11
    v_dot = (by - sx * r_dot) / a22
    return u_dot, v_dot, r_dot


@njit(cache=True, inline="always")
def global_velocity(u, v, yaw):
    """(X', Y') of the reference point in the ground frame from its yaw-frame velocity."""
    c = math.cos(yaw)
    s = math.sin(yaw)
    return u * c - v * s, u * s + v * c


@njit(cache=True, inline="always")
def store_planar(aux, u_dot, v_dot, vel, delta, p):
    """Planar accelerations of the reference point (a_x = u' - r v, a_y = v' + r u, m/s^2), the
    disturbance moments of eq. (71) and the steer angle into aux.

    The moments are the sprung mass's centripetal force m u r at the roll centre and its
    longitudinal inertia force at the pitch centre: M_x = h_r m u r, M_y = -h_p m a_x. The
    centripetal estimate (rather than the measured lateral acceleration, which also carries the
    body's reaction to its own tilting) keeps the AMC's eq. (80) free of a fast feedback loop; in
    a steady turn both are the same."""
    u, v, r = vel
    m = p[P_M]
    aux[A_AX] = u_dot - r * v
    aux[A_AY] = v_dot + r * u
    aux[A_MX] = p[P_HR] * m * r * u
    aux[A_MY] = -p[P_HP] * m * aux[A_AX]
    aux[A_STEER] = delta
