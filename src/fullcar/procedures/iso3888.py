"""ISO 3888-1 double lane change and ISO 3888-2 obstacle avoidance with a driver in the loop
(docs/procedures.md): the courses from the vehicle's width, the driver on a path planned for
the body through the corridor (:mod:`.corridor`), the corridor check on the body's corner
points with cone strikes, the reason of every failed run, the highest entry speed passed
(found by k-section in parallel batches) and the point-mass bound beside it.

Course coordinates: x along the course from the entry of section 1, y to the left, the
reference (entry) lane centred on y = 0, the lane change to the left. In the simulation the
course is moved ``APPROACH`` m ahead of the car's start.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .. import maneuvers as M
from ..control import Path
from ..control.protocol import describe_control
from ..errors import Bound
from ..errors import InputError
from ..params import Vehicle
from ..sim.runner import simulate
from .common import DT
from .common import RunRecord
from .common import Verdict
from .corridor import Corridor
from .corridor import PlannedPath
from .corridor import plan_path
from .corridor import point_mass_bound
from .iso3888_drivers import APPROACH
from .iso3888_drivers import DRIVERS
from .iso3888_drivers import SPEED_BIN_KPH
from .iso3888_drivers import centreline_driver
from .iso3888_drivers import heading_envelope

RUN_OUT = 30.0
"""m driven after the last section."""
DRIVER_MARGIN = {1: 0.05, 2: 0.03}
"""m, per part: the planned path keeps every body corner this far inside the lines (the
driver's tracking error; part 2's tight course pays for it in curvature, part 1's long one,
where the tracking limits, does not; docs/procedures.md)."""
CURVATURE_RATE = {1: 0.003, 2: 0.0045}
"""1/m per m, per part: the planned path's largest change of curvature (widened by 1.5 until a
path exists for the body)."""
PLAN_LEAD = 10.0
"""m of the path planned before the entry of section 1 and after the end of section 5 (the
rest of the approach and the run-out straight)."""
GRID_CHUNK = 4
"""Speeds of the search's 10 km/h grid run per batch, upward, until one fails above a pass."""
MIN_SPEED_FRACTION = 0.5
"""The run fails when its speed falls below this fraction of its entry speed before the course
end (a car braked to a crawl, by its ESC or a spin, has not avoided the obstacle at speed)."""
SPIN_DEG = 20.0
"""deg of sideslip at the reference point within the course: the run is a spin."""
REASONS = ("event", "spin", "cone_strike", "not_at_end", "speed_below_minimum")
"""Why a run failed, in the order they are reported (every one that holds is listed)."""
OFFSET_DEFINITIONS = ("same-side", "near-line")
"""ISO 3888-1's 3.5 m lane offset: between the same-side (right) cone lines of sections 1 and 3
(the usual reading of the standard's Fig. 1, a centre shift of 3.5 + (w3 - w1) / 2), or from
lane 1's centre line to lane 3's near line (Chrono's demo, a centre shift of 3.5 + w3 / 2)."""


@dataclass(frozen=True)
class Section:
    """A gated section from x0 to x1 (m) between the cone lines y_right < y_left (m)."""

    name: str
    x0: float
    x1: float
    y_right: float
    y_left: float

    @property
    def centre(self) -> float:
        return 0.5 * (self.y_right + self.y_left)


