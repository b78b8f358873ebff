"""The AMC's design model: the weights of the performance index (eq. 72), the settings of the
deterministic preview (section 3.2.2), the cost matrices of Appendix C, the discretisation (eq.
69) and the uncontrollable directions of the linear 7-DOF vertical model (derivation in
docs/amc.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..layouts.plant import L_PITCH
from ..layouts.plant import L_PITCH_RATE
from ..layouts.plant import L_ROLL
from ..layouts.plant import L_ROLL_RATE
from ..layouts.plant import L_ZC_DOT
from ..layouts.plant import L_ZS
from ..layouts.plant import L_ZT
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_STATE_7V
from ..params.fields import param
from ..params.fields import validate_dataclass


@dataclass(frozen=True, kw_only=True)
class AMCWeights:
    """Weights of the performance index, eq. (72) (SI; defaults tuned in docs/amc.md)."""

    heave_acc: float = param(1.0, unit="1/(m/s^2)^2", doc="rho_1: heave acceleration", lo=0)
    pitch_acc: float = param(1.0, unit="1/(rad/s^2)^2", doc="rho_2: pitch acceleration", lo=0)
    roll_acc: float = param(1.0, unit="1/(rad/s^2)^2", doc="rho_3: roll acceleration", lo=0)
    susp_travel: float = param(1e3, unit="1/m^2", doc="rho_4..7: suspension travel", lo=0)
    pitch_track: float = param(1e5, unit="1/rad^2", doc="rho_8: pitch tracking error", lo=0)
    roll_track: float = param(1e5, unit="1/rad^2", doc="rho_9: roll tracking error", lo=0)
    tire_defl: float = param(1e5, unit="1/m^2", doc="rho_10..13: tire deflection", lo=0)
    force: float = param(1e-5, unit="1/N^2", doc="rho_14..17: control force", lo=0)

    def __post_init__(self) -> None:
        validate_dataclass(self, "AMC weights")

    def rho(self) -> np.ndarray:
        """rho_1 .. rho_17 of eq. (72), shape (17,)."""
        return np.array([self.heave_acc, self.pitch_acc, self.roll_acc]
                        + [self.susp_travel] * 4 + [self.pitch_track, self.roll_track]
                        + [self.tire_defl] * 4 + [self.force] * 4)


@dataclass(frozen=True, kw_only=True)
class DeterministicPreview:
    """How the AMC's deterministic preview (section 3.2.2) makes its disturbance tables: a
    preliminary pass of the maneuver (the AMC holding its preview), then ``iterations`` passes,
    each previewing the moments of the pass before (docs/amc.md, "Deterministic preview").
    ``AMC(vehicle, preview="deterministic")`` is ``DeterministicPreview()``."""

    iterations: int = param(1, unit="-", lo=1, hi=50,
                            doc="passes after the preliminary one, an integer; more than 1 "
                                "iterates towards a self-consistent preview (under-relaxed by 1/2)")
    tolerance: float = param(0.02, unit="-", lo=0, hi=1, lo_open=True, hi_open=True,
                             doc="stop iterating when the RMS change of the previewed moments "
                                 "between passes is below this fraction of their peak")
    preliminary_sample_s: float = param(
        0.0, unit="s", lo=0, hi=0.05,
        doc="sample period of the preliminary pass (plant step and every controller), a whole "
            "multiple of the run's; 0: the run's own. 0.02 makes the preview cost about 1.3 "
            "one-pass runs instead of 2, at the accuracy measured in docs/performance.md")

    def __post_init__(self) -> None:
        validate_dataclass(self, "DeterministicPreview")
        if self.iterations != int(self.iterations):
            raise InputError(f"DeterministicPreview: iterations = {self.iterations!r} must be an "
                             "integer in [1, 50]")
        object.__setattr__(self, "iterations", int(self.iterations))

    def preliminary_steps(self, dt: float) -> int:
        """Run samples (of ``dt`` s) per preliminary-pass sample: 1 for the run's own sample."""
        if self.preliminary_sample_s == 0:
            return 1
        k = round(self.preliminary_sample_s / dt)
        if k < 1 or abs(k * dt - self.preliminary_sample_s) > 1e-9 * max(dt, 1e-3):
            raise InputError(f"DeterministicPreview: preliminary_sample_s = "
                             f"{self.preliminary_sample_s:g} s must be a whole multiple of the "
                             f"run's dt = {dt:g} s (or 0)")
        return int(k)


def cost_matrices(A, B, D, rho):
    """Q, R, N1, N2, M1, M2 of Appendix C from rho_1..17 (eq. 72 expanded).

    The accelerations are rows 1, 4, 5 of the continuous model (heave, pitch, roll):
    acc = A_r x + B_r u + D_r w. In x (not x_d - x) the stage cost is
    x'Qx + u'Ru + w'M2w + 2x'N1u + 2x'N2w + 2w'M1u - 2 x_d' Q_t x + x_d' Q_t x_d.
    """
    rows = [L_ZC_DOT, L_PITCH_RATE, L_ROLL_RATE]
    W = np.diag(rho[:3])
    Ar, Br, Dr = A[rows], B[rows], D[rows]
    Q = Ar.T @ W @ Ar
    for i in range(4):
        Q[L_ZS + i, L_ZS + i] += rho[3 + i]
        Q[L_ZT + i, L_ZT + i] += rho[9 + i]
    Q[L_PITCH, L_PITCH] += rho[7]
    Q[L_ROLL, L_ROLL] += rho[8]
    R = Br.T @ W @ Br + np.diag(rho[13:17])  # rho_14..17: the control forces
    N1 = Ar.T @ W @ Br
    N2 = Ar.T @ W @ Dr
    M1 = Dr.T @ W @ Br
    M2 = Dr.T @ W @ Dr
    return Q, R, N1, N2, M1, M2


def discretize(A, B, D, dt, method="euler"):
    """A1, B1, D1 of eq. (69): ``euler`` (A1 = I + A dt, B1 = B dt, D1 = D dt, as the thesis) or
    ``zoh`` (exact zero-order hold via the matrix exponential)."""
    import scipy.linalg as sla  # imported when used (start-up time)
    n = A.shape[0]
    if method == "euler":
        return np.eye(n) + A * dt, B * dt, D * dt
    if method == "zoh":
        m = B.shape[1] + D.shape[1]
        big = np.zeros((n + m, n + m))
        big[:n, :n] = A
        big[:n, n:] = np.hstack([B, D])
        e = sla.expm(big * dt)
        return e[:n, :n], e[:n, n : n + B.shape[1]], e[:n, n + B.shape[1] :]
    raise InputError(f"unknown discretization '{method}'; valid: euler, zoh")


def uncontrollable_directions(vehicle) -> np.ndarray:
    """Row vectors L (3, 17) of the conserved quantities of the linear model: with
    q_i = z_si + z_ti + y_i phi - x_i theta = z_oi - z_c, the differences q_fl - q_j change only
    with the road (L A = 0, L B = 0). They are the model's three uncontrollable modes (eigenvalue 0
    in continuous time, 1 after discretisation: the road's warp and its height relative to the
    body), so the Riccati equation is solved on the 14-dimensional controllable subspace
    L x = 0 (docs/amc.md)."""
    xi, yi = vehicle.corner_x, vehicle.corner_y
    q = np.zeros((N_CORNERS, N_STATE_7V))
    for i in range(N_CORNERS):
        q[i, L_ZS + i] = 1.0
        q[i, L_ZT + i] = 1.0
        q[i, L_ROLL] = yi[i]
        q[i, L_PITCH] = -xi[i]
    return q[0] - q[1:]
