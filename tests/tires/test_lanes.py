"""The tire lane loop of the vehicle models (``models.corner.corner_tires``): the four corners'
Pacejka '89 forces in one SIMD loop over the auxiliary outputs.

Checked against (1) the per-corner scalar dispatch (``tire_forces_slope``) bit for bit (the
same per-element functions serve both), (2) an independent NumPy evaluation of eqs. (35)-(46)
written here with NumPy's own atan/sin/cos, branches and all, including the edge cases the
branch-free code handles by selects (no load, non-positive D or BCD, zero resultant slip), and
(3) the compiled code: the loop must be vectorised (packed double instructions), which a
change such as passing an array into one of the inlined per-element functions silently undoes.
"""

from __future__ import annotations

import math
import platform
import re

import numpy as np
import pytest
from numba import njit

from fullcar.layouts import plant as LP
from fullcar.layouts import tire as LT
from fullcar.models.corner import corner_tires
from fullcar.tires.kernels import TIRE_COMBINED
from fullcar.tires.kernels import TIRE_PACEJKA
from fullcar.tires.kernels import tire_forces_slope
from fullcar.tires.models import load_pacejka_coefficients

TC = load_pacejka_coefficients()


def _cases(seed=1, n=4000):
    """(fz, kappa, alpha, phix, phiy, mu): random operating points and the edge cases."""
    rng = np.random.default_rng(seed)
    fz = rng.uniform(-500.0, 9000.0, n)
    kappa = rng.normal(0.0, 0.2, n)
    alpha = rng.normal(0.0, 0.2, n)
    phix = rng.normal(0.0, 0.2, n)
    phiy = np.tan(alpha)
    mu = rng.uniform(0.1, 1.2, n)
    edge = [(0.0, 0.1, 0.1, 0.1, 0.1, 1.0), (-10.0, 0.1, 0.1, 0.1, 0.1, 1.0),
            (4000.0, 0.0, 0.0, 0.0, 0.0, 1.0), (4000.0, 1e-14, 0.0, 1e-14, 1e-14, 1.0),
            (4000.0, 0.05, 0.05, 0.05, 0.05, 0.0), (4000.0, 5.0, 1.4, 50.0, 30.0, 1.0),
            (1e-3, 0.1, 0.1, 0.1, 0.1, 1.0), (60000.0, 0.1, 0.1, 0.1, 0.1, 1.0)]
    e = np.array(edge).T
    return [np.concatenate([a, b]) for a, b in zip((fz, kappa, alpha, phix, phiy, mu), e,
                                                    strict=True)]


@njit
def _lanes(code, fz, kappa, alpha, phix, phiy, mu, p, out):
    aux = np.zeros(LP.N_AUX)
    for k in range(0, fz.size - 3, 4):
        for i in range(4):
            aux[LP.A_FZ + i] = fz[k + i]
            aux[LP.A_KAPPA + i] = kappa[k + i]
            aux[LP.A_ALPHA + i] = alpha[k + i]
            aux[LP.A_PHIX + i] = phix[k + i]
            aux[LP.A_PHIY + i] = phiy[k + i]
            aux[LP.A_MU + i] = mu[k + i]
        corner_tires(code, 4, aux, p, TC, True)
        for i in range(4):
            out[0, k + i] = aux[LP.A_FX + i]
            out[1, k + i] = aux[LP.A_FY + i]
            out[2, k + i] = aux[LP.A_DFX + i]


@njit
def _scalar(code, fz, kappa, alpha, phix, phiy, mu, out):
    for k in range(fz.size):
        out[0, k], out[1, k], out[2, k] = tire_forces_slope(
            code, fz[k], 4000.0, (kappa[k], alpha[k], phix[k], phiy[k]), mu[k], 0.0, 1.0, 1.0,
            TC, True)


def _run(fn, code, cases, *extra):
    n = cases[0].size // 4 * 4
    out = np.full((3, n), np.nan)
    fn(code, *[c[:n] for c in cases], *extra, out)
    return out


@pytest.mark.parametrize("code", [TIRE_COMBINED, TIRE_PACEJKA])
def test_lane_loop_equals_per_corner_dispatch_bit_for_bit(code):
    cases = _cases()
    lanes = _run(_lanes, code, cases, np.zeros(200))
    scalar = _run(_scalar, code, cases)
    assert np.all(np.isfinite(lanes))
    assert np.array_equal(lanes, scalar)


def _magic(b, c, d, e, x):
    bx = b * x
    psi = bx * (1 - e) + e * np.arctan(bx)
    th = np.arctan(psi)
    dpsi = b * (1 - e) + e * b / (1 + bx * bx)
    return d * np.sin(c * th), d * np.cos(c * th) * c * dpsi / (1 + psi * psi)


