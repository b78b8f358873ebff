"""Compiled tire-force kernels: linear (eqs. 26-27), Pacejka '89 pure slip (eqs. 35-42) and
combined slip (eqs. 43-46).

These scalar numba functions are the single implementation used by the public tire classes and by
every vehicle model. Coefficients are passed in as one float64 array laid out by the index
constants below (``PX_*`` longitudinal, ``PY_*`` lateral); the values live in
``data/pacejka89.toml``.

Sign conventions (ISO 8855): positive slip ratio kappa is driving and gives positive Fx; positive
slip angle alpha means the wheel moves to the right of where it points and gives positive
(leftward) Fy.
"""

from __future__ import annotations

import math

from numba import njit

# layout of the coefficient array ------------------------------------------------------------
PX_C, PX_A1, PX_A2, PX_A3, PX_A4, PX_A5, PX_A6, PX_A7, PX_A8 = range(9)
PY_OFFSET = 9
PY_C, PY_A1, PY_A2, PY_A3, PY_A4, PY_A5, PY_A6, PY_A7, PY_A8, PY_A9, PY_A10, PY_A11, PY_A12 = (
    PY_OFFSET + i for i in range(13)
)
N_COEFFS = PY_OFFSET + 13

PERCENT = 100.0  # slip ratio -> percent
DEG = 180.0 / math.pi  # rad -> deg

# tire model codes used by the vehicle models --------------------------------------------------
TIRE_LINEAR = 0
TIRE_PACEJKA = 1
TIRE_COMBINED = 2


@njit(cache=True, inline="always")
def _magic(b, c, d, e, x):
    """Magic formula D sin(C atan(B(1-E)x + E atan(Bx))) (eqs. 35-36); x in formula units."""
    bx = b * x
    return d * math.sin(c * math.atan(bx * (1.0 - e) + e * math.atan(bx)))


@njit(cache=True, inline="always")
def _magic_slope(b, c, d, e, x):
    """d/dx of the magic formula at x (formula units): D cos(C theta) C psi' / (1 + psi^2)
    with psi = B(1-E)x + E atan(Bx), theta = atan(psi)."""
    bx = b * x
    psi = bx * (1.0 - e) + e * math.atan(bx)
    dpsi = b * (1.0 - e) + e * b / (1.0 + bx * bx)
    return d * math.cos(c * math.atan(psi)) * c * dpsi / (1.0 + psi * psi)


@njit(cache=True)
def pacejka_x_bcd(fz_n, tc):
    """Longitudinal C, D (N) and slope B*C*D (N per percent) at load ``fz_n`` (N), mu = 1."""
    f = fz_n * 1e-3
    c = tc[PX_C]
    d = tc[PX_A1] * f * f + tc[PX_A2] * f
    bcd = (tc[PX_A3] * f * f + tc[PX_A4] * f) / math.exp(tc[PX_A5] * f)
    e = tc[PX_A6] * f * f + tc[PX_A7] * f + tc[PX_A8]
    return c, d, bcd, e


@njit(cache=True)
def pacejka_y_bcd(fz_n, camber_deg, tc):
    """Lateral C, D (N), slope B*C*D (N per degree), E, Sh (deg) and Sv (N) at load ``fz_n``."""
    f = fz_n * 1e-3
    c = tc[PY_C]
    d = tc[PY_A1] * f * f + tc[PY_A2] * f
    bcd = tc[PY_A3] * math.sin(tc[PY_A4] * math.atan(tc[PY_A5] * f))
    bcd *= 1.0 - tc[PY_A12] * abs(camber_deg)
    e = tc[PY_A6] * f * f + tc[PY_A7] * f + tc[PY_A8]
    sh = tc[PY_A9] * camber_deg
    sv = (tc[PY_A10] * f * f + tc[PY_A11] * f) * camber_deg
    return c, d, bcd, e, sh, sv


@njit(cache=True)
def pacejka_fx(fz, kappa, mu, tc):
    """Pure longitudinal force, N (eqs. 35-40, H = V = 0).

    fz: vertical load, N (<= 0 gives 0); kappa: slip ratio (fraction); mu: friction scale
    (peak D is scaled by mu, the slip stiffness B*C*D is kept).
    """
    if fz <= 0.0:
        return 0.0
    c, d, bcd, e = pacejka_x_bcd(fz, tc)
    d *= mu
    if d <= 0.0 or bcd <= 0.0:
        return 0.0
    b = bcd / (c * d)
    return _magic(b, c, d, e, kappa * PERCENT)


@njit(cache=True)
def pacejka_fy(fz, alpha, mu, camber, tc):
    """Pure lateral force, N (eqs. 35-42).

    fz: load, N; alpha: slip angle, rad; camber: rad (shifts H = a9 gamma, V, eq. 41-42).
    """
    if fz <= 0.0:
        return 0.0
    g = camber * DEG
    c, d, bcd, e, sh, sv = pacejka_y_bcd(fz, g, tc)
    d *= mu
    if d <= 0.0 or bcd <= 0.0:
        return 0.0
    b = bcd / (c * d)
    return _magic(b, c, d, e, alpha * DEG + sh) + sv


