"""Tire models: linear (eqs. 26-27), Pacejka '89 (eqs. 35-42), combined slip (eqs. 43-46)."""

from .kernels import TIRE_COMBINED
from .kernels import TIRE_LINEAR
from .kernels import TIRE_PACEJKA
from .models import LinearTire
from .models import Pacejka89
from .models import load_pacejka_coefficients

TIRE_MODELS = {"linear": TIRE_LINEAR, "pacejka": TIRE_PACEJKA, "combined": TIRE_COMBINED}
"""Tire model names accepted by :func:`fullcar.simulate` and their kernel codes."""


def resolve_tire(tire) -> tuple[str, int, Pacejka89]:
    """(name, kernel code, Pacejka89 object) for what ``simulate(..., tire=)`` accepts: a name
    of :data:`TIRE_MODELS` (the shipped coefficients) or a :class:`Pacejka89` object (its
    coefficients, friction scale and slip model). The linear tire takes its stiffnesses from the
    vehicle (``cornering_stiffness_*``, ``longitudinal_stiffness_*``), so it is named."""
    if isinstance(tire, str):
        if tire not in TIRE_MODELS:
            raise ValueError(f"unknown tire '{tire}'; valid: {', '.join(TIRE_MODELS)} or a "
                             "Pacejka89 object")
        return tire, TIRE_MODELS[tire], Pacejka89(combined=tire == "combined")
    if isinstance(tire, Pacejka89):
        return tire.name, tire.kernel_code, tire
    if isinstance(tire, LinearTire):
        raise TypeError("tire: a LinearTire object is for standalone use; in a simulation the "
                        "linear tire takes the vehicle's stiffness fields: pass tire='linear'")
    raise TypeError(f"tire must be a name ({', '.join(TIRE_MODELS)}) or a Pacejka89 object, "
                    f"got {type(tire).__name__}")


__all__ = ["TIRE_MODELS", "LinearTire", "Pacejka89", "load_pacejka_coefficients",
           "resolve_tire"]
