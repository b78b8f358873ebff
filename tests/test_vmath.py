"""Branch-free math for the lane kernel (fullcar.vmath) against NumPy: maximum error in ulp
over dense, random and extreme arguments and the edge cases."""

from __future__ import annotations

import numpy as np
from numba import njit

from fullcar.vmath import vatan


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
