"""The maneuver's inputs at any time: linear interpolation of the input table into the stage
vector a right-hand side reads, compiled."""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .._jit import njit
from ..layouts.control import N_COUT
from ..layouts.control import O_DRIVE
from ..layouts.control import O_FACT
from ..layouts.control import O_STEER
from ..layouts.control import O_TORQUE
from ..layouts.plant import IN_MU
from ..layouts.plant import IN_MX
from ..layouts.plant import IN_MY
from ..layouts.plant import IN_ROAD
from ..layouts.plant import IN_STEER
from ..layouts.plant import IN_TORQUE
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_STAGE
from ..layouts.plant import S_FACT
from ..layouts.plant import S_MU
from ..layouts.plant import S_MX
from ..layouts.plant import S_MY
from ..layouts.plant import S_ROADV
from ..layouts.plant import S_STEER
from ..layouts.plant import S_TORQUE

Table = namedtuple("Table", ["time", "rows"])
"""A maneuver as the loop reads it: sample times ``time`` (nk,) s and the input rows ``rows``
(nk, N_INPUT, ``IN_*`` columns), interpolated linearly between rows."""


@njit(cache=True, inline="always")
def _lerp(a, b, g, f):
    """g a + f b (g = 1 - f), exactly a on a constant segment (so that a held input is the
    same number whichever table rows surround it)."""
    return a if a == b else g * a + f * b


@njit(cache=True)
def stage_inputs(t, tt, tab, hint, cout, s):
    """:func:`stage_values` at time t taking right limits (a step in the table at t applies):
    every stage except the last of an integration step. (``int`` / ``bool`` drop numba's
    literal types: one compiled stage_values whatever the call sites pass.)"""
    return stage_values(t, tt, tab, int(hint), cout, s, bool(False))  # noqa: UP018


@njit(cache=True)
def stage_inputs_left(t, tt, tab, hint, cout, s):
    """:func:`stage_values` taking left limits at t: the last stage of an integration step
    ending at t, so that a step in the table at t (two rows with the same time) acts from the
    next step on, as a zero-order hold of a co-simulation's inputs does."""
    return stage_values(t, tt, tab, int(hint), cout, s, bool(True))  # noqa: UP018


@njit(cache=True)
def stage_values(t, tt, tab, hint, cout, s, left):
    """Interpolate the maneuver table (times tt (nk,), s, non-decreasing: a repeated time is a
    step; rows tab (nk, N_INPUT)) at time t into the stage vector s (N_STAGE,) and add the held
    controller commands cout (``O_*``: the ESC's torques, the AMC's forces, the driver's steer
    and torques); ``left``: the value just before a step at t (the two limits are equal where
    the table is continuous, so the choice matters only at a step).

    Linear interpolation between table rows, held at the ends; the road velocity is the slope of
    the piecewise-linear road height (the right-hand slope at a row, 0 outside the table). The
    search starts at row ``hint``; returns the row index for the next call.
    """
    nk = tt.size
    k = hint
    while k < nk - 2 and tt[k + 1] <= t:
        k += 1
    while k > 0 and tt[k] > t:
        k -= 1
    t0 = tt[k]
    t1 = tt[k + 1]
    inside = t >= t0 and t < t1
    kv = k
    if left:
        while kv > 0 and tt[kv] >= t:
            kv -= 1
    f = (t - tt[kv]) / (tt[kv + 1] - tt[kv])
    if f < 0.0:
        f = 0.0
    elif f > 1.0:
        f = 1.0
    g = 1.0 - f
    s[S_STEER] = _lerp(tab[kv, IN_STEER], tab[kv + 1, IN_STEER], g, f) + cout[O_STEER]
    for i in range(N_CORNERS):
        s[S_TORQUE + i] = (_lerp(tab[kv, IN_TORQUE + i], tab[kv + 1, IN_TORQUE + i], g, f)
                           + cout[O_TORQUE + i] + cout[O_DRIVE + i])
        s[S_FACT + i] = cout[O_FACT + i]
        s[S_MU + i] = _lerp(tab[kv, IN_MU + i], tab[kv + 1, IN_MU + i], g, f)
        if inside:
            s[S_ROADV + i] = (tab[k + 1, IN_ROAD + i] - tab[k, IN_ROAD + i]) / (t1 - t0)
        else:
            s[S_ROADV + i] = 0.0
    s[S_MX] = _lerp(tab[kv, IN_MX], tab[kv + 1, IN_MX], g, f)
    s[S_MY] = _lerp(tab[kv, IN_MY], tab[kv + 1, IN_MY], g, f)
    return k


@njit(cache=True)
def road_velocity_samples(tt, tab, dt, out):
    """The road velocities the plant and the AMC see at the samples k dt (:func:`stage_inputs`)
    into out (n, 4), m/s: the preview of a maneuver's known road."""
    s = np.zeros(N_STAGE)
    cout = np.zeros(N_COUT)
    hint = 0
    for k in range(out.shape[0]):
        hint = stage_inputs(k * dt, tt, tab, hint, cout, s)
        for i in range(N_CORNERS):
            out[k, i] = s[S_ROADV + i]
