"""ISO 3888-1 / -2 courses, the corridor check and the speed search; ISO 4138 constant radius
(docs/procedures.md)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import fullcar
from fullcar.cli import main
from fullcar.errors import InputError
from fullcar.procedures import course
from fullcar.procedures import iso3888
from fullcar.procedures import iso4138
from fullcar.procedures.iso3888 import APPROACH
from fullcar.procedures.iso3888 import REASONS
from fullcar.procedures.iso3888 import failure_reasons
from fullcar.procedures.iso3888_drivers import heading_envelope


def test_courses_follow_the_standard_tables():
    """w = 1.8 m: ISO 3888-1 lengths 15/30/25/25/15 (110 m), widths 1.1 w + 0.25, 1.2 w + 0.25,
    1.3 w + 0.25; the 3.5 m offset both ways; ISO 3888-2 lengths 12/13.5/11/12.5/12 (61 m),
    widths 1.1 w + 0.25, w + 1, max(1.3 w + 0.25, 3), the 1 m gap."""
    w = 1.8
    c1 = course(1, w)
    s1, s3, s5 = c1.sections
    assert [(s.x0, s.x1) for s in c1.sections] == [(0, 15), (45, 70), (95, 110)]
    assert [s.y_left - s.y_right for s in c1.sections] == pytest.approx([2.23, 2.41, 2.59])
    assert s3.y_right - s1.y_right == pytest.approx(3.5)  # same-side lines
    assert s3.centre - s1.centre == pytest.approx(3.5 + (2.41 - 2.23) / 2)
    assert s5.y_right == pytest.approx(s1.y_right)
    near = course(1, w, offset_definition="near-line").sections[1]
    assert near.y_right - s1.centre == pytest.approx(3.5)
    assert near.centre - s1.centre == pytest.approx(3.5 + 2.41 / 2)
    c2 = course(2, w)
    a, b, c = c2.sections
    assert [(s.x0, s.x1) for s in c2.sections] == [(0, 12), (25.5, 36.5), (49, 61)]
    assert (a.y_left - a.y_right, b.y_left - b.y_right, c.y_left - c.y_right) == \
        pytest.approx((2.23, 2.8, 3.0))
    assert b.y_right - a.y_left == pytest.approx(1.0)
    assert course(2, 2.5).sections[2].y_left - course(2, 2.5).sections[2].y_right == \
        pytest.approx(1.3 * 2.5 + 0.25)
    with pytest.raises(InputError, match="width"):
        course(2, 0.1)
    with pytest.raises(InputError, match="offset_definition"):
        course(1, w, offset_definition="centre")


class _Track:
    """A synthetic run: the car's reference point on a given track."""

    def __init__(self, x, y, yaw):
        self.time = np.arange(x.size) * 0.01
        self._s = {"x": x, "y": y, "yaw": yaw}

    def __getitem__(self, k):
        return self._s[k]


def test_strikes_are_found_on_the_body_corners():
    """A car driving straight 0.1 m left of lane 1's centre hits nothing when its half-width
    fits (0.9 + 0.1 < 1.115) and strikes the left line with both left corners when moved 0.3 m;
    a yawed car strikes with the corner that swings out, at the corner's position."""
    car = fullcar.vehicle("neutral")
    crs = course(2, car.width)
    x = np.linspace(-20, 10, 301) + APPROACH
    assert crs.strikes(_Track(x, np.full(x.size, 0.1), np.zeros(x.size)), car) == []
    hits = crs.strikes(_Track(x, np.full(x.size, 0.3), np.zeros(x.size)), car)
    assert {(h["corner"], h["side"], h["section"]) for h in hits} == {
        ("front_left", "left", "1"), ("rear_left", "left", "1")}
    front = next(h for h in hits if h["corner"] == "front_left")
    assert front["x_m"] == pytest.approx(0.0, abs=0.11)  # where the corner enters the section
    assert front["depth_m"] == pytest.approx(0.3 + 0.9 - 1.115)
    yaw = np.full(x.size, 0.15)  # nose left: the front-left corner swings out
    hits = crs.strikes(_Track(x, np.zeros(x.size), yaw), car)
    xf, yf = car.body_corners[0]
    assert {h["corner"] for h in hits} == {"front_left", "rear_right"}
    hit = next(h for h in hits if h["corner"] == "front_left")
    assert hit["y_m"] == pytest.approx(math.sin(0.15) * xf + math.cos(0.15) * yf, abs=1e-9)


