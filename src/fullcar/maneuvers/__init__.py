"""Maneuvers: time tables of steer, wheel torque, road height and friction, plus initial
conditions. Factories take edge units in their names (``speed_kph``, ``steer_deg``)."""

from .core import (
    CSV_COLUMNS,
    Maneuver,
    ManeuverError,
    from_csv,
    from_table,
    lane_change,
    ramp_steer,
    road_bump,
    s_turn,
    sine_steer,
    split_friction,
    steady_curve,
    step_steer,
    straight,
)
from .library import NAMES, get

__all__ = [
    "CSV_COLUMNS",
    "NAMES",
    "Maneuver",
    "ManeuverError",
    "from_csv",
    "from_table",
    "get",
    "lane_change",
    "ramp_steer",
    "road_bump",
    "s_turn",
    "sine_steer",
    "split_friction",
    "steady_curve",
    "step_steer",
    "straight",
]