@dataclass(frozen=True)
class Course:
    """A cone course: its gated sections in x order (the gaps between them are free), and the
    part of ISO 3888 it is."""

    name: str
    width: float
    sections: tuple[Section, ...]
    definition: str = ""
    part: int = 2

    @property
    def length(self) -> float:
        return self.sections[-1].x1

    def path(self, *, approach: float = APPROACH, run_out: float = RUN_OUT,
             ds: float = 0.25) -> Path:
        """The driver's path in simulation coordinates (the car at X = 0, the entry at
        ``approach``): each section's centre line joined across the gaps by a cosine blend."""
        x = np.arange(-approach, self.length + run_out + ds / 2, ds)
        y = np.full(x.size, self.sections[0].centre)
        for a, b in zip(self.sections[:-1], self.sections[1:], strict=True):
            f = np.clip((x - a.x1) / (b.x0 - a.x1), 0.0, 1.0)
            y = np.where(x >= a.x1, a.centre + (b.centre - a.centre) * 0.5 * (1 - np.cos(
                math.pi * f)), y)
        return Path(x + approach, y, name=self.name)

    def corridor(self) -> Corridor:
        """The gated sections as a :class:`.corridor.Corridor` (course coordinates)."""
        return Corridor.of_sections(self.sections)

    def planned_path(self, car: Vehicle, speed_kph: float, *,
                     tire="combined") -> tuple[Path, PlannedPath]:
        """The driver's path for ``car`` at entry speeds in the bin of ``speed_kph`` (km/h;
        :data:`SPEED_BIN_KPH`), in simulation coordinates, and the plan it comes from: least
        peak curvature with every body corner :data:`DRIVER_MARGIN` inside the lines, the
        body's heading the path's at the driver model's neutral points over the bin's speeds
        (:func:`heading_envelope`), the curvature changing by at most
        :data:`CURVATURE_RATE` (x 1.5 until feasible; :func:`.corridor.plan_path`); straight
        before and after the planned stretch (:data:`PLAN_LEAD`). Planned once per course,
        body and envelope in a process."""
        pts = heading_envelope(car, speed_kph, tire)
        p = _planned(self, _corners(car), tuple(round(d, 6) for d in pts))
        x0, x1 = -APPROACH, self.length + RUN_OUT
        slope = (p.y[-1] - p.y[-2]) / (p.x[-1] - p.x[-2])
        head, tail = int(p.x[0] > x0 + 1e-6), int(p.x[-1] < x1 - 1e-6)
        x = np.concatenate([[x0]] * head + [p.x] + [[x1]] * tail)
        y = np.concatenate([[0.0]] * head + [p.y] + [[p.y[-1] + slope * (x1 - p.x[-1])]] * tail)
        return Path(x + APPROACH, y, name=f"{self.name}, planned"), p

    def bound(self, car: Vehicle):
        """The point-mass bound (:func:`.corridor.point_mass_bound`) for ``car``'s body and
        friction coefficient (once per course, body and friction in a process)."""
        return _bound(self, _corners(car), car.friction, car.gravity)

    def strikes(self, result, car: Vehicle, *, approach: float = APPROACH) -> list[dict]:
        """Cone strikes of a run: for each body corner (:attr:`Vehicle.body_corners`, roll and
        pitch neglected) and gated section, every interval of samples where the corner is in
        the section's x-range and outside its lines is one strike, reported at its first
        sample: time (s), corner, section, side, the corner's course position (m) and the
        largest excursion beyond the line (m)."""
        X = result["x"] - approach
        Y = result["y"]
        c, s = np.cos(result["yaw"]), np.sin(result["yaw"])
        out = []
        for j, (bx, by) in enumerate(car.body_corners):
            px = X + c * bx - s * by
            py = Y + s * bx + c * by
            for sec in self.sections:
                inside = (px >= sec.x0) & (px <= sec.x1)
                for side, over in (("left", py - sec.y_left), ("right", sec.y_right - py)):
                    bad = inside & (over > 0)
                    if not bad.any():
                        continue
                    edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int),
                                                                  [0]])))
                    for a, b in zip(edges[::2], edges[1::2], strict=True):
                        out.append({"time_s": float(result.time[a]),
                                    "corner": ("front_left", "front_right", "rear_left",
                                               "rear_right")[j],
                                    "section": sec.name, "side": side,
                                    "x_m": float(px[a]), "y_m": float(py[a]),
                                    "depth_m": float(over[a:b].max())})
        return sorted(out, key=lambda e: e["time_s"])


def _corners(car: Vehicle) -> tuple:
    return tuple((float(bx), float(by)) for bx, by in car.body_corners)


