"""Per-corner kinematics, tire forces and wheel torques shared by the 14-DOF and 7-DOF horizontal
models: each equation of a corner is written here once."""

from __future__ import annotations

import math
from collections import namedtuple

from .._jit import njit
from ..layouts.plant import A_ALPHA
from ..layouts.plant import A_DFX
from ..layouts.plant import A_DFXW
from ..layouts.plant import A_FACT
from ..layouts.plant import A_FX
from ..layouts.plant import A_FXG
from ..layouts.plant import A_FY
from ..layouts.plant import A_FYG
from ..layouts.plant import A_FZ
from ..layouts.plant import A_KAPPA
from ..layouts.plant import A_MU
from ..layouts.plant import A_PHIX
from ..layouts.plant import A_PHIY
from ..layouts.plant import A_TORQUE
from ..layouts.plant import N_FRONT
from ..layouts.tire import MF_MIRROR
from ..params.packed import P_CA
from ..params.packed import P_CRR
from ..params.packed import P_CT
from ..params.packed import P_FRICTION
from ..params.packed import P_FZS
from ..params.packed import P_JW
from ..params.packed import P_MAXBRAKE
from ..params.packed import P_MAXDRIVE
from ..params.packed import P_RO
from ..params.packed import P_VLOW
from ..params.packed import P_XI
from ..params.packed import P_YI
from ..tires.kernels import TIRE_COMBINED
from ..tires.kernels import TIRE_MF
from ..tires.kernels import TIRE_PACEJKA
from ..tires.kernels import combined_slope
from ..tires.kernels import other_forces_slope
from ..tires.kernels import pure_slope
from ..tires.kernels import x_coefficients
from ..tires.kernels import y_coefficients

CornerState = namedtuple("CornerState", ["i", "uw", "vw", "cos_steer", "sin_steer", "fz",
                                         "radius", "omega", "mu_road"])
"""What a corner's tire sees: corner index i, the wheel-frame velocity of the wheel centre (uw
forward, vw left; m/s), the steer angle as its cosine and sine, the vertical load fz (N), the
rolling radius (m), the wheel spin omega (rad/s) and the road's friction multiplier."""


@njit(cache=True, inline="always")
def loaded_radius(r0, xt):
    """Rolling radius r_o - x_t of a tire compressed by x_t (m); r_o in the air (x_t <= 0)
    (thesis-notes: r_i = r_o minus the tire deflection)."""
    return r0 - (xt if xt > 0.0 else 0.0)


@njit(cache=True, inline="always")
def corner_steer(i, cos_delta, sin_delta):
    """(cos, sin) of corner i's steer angle: the front road-wheel angle delta at the front
    corners, zero at the rear."""
    if i < N_FRONT:
        return cos_delta, sin_delta
    return 1.0, 0.0


@njit(cache=True, inline="always")
def corner_state(i, vel, scrub, steer, fz, radius, omega, mu_road, p):
    """:data:`CornerState` of corner i from the planar velocity vel = (u, v, r) of the body
    reference point (m/s, m/s, rad/s), the contact patch's own velocity scrub = (du, dv) in the
    yaw frame (m/s: the suspension kinematics, 0 for a rigid corner) and steer = (cos, sin) of
    the corner's steer angle.

    The contact moves at (u - r y_i + du, v + r x_i + dv) in the yaw frame (eq. 4's geometry);
    rotated by the steer angle into the wheel frame."""
    u, v, r = vel
    du, dv = scrub
    cd, sd = steer
    ui = u - r * p[P_YI + i] + du
    vi = v + r * p[P_XI + i] + dv
    return CornerState(i, ui * cd + vi * sd, -ui * sd + vi * cd, cd, sd, fz, radius, omega,
                       mu_road)


