"""Analysis: metrics, stability maps and test procedures."""

from . import comfort
from .comfort import seat_comfort
from .metrics import integrate
from .metrics import lr_difference
from .metrics import rms
from .metrics import value_at
from .stability import StabilityCriterion
from .stability import StabilityMap
from .stability import classify
from .stability import classify_metrics
from .stability import stability_map

__all__ = ["StabilityCriterion", "StabilityMap", "classify", "classify_metrics", "comfort",
           "integrate", "lr_difference", "rms", "seat_comfort", "stability_map", "value_at"]
