"""Paths through a cone corridor for a body's plan-view footprint, and the point-mass bound of
the entry speed (docs/procedures.md, "ISO 3888"): the path of least peak curvature that keeps
every body corner inside the gated sections, found by sequential linear programming (SciPy's
HiGHS ``linprog``), and from it the highest constant speed at which a point mass limited by the
friction circle passes.

Coordinates: x along the course, y to the left (m); the path starts at ``x_start`` on y = 0
heading along x. A body corner (bx, by) (m, ahead of and left of the path's reference point)
sits at (x + bx cos psi - by sin psi, y + bx sin psi + by cos psi) for the path heading psi;
the car's sideslip is neglected (a margin covers it where the path is driven).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import Bound
from ..errors import InputError

ITERATIONS = 16
"""Linearisations of the corner positions about the previous path (each damped by 1/2)."""
DS = 0.25
"""Node spacing of the planned path, m."""


@dataclass(frozen=True)
class Corridor:
    """Lateral limits y_right(x) < y_left(x) (m) sampled on a uniform grid ``x`` (m, shape (n,));
    NaN limits where the corridor is free (between gated sections)."""

    x: np.ndarray
    y_right: np.ndarray
    y_left: np.ndarray

    @classmethod
    def of_sections(cls, sections, *, dx: float = 0.01) -> Corridor:
        """The corridor of gated sections (objects with x0, x1, y_right, y_left, m; the x-ranges
        closed) sampled every ``dx`` m."""
        x = np.arange(sections[0].x0, sections[-1].x1 + dx / 2, dx)
        yr = np.full(x.size, np.nan)
        yl = np.full(x.size, np.nan)
        for s in sections:
            m = (x >= s.x0 - 1e-9) & (x <= s.x1 + 1e-9)
            yr[m] = s.y_right
            yl[m] = s.y_left
        return cls(x, yr, yl)

    def limits(self, X: float) -> tuple[float, float] | None:
        """(y_right, y_left) at course position X (m), None where free or off the grid."""
        start, stop, n = float(self.x.min()), float(self.x.max()), self.x.size
        if X < start - 1e-9 or X > stop + 1e-9:
            return None
        i = min(max(int(round((X - start) / (stop - start) * (n - 1))), 0), n - 1)
        if math.isnan(self.y_right[i]):
            return None
        return float(self.y_right[i]), float(self.y_left[i])


@dataclass(frozen=True)
class PlannedPath:
    """A planned path: nodes ``x``, ``y`` (m, shape (n,)), its curvature (1/m, shape (n,)) and
    its largest absolute curvature over its inner nodes ``peak_curvature`` (1/m)."""

    x: np.ndarray
    y: np.ndarray
    curvature: np.ndarray
    peak_curvature: float

    @property
    def least_radius(self) -> float:
        """1 / peak curvature, m."""
        return 1.0 / max(self.peak_curvature, 1e-12)

    def corner_positions(self, corners) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each corner's (X, Y) along the path, exact geometry (heading = path tangent)."""
        psi = np.arctan(np.gradient(self.y, self.x))
        c, s = np.cos(psi), np.sin(psi)
        return [(self.x + bx * c - by * s, self.y + bx * s + by * c) for bx, by in corners]


def curvature(x, y) -> np.ndarray:
    """Signed curvature (1/m, left positive) of the polyline (x, y) by central differences."""
    dx, dy = np.gradient(x), np.gradient(y)
    ddx, ddy = np.gradient(dx), np.gradient(dy)
    return (dx * ddy - dy * ddx) / (dx * dx + dy * dy) ** 1.5


