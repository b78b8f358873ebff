"""Paths through a cone corridor for a body's plan-view footprint, and the point-mass bound of
the entry speed (docs/procedures.md, "ISO 3888"): the path of least peak curvature that keeps
every body corner inside the gated sections, found by sequential linear programming (SciPy's
HiGHS ``linprog``), and from it the highest constant speed at which a point mass limited by the
friction circle passes.

Coordinates: x along the course, y to the left (m); the path starts at ``x_start`` on y = 0
heading along x. A body corner (bx, by) (m, ahead of and left of the path's reference point)
sits at (x + bx cos th - by sin th, y + bx sin th + by cos th) for the body heading th: the
path's heading at a given point ahead of or behind the reference point (a car's body points
along the velocity of its point of no sideslip; the ISO 3888 driver's envelope gives two).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import Bound
from ..errors import InputError

ITERATIONS = 8
"""Most linearisations of the corner positions about the previous path (each damped by 1/2)."""
HEADING_TOL = 2e-4
"""rad: the linearisations stop when the path's heading moves less than this from the one
they were made about (a corner 2.5 m away then moves under 0.5 mm)."""
DS = 0.5
"""Node spacing of the planned path, m (the gates' ends are kept exactly between nodes)."""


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

    def gate_ends(self) -> list[tuple[float, float, float]]:
        """Both ends of every gated range, (x, y_right, y_left) (m) there, from the grid's runs
        of limits."""
        ok = np.isfinite(self.y_right).astype(int)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], ok, [0]])))
        return [(float(self.x[i]), float(self.y_right[i]), float(self.y_left[i]))
                for a, b in zip(edges[::2], edges[1::2], strict=True) for i in (a, b - 1)]

    def limits_at(self, X) -> tuple[np.ndarray, np.ndarray]:
        """(y_right, y_left) at the course positions X (m, any shape): NaN where free or off
        the grid."""
        X = np.asarray(X, dtype=float)
        start, stop, n = float(self.x[0]), float(self.x[-1]), self.x.size
        idx = np.rint((X - start) / (stop - start) * (n - 1)).astype(int)
        off = (X < start - 1e-9) | (X > stop + 1e-9)
        idx = np.clip(idx, 0, n - 1)
        return (np.where(off, np.nan, self.y_right[idx]),
                np.where(off, np.nan, self.y_left[idx]))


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
              heading_points=(0.0,), ds: float = DS) -> PlannedPath:
    """The path y(x) from (x_start, 0) heading along x to x_end (m) of least peak curvature
    that keeps every corner (bx, by) (m; ``[(0, 0)]`` for a point) at least ``margin`` (m)
    inside the corridor wherever the corner is within a gated range; optionally with the
    curvature changing by at most ``curvature_rate`` (1/m per m of path, None: free; a path a
    car can follow, whose yaw rate cannot jump). The body's heading is the path's heading at
    the point d m ahead of the reference point (behind for d < 0), for each d of
    ``heading_points`` (m; the limits hold for each): a car's body points along the velocity of
    its point of no sideslip, the rear axle at low speed (d = -lr), further forward as the
    speed rises; d = 0 is a body along the path's tangent.

    Sequential linear programming: each programme minimises t + 1e-3 sum abs(kappa_i) ds
    subject to abs(kappa_i) <= t, kappa_i = cos^3(psi_i) y''_i (the curvature linearised about the
    previous path's heading psi_i) and the corner limits linearised the same way;
    at most :data:`ITERATIONS` programmes, each heading the mean of the last two (the undamped
    iteration alternates), until the heading moves less than :data:`HEADING_TOL`. Raises
    InputError when no path exists."""
    from scipy.optimize import linprog

    margin = Bound(0, 5, "m").check("margin", margin, "plan_path()")
    curvature_rate = Bound(0, 10, "1/m^2", lo_open=True, optional=True).check(
        "curvature_rate", curvature_rate, "plan_path()")
    offsets = tuple(Bound(-10, 10, "m").check(f"heading_points[{i}]", d, "plan_path()")
                    for i, d in enumerate(heading_points))
    if not offsets:
        raise InputError("plan_path(): heading_points must hold at least one offset")
    if not x_end > x_start:
        raise InputError(f"plan_path(): x_end = {x_end!r} must exceed x_start = {x_start!r}")
    x = np.arange(x_start, x_end + ds / 2, ds)
    n = x.size
    corners = np.array([(float(bx), float(by)) for bx, by in corners]).reshape(-1, 2)
    psi = np.zeros(n)
    inner = np.arange(1, n - 1)
    for it in range(ITERATIONS):
        wk = np.cos(psi) ** 3 / ds**2  # kappa_i = wk_i (y_{i+1} - 2 y_i + y_{i-1})
        rows = _Rows()
        # variables: y (n), t, u (n) with |kappa_i| <= u_i <= t
        k = wk[inner]
        u = n + 1 + inner
        rows.add([inner - 1, inner, inner + 1, u], [k, -2 * k, k, -1.0], 0.0)
        rows.add([inner - 1, inner, inner + 1, u], [-k, 2 * k, -k, -1.0], 0.0)
        rows.add([u, np.full(inner.size, n)], [1.0, -1.0], 0.0)
        if curvature_rate is not None:
            i = np.arange(1, n - 2)
            ka, kb = wk[i], wk[i + 1]
            rows.both([i - 1, i, i + 1, i + 2], [-ka, 2 * ka + kb, -ka - 2 * kb, kb],
                      curvature_rate * ds, curvature_rate * ds)
        _corner_rows(rows, corridor, corners, (x, psi), offsets, margin, ds)
        a_ub, b_ub = rows.matrix(2 * n + 1)
        cost = np.concatenate([np.zeros(n), [1.0], np.full(n, 1e-3 * ds)])
        bounds = [(0.0, 0.0)] * 2 + [(None, None)] * (n - 2) + [(0, None)] * (n + 1)
        res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
        if res.status != 0:
            raise InputError(f"plan_path(): no path keeps the body {margin:g} m inside the "
                             f"corridor ({res.message})")
        y = res.x[:n]
        new = np.arctan(np.gradient(y, ds))
        if it > 0 and np.abs(new - psi).max() < HEADING_TOL:
            break
        psi = new if it == 0 else 0.5 * (psi + new)
    kappa = curvature(x, y)
    return PlannedPath(x, y, kappa, float(np.abs(kappa[1:-1]).max()))