@functools.lru_cache(maxsize=64)
def _planned(crs: Course, corners: tuple, points: tuple) -> PlannedPath:
    rate = CURVATURE_RATE[crs.part]
    while True:
        try:
            return plan_path(crs.corridor(), corners, x_start=-PLAN_LEAD,
                             x_end=crs.length + PLAN_LEAD, margin=DRIVER_MARGIN[crs.part],
                             curvature_rate=rate, heading_points=points)
        except InputError:
            rate *= 1.5
            if rate > 1.0:
                raise


@functools.lru_cache(maxsize=32)
def _bound(crs: Course, corners: tuple, mu: float, gravity: float):
    return point_mass_bound(crs.corridor(), corners, mu=mu, gravity=gravity,
                            x_start=-APPROACH, x_end=crs.length + RUN_OUT)


def course(part: int, width: float, *, offset: float = 3.5,
           offset_definition: str = "same-side") -> Course:
    """The ISO 3888-``part`` course (1: double lane change, 2: obstacle avoidance) for a vehicle
    of overall ``width`` (m). Part 1: sections 15 / 30 / 25 / 25 / 15 m, lane widths 1.1 w +
    0.25, 1.2 w + 0.25, 1.3 w + 0.25 m, lane 3 offset by ``offset`` (m) as
    ``offset_definition`` says (:data:`OFFSET_DEFINITIONS`), lane 5's right line in line with
    lane 1's. Part 2: sections 12 / 13.5 / 11 / 12.5 / 12 m, widths 1.1 w + 0.25, w + 1,
    max(1.3 w + 0.25, 3) m, a 1 m gap between lane 1's left line and lane 3's right line,
    lane 5's right line in line with lane 1's."""
    width = Bound(0.5, 3.0, "m").check("width", width, "iso3888 course")
    if part not in (1, 2):
        raise InputError(f"iso3888 course: part must be 1 or 2, got {part!r}")
    w1 = 1.1 * width + 0.25
    if part == 1:
        offset = Bound(0, 10, "m").check("offset", offset, "iso3888 course")
        if offset_definition not in OFFSET_DEFINITIONS:
            raise InputError(f"iso3888 course: offset_definition must be one of "
                             f"{', '.join(OFFSET_DEFINITIONS)}, got {offset_definition!r}")
        w3, w5 = 1.2 * width + 0.25, 1.3 * width + 0.25
        r3 = -w1 / 2 + offset if offset_definition == "same-side" else offset
        lens, defn = (15.0, 30.0, 25.0, 25.0, 15.0), (f"3.5 m offset {offset_definition}: "
                                                     f"lane 3's right line at {r3:.3f} m")
        name = "ISO 3888-1 double lane change"
    else:
        w3, w5 = width + 1.0, max(1.3 * width + 0.25, 3.0)
        r3 = w1 / 2 + 1.0
        lens, defn = (12.0, 13.5, 11.0, 12.5, 12.0), "1 m gap between lanes 1 and 3"
        name = "ISO 3888-2 obstacle avoidance"
    e0, e1, e2, e3, e4, e5 = (float(e) for e in np.concatenate([[0.0], np.cumsum(lens)]))
    secs = (Section("1", e0, e1, -w1 / 2, w1 / 2),
            Section("3", e2, e3, r3, r3 + w3),
            Section("5", e4, e5, -w1 / 2, -w1 / 2 + w5))
    return Course(name, width, secs, defn, part)


def _drivers(driver, crs: Course, car: Vehicle, part: int, tire, speeds) -> list:
    """[(driver object, the speeds it drives)] for ``driver`` (a name of :data:`DRIVERS`, a
    driver object, or a function (planned path, part) -> driver): the planned-path drivers one
    per speed bin (:meth:`Course.planned_path`), the others one for all."""
    if isinstance(driver, str) and driver not in DRIVERS:
        raise InputError(f"iso3888: unknown driver {driver!r}; valid: {', '.join(DRIVERS)}")
    if driver == "centreline":
        return [(centreline_driver(crs.path(), part), list(speeds))]
    if not (driver == "corridor" or callable(driver)):
        return [(driver, list(speeds))]
    make = DRIVERS["corridor"] if driver == "corridor" else driver
    bins = {}
    for v in speeds:
        bins.setdefault(math.floor(v / SPEED_BIN_KPH), []).append(v)
    return [(make(crs.planned_path(car, vs[0], tire=tire)[0], part), vs)
            for vs in bins.values()]


