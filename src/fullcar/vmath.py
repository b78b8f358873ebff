"""Branch-free scalar math for loops that LLVM can vectorise across runs (issue 19, the lane
kernel; docs/performance.md): written with selects instead of branches, no library calls, so a
numba loop over lanes (``error_model="numpy"``) compiles to SIMD code. So far: ``vatan``.

Each function states its maximum error, measured in tests/test_vmath.py against NumPy over
dense and random arguments and the edge cases.
"""

from __future__ import annotations

import math
from decimal import Decimal
from decimal import getcontext

import numpy as np
from numba import njit


def _atan_decimal(c: Decimal, terms: int = 200) -> Decimal:
    """atan(c) for 0 <= c <= 1 to 40 digits (Euler's series, converges for every c)."""
    getcontext().prec = 50
    y = c * c / (1 + c * c)
    term = c / (1 + c * c)
    total = term
    for k in range(1, terms):
        term = term * y * (2 * k) / (2 * k + 1)
        total += term
    return total


def _hi_lo(v: Decimal) -> tuple[float, float]:
    hi = float(v)
    return hi, float(v - Decimal(hi))


_ATAN_HI = np.array([_hi_lo(_atan_decimal(Decimal(k) / 8))[0] for k in range(9)])
_ATAN_LO = np.array([_hi_lo(_atan_decimal(Decimal(k) / 8))[1] for k in range(9)])
"""atan(k / 8), k = 0 .. 8, as hi + lo (hi the double nearest, lo the rest to 1e-33)."""
_PI2_HI, _PI2_LO = _hi_lo(2 * _atan_decimal(Decimal(1)))


@njit(cache=True, inline="always", error_model="numpy")
def vatan(x):
    """atan(x), rad, for every finite or infinite x (NaN gives NaN, -0 gives -0): |x| > 1
    mapped to 1/|x| (atan = pi/2 - atan(1/|x|)), then t in [0, 1] reduced by atan(t) = atan(c)
    + atan((t - c) / (1 + c t)) with c = k/8 the nearest eighth (|u| <= 1/16), atan(c) from a
    table as hi + lo, and the odd Taylor polynomial of atan(u) to u^15 (next term below 1e-20
    relative). Every choice is a select or a table read (a gather in SIMD code). Maximum error
    1 ulp (tested)."""
    a = abs(x)
    inv = a > 1.0
    t = 1.0 / a if inv else a
    k = int(t * 8.0 + 0.5)
    c = k * 0.125
    u = (t - c) / (1.0 + c * t)
    z = u * u
    p = ((((((-1.0 / 15.0) * z + 1.0 / 13.0) * z - 1.0 / 11.0) * z + 1.0 / 9.0) * z
          - 1.0 / 7.0) * z + 0.2) * z - 1.0 / 3.0
    r = _ATAN_HI[k] + (u + (u * z * p + _ATAN_LO[k]))
    r = (_PI2_HI - r) + _PI2_LO if inv else r
    return math.copysign(r, x)
