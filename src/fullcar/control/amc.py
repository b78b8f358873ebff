"""Attitude motion control: discrete LQ tracking with preview on the 7-DOF linear vertical model
(thesis section 3.2, eqs. 68-80, Appendix C). The derivation is in docs/amc.md."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import InputError
from ..layouts import control as LC
from ..layouts.control import N_TAB
from ..layouts.control import N_Z
from ..layouts.control import Z_PHI
from ..layouts.control import Z_THETA
from ..layouts.plant import L_PITCH
from ..layouts.plant import L_ROLL
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_STATE_7V
from ..layouts.plant import STATE_7V
from ..layouts.signals import INDEX as SIGNAL_INDEX
from ..models.vertical7 import linear_matrices
from .amc_design import AMCWeights
from .amc_design import DeterministicPreview
from .amc_design import cost_matrices
from .amc_design import discretize
from .amc_design import uncontrollable_directions
from .amc_kernels import AMC_DETERMINISTIC
from .amc_kernels import AMC_HOLD
from .amc_kernels import AMC_RATE
from .amc_limits import limits_block
from .builtin import FORCES
from .builtin import BuiltinController
from .builtin import PackContext
from .preview_kernels import amc_desired_series
from .preview_kernels import amc_feedforward_batch
from .preview_kernels import amc_preview_tables
from .preview_kernels import lowpass_zero_lag
from .step import CTRL_AMC

PREVIEW_MODES = {"deterministic": AMC_DETERMINISTIC, "rate": AMC_RATE, "hold": AMC_HOLD}
MOMENT_ESTIMATES = {"centripetal": 0, "acceleration": 1, "checked": 2}
"""The disturbance roll moment of eq. (71), h_r m a with a: ``centripetal`` u r (the thesis's
reading; in a slide it has the wrong sign), ``acceleration`` the measured lateral acceleration
(it feeds the body's reaction to its own tilting back: a roll limit cycle near eq. (80)'s
saturation with the extrapolated preview), ``checked`` u r where it agrees in sign with the
measured acceleration and is the smaller of the two, the measured acceleration otherwise (the
default); all bounded by mu g (docs/amc.md)."""
"""Preview information (section 3.2.2): future disturbances known (from a first pass of the same
maneuver, iterated), the current rate of change extrapolated, or the current value held."""


_EXACT_PREVIEW = DeterministicPreview()
"""The default deterministic preview: one pass after a preliminary one at the run's sample."""
_DESIGNS: dict = {}
"""Designs by (vehicle, weights, discretization, preview time, dt): all inputs are frozen, so a
design is computed once per process (oldest dropped beyond ``_DESIGN_CACHE_SIZE``)."""
_DESIGN_CACHE_SIZE = 64
_R_EIGENVALUES: dict = {}  # eigenvalues of R by (vehicle, weights), for the singularity check


