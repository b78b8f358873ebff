"""Corridor paths and the point-mass bound (fullcar.procedures.corridor): closed forms and an
independent check of the planned path with the course's own strike detector."""

from __future__ import annotations

import math

import numpy as np
import pytest

import fullcar
from fullcar.errors import InputError
from fullcar.procedures import course
from fullcar.procedures.corridor import Corridor
from fullcar.procedures.corridor import plan_path
from fullcar.procedures.corridor import point_mass_bound
from fullcar.procedures.iso3888 import APPROACH
from fullcar.procedures.iso3888 import DRIVER_MARGIN
from fullcar.procedures.iso3888 import RUN_OUT
from fullcar.procedures.iso3888_drivers import heading_envelope


def _arc_corridor(radius, angle_deg, half_width, lead=10.0, dx=0.01):
    """A straight lane of half-width ``half_width`` (m) over ``lead`` m, then a left arc of
    ``radius`` (m) over ``angle_deg``, the same half-width measured across the arc (vertical
    limits y_c(x) -+ h / cos psi(x))."""
    x = np.arange(-lead, radius * math.sin(math.radians(angle_deg)) + dx / 2, dx)
    xa = np.clip(x, 0.0, None)
    yc = radius - np.sqrt(radius**2 - xa**2)
    half = half_width / np.cos(np.arcsin(xa / radius))
    return Corridor(x, yc - half, yc + half), float(x[-1])


@pytest.mark.parametrize("radius,mu", [(30.0, 1.0), (60.0, 0.8)])
def test_point_mass_bound_on_an_arc_is_sqrt_mu_g_r(radius, mu):
    """Through a lane that turns into a constant-radius arc, a point mass at constant speed can
    do no better than the arc itself: the bound is sqrt(mu g R). A 5 mm half-width lets a path
    of radius at most R + 2 h / (1 - cos(theta / 2)) fit (0.1 % of R here), so 0.5 % holds."""
    cor, x_end = _arc_corridor(radius, 50.0, 0.005)
    b = point_mass_bound(cor, [(0.0, 0.0)], mu=mu, gravity=9.81, x_start=-10.0, x_end=x_end)
    assert b.speed == pytest.approx(math.sqrt(mu * 9.81 * radius), rel=5e-3)
    assert b.path.least_radius == pytest.approx(radius, rel=1e-2)


def test_a_body_in_a_corridor_widened_by_its_half_width_is_the_point():
    """A body of width 2 b and no length in the arc lane widened by b on each side has the
    bound of the point in the lane (the corners sit at +-b across the path): 2 cm of
    half-width let a radius of at most R + 2 h / (1 - cos 25 deg) = R + 0.43 m fit, so the
    speed is sqrt(mu g R) within 1 %."""
    b = 0.8
    cor, x_end = _arc_corridor(40.0, 50.0, 0.02 + b)
    body = point_mass_bound(cor, [(0.0, b), (0.0, -b)], mu=1.0, x_start=-10.0, x_end=x_end)
    point = point_mass_bound(_arc_corridor(40.0, 50.0, 0.02)[0], [(0.0, 0.0)], mu=1.0,
                             x_start=-10.0, x_end=x_end)
    assert body.speed == pytest.approx(math.sqrt(9.81 * 40.0), rel=1e-2)
    assert body.speed == pytest.approx(point.speed, rel=2e-3)


def test_a_straight_wide_lane_needs_no_curvature_and_a_too_narrow_one_is_refused():
    x = np.arange(0.0, 50.0, 0.01)
    wide = Corridor(x, np.full(x.size, -1.0), np.full(x.size, 1.0))
    p = plan_path(wide, [(1.0, 0.5), (-1.0, -0.5)], x_start=-10.0, x_end=60.0)
    assert p.peak_curvature < 1e-9 and np.abs(p.y).max() < 1e-9
    narrow = Corridor(x, np.full(x.size, -0.4), np.full(x.size, 0.4))
    with pytest.raises(InputError, match="no path keeps the body 0 m inside"):
        plan_path(narrow, [(1.0, 0.5), (-1.0, -0.5)], x_start=-10.0, x_end=60.0)
    with pytest.raises(InputError, match=r"margin = -0.1 m is out of range"):
        plan_path(wide, [(0.0, 0.0)], x_start=-10.0, x_end=60.0, margin=-0.1)
    with pytest.raises(InputError, match=r"mu = 0.0 is out of range; allowed \(0, 3\]"):
        point_mass_bound(wide, [(0.0, 0.0)], mu=0.0, x_start=-10.0, x_end=60.0)