@pytest.mark.parametrize("part", [1, 2])
def test_highest_speed_is_bracketed_by_a_failure(part):
    """The search's answer passed, a run within 2 resolutions above it failed, every run below
    it on the grid passed; ISO 3888-2 coasts from the entry (entry speed = start speed), ISO
    3888-1 holds it."""
    car = fullcar.vehicle("neutral")
    v = iso3888(car, part=part, resolution_kph=1.0, speeds_kph=(40.0, 130.0))
    best = v["highest_speed_kph"]
    assert v["pass"] and best is not None
    runs = {r["speed_kph"]: r for r in v["runs"]}
    assert runs[best]["pass"] and runs[best]["cone_strikes"] == 0
    assert any(not r["pass"] and best < s <= best + 2.0 for s, r in runs.items())
    assert all(r["pass"] for s, r in runs.items() if s < best)
    for s, r in runs.items():
        assert r["entry_speed_kph"] == pytest.approx(s, abs=0.1)
    rec = next(x for x in v.runs if x.row["speed_kph"] == best)
    u = rec.result["u"]
    exit_ = rec.result["x"] > APPROACH + 60.0
    if part == 2:
        assert u[exit_][-1] < u[0] - 0.05  # coasting: tire drag slows the car
    else:
        assert abs(u[-1] - u[0]) < 0.05
    assert v["choices"]["driver"].startswith("macadam")


def test_iso3888_from_the_command_line(tmp_path):
    out = tmp_path / "lc"
    rc = main(["test", "iso3888-2", "--vehicle", "oversteer", "--out", str(out)])
    v = json.loads((out / "verdict.json").read_text())
    assert rc == (0 if v["pass"] else 1)
    assert v["procedure"] == "iso3888-2" and "lanes" in v
    assert v["point_mass_bound_kph"] > 0 and len(v["driver_path_m"]) > 50
    assert all("pass" in r and "reason" in r and "why" in r for r in v["runs"])
    page = (out / "index.html").read_text()
    assert "<th>reason</th>" in page and "fraction_of_bound" in page
    assert (out / "iso3888_course.png").is_file() and (out / "index.html").is_file()
    assert main(["test", "iso3888-1", "--speed-kph", "80", "--out", str(tmp_path / "x")]) == 2


class _Run(_Track):
    """A synthetic run with speeds and events (what :func:`failure_reasons` reads)."""

    def __init__(self, x, y, yaw, u, v, events=()):
        super().__init__(x, y, yaw)
        self._s.update(u=u, v=v)
        self.events = list(events)


def test_each_failure_reason_is_found_on_a_run_made_to_fail_that_way():
    """Runs built to fail one way each (a clean run along the planned path, body along it, to
    the end, then the same run changed): each gives its reason, with its details, in the
    reasons' order; a clean run gives none."""
    car = fullcar.vehicle("neutral")
    crs = course(2, car.width)
    plan = crs.planned_path(car, 30.0)[1]  # inside the lines, the body along its envelope
    x = plan.x + APPROACH
    y0 = plan.y
    d = heading_envelope(car, 30.0)[0]
    yaw0 = np.interp(plan.x + d, plan.x, np.arctan(np.gradient(plan.y, plan.x)))
    zero = np.zeros(x.size)
    u = np.full(x.size, 15.0)

    def why(**kw):
        args = dict(x=x, y=y0, yaw=yaw0, u=u, v=zero) | kw
        events = args.pop("events", ())
        r = _Run(**args, events=events)
        return [w["reason"] for w in failure_reasons(r, crs.strikes(r, car), crs)], r

    assert why()[0] == []
    reasons, r = why(y=y0 + 0.4)
    assert reasons == ["cone_strike"]
    first = failure_reasons(r, crs.strikes(r, car), crs)[0]
    assert first["strike"]["section"] == "1" and "section 1" in first["why"]
    assert why(events=["rollover at 1.20 s (|roll| > 45 deg)"])[0] == ["event"]
    course_x = x - APPROACH
    slide = np.where((course_x > 20) & (course_x < 30), 15.0 * math.tan(math.radians(30)), 0.0)
    assert why(v=slide)[0] == ["spin"]
    short = x < APPROACH + 40.0
    assert why(x=x[short], y=y0[short], yaw=yaw0[short], u=u[short], v=zero[short])[0] == [
        "not_at_end"]
    slow = np.where(course_x > 30.0, 6.0, 15.0)  # 6 < 50 % of the entry speed (15 m/s)
    assert why(u=slow)[0] == ["speed_below_minimum"]
    assert why(y=y0 + 0.4, events=["x"], v=slide)[0] == ["event", "spin", "cone_strike"]
    assert set(REASONS) == {"event", "spin", "cone_strike", "not_at_end", "speed_below_minimum"}


