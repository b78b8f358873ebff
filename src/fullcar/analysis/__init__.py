"""Analysis: metrics, stability maps and test procedures."""

from .metrics import integrate, lr_difference, rms, value_at
from .stability import StabilityCriterion, StabilityMap, classify, classify_metrics, stability_map

__all__ = ["StabilityCriterion", "StabilityMap", "classify", "classify_metrics", "integrate",
           "lr_difference", "rms", "stability_map", "value_at"]
