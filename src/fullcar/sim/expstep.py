"""One integration step: classic RK4 (eqs. 83-84) on every state, exponential RK4 (Krogstad 2005)
on the stiff wheel-spin modes in slip coordinates; and the sub-step schedule that keeps the modes
left to classic RK4 stable (derivation and measurements in docs/models.md)."""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from .._jit import njit
from ..layouts.plant import N_AUX
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_STAGE
from ..layouts.run import EW_CA
from ..layouts.run import EW_CB
from ..layouts.run import EW_CC1
from ..layouts.run import EW_CC2
from ..layouts.run import EW_CF1
from ..layouts.run import EW_CF2
from ..layouts.run import EW_CF3
from ..layouts.run import EW_E1
from ..layouts.run import EW_E2
from ..layouts.run import EW_N1
from ..layouts.run import EW_N2
from ..layouts.run import EW_N3
from ..layouts.run import EW_SG0
from ..layouts.run import EW_XA
from ..layouts.run import EW_XB
from ..layouts.run import EW_XC
from ..layouts.run import EW_XW
from ..layouts.run import N_EXPW
from ..layouts.run import SC_LAM
from ..layouts.run import SC_TR
from ..layouts.run import SC_TU
from ..layouts.run import SC_TV
from ..layouts.run import SC_TW
from ..layouts.run import SET_LAT_COEF
from ..layouts.run import SET_RATE0
from ..layouts.run import SET_STAB
from ..models.dispatch import MODEL_7V
from ..models.dispatch import planar_indices
from ..models.dispatch import rhs
from ..models.dispatch import spin_modes
from ..params.packed import P_VLOW
from .inputs import stage_inputs
from .inputs import stage_inputs_left

Work = namedtuple("Work", ["xt", "k", "aux", "s", "ew", "hint"])
"""Scratch of the loop: a stage state xt (nx,), the stage derivatives k (4, nx), the auxiliary
outputs aux (N_AUX,), the stage inputs s (N_STAGE,), the per-wheel coefficients ew
(4, N_EXPW: ``SC_*`` then ``EW_*`` columns) and the maneuver-table search hint (1,) int64."""

# The inner stages j = 2, 3, 4 of the method as data (Krogstad 2005; classic RK4 for the states
# without a linear part): stage state x + A h k_(j-1) at time t + C h; for the slip coordinates,
# N_(j-1) = sigma(k_(j-1)) + lambda sigma_(j-1) and sigma_j = E sigma_0 + W1 N_1 + W2 (N_(j-1) -
# N_1) (no W2 term in stage 2); the ``EW_*`` columns holding each.
_STAGE_A = (0.5, 0.5, 1.0)
_STAGE_C = (0.5, 0.5, 1.0)
_PREV = (EW_SG0, EW_XA, EW_XB)
_N = (EW_N1, EW_N2, EW_N3)
_OUT = (EW_XA, EW_XB, EW_XC)
_E = (EW_E2, EW_E2, EW_E1)
_W1 = (EW_CA, EW_CA, EW_CC1)
_W2 = (EW_CB, EW_CB, EW_CC2)

CORNER_ARM = 1.0
"""m: the slowest corner is taken to move at |u| - |r| x CORNER_ARM (sub-step schedule)."""


@njit(cache=True)
def make_work(nx):
    """Fresh scratch for a state of nx elements."""
    return Work(np.empty(nx), np.empty((4, nx)), np.zeros(N_AUX), np.zeros(N_STAGE),
                np.zeros((N_CORNERS, N_EXPW)), np.zeros(1, dtype=np.int64))


@njit(cache=True)
def phis(z):
    """phi_1, phi_2, phi_3 of the exponential integrators, phi_k(z) = sum_j z^j / (j + k)!,
    and exp(z); Taylor series for |z| < 1 (no cancellation), closed forms otherwise."""
    if abs(z) < 1.0:
        # phi_3 = sum_j z^j / (j + 3)!, j = 0..16 (terms fall below 1e-16), then
        # phi_k = 1/k! + z phi_(k+1)
        term = 1.0 / 6.0
        p3 = term
        for j in range(1, 17):
            term *= z / (j + 3)
            p3 += term
        p2 = 0.5 + z * p3
        p1 = 1.0 + z * p2
        ez = 1.0 + z * p1
    else:
        ez = math.exp(z)
        p1 = (ez - 1.0) / z
        p2 = (p1 - 1.0) / z
        p3 = (p2 - 0.5) / z
    return p1, p2, p3, ez


@njit(cache=True)
def stiff_rate(model, speed, vlow, settings):
    """Rate (1/s) of the stiffest mode left to classic RK4 at forward speed ``speed`` (m/s): the
    lateral and yaw slip modes, lat_coef / max(speed, v_low), plus the wheel hop (settings
    ``SET_LAT_COEF``, ``SET_RATE0``); the wheel hop alone for the vertical plant. The wheel-spin
    modes are integrated exponentially and set no step limit."""
    if model == MODEL_7V:
        return settings[SET_RATE0]
    sp = speed if speed > vlow else vlow
    return settings[SET_LAT_COEF] / sp + settings[SET_RATE0]


@njit(cache=True)
def auto_substeps(dt, x, model, p, settings):
    """Number of RK4 sub-steps for the next sample (period dt, s) so that h * lambda <= SET_STAB
    with lambda = :func:`stiff_rate` at the slowest corner's speed |u| - |r| CORNER_ARM.
    A 5 ms sample is one step at any speed for the presets (docs/models.md)."""
    iu, iv, ir, io = planar_indices(model)
    u_min = abs(x[iu]) - abs(x[ir]) * CORNER_ARM if iu >= 0 else 0.0
    n = int(math.ceil(dt * stiff_rate(model, u_min, p[P_VLOW], settings) / settings[SET_STAB]))
    if n < 1:
        n = 1
    return n


