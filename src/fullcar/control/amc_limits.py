"""The AMC within a real suspension (not in the thesis; docs/amc.md, "Within the travel"): the
travel governor that shapes eq. (80)'s targets to what the suspension travel and the actuators
allow, and the active-force actuator (lag, force-rate and power limits). Compiled kernels, read
by :func:`~.amc_kernels.amc_step` and the deterministic preview's table."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._jit import njit
from ..layouts.control import CA_ACT_A
from ..layouts.control import CA_ACT_POWER
from ..layouts.control import CA_ACT_RATE
from ..layouts.control import CA_FMAX
from ..layouts.control import CA_GOV
from ..layouts.control import CA_GOV_G
from ..layouts.control import CA_GOV_H
from ..layouts.control import CA_GOV_W
from ..layouts.control import CA_SLIDE_BETA
from ..layouts.control import CA_SLIDE_UR
from ..layouts.control import N_GOV
from ..layouts.control import N_Z
from ..layouts.control import Z_MX
from ..layouts.control import Z_MY
from ..layouts.control import Z_PHI
from ..layouts.control import Z_THETA
from ..layouts.plant import L_ZS
from ..layouts.plant import N_CORNERS
from ..params.fields import param
from ..params.fields import validate_dataclass

GOV_COLS = 2
"""Columns of a governor constraint row: (theta_d, phi_d) in ``CA_GOV_G``, (M_x, M_y) in
``CA_GOV_W``; the second of each at ``GOV_SECOND``."""
GOV_SECOND = 1


def governor_rows(design: dict, travel, force_limit: float) -> tuple:
    """The travel governor's constraints c(t) = G t + W m <= h on the attitude targets t =
    (theta_d, phi_d) (rad) at the held moments m = (M_x, M_y) (N m), from the design's closed-loop
    steady state for a constant z = [w, theta_d, phi_d] with the road at rest (hold-mode
    preview, which is the infinite-horizon optimum for a constant z; docs/amc.md):
    x_ss = T (I - Acl_c)^-1 T' (B1 (K3 w + F_sum z) + D1 w) and u_ss = K1 x_ss + K3 w + F_sum z.
    Rows per corner i: z_s,i <= bump_i, -z_s,i <= rebound_i, u_i <= F, -u_i <= F.

    travel: (bump (4,), rebound (4,)) in m, the allowed suspension compression and extension
    from static; force_limit in N. Returns (G (16, 2), W (16, 2), h (16,)) and the steady-state
    maps (Sx (17, 8), Su (4, 8)) per unit z."""
    T = design["T"]
    n = T.shape[1]
    n_w = design["K3"].shape[1]
    ew = np.zeros((n_w, N_Z))  # z -> w
    ew[:, :n_w] = np.eye(n_w)
    fsum = design["F"].sum(axis=0)
    drive = design["B1_c"] @ (design["K3"] @ ew + fsum) + design["D1_c"] @ ew
    sx = T @ np.linalg.solve(np.eye(n) - design["Acl_c"], drive)
    su = design["K1"] @ sx + design["K3"] @ ew + fsum
    bump, rebound = travel
    rows, bounds = [], []
    for i in range(N_CORNERS):
        rows += [sx[L_ZS + i], -sx[L_ZS + i], su[i], -su[i]]
        bounds += [bump[i], rebound[i], force_limit, force_limit]
    c = np.array(rows)
    return (np.ascontiguousarray(c[:, [Z_THETA, Z_PHI]]),
            np.ascontiguousarray(c[:, [Z_MX, Z_MY]]), np.array(bounds), sx, su)


@njit(cache=True, inline="always")
def _violation(t0, t1, mx, my, cp, cap=math.inf):
    """Largest constraint excess of the targets (t0, t1) = (theta_d, phi_d) at moments (mx, my),
    each row relative to its bound (<= 0: feasible). Stops at the first row whose excess is above
    ``cap`` and returns that excess (the caller only needs to know that it is above)."""
    worst = -math.inf
    for j in range(N_GOV):
        g = CA_GOV_G + GOV_COLS * j
        w = CA_GOV_W + GOV_COLS * j
        h = cp[CA_GOV_H + j]
        v = (cp[g] * t0 + cp[g + GOV_SECOND] * t1 + cp[w] * mx + cp[w + GOV_SECOND] * my - h) / h
        if v > worst:
            worst = v
            if worst > cap:
                return worst
    return worst


@njit(cache=True, inline="always")
def _line(j, mx, my, cp):
    """Governor constraint j at moments (mx, my) as a line a . t <= b on the targets t:
    (a0, a1, b)."""
    g = CA_GOV_G + GOV_COLS * j
    w = CA_GOV_W + GOV_COLS * j
    return (cp[g], cp[g + GOV_SECOND],
            cp[CA_GOV_H + j] - cp[w] * mx - cp[w + GOV_SECOND] * my)


@njit(cache=True, inline="always")
def _project(th, ph, a0, a1, b):
    """The point (th, ph) projected on the line a0 t0 + a1 t1 = b (a != 0)."""
    f = (a0 * th + a1 * ph - b) / (a0 * a0 + a1 * a1)
    return th - f * a0, ph - f * a1


@njit(cache=True)
def govern(th, ph, mx, my, cp):
    """Travel governor: the attitude targets (theta_d, phi_d) (rad) nearest to eq. (80)'s (th,
    ph) in the Euclidean norm whose closed-loop steady state keeps every suspension within its
    allowed travel and every actuator within its force (:func:`governor_rows`), at the held
    moments (mx, my) (N m). A two-variable QP solved exactly: the unconstrained target; else its
    projection on a violated constraint's line where that is feasible (then optimal); else the
    feasible vertex of two lines, one of them violated, with non-negative multipliers (the KKT
    point, :func:`_kkt_vertex`); else the projections on every line and the intersections of
    each pair, the feasible one of least cost (tested against a dense QP). If none is feasible
    (the moments alone exceed the travel), the candidate of least largest violation. Off
    (cp[CA_GOV] = 0): (th, ph)."""
    if cp[CA_GOV] == 0.0:
        return th, ph
    tol = 1e-9
    if _violation(th, ph, mx, my, cp, tol) <= tol:
        return th, ph
    # the projection on a violated constraint's line, where feasible, is the optimum: the
    # feasible set lies inside that half-plane, whose nearest point it is (the usual case)
    for j in range(N_GOV):
        a0, a1, bj = _line(j, mx, my, cp)
        if a0 * a0 + a1 * a1 == 0.0 or a0 * th + a1 * ph <= bj:
            continue
        c0, c1 = _project(th, ph, a0, a1, bj)
        if _violation(c0, c1, mx, my, cp, tol) <= tol:
            return c0, c1
    # the optimum has an active constraint that the target violates (KKT: t - t* is a
    # non-negative combination of the active rows' normals), so the candidates on a violated
    # line come first; only if none is feasible are all candidates needed (the least violation)
    violated = 0
    for j in range(N_GOV):
        a0, a1, bj = _line(j, mx, my, cp)
        if a0 * th + a1 * ph > bj:
            violated |= 1 << j
    found, c0, c1 = _kkt_vertex(th, ph, mx, my, cp, violated, tol)
    if found:
        return c0, c1
    return _candidates(th, ph, mx, my, cp, tol)[1:]


@njit(cache=True)
def _kkt_vertex(th, ph, mx, my, cp, violated, tol):
    """The optimum where two constraints are active: the feasible vertex of lines j and l (one
    of them in the bit set ``violated``) whose multipliers are non-negative (t - v = lambda_j a_j
    + lambda_l a_l, lambda >= 0: the KKT point of the convex QP, so the optimum). Returns
    (True, vertex) or (False, 0, 0) where there is none (then the least-cost enumeration
    decides)."""
    for j in range(N_GOV):
        a0, a1, bj = _line(j, mx, my, cp)
        nn = a0 * a0 + a1 * a1
        if nn == 0.0:
            continue
        rj = a0 * th + a1 * ph - bj  # the target's excess over line j
        for l in range(j + 1, N_GOV):
            if not ((violated >> j) & 1 or (violated >> l) & 1):
                continue
            e0, e1, bl = _line(l, mx, my, cp)
            rl = e0 * th + e1 * ph - bl
            # the multipliers solve the Gram system [a_j a_l]' [a_j a_l] lambda = (r_j, r_l),
            # whose determinant is >= 0: their signs without a division
            gjl = a0 * e0 + a1 * e1
            if (e0 * e0 + e1 * e1) * rj - gjl * rl < 0.0 or nn * rl - gjl * rj < 0.0:
                continue  # a negative multiplier: not the optimum
            det = a0 * e1 - a1 * e0
            if abs(det) <= 1e-12 * math.sqrt(nn * (e0 * e0 + e1 * e1)):
                continue
            c0 = (bj * e1 - a1 * bl) / det
            c1 = (a0 * bl - e0 * bj) / det
            if _violation(c0, c1, mx, my, cp, tol) <= tol:
                return True, c0, c1
    return False, 0.0, 0.0


@njit(cache=True)
def _candidates(th, ph, mx, my, cp, tol):
    """The governor's candidates: the projections on each line and the vertices of each pair.
    Returns (True, the feasible one of least cost) or (False, the one of least largest
    violation)."""
    best0, best1 = 0.0, 0.0
    best_cost = math.inf
    least0, least1 = 0.0, 0.0
    least = _violation(0.0, 0.0, mx, my, cp)
    for j in range(N_GOV):
        a0, a1, bj = _line(j, mx, my, cp)
        nn = a0 * a0 + a1 * a1
        if nn == 0.0:
            continue
        for l in range(j, N_GOV):
            if l == j:  # the projection on line j
                c0, c1 = _project(th, ph, a0, a1, bj)
            else:  # the vertex of lines j and l
                e0, e1, bl = _line(l, mx, my, cp)
                det = a0 * e1 - a1 * e0
                if abs(det) <= 1e-12 * math.sqrt(nn * (e0 * e0 + e1 * e1)):
                    continue
                c0 = (bj * e1 - a1 * bl) / det
                c1 = (a0 * bl - e0 * bj) / det
            cost = (c0 - th) ** 2 + (c1 - ph) ** 2
            if best_cost < math.inf and cost >= best_cost:
                continue  # cannot be the optimum (and, a feasible point known, least is moot)
            # a row above max(tol, least) decides: neither feasible nor of less violation
            v = _violation(c0, c1, mx, my, cp, max(tol, least))
            if v <= tol:
                best_cost, best0, best1 = cost, c0, c1
            elif v < least:
                least, least0, least1 = v, c0, c1
    if best_cost < math.inf:
        return True, best0, best1
    return False, least0, least1


SLIDE_FADE = 0.5
"""The slide fade goes from full force at the thresholds to none at (1 + SLIDE_FADE) times
them."""


@njit(cache=True, inline="always")
def slide_gain(beta, u, r, cp):
    """Share of its force the AMC keeps in a slide, 0..1: 1 while |beta| (rad) and |u r|
    (m/s^2) stay below their thresholds (``CA_SLIDE_BETA``, ``CA_SLIDE_UR``), falling linearly
    to 0 at 1.5 times the larger excess (a comfort controller gives the car back to its
    passive suspension where it slides, docs/amc.md). 1 when off or without planar motion
    (NaN signals, the 7-DOF vertical plant)."""
    b0 = cp[CA_SLIDE_BETA]
    if b0 <= 0.0 or beta != beta:
        return 1.0
    x = max(abs(beta) / b0, abs(u * r) / cp[CA_SLIDE_UR])
    if x <= 1.0:
        return 1.0
    return max(0.0, 1.0 - (x - 1.0) / SLIDE_FADE)


@njit(cache=True, inline="always")
def actuate(cmd, prev, xs_dot, cp):
    """Force an active-suspension actuator delivers over the next sample (N), from the command
    ``cmd`` and its force at the last sample ``prev`` (N), xs_dot the suspension compression
    rate (m/s): the first-order lag tau f' = cmd - f held over the sample (exact, f = cmd +
    (prev - cmd) exp(-dt/tau), its value at the sample's end), then the force-rate limit
    (|f - prev| <= rate dt), the power limit (the power it puts in, -f xs_dot, at most P; it
    may absorb any) and the force limit. An ideal actuator (all zero) returns cmd."""
    f = cmd + (prev - cmd) * cp[CA_ACT_A]
    step = cp[CA_ACT_RATE]
    if step > 0.0:
        f = min(max(f, prev - step), prev + step)
    pmax = cp[CA_ACT_POWER]
    if pmax > 0.0 and -f * xs_dot > pmax:
        f = -pmax / xs_dot
    fmax = cp[CA_FMAX]
    return min(max(f, -fmax), fmax)


@dataclass(frozen=True, kw_only=True)
class Actuator:
    """Active-suspension actuator per corner (SI): a first-order lag of bandwidth
    ``bandwidth_hz`` (tau = 1 / (2 pi f)), a force-rate limit and a limit on the power it puts
    in. Defaults are assumed values of the order production body-control actuators are
    described with (a few hertz, tens of kN/s, a few kW per corner; docs/amc.md), not a data
    sheet; 0 switches a part off."""

    bandwidth_hz: float = param(5.0, unit="Hz", doc="first-order lag bandwidth (0: no lag)",
                                lo=0, hi=1e4)
    force_rate: float = param(40e3, unit="N/s", doc="largest rate of force change (0: none)",
                              lo=0)
    power: float = param(3000.0, unit="W", doc="largest power put in per corner (0: none)",
                         lo=0)

    def __post_init__(self) -> None:
        validate_dataclass(self, "Actuator")

    def packed(self, dt: float) -> dict:
        """The actuator's entries of the AMC block at sample period dt (s)."""
        a = math.exp(-2 * math.pi * self.bandwidth_hz * dt) if self.bandwidth_hz > 0 else 0.0
        return {"act_a": a, "act_rate": self.force_rate * dt, "act_power": self.power}


