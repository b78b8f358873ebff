"""The plants by code: one right-hand-side entry for every model, and what the integrator needs
to know of each (where its planar velocities and wheel spins sit, the wheel-spin modes)."""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..layouts.plant import A_DFXW
from ..layouts.plant import A_FACT
from ..layouts.plant import A_FX
from ..layouts.plant import A_FZ
from ..layouts.plant import A_TORQUE
from ..layouts.plant import H_OMEGA
from ..layouts.plant import H_U
from ..layouts.plant import H_V
from ..layouts.plant import H_YAW_RATE
from ..layouts.plant import MODEL_7H
from ..layouts.plant import MODEL_7V
from ..layouts.plant import MODEL_14
from ..layouts.plant import N_AUX
from ..layouts.plant import N_CORNERS
from ..layouts.plant import OMEGA
from ..layouts.plant import S_FACT
from ..layouts.plant import S_STEER
from ..layouts.plant import S_TORQUE
from ..layouts.plant import XT
from ..layouts.plant import YAW_RATE
from ..layouts.plant import U
from ..layouts.plant import V
from ..layouts.run import SC_LAM
from ..layouts.run import SC_TR
from ..layouts.run import SC_TU
from ..layouts.run import SC_TV
from ..layouts.run import SC_TW
from ..params.packed import P_JW
from ..params.packed import P_RO
from ..params.packed import P_XI
from ..params.packed import P_XT0
from ..params.packed import P_YI
from .corner import corner_steer
from .corner import loaded_radius
from .corner import wheel_torque
from .corner import wheel_torque_slope
from .full14 import rhs14
from .horizontal7 import rhs7h
from .vertical7 import rhs7v

MODELS = {"14dof": MODEL_14, "7dof-h": MODEL_7H, "7dof-v": MODEL_7V}
"""Plant names and kernel codes."""
MODEL_DOCS = {
    "14dof": "14-DOF nonlinear full vehicle (section 2.3, Appendix A)",
    "7dof-h": "7-DOF nonlinear horizontal model: u, v, yaw rate, wheel spins (section 2.1)",
    "7dof-v": "7-DOF linear vertical model: heave, roll, pitch, wheel hop (section 2.2, App. C)",
}


@njit(cache=True)
def rhs(model, x, s, p, tire, tc, lin, dx, aux, reuse=False, full=False):
    """x' of plant ``model`` into dx and its auxiliary outputs into aux (see
    :func:`~.full14.rhs14` for ``reuse`` and ``full``: with ``reuse``, dx and aux must hold the
    previous call's outputs, and if the active forces are unchanged only the wheels are
    updated, :func:`_wheels_only`); ``lin`` is the packed linear model of
    the 7-DOF vertical plant (unused by the others).

    The flags are passed on as plain booleans (``bool()`` drops numba's literal type), so the
    plants below compile once, not once per constant combination at the call sites (compile
    time; a runtime branch costs nothing measurable here)."""
    reuse = bool(reuse)
    full = bool(full)
    if reuse and model != MODEL_7V and _forces_held(model, s, aux):
        _wheels_only(model, x, s, p, dx, aux)
        return
    if model == MODEL_14:
        rhs14(x, s, p, tire, tc, dx, aux, reuse, full)
    elif model == MODEL_7H:
        rhs7h(x, s, p, tire, tc, dx, aux, reuse, full)
    else:
        rhs7v(x, s, p, lin, dx, aux)


@njit(cache=True, inline="always")
def _radius(model, x, p, i):
    """Rolling radius of wheel i, m: loaded by the 14-DOF tire deflection, static otherwise."""
    return loaded_radius(p[P_RO], x[XT + i] if model == MODEL_14 else p[P_XT0 + i])


@njit(cache=True, inline="always")
def _forces_held(model, s, aux):
    """True when the active suspension forces of the stage inputs are those the previous
    evaluation stored (always for the 7-DOF horizontal model, which has none)."""
    if model != MODEL_14:
        return True
    for i in range(N_CORNERS):
        if s[S_FACT + i] != aux[A_FACT + i]:
            return False
    return True


@njit(cache=True)
def _wheels_only(model, x, s, p, dx, aux):
    """A ``reuse`` evaluation in which only the wheel torques changed (the ESC's commands): the
    torques enter nothing but the wheel spins (eqs. 5, 21), so dx and aux keep the previous
    call's values except each wheel's torque and spin acceleration, computed as
    :func:`~.corner.corner_outputs` does. Bit-identical to the full evaluation, about a fifth of
    the body's work fewer per controller sample."""
    o = planar_indices(model)[3]
    for i in range(N_CORNERS):
        radius = _radius(model, x, p, i)
        tau = wheel_torque(s[S_TORQUE + i], x[o + i], aux[A_FZ + i], radius, p)
        aux[A_TORQUE + i] = tau
        dx[o + i] = (-aux[A_FX + i] * radius + tau) / p[P_JW]


@njit(cache=True)
def rhs_eval(model, tire, x, s, p, tc, lin):
    """Derivative and auxiliary outputs at one state (fresh arrays), for equilibrium solving
    and solve_ivp."""
    dx = np.empty(x.size)
    aux = np.zeros(N_AUX)
    rhs(model, x, s, p, tire, tc, lin, dx, aux, reuse=False, full=True)
    return dx, aux


@njit(cache=True, inline="always")
def planar_indices(model):
    """State indices (u, v, r, first wheel spin) of a horizontal plant; (-1, -1, -1, -1) for the
    vertical one, which has no planar motion."""
    if model == MODEL_14:
        return U, V, YAW_RATE, OMEGA
    if model == MODEL_7H:
        return H_U, H_V, H_YAW_RATE, H_OMEGA
    return -1, -1, -1, -1


@njit(cache=True)
def spin_modes(model, x, s, p, aux, sc):
    """Linear parts and coordinates of the four wheel-spin modes for the exponential step.

    The stiff coordinate of wheel i is its slip velocity with the geometry frozen at the step
    start, sigma_i = R_i omega_i - (cos d_i (u - r y_i) + sin d_i (v + r x_i)), i.e.
    sigma_i = tw_i omega_i - tu_i u - tv_i v + tr_i r (eqs. 28, 45: R_i the loaded radius, d_i the
    steer angle of the corner). lambda_i is the wheel's local spin stiffness
    -d(omega_i')/d(omega_i) at the step start: the tire's R dFx/domega stored by the first-stage
    evaluation (aux, ``full=True``) minus the brake fade (:func:`~.corner.wheel_torque_slope`).
    Writes sc (4, N_SPIN) (columns ``SC_*``). Returns the state indices of
    :func:`planar_indices`.
    """
    idx = planar_indices(model)
    o = idx[3]
    if o < 0:
        return idx
    cdel = math.cos(s[S_STEER])
    sdel = math.sin(s[S_STEER])
    for i in range(N_CORNERS):
        c, sn = corner_steer(i, cdel, sdel)
        radius = _radius(model, x, p, i)
        sc[i, SC_TW] = radius
        sc[i, SC_TU] = c
        sc[i, SC_TV] = sn
        sc[i, SC_TR] = c * p[P_YI + i] - sn * p[P_XI + i]
        # lambda = -d(omega')/d(omega) of eq. (21): tire slope (from the first-stage
        # evaluation, aux) minus the brake fade
        dtau = wheel_torque_slope(s[S_TORQUE + i], x[o + i], aux[A_FZ + i], radius, p)
        sc[i, SC_LAM] = (aux[A_DFXW + i] - dtau) / p[P_JW]
    return idx
