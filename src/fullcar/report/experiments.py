"""The experiments of thesis section 4, each producing figures, time-history CSVs, metrics, the
configuration it ran, robustness tables and a plain verdict against the thesis's claim
(:mod:`fullcar.report.configs`). ``quick=True`` shortens them for the test suite."""

from __future__ import annotations

from .common import Outcome
from .exp_amc import exp_amc
from .exp_basic import exp_presets
from .exp_basic import exp_tires
from .exp_comfort import exp_comfort
from .exp_comfort import exp_ride
from .exp_esc import exp_esc
from .exp_esc import exp_integrated
from .exp_stability import exp_stability

EXPERIMENTS = {
    "presets": exp_presets,
    "tires": exp_tires,
    "esc": exp_esc,
    "amc": exp_amc,
    "integrated": exp_integrated,
    "stability": exp_stability,
    "comfort": exp_comfort,
    "ride": exp_ride,
}
"""Experiment names in run order."""

__all__ = ["EXPERIMENTS", "Outcome"]