def _path_points(drv, approach: float, step: float = 1.0) -> list | None:
    """The driver's path in course coordinates, about every ``step`` m (None without one)."""
    path = getattr(drv, "path", None)
    if not isinstance(path, Path):
        return None
    every = max(int(round(step / max(float(np.mean(np.diff(path.s))), 1e-9))), 1)
    return np.column_stack([path.x - approach, path.y])[::every].tolist()


def failure_reasons(result, strikes: list[dict], crs: Course, *,
                    approach: float = APPROACH) -> list[dict]:
    """Why a run failed (empty: it passed), in :data:`REASONS` order: a validity event (the
    first), a spin (sideslip beyond :data:`SPIN_DEG` within the course), a cone strike (the
    first: section, corner, side, where), the car not reaching the course's end, the speed
    below :data:`MIN_SPEED_FRACTION` of the entry speed before the end. Each is {"reason",
    "why" (a sentence), details}."""
    xc = result["x"] - approach
    inside = (xc >= 0.0) & (xc <= crs.length)
    out = []
    events = getattr(result, "events", [])
    if events:
        out.append({"reason": "event", "why": f"stopped by a validity event: {events[0]}",
                    "event": str(events[0])})
    beta = np.degrees(np.abs(np.arctan2(result["v"], np.maximum(np.abs(result["u"]), 0.1))))
    if inside.any() and beta[inside].max() > SPIN_DEG:
        b = float(beta[inside].max())
        out.append({"reason": "spin", "why": f"spun: sideslip {b:.0f} deg (> {SPIN_DEG:g})",
                    "max_sideslip_deg": b})
    if strikes:
        h = strikes[0]
        out.append({"reason": "cone_strike", "why": (
            f"cone strike: {h['corner'].replace('_', '-')} corner, section {h['section']}, "
            f"{h['side']} line at x = {h['x_m']:.1f} m, {h['depth_m']:.2f} m deep"),
            "strike": h})
    reached = float(xc.max())
    if reached < crs.length:
        out.append({"reason": "not_at_end", "why": f"did not reach the course end (stopped "
                    f"at x = {reached:.1f} m of {crs.length:g} m)", "x_reached_m": reached})
    before = inside
    if before.any():
        u_entry = float(result["u"][int(np.argmax(before))]) * 3.6
        u_min = float(result["u"][before].min()) * 3.6
        if u_min < MIN_SPEED_FRACTION * u_entry:
            out.append({"reason": "speed_below_minimum", "why": (
                f"speed fell to {u_min:.1f} km/h before the course end, below "
                f"{MIN_SPEED_FRACTION:.0%} of the entry speed {u_entry:.1f} km/h"),
                "min_speed_kph": u_min})
    return out


def _runs(car, crs, speeds_kph, control, tire, drv):
    """One batch of runs of driver ``drv`` at ``speeds_kph``: (rows, results)."""
    ctrl = [drv] + ([] if control in (None, "none") else
                    (list(control) if isinstance(control, (list, tuple)) else [control]))
    duration = (APPROACH + crs.length + RUN_OUT) / (min(speeds_kph) / 3.6)
    man = M.straight(speed_kph=min(speeds_kph), duration=duration)
    res = simulate(car, man, control=ctrl, tire=tire, dt=DT,
                   initial=[{"speed": v / 3.6} for v in speeds_kph])
    rows = []
    for v, r in zip(speeds_kph, res, strict=True):
        strikes = crs.strikes(r, car)
        entry = int(np.searchsorted(r["x"], APPROACH))
        why = failure_reasons(r, strikes, crs)
        rows.append({"speed_kph": float(v), "pass": not why,
                     "reason": why[0]["reason"] if why else None,
                     "why": "; ".join(w["why"] for w in why) if why else "passed",
                     "reasons": why,
                     "entry_speed_kph": float(r["u"][min(entry, r.time.size - 1)] * 3.6),
                     "cone_strikes": strikes, "events": [str(e) for e in r.events],
                     "max_abs_ay_mps2": float(np.abs(r["ay"]).max()),
                     "max_abs_swa_deg": float(np.degrees(np.abs(r["steer"]).max())
                                              * car.steering_ratio)})
    return rows, res