def plan_path(corridor: Corridor, corners, *, x_start: float, x_end: float,
              margin: float = 0.0, curvature_rate: float | None = None,
              sideslip_arms=(0.0, 0.0), ds: float = DS) -> PlannedPath:
    """The path y(x) from (x_start, 0) heading along x to x_end (m) of least peak curvature
    that keeps every corner (bx, by) (m; ``[(0, 0)]`` for a point) at least ``margin`` (m)
    inside the corridor wherever the corner is within a gated range; optionally with the
    curvature changing by at most ``curvature_rate`` (1/m per m of path, None: free; a path a
    car can follow, whose yaw rate cannot jump) and with the body's heading anywhere from psi -
    a kappa to psi + b kappa, (a, b) = ``sideslip_arms`` (m), psi the path's heading (a car's
    sideslip at its reference point: its heading lags the path's by lr kappa at low speed, the
    kinematic sideslip, and leads it at high lateral acceleration).

    Sequential linear programming: each programme minimises t + 1e-3 sum abs(kappa_i) ds
    subject to abs(kappa_i) <= t, kappa_i = cos^3(psi_i) y''_i (the curvature linearised about the
    previous path's heading psi_i) and the corner limits linearised the same way;
    :data:`ITERATIONS` programmes, each heading the mean of the last two (the undamped
    iteration alternates). Raises InputError when no path exists."""
    from scipy import sparse
    from scipy.optimize import linprog

    margin = Bound(0, 5, "m").check("margin", margin, "plan_path()")
    curvature_rate = Bound(0, 10, "1/m^2", lo_open=True, optional=True).check(
        "curvature_rate", curvature_rate, "plan_path()")
    lag, lead = (Bound(0, 10, "m").check(f"sideslip_arms[{i}]", a, "plan_path()")
                 for i, a in enumerate(sideslip_arms))
    if not x_end > x_start:
        raise InputError(f"plan_path(): x_end = {x_end!r} must exceed x_start = {x_start!r}")
    x = np.arange(x_start, x_end + ds / 2, ds)
    n = x.size
    corners = [(float(bx), float(by)) for bx, by in corners]
    psi = np.zeros(n)
    y = np.zeros(n)
    arms = tuple(a for a in (-lag, lead) if a != 0.0) or (0.0,)
    for it in range(ITERATIONS):
        rows = _Rows()
        wk = np.cos(psi) ** 3 / ds**2  # kappa_i = wk_i (y_{i+1} - 2 y_i + y_{i-1})
        # variables: y (n), t, u (n) with |kappa_i| <= u_i <= t
        for i in range(1, n - 1):
            k = wk[i]
            rows.add([(i - 1, k), (i, -2 * k), (i + 1, k), (n + 1 + i, -1.0)], 0.0)
            rows.add([(i - 1, -k), (i, 2 * k), (i + 1, -k), (n + 1 + i, -1.0)], 0.0)
            rows.add([(n + 1 + i, 1.0), (n, -1.0)], 0.0)
        if curvature_rate is not None:
            for i in range(1, n - 2):
                ka, kb = wk[i], wk[i + 1]
                rows.both([(i - 1, -ka), (i, 2 * ka + kb), (i + 1, -ka - 2 * kb), (i + 2, kb)],
                          curvature_rate * ds, curvature_rate * ds)
        _corner_rows(rows, corridor, corners, (x, y, psi, wk), arms, margin, ds)
        a_ub = sparse.csr_matrix((rows.vals, (rows.rows, rows.cols)),
                                 shape=(len(rows.ub), 2 * n + 1))
        cost = np.concatenate([np.zeros(n), [1.0], np.full(n, 1e-3 * ds)])
        bounds = [(0.0, 0.0)] * 2 + [(None, None)] * (n - 2) + [(0, None)] * (n + 1)
        res = linprog(cost, A_ub=a_ub, b_ub=np.array(rows.ub), bounds=bounds, method="highs")
        if res.status != 0:
            raise InputError(f"plan_path(): no path keeps the body {margin:g} m inside the "
                             f"corridor ({res.message})")
        y = res.x[:n]
        new = np.arctan(np.gradient(y, ds))
        psi = new if it == 0 else 0.5 * (psi + new)
    kappa = curvature(x, y)
    return PlannedPath(x, y, kappa, float(np.abs(kappa[1:-1]).max()))


class _Rows:
    """Rows of a sparse inequality system A y <= b, built one row at a time."""

    def __init__(self):
        self.rows, self.cols, self.vals, self.ub = [], [], [], []

    def add(self, coefs, b: float) -> None:
        """The row sum_j v_j y_c_j <= b for ``coefs`` = [(c_j, v_j), ...]."""
        r = len(self.ub)
        for c, v in coefs:
            self.rows.append(r)
            self.cols.append(c)
            self.vals.append(v)
        self.ub.append(b)

    def both(self, coefs, hi: float, lo: float) -> None:
        """-lo <= sum_j v_j y_c_j <= hi."""
        self.add(coefs, hi)
        self.add([(c, -v) for c, v in coefs], lo)


def _corner_rows(rows: _Rows, corridor, corners, path, arms, margin, ds) -> None:
    """Each corner's corridor limits at each node, linearised about ``path`` = (x, y, heading psi,
    curvature weights wk = cos^3 psi / ds^2), for each body heading psi + sgn kappa, sgn in
    ``arms``: the corner's lateral position Y = y_i + bx sin th + by cos th about th0, with psi
    - psi0 ~ cos^2 psi0 (y' - tan psi0) and th - th0 = psi - psi0 + sgn (kappa - kappa0), is
    linear in y; its course position is taken at th0."""
    x, y, psi, wk = path
    n = x.size
    kap0 = np.zeros(n)
    kap0[1:-1] = wk[1:-1] * np.diff(y, 2)
    for i in range(1, n - 1):
        c0, w = math.cos(psi[i]), wk[i]
        for sgn in arms:
            th = psi[i] + sgn * kap0[i]
            st, ct = math.sin(th), math.cos(th)
            for bx, by in corners:
                lim = corridor.limits(x[i] + bx * ct - by * st)
                if lim is None:
                    continue
                a = bx * ct - by * st  # dY / dth
                g = a * c0**2 / (2 * ds)
                h = a * sgn * w
                const = bx * st + by * ct - a * c0**2 * math.tan(psi[i]) - a * sgn * kap0[i]
                rows.both([(i - 1, h - g), (i, 1.0 - 2 * h), (i + 1, g + h)],
                          lim[1] - margin - const, const - lim[0] - margin)


@dataclass(frozen=True)
class PointMassBound:
    """The highest constant speed ``speed`` (m/s) at which a point mass whose acceleration is
    limited by the friction circle (mu g) follows ``path`` (whose least radius is R): sqrt(mu g
    R). With no force along the path (ISO 3888-2 coasts: no pedal in the course, drag
    neglected) the friction circle leaves mu g to the lateral acceleration, so the bound is the
    speed at which the tightest bend of the best path takes all of it."""

    speed: float
    path: PlannedPath
    mu: float

    @property
    def speed_kph(self) -> float:
        return self.speed * 3.6


def point_mass_bound(corridor: Corridor, corners, *, mu: float, gravity: float = 9.81,
                     x_start: float, x_end: float) -> PointMassBound:
    """:class:`PointMassBound` for a body with plan-view ``corners`` (m) through ``corridor``:
    the path of least peak curvature (:func:`plan_path`, no margin) and sqrt(mu g R)."""
    mu = Bound(0, 3, "", lo_open=True).check("mu", mu, "point_mass_bound()")
    p = plan_path(corridor, corners, x_start=x_start, x_end=x_end, margin=0.0)
    return PointMassBound(math.sqrt(mu * gravity * p.least_radius), p, mu)