class AMC(BuiltinController):
    """LQ attitude motion controller for ``vehicle``.

    Parameters
    ----------
    vehicle : Vehicle
    weights : AMCWeights or dict of its fields, optional
    preview : "deterministic" | "rate" | "hold" | DeterministicPreview
        Preview information (:data:`PREVIEW_MODES`); a :class:`DeterministicPreview` sets the
        deterministic preview's passes (iterations, tolerance, the preliminary pass's sample).
    preview_time : float
        Preview window, s (0.3 s as the thesis); 0 means no preview.
    attitude_limits_deg : (float, float)
        Limits of the desired roll and pitch, deg (20 and 10, section 3.2.1).
    max_force : float, optional
        Actuator force limit per corner, N (default: the vehicle's ``max_active_force``).
    discretization : "euler" | "zoh"
    moment_filter_hz : float
        Cut-off of the first-order low-pass on the measured disturbance moments (the moment
        estimate fed to eq. 80 and to the preview), Hz; the deterministic preview table is
        smoothed forward and backward with the same filter (no lag).
    moment_estimate : "checked" | "acceleration" | "centripetal"
        How eq. (71)'s roll moment is estimated (:data:`MOMENT_ESTIMATES`).
    attitude_rate_deg_s : float
        Largest rate of the desired attitude of eq. (80), deg/s; 0 (default) leaves it unshaped
        (the measured effect of shaping is in docs/amc.md).
    """

    def __init__(self, vehicle, *, weights=None, preview="deterministic",
                 preview_time: float = 0.3, attitude_limits_deg=(20.0, 10.0),
                 max_force: float | None = None, discretization: str = "euler",
                 moment_filter_hz: float = 2.0, moment_estimate: str = "checked",
                 attitude_rate_deg_s: float = 0.0):
        if isinstance(weights, dict):
            unknown = set(weights) - {f.name for f in dataclasses.fields(AMCWeights)}
            if unknown:
                raise InputError(f"unknown AMC weights {sorted(unknown)}; valid: "
                                 f"{', '.join(f.name for f in dataclasses.fields(AMCWeights))}")
            weights = AMCWeights(**weights)
        self.weights = weights or AMCWeights()
        self.preview_settings = _EXACT_PREVIEW
        if isinstance(preview, DeterministicPreview):
            self.preview_settings, preview = preview, "deterministic"
        if preview not in PREVIEW_MODES:
            raise InputError(f"unknown preview '{preview}'; valid: {', '.join(PREVIEW_MODES)}")
        try:
            roll_limit_deg, pitch_limit_deg = (float(a) for a in attitude_limits_deg)
        except (TypeError, ValueError):
            raise InputError(f"AMC: attitude_limits_deg = {attitude_limits_deg!r} must be two "
                             "numbers (roll, pitch) in deg") from None
        if moment_estimate not in MOMENT_ESTIMATES:
            raise InputError(f"AMC: unknown moment_estimate '{moment_estimate}'; valid: "
                             f"{', '.join(MOMENT_ESTIMATES)}")
        if not (math.isfinite(attitude_rate_deg_s) and 0 <= attitude_rate_deg_s <= 1e4):
            raise InputError(f"AMC: attitude_rate_deg_s = {attitude_rate_deg_s!r} is out of "
                             "range; allowed [0, 1e4] deg/s (0: unshaped)")
        self.moment_estimate = moment_estimate
        self.attitude_rate = math.radians(attitude_rate_deg_s)
        for name, val, hi in (("roll limit (attitude_limits_deg[0])", roll_limit_deg, 90.0),
                              ("pitch limit (attitude_limits_deg[1])", pitch_limit_deg, 90.0)):
            if not (math.isfinite(val) and 0 < val <= hi):
                raise InputError(f"AMC: {name} = {val!r} is out of range; allowed (0, {hi:g}]")
        if not (math.isfinite(preview_time) and preview_time >= 0):
            raise InputError(f"AMC: preview_time = {preview_time!r} s must be >= 0")
        fmax = vehicle.max_active_force if max_force is None else max_force
        if not (math.isfinite(fmax) and fmax > 0):
            raise InputError(f"AMC: max_force = {fmax!r} N is out of range; allowed (0, inf)")
        if not (math.isfinite(moment_filter_hz) and moment_filter_hz > 0):
            raise InputError(f"AMC: moment_filter_hz = {moment_filter_hz!r} is out of range; "
                             "allowed (0, inf) Hz")
        self.moment_filter_hz = float(moment_filter_hz)
        self.vehicle = vehicle
        self.preview = preview
        self.preview_time = float(preview_time)
        self.roll_limit = math.radians(roll_limit_deg)
        self.pitch_limit = math.radians(pitch_limit_deg)
        self.max_force = float(fmax)
        self.discretization = discretization
        discretize(np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), 1.0, discretization)
        ev = _R_EIGENVALUES.get((vehicle, self.weights))
        if ev is None:
            R = cost_matrices(*linear_matrices(vehicle), self.weights.rho())[1]
            ev = np.linalg.eigvalsh(0.5 * (R + R.T))
            if len(_R_EIGENVALUES) >= _DESIGN_CACHE_SIZE:
                _R_EIGENVALUES.pop(next(iter(_R_EIGENVALUES)))
            _R_EIGENVALUES[(vehicle, self.weights)] = ev
        if ev.min() <= 1e-12 * max(ev.max(), 1e-300):
            raise InputError(f"AMC weights make R singular (eigenvalues {ev}); the control-force "
                             f"weight 'force' (rho_14..17) = {self.weights.force:g} must be > 0")

    name = "amc"
    governor = False
    """Eq. (80)'s targets unshaped by the travel (:class:`~.amc_constrained.ConstrainedAMC`
    governs them)."""
    travel_margin = 1.0
    actuator = None
    """An ideal actuator (the thesis's)."""

    def slide_thresholds(self) -> tuple[float, float, float, float]:
        """(``|beta|`` rad, ``|u r|`` m/s^2) beyond which the forces fade out and the rates (1/s) at
        which they may come back and go; zeros: never."""
        return 0.0, 0.0, 0.0, 0.0
    # the controller protocol (.builtin): the 7-DOF vertical state by name, the roll and pitch
    # moments, the lateral acceleration (and the road velocities it previews)
    reads = (tuple(n for n in STATE_7V.names if n in SIGNAL_INDEX)
             + ("roll_moment", "pitch_moment", "ay"))
    writes = FORCES
    kernel = CTRL_AMC
    slot = "amc"
    kind = "AMC"
    plants = ("14dof", "7dof-v")
    needs = "a vertical plant (14dof or 7dof-v)"

    @property
    def multipass(self) -> bool:
        """The deterministic preview repeats the run (:func:`.preview.deterministic_preview`)."""
        return self.preview == "deterministic"

    def pack(self, ctx: PackContext) -> np.ndarray:
        """The AMC's parameters for a run (:meth:`params` with the run's context)."""
        return self.params(dt=ctx.dt, model=ctx.model, maneuver=ctx.maneuver, static=ctx.static,
                           table=ctx.table, feedforward=ctx.feedforward, once=ctx.once)

    def batch_feedforward(self, tables, dt: float) -> list:
        """:meth:`feedforward_tables` (the deterministic preview's, all runs at once)."""
        return self.feedforward_tables(tables, dt)

    def design(self, dt: float) -> dict:
        """Discrete design at sample period ``dt`` (s): matrices of eqs. (69), (73), the Riccati
        solution P (eq. 75), gains K1 (x), K3 (w), K4 (b_R), the closed loop A1 + B1 K1 and the
        preview gains F_j (4 x 8 each, on z = [w, theta_d, phi_d]) with the tail gain."""
        key = (self.vehicle, self.weights, self.discretization, self.preview_time, float(dt))
        d = _DESIGNS.get(key)
        if d is None:
            d = self._design(dt)
            for a in d.values():
                if isinstance(a, np.ndarray):
                    a.setflags(write=False)
            if len(_DESIGNS) >= _DESIGN_CACHE_SIZE:
                _DESIGNS.pop(next(iter(_DESIGNS)))
            _DESIGNS[key] = d
        return d

    def _design(self, dt: float) -> dict:
        import scipy.linalg as sla  # imported when used (start-up time)
        A, B, D = linear_matrices(self.vehicle)
        A1f, B1f, D1f = discretize(A, B, D, dt, self.discretization)
        Qf, R, N1f, N2f, M1, M2 = cost_matrices(A, B, D, self.weights.rho())
        Qtf = np.zeros((N_STATE_7V, 2))
        Qtf[L_PITCH, 0] = self.weights.pitch_track
        Qtf[L_ROLL, 1] = self.weights.roll_track
        # controllable subspace: orthonormal basis T of {x : L x = 0}
        T = sla.null_space(uncontrollable_directions(self.vehicle))
        A1, B1, D1 = T.T @ A1f @ T, T.T @ B1f, T.T @ D1f
        Q, N1, N2, Qt = T.T @ Qf @ T, T.T @ N1f, T.T @ N2f, T.T @ Qtf
        n = T.shape[1]
        try:
            P = sla.solve_discrete_are(A1, B1, Q, R, s=N1)
        except (np.linalg.LinAlgError, ValueError) as e:
            raise InputError(
                f"AMC Riccati equation has no stabilising solution for weights {self.weights} "
                f"at dt = {dt:g} s ({e}); raise the tracking/travel weights or lower 'force'"
            ) from None
        H = R + B1.T @ P @ B1
        Hinv = np.linalg.inv(H)
        Kc = -Hinv @ (B1.T @ P @ A1 + N1.T)
        K3 = -Hinv @ (M1.T + B1.T @ P @ D1)
        K4 = -Hinv @ B1.T
        Acl = A1 + B1 @ Kc
        Gw = N2 + A1.T @ P @ D1 + (N1 + A1.T @ P @ B1) @ K3
        G = np.hstack([Gw, -Qt])  # b_k = Acl' b_{k+1} + G z_k  (docs/amc.md)
        npv = int(round(self.preview_time / dt))
        F = np.empty((npv + 1, N_CORNERS, N_Z))
        M = np.eye(n)
        for j in range(npv):
            F[j] = K4 @ M @ G
            M = M @ Acl.T
        F[npv] = K4 @ M @ np.linalg.solve(np.eye(n) - Acl.T, G)
        S = np.zeros((n, n))
        An = np.eye(n)
        for _ in range(npv):
            S += An
            An = An @ Acl.T
        return {"A1": A1f, "B1": B1f, "D1": D1f, "Q": Qf, "R": R, "N1": N1f, "N2": N2f,
                "M1": M1, "M2": M2, "T": T, "P": P, "K1": Kc @ T.T, "K3": K3, "K4": K4,
                "Acl_c": Acl, "A1_c": A1, "B1_c": B1, "D1_c": D1, "Q_c": Q, "N1_c": N1,
                "G": G, "F": F, "np": npv, "A_pre": np.ascontiguousarray(Acl.T), "A_np": An,
                "S_pre": S}

    def params(self, *, dt: float, model: str, maneuver=None, static=None, table=None,
               mode=None, feedforward=None, once=None) -> np.ndarray:
        """The packed AMC block (layout ``CA_*`` after the ESC block), without the ESC part.

        ``static`` = (x_s, x_t) static compressions to subtract (eqs. 88-89; zero on the linear
        plant); ``table`` (n, 8) the deterministic preview [w, theta_d, phi_d] per sample;
        ``feedforward`` (n, 6) that table already passed through :meth:`feedforward_table`;
        ``once`` a :meth:`.builtin.PackContext.once` (the table-free parts shared by runs)."""
        if maneuver is not None and self.preview_time > maneuver.duration:
            raise InputError(f"AMC: preview_time = {self.preview_time:g} s is longer than the "
                             f"maneuver ({maneuver.duration:g} s)")
        if feedforward is not None:
            ff = feedforward
        elif table is not None:
            ff = self.feedforward_table(table, dt)
        else:
            ff = np.zeros((0, N_TAB))
        mode_code = PREVIEW_MODES[self.preview] if mode is None else mode
        if mode_code == AMC_DETERMINISTIC and table is None:
            mode_code = AMC_HOLD  # first pass of the deterministic iteration
        key = ("amc", id(self), mode_code, ff.shape[0],
               None if static is None else (np.asarray(static[0], float).tobytes(),
                                            np.asarray(static[1], float).tobytes()))
        def make():
            return self._blocks(dt, static, mode_code, ff.shape[0])

        block, clip = make() if once is None else once(key, make)
        return np.concatenate([block, ff.ravel(), clip])

    def _blocks(self, dt: float, static, mode_code: int, ntab: int) -> tuple:
        """The parts of :meth:`params` that do not depend on the preview table: the parameter
        block (its ``ntab`` rows of table announced) and the rate-mode clip gains."""
        d = self.design(dt)
        npv = d["np"]
        mghr, mghp = self._mgh()
        F = d["F"]
        ahead = np.append(np.arange(1, npv + 1), npv).astype(float)
        zeros = np.zeros(N_CORNERS)
        block = LC.AMC_PARAMS.pack({
            "mode": mode_code, "np": npv, "mghr": mghr, "mghp": mghp,
            "roll_lim": self.roll_limit, "pitch_lim": self.pitch_limit, "fmax": self.max_force,
            "ntab": ntab, "alpha": self.filter_alpha(dt),
            "est": MOMENT_ESTIMATES[self.moment_estimate],
            "mhr": self.vehicle.sprung_mass * max(self.vehicle.cg_to_roll_axis, 1e-6),
            "ay_max": self.vehicle.friction * self.vehicle.gravity,
            "att_rate": self.attitude_rate * dt,
            "xs0": zeros if static is None else static[0],
            "xt0": zeros if static is None else static[1],
            "k": d["K1"].ravel(), "kw": d["K3"].ravel(), "fsum": F.sum(axis=0).ravel(),
            "frate": np.einsum("s,sij->ij", ahead, F).ravel(),
            **limits_block(self.vehicle, d, governor=self.governor, margin=self.travel_margin,
                           force_limit=self.max_force, actuator=self.actuator, dt=dt,
                           slide=self.slide_thresholds()),
        })
        return block, self._rate_clip_gains(d)

    @staticmethod
    def _rate_clip_gains(d) -> np.ndarray:
        """Cumulative preview gains of the attitude channels (theta_d, phi_d) for the clipped
        rate-mode extrapolation: per channel C0[i, m] = sum_{s<m} F_s[i, c] and C1[i, m] =
        sum_{s<m} a_s F_s[i, c], m = 0 .. np + 1, a_s = samples ahead (layout after ``CA_TAB``)."""
        F = d["F"]
        npv = d["np"]
        ahead = np.append(np.arange(1, npv + 1), npv).astype(float)
        blocks = []
        for c in (Z_THETA, Z_PHI):
            f = F[:, :, c].T  # (4, np + 1)
            c0 = np.zeros((N_CORNERS, npv + 2))
            c1 = np.zeros((N_CORNERS, npv + 2))
            c0[:, 1:] = np.cumsum(f, axis=1)
            c1[:, 1:] = np.cumsum(f * ahead, axis=1)
            blocks += [c0.ravel(), c1.ravel()]
        return np.concatenate(blocks)

    def _ff_args(self, dt: float) -> tuple:
        d = self.design(dt)
        return (np.ascontiguousarray(d["K4"]), d["A_pre"], np.ascontiguousarray(d["G"]),
                np.ascontiguousarray(d["A_np"]), np.ascontiguousarray(d["S_pre"]),
                np.ascontiguousarray(d["F"][d["np"]]), d["np"])

    def feedforward_table(self, table, dt: float) -> np.ndarray:
        """Per-sample preview feed-forward for known future disturbances, shape (n, N_TAB):
        u_ff(k) = sum_j F_j z(k+1+j) + F_tail z(k+Np) (4 columns, samples past the end hold the
        last row), then theta_d(k) and phi_d(k) from the table (n, N_Z)."""
        return self.feedforward_tables([table], dt)[0]

    def feedforward_tables(self, tables, dt: float) -> list:
        """:meth:`feedforward_table` for a list of tables of equal length, in one parallel
        compiled call."""
        z = np.ascontiguousarray(np.stack(tables), dtype=float)
        u_ff = np.empty((z.shape[0], z.shape[1], N_CORNERS))
        amc_feedforward_batch(self._ff_args(dt), z, u_ff)
        return [np.column_stack([u_ff[i], z[i, :, Z_THETA], z[i, :, Z_PHI]])
                for i in range(z.shape[0])]

    def preview_tables(self, out, n_valid, rows, *, dt: float, dec: int, road_velocity):
        """Deterministic preview tables (len(rows), n, N_Z) = [road velocities, M_x, M_y,
        theta_d, phi_d] per sample for the runs ``rows`` of a previous pass's signals ``out``
        (nb, nrec, N_SIG, logged every ``dec`` samples; ``n_valid`` (nb,) samples simulated), in
        one parallel compiled call (:func:`.preview_kernels.amc_preview_tables`).
        ``road_velocity`` (n, 4), m/s."""
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        road = np.ascontiguousarray(road_velocity, dtype=float)
        Z = np.empty((rows.size, road.shape[0], N_Z))
        amc_preview_tables(out, np.ascontiguousarray(n_valid, dtype=float), rows, int(dec), road,
                           self._attitude_params(self.filter_alpha(dt), dt), Z)
        return Z

    def _mgh(self) -> tuple[float, float]:
        """m g h_r and m g h_p of eq. (80), N m (heights floored at 1 um: a car without a roll
        or pitch arm has no gravity moment to trade against)."""
        return _mgh(self.vehicle)

    def _attitude_params(self, alpha: float = 0.0, dt: float = 0.0) -> np.ndarray:
        """An AMC parameter vector with what eq. (80), the moment estimate, its filter and the
        attitude shaping read."""
        cp = _attitude_params(self.vehicle, self.roll_limit, self.pitch_limit, alpha)
        cp[LC.CA_EST] = MOMENT_ESTIMATES[self.moment_estimate]
        cp[LC.CA_ATT_RATE] = self.attitude_rate * dt
        if self.governor and dt > 0:
            gov = limits_block(self.vehicle, self.design(dt), governor=True,
                               margin=self.travel_margin, force_limit=self.max_force,
                               actuator=None, dt=dt)
            for key in ("gov", "gov_g", "gov_w", "gov_h"):
                at = getattr(LC, f"CA_{key.upper()}")
                cp[at:at + np.size(gov[key])] = gov[key]
        return cp

    @classmethod
    def thesis(cls, vehicle, **kw) -> AMC:
        """The thesis's reading: eq. (71)'s roll moment from the centripetal h_r m u r and eq.
        (80)'s attitude unshaped."""
        kw.setdefault("moment_estimate", "centripetal")
        kw.setdefault("attitude_rate_deg_s", 0.0)
        return cls(vehicle, **kw)

    def describe(self) -> str:
        """The configuration in words (for reports)."""
        shape = (f"attitude rate <= {math.degrees(self.attitude_rate):g} deg/s"
                 if self.attitude_rate > 0 else "attitude unshaped")
        ps = self.preview_settings
        prelim = (f"{ps.preliminary_sample_s * 1e3:g} ms" if ps.preliminary_sample_s
                  else "the run's sample")
        passes = ("" if self.preview != "deterministic" or ps == _EXACT_PREVIEW else
                  f", {ps.iterations} pass(es) after a preliminary one at {prelim}")
        return (f"amc ({self.preview} preview {self.preview_time:g} s{passes}; "
                f"{self.moment_estimate} moment estimate; {shape})")

    def filter_alpha(self, dt: float) -> float:
        """Discrete first-order low-pass factor dt / (tau + dt), tau = 1 / (2 pi f_c)."""
        tau = 1.0 / (2 * math.pi * self.moment_filter_hz)
        return dt / (tau + dt)

    def smooth(self, signal: np.ndarray, dt: float) -> np.ndarray:
        """Forward-backward (zero-lag) pass of the moment low-pass over a sampled signal."""
        y = np.array(signal, dtype=float)
        lowpass_zero_lag(y, self.filter_alpha(dt))
        return y

    def __repr__(self) -> str:
        return (f"AMC(preview={self.preview!r}, preview_time={self.preview_time}, "
                f"moment_estimate={self.moment_estimate!r}, "
                f"attitude_rate_deg_s={math.degrees(self.attitude_rate):g}, "
                f"weights={self.weights})")


