"""Controllers: sliding-mode ESC (section 3.1) and LQ attitude motion control (section 3.2)."""

from __future__ import annotations

import numpy as np

from .kernels import CTRL_NONE, N_CPARAM

CONTROLLERS = {"none": "no controller (passive vehicle)"}
"""Controller names accepted by :func:`fullcar.simulate` with a one-line description."""


def resolve_control(control, vehicles, *, model: str, dt: float):
    """Controller code, parameter array (nb, N_CPARAM) and a metadata string for ``control``."""
    nb = len(vehicles)
    if control is None or control == "none":
        return CTRL_NONE, np.zeros((nb, N_CPARAM)), "none"
    if isinstance(control, str):
        raise ValueError(f"unknown control '{control}'; valid: {', '.join(CONTROLLERS)}")
    raise TypeError(f"control must be a name or a fullcar controller, got {type(control).__name__}")


__all__ = ["CONTROLLERS", "resolve_control"]
