"""Maneuvers: time tables of steer, wheel torque, road height and friction, plus initial
conditions. Factories take edge units in their names (``speed_kph``, ``steer_deg``)."""

from .core import Maneuver
from .core import ManeuverError
from .core import lane_change
from .core import ramp_steer
from .core import road_bump
from .core import s_turn
from .core import sine_steer
from .core import split_friction
from .core import steady_curve
from .core import step_steer
from .core import straight
from .library import NAMES
from .library import get
from .roads import iso8608_profile
from .roads import pothole
from .roads import rough_road
from .tables import CSV_COLUMNS
from .tables import from_csv
from .tables import from_table

__all__ = [
    "CSV_COLUMNS",
    "NAMES",
    "Maneuver",
    "ManeuverError",
    "from_csv",
    "from_table",
    "get",
    "iso8608_profile",
    "lane_change",
    "pothole",
    "ramp_steer",
    "road_bump",
    "rough_road",
    "s_turn",
    "sine_steer",
    "split_friction",
    "steady_curve",
    "step_steer",
    "straight",
]
