"""Analysis: metrics, stability maps, ride comfort and parameter sweeps."""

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
from .sweep import grid_samples
from .sweep import monte_carlo
from .sweep import sweep

__all__ = ["StabilityCriterion", "StabilityMap", "classify", "classify_metrics", "comfort",
           "grid_samples", "integrate", "lr_difference", "monte_carlo", "rms", "seat_comfort",
           "stability_map", "sweep", "value_at"]
