"""Compiled tire-force kernels: linear (eqs. 26-27), Pacejka '89 pure slip (eqs. 35-42) and
combined slip (eqs. 43-46).

These scalar numba functions are the single implementation used by the public tire classes and by
every vehicle model. Coefficients are passed in as one float64 array laid out by
:mod:`fullcar.layouts.tire` (``PX_*`` longitudinal, ``PY_*`` lateral); the values live in
``data/pacejka89.toml``.

Sign conventions (ISO 8855): positive slip ratio kappa is driving and gives positive Fx; positive
slip angle alpha means the wheel moves to the right of where it points and gives positive
(leftward) Fy.
"""

from __future__ import annotations

import math

from numba import njit

from ..layouts.tire import PX_A1
from ..layouts.tire import PX_A2
from ..layouts.tire import PX_A3
from ..layouts.tire import PX_A4
from ..layouts.tire import PX_A5
from ..layouts.tire import PX_A6
from ..layouts.tire import PX_A7
from ..layouts.tire import PX_A8
from ..layouts.tire import PX_C
from ..layouts.tire import PY_A1
from ..layouts.tire import PY_A2
from ..layouts.tire import PY_A3
from ..layouts.tire import PY_A4
from ..layouts.tire import PY_A5
from ..layouts.tire import PY_A6
from ..layouts.tire import PY_A7
from ..layouts.tire import PY_A8
from ..layouts.tire import PY_A9
from ..layouts.tire import PY_A10
from ..layouts.tire import PY_A11
from ..layouts.tire import PY_A12
from ..layouts.tire import PY_C
from .mf_kernels import mf_forces_slope

PERCENT = 100.0  # slip ratio -> percent
DEG = 180.0 / math.pi  # rad -> deg

# tire model codes used by the vehicle models --------------------------------------------------
TIRE_LINEAR = 0  # eqs. (26)-(27): stiffness scaled by F_z / F_z,static
TIRE_PACEJKA = 1
TIRE_COMBINED = 2
TIRE_LINEAR_FIXED = 3  # stiffness independent of the load (zero force in the air)
TIRE_MF = 4  # Magic Formula 6.1 / 5.2 from a property file, combined slip (mf_kernels)


@njit(cache=True, inline="always")
def _magic_and_slope(b, c, d, e, x, want):
    """Magic formula D sin(C atan(B(1-E)x + E atan(Bx))) (eqs. 35-36) at x (formula units) and,
    if ``want``, its derivative D cos(C theta) C psi' / (1 + psi^2) (psi = B(1-E)x + E atan(Bx),
    theta = atan(psi)); 0 otherwise."""
    bx = b * x
    psi = bx * (1.0 - e) + e * math.atan(bx)
    ct = c * math.atan(psi)
    y = d * math.sin(ct)
    dy = 0.0
    if want:
        dpsi = b * (1.0 - e) + e * b / (1.0 + bx * bx)
        dy = d * math.cos(ct) * c * dpsi / (1.0 + psi * psi)
    return y, dy


@njit(cache=True, inline="always")
def _magic(b, c, d, e, x):
    """Magic formula D sin(C atan(B(1-E)x + E atan(Bx))) (eqs. 35-36); x in formula units."""
    return _magic_and_slope(b, c, d, e, x, False)[0]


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
def pacejka_fx_slope(fz, kappa, mu, tc, want):
    """Pure longitudinal force, N (eqs. 35-40, H = V = 0), and, if ``want``, its slope
    dFx/dkappa, N per unit slip (else 0).

    fz: vertical load, N (<= 0 gives 0); kappa: slip ratio (fraction); mu: friction scale
    (peak D is scaled by mu, the slip stiffness B*C*D is kept).
    """
    if fz <= 0.0:
        return 0.0, 0.0
    c, d, bcd, e = pacejka_x_bcd(fz, tc)
    d *= mu
    if d <= 0.0 or bcd <= 0.0:
        return 0.0, 0.0
    b = bcd / (c * d)
    f, df = _magic_and_slope(b, c, d, e, kappa * PERCENT, want)
    return f, df * PERCENT