def _mgh(vehicle) -> tuple[float, float]:
    w = vehicle.sprung_mass * vehicle.gravity
    return w * max(vehicle.cg_to_roll_axis, 1e-6), w * max(vehicle.cg_to_pitch_axis, 1e-6)


def _attitude_params(vehicle, roll_limit: float, pitch_limit: float, alpha: float):
    cp = np.zeros(LC.CA_TAB)
    cp[LC.CA_MGHR], cp[LC.CA_MGHP] = _mgh(vehicle)
    cp[LC.CA_MHR] = vehicle.sprung_mass * max(vehicle.cg_to_roll_axis, 1e-6)
    cp[LC.CA_AY_MAX] = vehicle.friction * vehicle.gravity
    cp[LC.CA_ROLL_LIM] = roll_limit
    cp[LC.CA_PITCH_LIM] = pitch_limit
    cp[LC.CA_ALPHA] = alpha
    return cp


def desired_attitude(vehicle, mx, my, roll_limit_deg=20.0, pitch_limit_deg=10.0):
    """Eq. (80) along arrays of moments (N m): (theta_d, phi_d) in rad, clipped."""
    cp = _attitude_params(vehicle, math.radians(roll_limit_deg), math.radians(pitch_limit_deg),
                          0.0)
    mx = np.ascontiguousarray(np.ravel(mx), dtype=float)
    my = np.ascontiguousarray(np.ravel(my), dtype=float)
    th = np.empty_like(mx)
    ph = np.empty_like(mx)
    amc_desired_series(mx, my, cp, th, ph)
    return th, ph


__all__ = ["AMC", "MOMENT_ESTIMATES", "PREVIEW_MODES", "AMCWeights", "cost_matrices",
           "desired_attitude", "discretize", "uncontrollable_directions"]
