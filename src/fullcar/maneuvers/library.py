"""The named thesis maneuvers (section 4). The thesis only draws its steering inputs; each choice
here matches the description (speed, amplitude, shape) and is recorded in docs/maneuvers.md."""

from __future__ import annotations

from dataclasses import replace

from ..errors import choice
from .core import Maneuver
from .core import s_turn
from .core import steady_curve
from .core import step_steer


def _tire_small() -> Maneuver:
    m = step_steer(speed_kph=20.0, steer_deg=0.3, t_start=0.5, duration=5.0, rise_time=0.5)
    return replace(m, name="tire-small", vehicle="neutral",
                   description="Figs. 11-13: 0.3 deg steer at 20 km/h, neutral set")


def _tire_large() -> Maneuver:
    m = step_steer(speed_kph=80.0, steer_deg=4.0, t_start=0.5, duration=5.0, rise_time=0.5)
    return replace(m, name="tire-large", vehicle="neutral",
                   description="Figs. 14-16: 4 deg steer at 80 km/h, neutral set")


def _s_turn() -> Maneuver:
    m = s_turn(speed_kph=50.0, amplitude_deg=5.0, period=4.0, t_start=0.5, duration=8.0)
    return replace(m, vehicle="oversteer",
                   description="Fig. 17: S-turn at 50 km/h, 5 deg, one 4 s period, "
                               "'over-steering' set")


def _steady_curve() -> Maneuver:
    m = steady_curve(speed_kph=80.0, steer_deg=2.0, t_start=0.5, ramp_time=1.0, duration=6.0)
    return replace(m, vehicle="neutral",
                   description="Fig. 26: steady 2 deg curve at 80 km/h, neutral set")


def _integrated() -> Maneuver:
    m = steady_curve(speed_kph=80.0, steer_deg=3.0, t_start=0.5, ramp_time=1.0, duration=6.0)
    return replace(m, name="integrated", vehicle="oversteer",
                   description="Fig. 37: 3 deg curve at 80 km/h, 'over-steering' set")


_LIBRARY = {
    "tire-small": _tire_small,
    "tire-large": _tire_large,
    "s-turn": _s_turn,
    "steady-curve": _steady_curve,
    "integrated": _integrated,
}

NAMES = tuple(_LIBRARY)


def get(name: str) -> Maneuver:
    """A named thesis maneuver: ``tire-small``, ``tire-large``, ``s-turn``, ``steady-curve``,
    ``integrated``. Its ``.vehicle`` names the preset the thesis uses."""
    return _LIBRARY[choice("maneuver", name, NAMES)]()