@njit(cache=True, inline="always")
def corner_slips(c, vlow, need_alpha):
    """Slip kinematics of corner state c (eqs. 28, 29, 45).

    Slip ratio (eq. 28) and slip angle (eq. 29, ISO sign: alpha = delta - atan(v_i/u_i) for
    forward motion) use max(|u_w|, v_low) as denominator, which regularises the slips at
    standstill (docs/models.md). Returns (den, wr, kappa, alpha, phix, phiy): the slip
    denominator (m/s), rolling speed r omega (m/s), slip ratio, slip angle (rad; NaN unless
    ``need_alpha``: the combined model works with tan(alpha) = phiy) and the combined-slip
    inputs of eq. (45).
    """
    uw = c.uw
    den = max(abs(uw), vlow)
    alpha = -math.atan(c.vw / den) if need_alpha else math.nan
    wr = c.radius * c.omega
    slip_v = wr - uw
    kappa = slip_v / max(max(abs(wr), abs(uw)), vlow)
    return den, wr, kappa, alpha, slip_v / den, -c.vw / den


@njit(cache=True, inline="always")
def store_slips(aux, c, tire, p, need_alpha):
    """Write the tire inputs of corner state c into aux: load, slip ratio, slip angle (NaN
    unless ``need_alpha`` or the tire is not the combined one, which works with tan(alpha) =
    phiy), the combined-slip inputs (eqs. 28, 29, 45; :func:`corner_slips`) and the friction
    scale (vehicle times road), for :func:`corner_tires`."""
    i = c.i
    _, _, kappa, alpha, phix, phiy = corner_slips(c, p[P_VLOW], need_alpha or
                                                  tire != TIRE_COMBINED)
    aux[A_FZ + i] = c.fz
    aux[A_KAPPA + i] = kappa
    aux[A_ALPHA + i] = alpha
    aux[A_PHIX + i] = phix
    aux[A_PHIY + i] = phiy
    aux[A_MU + i] = p[P_FRICTION] * c.mu_road


@njit(cache=True, error_model="numpy")
def corner_tires(tire, n, aux, p, tc, want):
    """Tire forces of the n corners from the inputs :func:`store_slips` wrote: wheel-frame Fx,
    Fy (N) and dFx/d(slip) (N per unit slip; with respect to kappa, or phix for the combined
    model) into aux (``A_FX``, ``A_FY``, ``A_DFX``).

    The Pacejka '89 models run as one lane loop over the corners (structure of arrays in aux,
    branch-free per-element functions with :mod:`fullcar.vmath`'s atan/sin/cos, so that LLVM
    vectorises it: docs/performance.md); the others corner by corner through
    :func:`~fullcar.tires.kernels.other_forces_slope` (``want``: their slope, else 0)."""
    if tire == TIRE_COMBINED or tire == TIRE_PACEJKA:
        cx = x_coefficients(tc)
        cy = y_coefficients(tc)
        if tire == TIRE_COMBINED:
            for i in range(n):
                fx, fy, dfx = combined_slope(aux[A_FZ + i], aux[A_PHIX + i], aux[A_PHIY + i],
                                             aux[A_MU + i], 0.0, cx, cy)
                aux[A_FX + i] = fx
                aux[A_FY + i] = fy
                aux[A_DFX + i] = dfx
        else:
            for i in range(n):
                fx, fy, dfx = pure_slope(aux[A_FZ + i], aux[A_KAPPA + i], aux[A_ALPHA + i],
                                         aux[A_MU + i], 0.0, cx, cy)
                aux[A_FX + i] = fx
                aux[A_FY + i] = fy
                aux[A_DFX + i] = dfx
        return
    for i in range(n):
        m = mirrored(tire, tc, p[P_YI + i])
        slips = (aux[A_KAPPA + i], m * aux[A_ALPHA + i], aux[A_PHIX + i], m * aux[A_PHIY + i])
        fx, fy, dfx = other_forces_slope(tire, aux[A_FZ + i], p[P_FZS + i], slips, aux[A_MU + i],
                                         0.0, p[P_CT + i], p[P_CA + i], tc, want)
        aux[A_FX + i] = fx
        aux[A_FY + i] = m * fy
        aux[A_DFX + i] = dfx


