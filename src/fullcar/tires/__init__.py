"""Tire models: linear (eqs. 26-27), Pacejka '89 (eqs. 35-42), combined slip (eqs. 43-46)."""

from .kernels import TIRE_COMBINED, TIRE_LINEAR, TIRE_PACEJKA
from .models import LinearTire, Pacejka89, load_pacejka_coefficients

TIRE_MODELS = {"linear": TIRE_LINEAR, "pacejka": TIRE_PACEJKA, "combined": TIRE_COMBINED}
"""Tire model names accepted by :func:`fullcar.simulate` and their kernel codes."""

__all__ = ["TIRE_MODELS", "LinearTire", "Pacejka89", "load_pacejka_coefficients"]