def _search_batch(car, crs, speeds, part, how):
    """Runs at ``speeds`` (km/h) with ``how`` = (control, tire, driver): [(row, result,
    driver)], one batch per driver (:func:`_drivers`)."""
    control, tire, driver = how
    out = []
    for drv, vs in _drivers(driver, crs, car, part, tire, speeds):
        rows, res = _runs(car, crs, vs, control, tire, drv)
        out += [(row, r, drv) for row, r in zip(rows, res, strict=True)]
    return out


def _bracket(done) -> tuple[float | None, list[float]]:
    """(the first failure above a pass, the passes below it) of the runs so far."""
    by = sorted(done, key=lambda t: t[0]["speed_kph"])
    first_fail = next((r["speed_kph"] for r, _, _ in by if not r["pass"]
                       and any(p["pass"] for p, _, _ in by if p["speed_kph"] < r["speed_kph"])),
                      None)
    passes = [r["speed_kph"] for r, _, _ in by if r["pass"]
              and (first_fail is None or r["speed_kph"] < first_fail)]
    return first_fail, passes


def highest_speed(car: Vehicle, part: int, *, control=None, tire: str = "combined",
                  speeds_kph=(20.0, 130.0), resolution_kph: float = 0.5, driver="corridor",
                  course_kw=None):
    """The highest entry speed (km/h) passed (no :func:`failure_reasons`): the 10 km/h grid
    over ``speeds_kph`` run upward :data:`GRID_CHUNK` speeds at a time until a speed fails
    above a pass, then k-section (8 speeds per round) between the last pass below the first
    failure and that failure, to ``resolution_kph``. Returns (speed or None when no speed
    passed below a failure, every run as (row, result, driver) in speed order, the course)."""
    lo, hi = (Bound(10, 250, "km/h").check(f"speeds_kph[{i}]", v, "iso3888")
              for i, v in enumerate(speeds_kph))
    if not lo < hi:
        raise InputError(f"iso3888: speeds_kph = {speeds_kph!r} must be increasing")
    resolution_kph = Bound(0.01, 10, "km/h").check("resolution_kph", resolution_kph, "iso3888")
    crs = course(part, car.width, **(course_kw or {}))
    how = (control, tire, driver)
    grid = [float(v) for v in np.arange(lo, hi + 1e-9, 10.0)]
    done = []
    for k in range(0, len(grid), GRID_CHUNK):
        done += _search_batch(car, crs, grid[k:k + GRID_CHUNK], part, how)
        if _bracket(done)[0] is not None:
            break
    step = 10.0
    while True:
        first_fail, passes = _bracket(done)
        if not passes or first_fail is None or step <= resolution_kph:
            break
        best = max(passes)
        step = (first_fail - best) / 9.0
        done += _search_batch(car, crs, list(best + step * np.arange(1, 9)), part, how)
    best = max(passes) if passes else None
    return best, sorted(done, key=lambda t: t[0]["speed_kph"]), crs