class _Track:
    """A synthetic run: the car's reference point on a given track (the course's strike
    detector reads x, y and yaw)."""

    def __init__(self, x, y, yaw):
        self.time = np.arange(x.size) * 0.01
        self._s = {"x": x, "y": y, "yaw": yaw}

    def __getitem__(self, k):
        return self._s[k]


def _heading(plan, xs, d):
    """The planned path's heading (rad) at the points xs + d (m) of its polyline."""
    return np.interp(xs + d, plan.x, np.arctan(np.gradient(plan.y, plan.x)))


@pytest.mark.parametrize("part, speed", [(1, 90.0), (2, 30.0), (2, 72.0)])
def test_planned_paths_keep_the_body_inside_the_lines(part, speed):
    """The course's strike detector (independent of the planner's linearisation) finds no
    strike deeper than round-off along the bound's path with the body heading along it; the
    driver's path for a speed bin keeps DRIVER_MARGIN (less 5 mm) with the body along the
    path's heading at each of its heading points, on the polyline the driver follows sampled
    every 1 cm (a corner crossing a gate's end between two nodes is seen); a path planned with
    the body along the tangent breaks the margin for the slow bin's heading (the envelope has
    teeth); the bound's path is tight and bends less than the driver's."""
    car = fullcar.vehicle("sedan")
    crs = course(part, car.width)
    bound = crs.bound(car)
    path, plan = crs.planned_path(car, speed)
    x = bound.path.x + APPROACH
    psi = np.arctan(np.gradient(bound.path.y, bound.path.x))
    # the optimum touches the lines: at most round-off beyond them
    assert all(h["depth_m"] < 1e-6 for h in crs.strikes(_Track(x, bound.path.y, psi), car))
    gaps = []
    for X, Y in bound.path.corner_positions(car.body_corners):
        for s in crs.sections:
            m = (X >= s.x0) & (X <= s.x1)
            gaps.append(min((s.y_left - Y[m]).min(), (Y[m] - s.y_right).min()))
    assert min(gaps) < 0.01
    shrunk = type(crs)(crs.name, crs.width, tuple(
        type(s)(s.name, s.x0, s.x1, s.y_right + DRIVER_MARGIN[part] - 0.005,
                s.y_left - DRIVER_MARGIN[part] + 0.005) for s in crs.sections), part=part)
    xs = np.arange(plan.x[0], plan.x[-1], 0.01)
    ys = np.interp(xs, plan.x, plan.y)
    points = heading_envelope(car, speed, "combined")
    for d in points:
        assert shrunk.strikes(_Track(xs + APPROACH, ys, _heading(plan, xs, d)), car) == [], d
    assert plan.least_radius < bound.path.least_radius
    assert path.x[0] == pytest.approx(0.0) and path.x[-1] == pytest.approx(
        APPROACH + crs.length + RUN_OUT, abs=0.25)
    if speed == 30.0:
        tangent = plan_path(crs.corridor(), car.body_corners, x_start=plan.x[0],
                            x_end=plan.x[-1], margin=DRIVER_MARGIN[part], curvature_rate=0.0045,
                            heading_points=(0.0,), ds=0.5)
        yt = np.interp(xs, tangent.x, tangent.y)
        assert shrunk.strikes(_Track(xs + APPROACH, yt, _heading(tangent, xs, points[0])),
                              car)


def test_the_bound_grows_as_the_square_root_of_friction():
    car = fullcar.vehicle("sedan")
    crs = course(2, car.width)
    b1 = point_mass_bound(crs.corridor(), car.body_corners, mu=1.0, x_start=-APPROACH,
                          x_end=crs.length + RUN_OUT)
    b2 = point_mass_bound(crs.corridor(), car.body_corners, mu=0.5, x_start=-APPROACH,
                          x_end=crs.length + RUN_OUT)
    assert b2.speed / b1.speed == pytest.approx(math.sqrt(0.5), rel=1e-9)
