"""The ISO 3888 drivers (docs/procedures.md, "ISO 3888"): the corridor driver on the path
planned for the body (:meth:`.iso3888.Course.planned_path`) and the earlier centre-line driver,
by name in :data:`DRIVERS`, and the planned path's heading envelope from the driver's model.
"""

from __future__ import annotations

import math

from ..control import Path
from ..control import PreviewDriver
from ..control import SpeedControl
from ..errors import Bound
from ..params import Vehicle
from ..tires import resolve_tire

APPROACH = 30.0
"""m of straight path before the entry of section 1 (the car starts there at the test speed)."""
ENVELOPE_LOW = 0.7
"""The planned path's heading envelope spans the driver model's neutral points
(:meth:`.PreviewDriver.neutral_point`) from this fraction of the speed bin's lowest speed to
its highest: on part 2 about the speed the car coasts down to by the course's end (tire drag
and the ESC's braking); part 1 holds the speed and takes the same envelope (its sensitivity:
docs/procedures.md)."""
SPEED_BIN_KPH = 5.0
"""km/h: the driver's path is planned once per bin of entry speeds this wide, for every speed
in it."""
PREVIEW_S = {1: 0.2, 2: 0.6}
"""s, per part: the corridor driver's preview (part 2's tight course needs a window that
plans the steering reversal; on part 1's long arcs a short one tracks closer;
docs/procedures.md, "driver sensitivity")."""


def corridor_driver(path: Path, part: int) -> PreviewDriver:
    """The procedure's driver (``driver="corridor"``) on the planned path
    (:meth:`.iso3888.Course.planned_path`): optimal preview over :data:`PREVIEW_S` (10
    points, no lag) with a steer ramp over the window, a single-track model whose axle forces
    saturate at the tire's peak, the neutral point steered and no front slip beyond the tire's
    peak (docs/drivers.md), within a steering robot's limits (720 deg, 1,000 deg/s at the
    steering wheel); the speed held at the start's, released at the entry of section 1 for
    part 2 (coasting), held throughout for part 1."""
    release = APPROACH if part == 2 else None
    return PreviewDriver(path=path, preview=PREVIEW_S[part], points=10, lag=0.0,
                         max_swa_deg=720.0, max_swa_rate_deg_s=1000.0, steer_profile="ramp",
                         model="saturating", reference_point="neutral",
                         front_slip_limit="peak",
                         speed=SpeedControl(release_station=release))


def centreline_driver(path: Path, part: int) -> PreviewDriver:
    """The earlier driver (``driver="centreline"``, fullcar 0.2): MacAdam optimal preview over
    0.6 s on the course's centre line (:meth:`.iso3888.Course.path`), no steering limits beyond the
    defaults; it cuts the corners (docs/procedures.md)."""
    release = APPROACH if part == 2 else None
    return PreviewDriver(path=path, preview=0.6, points=10, lag=0.0,
                         speed=SpeedControl(release_station=release))


DRIVERS = {"corridor": corridor_driver, "centreline": centreline_driver}
"""The procedure's drivers by name."""


def heading_envelope(car: Vehicle, speed_kph: float, tire="combined") -> tuple[float, float]:
    """The planned path's heading points (m ahead of the c.g.) for entry speeds in the bin of
    ``speed_kph``: the corridor driver model's neutral points at :data:`ENVELOPE_LOW` of the
    bin's lowest speed and at its highest (the body points along the path's heading there)."""
    speed_kph = Bound(1, 250, "km/h").check("speed_kph", speed_kph, "iso3888 planned path")
    lo = math.floor(speed_kph / SPEED_BIN_KPH) * SPEED_BIN_KPH
    model = corridor_driver(Path([0.0, 1.0], [0.0, 0.0]), 2)
    t = resolve_tire(tire)
    return (model.neutral_point(car, ENVELOPE_LOW * max(lo, 1.0) / 3.6, t),
            model.neutral_point(car, (lo + SPEED_BIN_KPH) / 3.6, t))