@njit(cache=True)
def pacejka_combined(fz, phix, phiy, mu, camber, tc):
    """Combined-slip forces (Fx, Fy), N, by the theoretical-slip method of eqs. (43)-(46).

    phix = V_sx / u_eff (the slip ratio with the wheel-centre speed as denominator), phiy =
    V_sy / u_eff = tan(alpha). The resultant slip phi = hypot(phix, phiy) is fed to the pure
    longitudinal formula as a slip ratio and to the lateral one as the slip angle atan(phi); each
    force takes its share phi_j / phi (eq. 46). At phi = 0 the ratio F(phi)/phi is replaced by its
    limit, the slip stiffness, so no epsilon enters. The camber shift Sv is added to Fy.
    """
    if fz <= 0.0:
        return 0.0, 0.0
    g = camber * DEG
    phi = math.sqrt(phix * phix + phiy * phiy)
    cx, dx, bcdx, ex = pacejka_x_bcd(fz, tc)
    cy, dy, bcdy, ey, sh, sv = pacejka_y_bcd(fz, g, tc)
    dx *= mu
    dy *= mu
    gx = 0.0
    gy = 0.0
    if phi < 1e-12:
        # limits of F(phi)/phi at phi -> 0: slope B*C*D per unit slip / per unit tan(alpha)
        if dx > 0.0 and bcdx > 0.0:
            gx = bcdx * PERCENT
        if dy > 0.0 and bcdy > 0.0:
            gy = bcdy * DEG
    else:
        if dx > 0.0 and bcdx > 0.0:
            gx = _magic(bcdx / (cx * dx), cx, dx, ex, phi * PERCENT) / phi
        if dy > 0.0 and bcdy > 0.0:
            gy = _magic(bcdy / (cy * dy), cy, dy, ey, math.atan(phi) * DEG + sh) / phi
    return phix * gx, phiy * gy + sv


@njit(cache=True)
def linear_forces(fz, fz_static, kappa, alpha, c_t, c_a):
    """Linear tire (eqs. 26-27): Fx = Fz/Fz,static * C_t * kappa, Fy = Fz/Fz,static * C_a * alpha.

    Sign of Fy follows ISO (positive alpha -> positive Fy), i.e. eq. (27) with the thesis's
    alpha_y = -alpha. fz <= 0 gives zero force.
    """
    if fz <= 0.0:
        return 0.0, 0.0
    ratio = fz / fz_static
    return ratio * c_t * kappa, ratio * c_a * alpha


@njit(cache=True)
def longitudinal_slope(code, fz, fz_static, kappa, phix, phiy, mu, c_t, tc):
    """dFx/d(slip) at the given slips, N per unit slip: with respect to kappa for the linear and
    pure-slip models, to phix (the combined model's longitudinal slip, eq. 45) for the combined
    one. Derivative of :func:`tire_forces`'s Fx (eqs. 26, 35-40, 43-46); zero camber. Used for
    the exponential integration of the wheel spins (the local stiffness of a wheel against its
    tire). fz <= 0 gives 0."""
    if fz <= 0.0:
        return 0.0
    if code == TIRE_LINEAR:
        return mu * fz / fz_static * c_t
    cx, dx, bcdx, ex = pacejka_x_bcd(fz, tc)
    dx *= mu
    if dx <= 0.0 or bcdx <= 0.0:
        return 0.0
    bx = bcdx / (cx * dx)
    if code == TIRE_PACEJKA:
        return PERCENT * _magic_slope(bx, cx, dx, ex, kappa * PERCENT)
    phi = math.sqrt(phix * phix + phiy * phiy)
    if phi < 1e-12:
        return bcdx * PERCENT
    gx = _magic(bx, cx, dx, ex, phi * PERCENT) / phi
    c2 = phix * phix / (phi * phi)
    return gx * (1.0 - c2) + c2 * PERCENT * _magic_slope(bx, cx, dx, ex, phi * PERCENT)


@njit(cache=True)
def tire_forces(code, fz, fz_static, kappa, alpha, phix, phiy, mu, camber, c_t, c_a, tc):
    """Dispatch on the tire model code; returns (Fx, Fy) in N in the wheel frame.

    ``kappa`` (eq. 28) and ``alpha`` (eq. 29) feed the linear and pure-slip models, ``phix`` and
    ``phiy`` (eq. 45) the combined model.
    """
    if code == TIRE_LINEAR:
        fx, fy = linear_forces(fz, fz_static, kappa, alpha, c_t, c_a)
        return mu * fx, mu * fy
    if code == TIRE_PACEJKA:
        return pacejka_fx(fz, kappa, mu, tc), pacejka_fy(fz, alpha, mu, camber, tc)
    return pacejka_combined(fz, phix, phiy, mu, camber, tc)