def _coeffs(fz_n, mu):
    """Eqs. (37)-(42) at zero camber, written from the thesis's table layout."""
    f = fz_n / 1000.0
    x = {k: TC[getattr(LT, "PX_" + k.upper())] for k in ["c"] + [f"a{j}" for j in range(1, 9)]}
    y = {k: TC[getattr(LT, "PY_" + k.upper())] for k in ["c"] + [f"a{j}" for j in range(1, 13)]}
    dx = (x["a1"] * f**2 + x["a2"] * f) * mu
    bcdx = (x["a3"] * f**2 + x["a4"] * f) / math.exp(x["a5"] * f)
    ex = x["a6"] * f**2 + x["a7"] * f + x["a8"]
    dy = (y["a1"] * f**2 + y["a2"] * f) * mu
    bcdy = y["a3"] * math.sin(y["a4"] * math.atan(y["a5"] * f))
    ey = y["a6"] * f**2 + y["a7"] * f + y["a8"]
    return (x["c"], dx, bcdx, ex), (y["c"], dy, bcdy, ey)


def _reference(code, fz, kappa, alpha, phix, phiy, mu):
    """(Fx, Fy, dFx/dslip) by the thesis's equations with branches, one point at a time."""
    if fz <= 0:
        return 0.0, 0.0, 0.0
    (cx, dx, bcdx, ex), (cy, dy, bcdy, ey) = _coeffs(fz, mu)
    okx = dx > 0 and bcdx > 0
    oky = dy > 0 and bcdy > 0
    if code == TIRE_PACEJKA:
        fx, dfx = _magic(bcdx / (cx * dx), cx, dx, ex, 100 * kappa) if okx else (0.0, 0.0)
        fy = _magic(bcdy / (cy * dy), cy, dy, ey, math.degrees(alpha))[0] if oky else 0.0
        return fx, fy, 100 * dfx
    phi = math.hypot(phix, phiy)
    if phi < 1e-12:  # F(phi)/phi -> the slip stiffness
        gx = 100 * bcdx if okx else 0.0
        gy = math.degrees(1.0) * bcdy if oky else 0.0
        return phix * gx, phiy * gy, gx
    gx = dfx = gy = 0.0
    if okx:
        f0, df0 = _magic(bcdx / (cx * dx), cx, dx, ex, 100 * phi)
        gx = f0 / phi
        c2 = (phix / phi) ** 2
        dfx = gx * (1 - c2) + c2 * 100 * df0
    if oky:
        gy = _magic(bcdy / (cy * dy), cy, dy, ey, math.degrees(math.atan(phi)))[0] / phi
    return phix * gx, phiy * gy, dfx


@pytest.mark.parametrize("code", [TIRE_COMBINED, TIRE_PACEJKA])
def test_lane_loop_against_independent_formulas(code):
    cases = [c[::4] for c in _cases(seed=2)]  # fewer points: the reference is pure Python
    cases = [np.concatenate([c, e]) for c, e in zip(cases, [c[-8:] for c in _cases()],
                                                      strict=True)]
    n = cases[0].size // 4 * 4
    lanes = _run(_lanes, code, cases, np.zeros(200))
    ref = np.array([_reference(code, *[c[k] for c in cases]) for k in range(n)]).T
    # relative to each value, floored at 1e-4 of the signal's range (the slope crosses zero at
    # the peak, where its terms cancel)
    scale = np.maximum(np.abs(ref), 1e-4 * np.abs(ref).max(axis=1, keepdims=True))
    err = np.abs(lanes - ref) / scale
    assert err.max() < 1e-12, (err.max(), np.unravel_index(err.argmax(), err.shape))


def test_lane_loop_is_vectorised():
    if platform.machine().lower() not in ("x86_64", "amd64"):
        pytest.skip("packed-instruction check written for x86-64")
    fresh = njit(error_model="numpy")(corner_tires.py_func)  # cached code cannot be inspected
    fresh(TIRE_COMBINED, 4, np.full(LP.N_AUX, 0.1), np.zeros(200), TC, True)
    asm = "\n".join(fresh.inspect_asm().values())
    if "ymm" not in asm and "zmm" not in asm:
        pytest.skip("no 256/512-bit vector registers on this CPU")
    packed = re.findall(r"\bv(?:mul|add|sub|div)pd\s+%[yz]mm", asm)
    assert len(packed) > 50, f"{len(packed)} packed double operations: the lane loop is scalar"
