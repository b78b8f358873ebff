"""Scalar metrics of time histories used by the experiments and the report."""

from __future__ import annotations

import numpy as np


def rms(x) -> float:
    """Root mean square of a sampled signal (eq. 90)."""
    a = np.asarray(x, float)
    return float(np.sqrt(np.mean(a * a)))


def value_at(res, name: str, t: float) -> float:
    """Signal value at time t (s), linear interpolation."""
    return float(np.interp(t, res.time, res[name]))


def lr_difference(res, quantity: str, axle: str = "front"):
    """Right minus left of a per-corner quantity on an axle, shape (n,): e.g. fz_fr - fz_fl."""
    if axle == "front":
        return res[f"{quantity}_fr"] - res[f"{quantity}_fl"]
    return res[f"{quantity}_rr"] - res[f"{quantity}_rl"]


def integrate(t, y) -> np.ndarray:
    """Cumulative trapezoidal integral of y over t, starting at 0."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])
