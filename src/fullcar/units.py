"""Physical constants and the conversions between SI and the edge units of argument names.

Inside fullcar every quantity is SI (m, s, kg, N, rad). Non-SI units appear only at the edges, in
argument and column names with a suffix (``speed_kph``, ``steer_deg``); these functions are the
one place where they are converted.
"""

from __future__ import annotations

import math

STANDARD_GRAVITY = 9.81
"""Gravitational acceleration used by the presets, m/s^2 (the thesis's value)."""

MPS_PER_KPH = 1.0 / 3.6
"""Metres per second in one kilometre per hour."""
KPH_PER_MPS = 3.6
"""Kilometres per hour in one metre per second (code that divides by it keeps the rounding of
``x / 3.6``, which differs from ``x * MPS_PER_KPH`` in the last bit)."""


def kph_to_mps(speed_kph):
    """Speed in km/h -> m/s (scalars or arrays)."""
    return speed_kph * MPS_PER_KPH


def mps_to_kph(speed_mps):
    """Speed in m/s -> km/h (scalars or arrays)."""
    return speed_mps * 3.6


RAD_PER_DEG = math.pi / 180.0
"""Radians in one degree."""
