"""Per-corner kinematics and tire forces shared by the 14-DOF and 7-DOF horizontal models."""

from __future__ import annotations

import math

from numba import njit

from ..tires.kernels import TIRE_COMBINED, tire_forces_slope
from .layout import (
    A_ALPHA,
    A_DFXW,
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


@njit(cache=True, inline="always")
def corner_slips(u, v, r, xi, yi, cd, sd, radius, omega, vlow, need_alpha=True):
    """Slip kinematics of a corner (eqs. 28, 29, 45).

    Corner velocity in the yaw frame (u - r y_i, v + r x_i) is rotated into the wheel frame by
    the steer angle delta, given as cd = cos(delta), sd = sin(delta). Slip ratio (eq. 28) and
    slip angle (eq. 29, ISO sign: alpha = delta - atan(v_i/u_i) for forward motion) use
    max(|u_w|, v_low) as denominator, which regularises the slips at standstill
    (docs/models.md). Returns (u_w, den, wr, kappa, alpha, phix, phiy): wheel-frame forward
    speed and slip denominator (m/s), rolling speed r omega (m/s), slip ratio, slip angle (rad;
    NaN unless ``need_alpha``: the combined model works with tan(alpha) = phiy) and the
    combined-slip inputs of eq. (45).
    """
    ui = u - r * yi
    vi = v + r * xi
    uw = ui * cd + vi * sd
    vw = -ui * sd + vi * cd
    den = max(abs(uw), vlow)
    alpha = -math.atan(vw / den) if need_alpha else math.nan
    wr = radius * omega
    slip_v = wr - uw
    kappa = slip_v / max(max(abs(wr), abs(uw)), vlow)
    return uw, den, wr, kappa, alpha, slip_v / den, -vw / den


@njit(cache=True)
def corner_forces(i, tire, u, v, r, xi, yi, cd, sd, fz, radius, omega, mu_road, p, tc,
                  want=False):
    """Slip (:func:`corner_slips`) and tire forces of corner ``i``.

    Returns (fx, fy, fxg, fyg, alpha, kappa, dfxw): wheel-frame forces, ground (yaw-frame) forces
    (eq. 4), all in N, slip angle in rad, slip ratio and, if ``want``, R dFx/domega (N s: the
    tire's resistance to a change of wheel speed, the slip slope of the tire model times the
    slip's derivative; 0 otherwise). Without ``want`` the combined model skips the slip angle
    (NaN), which it does not use.
    """
    vlow = p[P_VLOW]
    uw, den, wr, kappa, alpha, phix, phiy = corner_slips(u, v, r, xi, yi, cd, sd, radius, omega,
                                                         vlow, want or tire != TIRE_COMBINED)
    mu = p[P_FRICTION] * mu_road
    fx, fy, dfx = tire_forces_slope(
        tire, fz, p[P_FZS + i], kappa, alpha, phix, phiy, mu, 0.0, p[P_CT + i], p[P_CA + i], tc,
        want
    )
    fxg = fx * cd - fy * sd
    fyg = fx * sd + fy * cd
    dfxw = 0.0
    if want:
        if tire == TIRE_COMBINED:
            dslip = radius / den  # d(phix)/d(omega)
        else:
            # d(kappa)/d(omega) with kappa = slip_v / max(|r omega|, |u_w|, v_low)
            dk = max(max(abs(wr), abs(uw)), vlow)
            dslip = radius / dk
            if abs(wr) >= abs(uw) and abs(wr) >= vlow:
                dslip -= kappa * radius * (1.0 if wr >= 0.0 else -1.0) / dk
        dfxw = radius * dfx * dslip
    return fx, fy, fxg, fyg, alpha, kappa, dfxw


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


@njit(cache=True)
def wheel_torque_slope(cmd, omega, fz, radius, p):
    """d(tau)/d(omega) of :func:`wheel_torque`, N m s: the brake and rolling-resistance fade
    below v_low / r_o (0 above it and for drive torques)."""
    w_eps = p[P_VLOW] / p[P_RO]
    if abs(omega) >= w_eps:
        return 0.0
    d = 0.0
    if cmd < 0.0:
        d = max(cmd, -p[P_MAXBRAKE]) / w_eps
    if p[P_CRR] > 0.0 and fz > 0.0:
        d -= p[P_CRR] * fz * radius / w_eps
    return d


@njit(cache=True, inline="always")
def store_corner(aux, i, fz, fx, fy, fxg, fyg, alpha, kappa, tau, fact):
    """Write corner i's loads, forces, slips, torque and active force into the aux outputs
    (the wheel-speed slope A_DFXW is written by the caller when computed)."""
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


@njit(cache=True, inline="always")
def rhs_corner_forces(aux, reuse, full, i, tire, u, v, r, xi, yi, cd, sd, fz, radius, omega,
                      mu_road, p, tc):
    """:func:`corner_forces` as a right-hand side calls it. ``reuse``: the state and maneuver
    inputs are those of the last call and only the commands changed; the tire forces do not depend
    on them (torques act on the wheel spin, active forces on the suspension), so the forces stored
    in aux are returned. ``full``: also store R dFx/domega in aux (A_DFXW) for the exponential
    wheel-spin step. Returns (fx, fy, fxg, fyg, alpha, kappa)."""
    if reuse:
        return load_corner(aux, i)
    fx, fy, fxg, fyg, alpha, kappa, dfxw = corner_forces(i, tire, u, v, r, xi, yi, cd, sd, fz,
                                                         radius, omega, mu_road, p, tc, full)
    if full:
        aux[A_DFXW + i] = dfxw
    return fx, fy, fxg, fyg, alpha, kappa