def limits_block(vehicle, design: dict, *, governor: bool, margin: float, force_limit: float,
                 actuator, dt: float, slide=(0.0, 0.0, 0.0, 0.0)) -> dict:
    """The travel governor's and the actuator's entries of the AMC block (``CA_GOV``...):
    the governor rows (:func:`governor_rows`) for ``margin`` times the vehicle's travel to its
    stops and its force limit (N), the actuator (:class:`Actuator` or None: ideal) and the
    design model's suspension-rate rows, the slide fade ``slide`` = (|beta| in rad, |u r| in
    m/s^2, :func:`slide_gain`; the largest rise and fall of the force share, 1/s). Zeros
    where switched off."""
    from ..models.vertical7 import linear_matrices

    out = {"gov": 0.0, "gov_g": np.zeros(GOV_COLS * N_GOV), "gov_w": np.zeros(GOV_COLS * N_GOV),
           "gov_h": np.ones(N_GOV), "act_a": 0.0, "act_rate": 0.0, "act_power": 0.0,
           "act_zs": linear_matrices(vehicle)[0][L_ZS:L_ZS + N_CORNERS].ravel(),
           "slide_beta": slide[0], "slide_ur": slide[1], "slide_on": slide[2] * dt,
           "slide_off": slide[3] * dt}
    if governor:
        g, w, h, _, _ = governor_rows(design, (margin * vehicle.bump_travels,
                                               margin * vehicle.rebound_travels), force_limit)
        out.update(gov=1.0, gov_g=g.ravel(), gov_w=w.ravel(), gov_h=h)
    if actuator is not None:
        out.update(actuator.packed(dt))
    return out