def iso3888(car: Vehicle, *, part: int = 2, control=None, tire: str = "combined",
            speeds_kph=(20.0, 130.0), resolution_kph: float = 0.5, driver="corridor",
            offset_definition: str = "same-side") -> Verdict:
    """ISO 3888-``part`` on ``car`` with ``control``: the highest entry speed passed (the
    standard's result), the point-mass bound beside it (:meth:`Course.bound`) and every run
    with its pass flag, the reason it failed and its cone strikes. ``pass`` is True when some
    speed in the range passed. ``driver``: a name of :data:`DRIVERS` ("corridor", the default,
    or "centreline"), a driver object, or a function (planned path, part) -> driver (called
    with the path of each speed bin, :meth:`Course.planned_path`)."""
    if not isinstance(car, Vehicle):
        raise InputError(f"iso3888(): car must be a fullcar Vehicle, got {type(car).__name__}")
    kw = {"offset_definition": offset_definition} if part == 1 else {}
    best, done, crs = highest_speed(car, part, control=control, tire=tire,
                                    speeds_kph=speeds_kph, resolution_kph=resolution_kph,
                                    driver=driver, course_kw=kw)
    rows = [row for row, _, _ in done]
    records = [RunRecord(f"iso3888_{part}_{row['speed_kph']:.2f}kph", r,
                         np.degrees(r["steer"]) * car.steering_ratio, row)
               for row, r, _ in done]
    shown = next((t for t in done if t[0]["speed_kph"] == best), done[0])
    drv = shown[2]
    lanes = [{"section": s.name, "x0_m": s.x0, "x1_m": s.x1, "y_right_m": s.y_right,
              "y_left_m": s.y_left} for s in crs.sections]
    bound = crs.bound(car)
    data = {"procedure": f"iso3888-{part}", "pass": best is not None,
            "highest_speed_kph": best, "point_mass_bound_kph": bound.speed_kph,
            "fraction_of_bound": None if best is None else best / bound.speed_kph,
            "course": crs.name, "lanes": lanes, "approach_m": APPROACH,
            "driver_path_m": _path_points(drv, APPROACH),
            "runs": [{k: x[k] for k in ("speed_kph", "entry_speed_kph", "pass", "reason",
                                        "why", "events", "max_abs_ay_mps2",
                                        "max_abs_swa_deg")}
                     | {"cone_strikes": len(x["cone_strikes"]),
                        "first_strike": x["cone_strikes"][0] if x["cone_strikes"] else None}
                     for x in rows],
            "choices": {"tire": tire, "control": describe_control(control),
                        "driver": drv.describe() + f": preview {getattr(drv, 'preview', '-')} "
                        f"s, lag {drv.lag:g} s", "course": crs.definition,
                        "vehicle_width_m": car.width,
                        "body_corners_m": car.body_corners.tolist(),
                        "speed": "held by the driver's PI to the entry; "
                        + ("coasting from the entry (Annex A)" if part == 2 else
                           "held through the course"),
                        "search": f"10 km/h grid over {speeds_kph} upward until a failure "
                        f"above a pass, then 8 speeds per round to {resolution_kph:g} km/h; the "
                        "highest pass below the first failure",
                        "driver_path": ("planned per " f"{SPEED_BIN_KPH:g} km/h bin of entry "
                                        "speed (the path drawn: the highest pass's)"
                                        if driver == "corridor" or callable(driver)
                                        else "one for every speed"),
                        "strike": "a body corner (roll and pitch neglected) outside a gated "
                        "section's lines within its x-range",
                        "failure": "a validity event, a spin (sideslip > "
                        f"{SPIN_DEG:g} deg in the course), a cone strike, not reaching the "
                        f"course end, or the speed below {MIN_SPEED_FRACTION:.0%} of the entry "
                        "speed before it",
                        "bound": "a point mass (|a| <= mu g, no force along the path: "
                        "coasting, drag neglected) carrying the body's corners on the path of "
                        f"least peak curvature through the corridor: R = "
                        f"{bound.path.least_radius:.1f} m, mu = {bound.mu:g}, sqrt(mu g R)"}}
    headline = ("no speed passed" if best is None else
                f"highest entry speed passed {best:.1f} km/h, "
                f"{100 * best / bound.speed_kph:.0f} % of the point-mass bound "
                f"{bound.speed_kph:.1f} km/h")
    return Verdict(f"iso3888-{part}", data, records, headline=headline)
