"""Vehicle parameters: frozen dataclasses with unit/doc/bounds metadata and TOML presets."""

from ..layouts.core import CORNERS
from .fields import ParameterError
from .fields import describe
from .fields import param
from .vehicles import GRAVITY
from .vehicles import PRESETS
from .vehicles import THESIS_WHEEL_NUMBER
from .vehicles import Vehicle
from .vehicles import load_vehicle
from .vehicles import vehicle
from .vehicles import vehicle_from_dict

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