def test_the_sedan_with_the_esc_reaches_85_percent_of_the_point_mass_bound():
    """Issue 32's acceptance: on ISO 3888-2 the sedan preset with the production ESC passes
    at least 85 % of the point-mass bound's entry speed, and no failed run below the highest
    pass is a cone strike inside section 1 (the driver cutting the first gate); the bound is
    above every passed speed."""
    v = iso3888(fullcar.vehicle("sedan"), part=2, control="esc")
    assert v["fraction_of_bound"] >= 0.85
    best = v["highest_speed_kph"]
    below = [r for r in v["runs"] if not r["pass"] and r["speed_kph"] < best]
    assert not [r for r in below if r["first_strike"]
                and r["first_strike"]["section"] == "1"], below
    assert all(r["speed_kph"] < v["point_mass_bound_kph"] for r in v["runs"] if r["pass"])
    assert "steer ramp" in v["choices"]["driver"]


def test_every_run_has_a_pass_flag_and_a_failed_one_its_reason():
    """In a verdict every run says pass or fail and why, the failed ones with a reason of
    REASONS (the strikes of the search's fast runs in section 3 or 5 with the default driver);
    the verdict gives the point-mass bound and the fraction of it passed; the centre-line
    driver is there by name, and an unknown name is refused."""
    car = fullcar.vehicle("neutral")
    v = iso3888(car, part=2, resolution_kph=2.0)
    assert v["point_mass_bound_kph"] > v["highest_speed_kph"] > 0
    assert v["fraction_of_bound"] == pytest.approx(v["highest_speed_kph"]
                                                   / v["point_mass_bound_kph"])
    assert "sqrt(mu g R)" in v["choices"]["bound"]
    for r in v["runs"]:
        assert isinstance(r["pass"], bool)
        assert (r["reason"] is None) == r["pass"]
        assert r["pass"] or (r["reason"] in REASONS and r["why"])
    assert any(r["reason"] == "cone_strike" for r in v["runs"])
    old = iso3888(car, part=2, resolution_kph=5.0, driver="centreline",
                  speeds_kph=(40.0, 70.0))
    assert "preview 0.6 s" in old["choices"]["driver"]
    with pytest.raises(InputError, match="unknown driver 'robot'; valid: corridor, centreline"):
        iso3888(car, part=2, driver="robot")


@pytest.mark.parametrize("preset", ["neutral", "understeer", "oversteer"])
def test_iso4138_constant_radius_understeer_gradient(preset):
    """Constant radius 100 m, fixed linear tires, speed ramp 0.1 m/s^2: U = (1 / i_s)
    d(delta_H)/d(a_y) over 1-3 m/s^2 is the bicycle model's K_us within 5 % (neutral: within
    5 % of the others' |K_us|), both directions."""
    car = fullcar.vehicle(preset)
    v = iso4138(car, tire="linear-fixed", method="constant-radius")
    k = car.understeer_gradient_deg_per_g
    tol = 0.05 * (abs(k) if abs(k) > 0.5 else 3.113)
    assert len(v["runs"]) == 2
    for run in v["runs"]:
        assert run["understeer_gradient_deg_per_g"] == pytest.approx(k, abs=tol), run
        assert run["roll_gradient_deg_per_mps2"] > 0
    assert v["method"] == "constant-radius" and v["radius_m"] == 100.0


def test_iso4138_constant_radius_from_the_command_line(tmp_path):
    out = tmp_path / "r"
    assert main(["test", "iso4138", "--method", "constant-radius", "--radius-m", "40",
                 "--tire", "linear-fixed", "--out", str(out)]) == 0
    v = json.loads((out / "verdict.json").read_text())
    assert v["radius_m"] == 40.0 and v["method"] == "constant-radius"
    assert (out / "iso4138_radius_ccw.csv").is_file()
    assert main(["test", "iso4138", "--radius-m", "40", "--out", str(tmp_path / "x")]) == 2
