"""Per-corner kinematics and tire forces shared by the 14-DOF and 7-DOF horizontal models."""

from __future__ import annotations

import math

from numba import njit

from ..tires.kernels import tire_forces
from .layout import (
    A_ALPHA,
    A_FACT,
    A_FX,
    A_FXG,
    A_FY,
    A_FYG,
    A_FZ,
    A_KAPPA,
    A_TORQUE,
    P_CA,
    P_CRR,
    P_CT,
    P_FRICTION,
    P_FZS,
    P_MAXBRAKE,
    P_MAXDRIVE,
    P_RO,
    P_VLOW,
)


@njit(cache=True)
def corner_forces(i, tire, u, v, r, xi, yi, cd, sd, fz, radius, omega, mu_road, p, tc):
    """Slip and tire forces of corner ``i``.

    Corner velocity in the yaw frame (u - r y_i, v + r x_i) is rotated into the wheel frame by
    the steer angle delta, given as cd = cos(delta), sd = sin(delta). Slip ratio (eq. 28) and
    slip angle (eq. 29, ISO sign: alpha = delta - atan(v_i/u_i) for forward motion) use
    max(|u_w|, v_low) as denominator, which
    regularises the slips at standstill (docs/models.md). Combined-slip inputs follow eq. (45).

    Returns (fx, fy, fxg, fyg, alpha, kappa): wheel-frame forces, ground (yaw-frame) forces
    (eq. 4), all in N, slip angle in rad and slip ratio.
    """
    ui = u - r * yi
    vi = v + r * xi
    uw = ui * cd + vi * sd
    vw = -ui * sd + vi * cd
    vlow = p[P_VLOW]
    den = max(abs(uw), vlow)
    alpha = -math.atan(vw / den)
    wr = radius * omega
    slip_v = wr - uw
    kappa = slip_v / max(max(abs(wr), abs(uw)), vlow)
    phix = slip_v / den
    phiy = -vw / den
    mu = p[P_FRICTION] * mu_road
    fx, fy = tire_forces(
        tire, fz, p[P_FZS + i], kappa, alpha, phix, phiy, mu, 0.0, p[P_CT + i], p[P_CA + i], tc
    )
    fxg = fx * cd - fy * sd
    fyg = fx * sd + fy * cd
    return fx, fy, fxg, fyg, alpha, kappa


@njit(cache=True)
def wheel_torque(cmd, omega, fz, radius, p):
    """Torque applied to a wheel, N m, from the commanded torque ``cmd`` (eq. 21: drive +,
    brake -), clipped to the vehicle's limits.

    A brake torque opposes rotation and fades linearly to zero below the wheel speed
    v_low / r_o, so a braked car comes to rest instead of spinning its wheels backwards;
    rolling resistance acts the same way with magnitude c_rr F_z r.
    """
    w_eps = p[P_VLOW] / p[P_RO]
    s = omega / w_eps
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    if cmd >= 0.0:
        tau = min(cmd, p[P_MAXDRIVE])
    else:
        tau = max(cmd, -p[P_MAXBRAKE]) * s
    if p[P_CRR] > 0.0 and fz > 0.0:
        tau -= p[P_CRR] * fz * radius * s
    return tau


@njit(cache=True, inline="always")
def store_corner(aux, i, fz, fx, fy, fxg, fyg, alpha, kappa, tau, fact):
    """Write corner i's loads, forces, slips, torque and active force into the aux outputs."""
    aux[A_FZ + i] = fz
    aux[A_FX + i] = fx
    aux[A_FY + i] = fy
    aux[A_FXG + i] = fxg
    aux[A_FYG + i] = fyg
    aux[A_ALPHA + i] = alpha
    aux[A_KAPPA + i] = kappa
    aux[A_TORQUE + i] = tau
    aux[A_FACT + i] = fact


@njit(cache=True, inline="always")
def load_corner(aux, i):
    """Corner i's forces and slips as stored by :func:`store_corner`:
    (fx, fy, fxg, fyg, alpha, kappa)."""
    return (aux[A_FX + i], aux[A_FY + i], aux[A_FXG + i], aux[A_FYG + i], aux[A_ALPHA + i],
            aux[A_KAPPA + i])