@njit(cache=True, inline="always")
def mirrored(tire, tc, y):
    """-1.0 where a corner at lateral position y (m, left positive) uses its property file's tire
    mirrored (a Magic Formula file for the other side of the car, TYRESIDE; docs/tires.md), else
    1.0: the mirrored tire sees the slip angle and camber with their signs changed and gives Fy
    (and Mx, Mz) with its sign changed, Fx and My unchanged."""
    if tire != TIRE_MF:
        return 1.0
    side = tc[MF_MIRROR]  # 1: the file is for the left side, -1 for the right, 0 symmetric
    if (side > 0.0 and y < 0.0) or (side < 0.0 and y > 0.0):
        return -1.0
    return 1.0


@njit(cache=True, inline="always")
def wheel_slope(c, tire, dfx, kappa, p):
    """R dFx/domega of corner state c, N s: the tire's resistance to a change of wheel speed,
    its slip slope dfx (N per unit slip, :func:`corner_tires`) times the slip's derivative with
    respect to omega (of phix = slip_v / den for the combined model, else of kappa = slip_v /
    max(|r omega|, |u_w|, v_low))."""
    vlow = p[P_VLOW]
    radius = c.radius
    uw = c.uw
    den = max(abs(uw), vlow)
    wr = radius * c.omega
    if tire == TIRE_COMBINED:
        dslip = radius / den  # d(phix)/d(omega)
    else:
        dk = max(max(abs(wr), abs(uw)), vlow)
        dslip = radius / dk
        if abs(wr) >= abs(uw) and abs(wr) >= vlow:
            dslip -= kappa * radius * (1.0 if wr >= 0.0 else -1.0) / dk
    return radius * dfx * dslip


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
def store_corner(aux, i, fz, forces, tau, fact):
    """Write corner i's load, forces = (fx, fy, fxg, fyg, alpha, kappa), torque and active force
    into the aux outputs (the wheel-speed slope A_DFXW is written where it is computed)."""
    fx, fy, fxg, fyg, alpha, kappa = forces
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
def corner_outputs(aux, reuse, full, c, tire, cmd, fact, p):
    """Everything a horizontal model needs from corner state c once :func:`corner_tires` has
    run: the ground (yaw-frame) forces of its tire (eq. 4), the torque applied to its wheel for
    the command ``cmd`` (N m) and the wheel's spin acceleration J_w omega' = -F_x r + tau (eqs.
    5, 21); the corner's outputs (with the active force ``fact``, N) are stored in aux. Returns
    (fxg, fyg, omega_dot): N, N, rad/s^2.

    ``reuse``: the state and maneuver inputs are those of the last call and only the commands
    changed; the tire forces do not depend on them (torques act on the wheel spin, active forces
    on the suspension), so the forces and slopes stored in aux stand. ``full`` (and not reuse):
    also store R dFx/domega (A_DFXW, :func:`wheel_slope`) for the exponential wheel-spin step.
    """
    i = c.i
    fx = aux[A_FX + i]
    fy = aux[A_FY + i]
    cd = c.cos_steer
    sd = c.sin_steer
    fxg = fx * cd - fy * sd
    fyg = fx * sd + fy * cd
    if full and not reuse:
        aux[A_DFXW + i] = wheel_slope(c, tire, aux[A_DFX + i], aux[A_KAPPA + i], p)
    tau = wheel_torque(cmd, c.omega, c.fz, c.radius, p)
    aux[A_FXG + i] = fxg
    aux[A_FYG + i] = fyg
    aux[A_TORQUE + i] = tau
    aux[A_FACT + i] = fact
    return fxg, fyg, (-fx * c.radius + tau) / p[P_JW]