class _Rows:
    """Rows of a sparse inequality system A z <= b, built a block of rows at a time."""

    def __init__(self):
        self.rows, self.cols, self.vals, self.ub = [], [], [], []
        self.count = 0

    def add(self, cols, vals, b) -> None:
        """Rows r (one per element of the index arrays in ``cols``): sum_j vals[j] z[cols[j]]
        <= b (scalars broadcast)."""
        cols = [np.asarray(c) for c in cols]
        m = cols[0].size
        r = self.count + np.arange(m)
        for c, v in zip(cols, vals, strict=True):
            self.rows.append(r)
            self.cols.append(c)
            self.vals.append(np.broadcast_to(np.asarray(v, dtype=float), (m,)))
        self.ub.append(np.broadcast_to(np.asarray(b, dtype=float), (m,)))
        self.count += m

    def both(self, cols, vals, hi, lo) -> None:
        """-lo <= sum_j vals[j] z[cols[j]] <= hi."""
        self.add(cols, vals, hi)
        self.add(cols, [-np.asarray(v) for v in vals], lo)

    def sides(self, cols, vals, bounds, which) -> None:
        """sum_j vals[j] z[cols[j]] <= bounds[0] if which[0]; >= -bounds[1] if which[1]."""
        if which[0]:
            self.add(cols, vals, bounds[0])
        if which[1]:
            self.add(cols, [-np.asarray(v) for v in vals], bounds[1])

    def matrix(self, width: int):
        """(A as a CSR matrix (rows, ``width``), b); repeated entries add."""
        from scipy import sparse

        a = sparse.csr_matrix((np.concatenate(self.vals), (np.concatenate(self.rows),
                                                          np.concatenate(self.cols))),
                              shape=(self.count, width))
        return a, np.concatenate(self.ub)


def _corner_rows(rows: _Rows, corridor, corners, path, offsets, margin, ds) -> None:
    """Each corner's corridor limits at each inner node i, linearised about ``path`` = (x,
    previous heading psi), for each body heading th = the path's heading at x_i + d, d in
    ``offsets``: the corner's lateral position Y = y_i + bx sin th + by cos th about th0 (psi
    interpolated at x_i + d), with th - th0 ~ cos^2 th0 (y'(x_i + d) - tan th0) and y' the
    central difference interpolated between the nodes around x_i + d, is linear in y; its
    course position X is taken at th0. Besides the nodes whose corner is in a gated range, the
    corner's position interpolated to each range's ends between the two nodes around them
    (a corner that crosses a gate's end between two nodes). A corner with another at the same
    bx further left (right) is never the body's left-most (right-most) there: its left (right)
    limit is left out."""
    x, psi = path
    n = x.size
    i = np.arange(1, n - 1)
    ends = corridor.gate_ends()
    sides = [(not any(cx == bx and cy > by for cx, cy in corners),
              not any(cx == bx and cy < by for cx, cy in corners)) for bx, by in corners]
    for d in offsets:
        pos = np.clip(i + d / ds, 1.0, n - 2.0)
        j = np.minimum(np.floor(pos).astype(int), n - 3)
        w = pos - j
        th = (1 - w) * psi[j] + w * psi[j + 1]
        st, ct = np.sin(th), np.cos(th)
        for (bx, by), side in zip(corners, sides, strict=True):
            a = bx * ct - by * st  # dY / dth
            g = a * ct**2 / (2 * ds)  # dY / dy' / (2 ds)
            cols = [i, j - 1, j, j + 1, j + 2]
            vals = [np.ones(i.size), -(1 - w) * g, -w * g, (1 - w) * g, w * g]
            const = bx * st + by * ct - a * ct**2 * np.tan(th)
            X = x[i] + a
            lo, hi = corridor.limits_at(X)
            ok = np.isfinite(lo)
            if ok.any():
                rows.sides([c[ok] for c in cols], [v[ok] for v in vals],
                           (hi[ok] - margin - const[ok], const[ok] - lo[ok] - margin), side)
            for xb, yr, yl in ends:
                k = np.flatnonzero((X[:-1] < xb) & (X[1:] >= xb))
                if k.size == 0:
                    continue
                f = (xb - X[k]) / (X[k + 1] - X[k])
                rows.sides([c[k] for c in cols] + [c[k + 1] for c in cols],
                           [v[k] * (1 - f) for v in vals] + [v[k + 1] * f for v in vals],
                           (yl - margin - (1 - f) * const[k] - f * const[k + 1],
                            (1 - f) * const[k] + f * const[k + 1] - yr - margin), side)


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
