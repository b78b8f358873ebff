"""Initial states: the static equilibrium of the 14-DOF model, solved numerically on the compiled
right-hand side, and free-rolling wheel speeds from the loaded radius."""

from __future__ import annotations

import numpy as np
from scipy.optimize import root

from .layout import (
    H_OMEGA,
    H_U,
    H_V,
    H_YAW_RATE,
    N_STAGE,
    N_STATE_7H,
    N_STATE_7V,
    N_STATE_14,
    OMEGA,
    P_M,
    P_MUS,
    P_RO,
    P_XS0,
    P_XT0,
    P_YI,
    PITCH_RATE,
    ROLL_RATE,
    S_MU,
    WU,
    XS,
    XT,
    YAW_RATE,
    U,
    V,
)
from .layout import W as W_


class EquilibriumError(RuntimeError):
    """The static equilibrium could not be found (the message says why)."""


def _stage_at_rest() -> np.ndarray:
    s = np.zeros(N_STAGE)
    s[S_MU : S_MU + 4] = 1.0
    return s


def free_rolling_omega(p: np.ndarray, u: float, v: float, r: float, radius: np.ndarray):
    """Wheel spin rates (rad/s, shape (4,)) that give zero slip ratio at zero steer."""
    uw = u - r * p[P_YI : P_YI + 4]
    return uw / radius


_EQUILIBRIA: dict = {}
_EQUILIBRIUM_CACHE_SIZE = 64


def static_equilibrium(p: np.ndarray, tire: int, tc: np.ndarray, *, tol: float = 1e-10):
    """:func:`solve_static_equilibrium`, remembered per (packed vehicle, tire, coefficients,
    tol): a batch over initial states of one vehicle solves once. Returns copies."""
    key = (np.asarray(p, dtype=float).tobytes(), int(tire),
           np.asarray(tc, dtype=float).tobytes(), float(tol))
    hit = _EQUILIBRIA.get(key)
    if hit is None:
        hit = solve_static_equilibrium(p, tire, tc, tol=tol)
        if len(_EQUILIBRIA) >= _EQUILIBRIUM_CACHE_SIZE:
            _EQUILIBRIA.pop(next(iter(_EQUILIBRIA)))
        _EQUILIBRIA[key] = hit
    return hit[0].copy(), hit[1].copy()


def solve_static_equilibrium(p: np.ndarray, tire: int, tc: np.ndarray, *, tol: float = 1e-10):
    """Suspension and tire compressions (m, shape (4,) each) at which the 14-DOF model at rest is
    in equilibrium, found with a Newton-type root solver on the compiled right-hand side.

    Unknowns x_s and x_t; equations: heave, roll and pitch accelerations, the four wheel vertical
    accelerations, and the rigid-body (no-warp) condition that the four corner heights lie in a
    plane, with the design free lengths chosen so that the body sits level at its static load.
    The formulas (eqs. 85-86 with the label fix) are the starting guess; the solved values are
    checked against them in the tests.
    """
    from ..sim.kernel import MODEL_14, rhs_eval

    xs0 = p[P_XS0 : P_XS0 + 4].copy()
    xt0 = p[P_XT0 : P_XT0 + 4].copy()
    s = _stage_at_rest()
    lin = np.zeros((1, 1))
    warp_design = (xs0 + xt0) @ np.array([1.0, -1.0, -1.0, 1.0])
    scale_body = p[P_M] * 9.81
    mus = p[P_MUS : P_MUS + 4]

    def residual(z):
        x = np.zeros(N_STATE_14)
        x[XS : XS + 4] = z[:4]
        x[XT : XT + 4] = z[4:]
        dx, _ = rhs_eval(MODEL_14, tire, x, s, p, tc, lin)
        res = np.empty(8)
        res[0] = dx[W_] * p[P_M] / scale_body
        res[1] = dx[ROLL_RATE]
        res[2] = dx[PITCH_RATE]
        res[3:7] = dx[WU : WU + 4] * mus / scale_body
        res[7] = ((z[:4] + z[4:]) @ np.array([1.0, -1.0, -1.0, 1.0]) - warp_design) * 100.0
        return res

    sol = root(residual, np.concatenate([xs0, xt0]), method="hybr", tol=tol)
    if not sol.success or np.max(np.abs(residual(sol.x))) > 1e-8:
        raise EquilibriumError(f"static equilibrium not found: {sol.message}")
    xs, xt = sol.x[:4], sol.x[4:]
    if np.any(xt <= 0) or np.any(xt >= p[P_RO]):
        raise EquilibriumError(f"static tire compression {xt} m outside (0, r_o)")
    return xs, xt


def initial_state(model: str, p: np.ndarray, tire: int, tc: np.ndarray, *, speed: float,
                  lateral_velocity: float = 0.0, yaw_rate: float = 0.0) -> np.ndarray:
    """Initial state vector of ``model`` ("14dof", "7dof-h", "7dof-v"): static equilibrium,
    forward speed ``speed`` (m/s), lateral velocity (m/s) and yaw rate (rad/s) as given, wheels
    free rolling at their loaded radius."""
    if model == "14dof":
        x = np.zeros(N_STATE_14)
        xs, xt = static_equilibrium(p, tire, tc)
        x[XS : XS + 4] = xs
        x[XT : XT + 4] = xt
        x[U], x[V], x[YAW_RATE] = speed, lateral_velocity, yaw_rate
        x[OMEGA : OMEGA + 4] = free_rolling_omega(p, speed, lateral_velocity, yaw_rate,
                                                  p[P_RO] - xt)
        return x
    if model == "7dof-h":
        x = np.zeros(N_STATE_7H)
        x[H_U], x[H_V], x[H_YAW_RATE] = speed, lateral_velocity, yaw_rate
        x[H_OMEGA : H_OMEGA + 4] = free_rolling_omega(p, speed, lateral_velocity, yaw_rate,
                                                      p[P_RO] - p[P_XT0 : P_XT0 + 4])
        return x
    if model == "7dof-v":
        return np.zeros(N_STATE_7V)
    raise ValueError(model)

