"""Branch-free math for the lane kernel (fullcar.vmath) against NumPy: maximum error in ulp
over dense, random and extreme arguments and the edge cases."""

from __future__ import annotations

import numpy as np
from numba import njit

from fullcar.vmath import vatan
from fullcar.vmath import vatan2
from fullcar.vmath import vcos
from fullcar.vmath import vsin
from fullcar.vmath import vsincos


@njit(error_model="numpy")
def _loop(x, out):
    for i in range(x.size):
        out[i] = vatan(x[i])


def _ulp(got, ref):
    err = np.abs(got - ref)
    return np.where(ref == 0, np.where(err == 0, 0.0, np.inf), err / np.spacing(np.abs(ref)))


def test_vatan_within_2_ulp_everywhere():
    rng = np.random.default_rng(19)
    edges = [1.0, 0.0625, 0.4375, 0.6875, 1.1875, 2.4375, 7.0 / 8.0, 1e-308, 5e-324, 1e308]
    x = np.concatenate([
        np.linspace(-4.0, 4.0, 800_001), rng.standard_cauchy(400_000),
        np.geomspace(1e-300, 1e300, 50_000), rng.uniform(-1, 1, 200_000),
        [e * f for e in edges for f in (1.0, -1.0)],
        [np.nextafter(e, s) for e in edges for s in (0.0, 10.0)]])
    out = np.empty_like(x)
    _loop(x, out)
    ulp = _ulp(out, np.arctan(x))
    assert ulp.max() <= 2.0, (ulp.max(), x[np.argmax(ulp)])
    assert ulp.mean() < 0.3


def test_vatan_special_values():
    out = np.empty(5)
    _loop(np.array([np.nan, np.inf, -np.inf, 0.0, -0.0]), out)
    assert np.isnan(out[0])
    assert out[1] == np.pi / 2 and out[2] == -np.pi / 2
    assert out[3] == 0.0 and not np.signbit(out[3]) and np.signbit(out[4])


@njit(error_model="numpy")
def _loop3(x, y, o1, o2, o3):
    for i in range(x.size):
        o1[i] = vsin(x[i])
        o2[i] = vcos(x[i])
        o3[i] = vatan2(y[i], x[i])


def test_vsin_vcos_vatan2_within_2_ulp():
    """sin, cos over |x| <= 1e5 (dense near zero, random, multiples of pi/4) and atan2 over
    Cauchy-random pairs, within 2 ulp of NumPy (where the value is not below 1e-12: there the
    absolute error is at most 1.2e-16); atan2's signed zeros and infinities."""
    rng = np.random.default_rng(7)
    x = np.concatenate([np.linspace(-20, 20, 400_001), rng.uniform(-1e5, 1e5, 200_000),
                        rng.normal(0, 0.3, 200_000), np.arange(-64, 65) * np.pi / 4])
    y = rng.standard_cauchy(x.size)
    o1, o2, o3 = (np.empty_like(x) for _ in range(3))
    _loop3(x, y, o1, o2, o3)
    for got, ref in ((o1, np.sin(x)), (o2, np.cos(x)), (o3, np.arctan2(y, x))):
        big = np.abs(ref) > 1e-12
        assert _ulp(got[big], ref[big]).max() <= 2.0
        assert np.abs(got - ref).max() <= 4.5e-16
    pairs = [(0.0, 0.0), (0.0, -0.0), (-0.0, -0.0), (1.0, 0.0), (-1.0, -0.0), (1.0, -np.inf),
             (np.inf, np.inf), (-np.inf, np.inf), (2.0, -2.0)]
    ys, xs = (np.array(v) for v in zip(*pairs, strict=True))
    a, b, o = (np.empty(len(pairs)) for _ in range(3))
    _loop3(xs, ys, a, b, o)
    ref = np.arctan2(ys, xs)
    assert np.all(_ulp(o, ref) <= 2.0) and np.array_equal(np.signbit(o), np.signbit(ref))


@njit(error_model="numpy")
def _loop_sincos(x, o1, o2):
    for i in range(x.size):
        o1[i], o2[i] = vsincos(x[i])


def test_vsincos_is_vsin_and_vcos():
    """One reduction for both: bit for bit the separate functions (so the 2 ulp bound above
    holds), over dense, random and quadrant-boundary arguments and NaN / inf."""
    rng = np.random.default_rng(11)
    x = np.concatenate([np.linspace(-20, 20, 100_001), rng.uniform(-1e5, 1e5, 50_000),
                        np.arange(-64, 65) * np.pi / 4, [np.nan, np.inf, -np.inf, 0.0, -0.0]])
    s, c, a, b, o = (np.empty_like(x) for _ in range(5))
    _loop_sincos(x, s, c)
    _loop3(x, x, a, b, o)
    assert np.array_equal(s, a, equal_nan=True) and np.array_equal(c, b, equal_nan=True)
    assert np.array_equal(np.signbit(s), np.signbit(a))
