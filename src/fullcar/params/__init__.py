"""Vehicle parameters: frozen dataclasses with unit/doc/bounds metadata and TOML presets."""

from .fields import ParameterError, describe, param
from .vehicle import (
    CORNERS,
    GRAVITY,
    PRESETS,
    THESIS_WHEEL_NUMBER,
    Vehicle,
    load_vehicle,
    vehicle,
    vehicle_from_dict,
)

__all__ = [
    "CORNERS",
    "GRAVITY",
    "PRESETS",
    "THESIS_WHEEL_NUMBER",
    "ParameterError",
    "Vehicle",
    "describe",
    "load_vehicle",
    "param",
    "vehicle",
    "vehicle_from_dict",
]