@njit(cache=True, inline="always")
def _sigma(y, i, ew, idx):
    """Slip-velocity coordinate of wheel i (:func:`~fullcar.models.dispatch.spin_modes`) of a
    state or derivative y; idx = state indices (u, v, r, first wheel spin)."""
    iu, iv, ir, io = idx
    return (ew[i, SC_TW] * y[io + i] - ew[i, SC_TU] * y[iu] - ew[i, SC_TV] * y[iv]
            + ew[i, SC_TR] * y[ir])


@njit(cache=True, inline="always")
def _set_omega(y, i, sig, ew, idx):
    """Write the wheel speed of wheel i into y so that its slip coordinate equals sig."""
    iu, iv, ir, io = idx
    y[io + i] = (sig + ew[i, SC_TU] * y[iu] + ew[i, SC_TV] * y[iv] - ew[i, SC_TR] * y[ir]) \
        / ew[i, SC_TW]


@njit(cache=True, inline="always")
def _exp_coefficients(ew, h):
    """phi-function weights of the step for every wheel (rows of ew, ``EW_*``)."""
    for i in range(N_CORNERS):
        z = -ew[i, SC_LAM] * h
        p1h, p2h, _, e2 = phis(0.5 * z)
        p1, p2, p3, e1 = phis(z)
        ew[i, EW_E2] = e2
        ew[i, EW_CA] = 0.5 * h * p1h
        ew[i, EW_CB] = h * p2h
        ew[i, EW_CC1] = h * p1
        ew[i, EW_CC2] = 2.0 * h * p2
        ew[i, EW_E1] = e1
        ew[i, EW_CF1] = h * (p1 - 3.0 * p2 + 4.0 * p3)
        ew[i, EW_CF2] = h * (p2 - 2.0 * p3)
        ew[i, EW_CF3] = h * (4.0 * p3 - p2)


@njit(cache=True)
def exp_rk4_step(model, tire, x, ts, h, man, cout, p, tc, lin, wk):
    """Advance the state x (in place) by one step h (s) from time ts.

    Exponential RK4 (Krogstad 2005) on the wheels' slip coordinates sigma with the linear part
    -lambda_i (:func:`~fullcar.models.dispatch.spin_modes`); classic RK4 (eqs. 83-84) on every
    other state, which is the same method with a zero linear part; the wheel speeds of each
    stage follow from its sigma and the stage's u, v, r. The maneuver ``man``
    (:data:`~.inputs.Table`) is interpolated at every stage time, the commands cout held.

    On entry ``wk.k[0]`` = x'(x, ts) from a first-stage evaluation (``full=True``: wk.aux holds
    its tire slopes) and ``wk.s`` the stage inputs at ts; wk is the loop's scratch
    (:data:`Work`).
    """
    tt, tab = man.time, man.rows
    xt = wk.xt
    k = wk.k
    s = wk.s
    ew = wk.ew
    hint = wk.hint
    nx = x.size
    idx = spin_modes(model, x, s, p, wk.aux, ew)
    spin = idx[0] >= 0
    if spin:
        _exp_coefficients(ew, h)
        for i in range(N_CORNERS):
            ew[i, EW_SG0] = _sigma(x, i, ew, idx)
    for j in range(3):
        if j == 0 or _STAGE_C[j] != _STAGE_C[j - 1]:
            if j == 2:  # the last stage, at the step's end: left limits of the inputs
                hint[0] = stage_inputs_left(ts + h, tt, tab, hint[0], cout, s)
            else:
                hint[0] = stage_inputs(ts + _STAGE_C[j] * h, tt, tab, hint[0], cout, s)
        kj = k[j]
        for c in range(nx):
            xt[c] = x[c] + _STAGE_A[j] * h * kj[c]
        if spin:
            for i in range(N_CORNERS):
                ew[i, _N[j]] = _sigma(kj, i, ew, idx) + ew[i, SC_LAM] * ew[i, _PREV[j]]
                sig = ew[i, _E[j]] * ew[i, EW_SG0] + ew[i, _W1[j]] * ew[i, EW_N1]
                if j > 0:
                    sig += ew[i, _W2[j]] * (ew[i, _N[j]] - ew[i, EW_N1])
                ew[i, _OUT[j]] = sig
                _set_omega(xt, i, sig, ew, idx)
        rhs(model, xt, s, p, tire, tc, lin, k[j + 1], wk.aux)
    if spin:
        for i in range(N_CORNERS):
            n4 = _sigma(k[3], i, ew, idx) + ew[i, SC_LAM] * ew[i, EW_XC]
            ew[i, EW_XW] = (ew[i, EW_E1] * ew[i, EW_SG0] + ew[i, EW_CF1] * ew[i, EW_N1]
                            + 2.0 * ew[i, EW_CF2] * (ew[i, EW_N2] + ew[i, EW_N3])
                            + ew[i, EW_CF3] * n4)
    for c in range(nx):
        x[c] += h / 6.0 * (k[0, c] + 2.0 * k[1, c] + 2.0 * k[2, c] + k[3, c])
    if spin:
        for i in range(N_CORNERS):
            _set_omega(x, i, ew[i, EW_XW], ew, idx)