@njit(cache=True)
def pacejka_fx(fz, kappa, mu, tc):
    """Pure longitudinal force, N (:func:`pacejka_fx_slope` without the slope)."""
    return pacejka_fx_slope(fz, kappa, mu, tc, False)[0]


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
def pacejka_combined_slope(fz, phix, phiy, mu, camber, tc, want):
    """Combined-slip forces (Fx, Fy), N, by the theoretical-slip method of eqs. (43)-(46), and,
    if ``want``, dFx/dphix (N per unit slip; else 0).

    phix = V_sx / u_eff (the slip ratio with the wheel-centre speed as denominator), phiy =
    V_sy / u_eff = tan(alpha). The resultant slip phi = hypot(phix, phiy) is fed to the pure
    longitudinal formula as a slip ratio and to the lateral one as the slip angle atan(phi); each
    force takes its share phi_j / phi (eq. 46). At phi = 0 the ratio F(phi)/phi is replaced by its
    limit, the slip stiffness, so no epsilon enters. The camber shift Sv is added to Fy. With
    Fx = phix g(phi), g = F_x0(phi)/phi: dFx/dphix = g (1 - c^2) + c^2 F_x0'(phi), c = phix/phi.
    """
    if fz <= 0.0:
        return 0.0, 0.0, 0.0
    g = camber * DEG
    phi = math.sqrt(phix * phix + phiy * phiy)
    cx, dx, bcdx, ex = pacejka_x_bcd(fz, tc)
    cy, dy, bcdy, ey, sh, sv = pacejka_y_bcd(fz, g, tc)
    dx *= mu
    dy *= mu
    gx = 0.0
    gy = 0.0
    dfx = 0.0
    if phi < 1e-12:
        # limits of F(phi)/phi at phi -> 0: slope B*C*D per unit slip / per unit tan(alpha)
        if dx > 0.0 and bcdx > 0.0:
            gx = bcdx * PERCENT
            dfx = gx
        if dy > 0.0 and bcdy > 0.0:
            gy = bcdy * DEG
    else:
        if dx > 0.0 and bcdx > 0.0:
            f0, df0 = _magic_and_slope(bcdx / (cx * dx), cx, dx, ex, phi * PERCENT, want)
            gx = f0 / phi
            if want:
                c2 = phix * phix / (phi * phi)
                dfx = gx * (1.0 - c2) + c2 * PERCENT * df0
        if dy > 0.0 and bcdy > 0.0:
            gy = _magic(bcdy / (cy * dy), cy, dy, ey, math.atan(phi) * DEG + sh) / phi
    return phix * gx, phiy * gy + sv, dfx


@njit(cache=True)
def pacejka_combined(fz, phix, phiy, mu, camber, tc):
    """Combined-slip forces (Fx, Fy), N (:func:`pacejka_combined_slope` without the slope)."""
    fx, fy, _ = pacejka_combined_slope(fz, phix, phiy, mu, camber, tc, False)
    return fx, fy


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
def tire_forces_slope(code, fz, fz_static, slips, mu, camber, c_t, c_a, tc, want):
    """Dispatch on the tire model code; returns (Fx, Fy) in N in the wheel frame and, if
    ``want``, dFx/d(slip) in N per unit slip (else 0): with respect to kappa for the linear and
    pure-slip models, to phix for the combined one (the wheel's stiffness against its tire, used
    by the exponential wheel-spin integration).

    ``slips`` = (kappa, alpha, phix, phiy): the slip ratio (eq. 28) and slip angle (eq. 29, rad)
    feed the linear, pure-slip and Magic Formula models (``TIRE_MF``: its own combined slip,
    ``tc`` then the MF coefficient vector), the combined-slip inputs phix, phiy (eq. 45) the
    combined model. fz, fz_static in N; mu the friction scale; camber in rad; c_t (N) and c_a
    (N/rad) the linear tire's stiffnesses; tc the coefficient vector (layout ``PX_*``, ``PY_*``).
    """
    kappa, alpha, phix, phiy = slips
    if code == TIRE_LINEAR or code == TIRE_LINEAR_FIXED:
        # the fixed-stiffness tire is the load-scaled one at its static load while it touches
        load = fz if code == TIRE_LINEAR else (fz_static if fz > 0.0 else 0.0)
        fx, fy = linear_forces(load, fz_static, kappa, alpha, c_t, c_a)
        dfx = mu * load / fz_static * c_t if (want and load > 0.0) else 0.0
        return mu * fx, mu * fy, dfx
    if code == TIRE_PACEJKA:
        fx, dfx = pacejka_fx_slope(fz, kappa, mu, tc, want)
        return fx, pacejka_fy(fz, alpha, mu, camber, tc), dfx
    if code == TIRE_MF:
        return mf_forces_slope(fz, kappa, alpha, mu, camber, tc, want)
    return pacejka_combined_slope(fz, phix, phiy, mu, camber, tc, want)
