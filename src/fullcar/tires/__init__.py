"""Tire models: linear (eqs. 26-27, with or without the load scaling), Pacejka '89 (eqs. 35-42),
combined slip (eqs. 43-46), Magic Formula 6.1 / 5.2 from .tir property files."""

import dataclasses
from pathlib import Path

from ..errors import InputError
from ..errors import InputTypeError
from .kernels import TIRE_COMBINED
from .kernels import TIRE_LINEAR
from .kernels import TIRE_LINEAR_FIXED
from .kernels import TIRE_MF
from .kernels import TIRE_PACEJKA
from .magic import MagicFormula
from .magic import shipped_tires
from .models import LinearTire
from .models import Pacejka89
from .models import load_pacejka_coefficients

TIRE_MODELS = {"linear": TIRE_LINEAR, "linear-fixed": TIRE_LINEAR_FIXED,
               "pacejka": TIRE_PACEJKA, "combined": TIRE_COMBINED}
"""Tire model names accepted by :func:`fullcar.simulate` and their kernel codes: ``linear`` is
the thesis's eqs. (26)-(27), stiffness scaled by F_z / F_z,static; ``linear-fixed`` keeps the
stiffness at its static value whatever the load (zero force in the air), as most linear
reference models do."""

TIRE_DOCS = {
    "linear": "linear, stiffness scaled by Fz / Fz,static (eqs. 26-27)",
    "linear-fixed": "linear, stiffness independent of the load",
    "pacejka": "Pacejka '89, pure slip in each direction (eqs. 35-42)",
    "combined": "Pacejka '89 with combined slip (eqs. 43-46)",
}


def resolve_tire(tire) -> tuple[str, int, Pacejka89 | MagicFormula]:
    """(name, kernel code, tire object) for what ``simulate(..., tire=)`` accepts: a name of
    :data:`TIRE_MODELS` (the shipped coefficients), a :class:`Pacejka89` object (its
    coefficients, friction scale and slip model), a :class:`MagicFormula` object, or a .tir
    file (a path, or the stem of a shipped one, ``mf:NAME``). The linear tire takes its
    stiffnesses from the vehicle (``cornering_stiffness_*``, ``longitudinal_stiffness_*``), so it
    is named."""
    if isinstance(tire, Path) or (isinstance(tire, str) and (
            tire.lower().endswith(".tir") or tire.startswith("mf:"))):
        tire = MagicFormula.from_tir(str(tire).removeprefix("mf:"))
    if isinstance(tire, MagicFormula):
        return tire.name, TIRE_MF, tire
    if isinstance(tire, str):
        if tire not in TIRE_MODELS:
            raise InputError(f"unknown tire '{tire}'; valid: {', '.join(TIRE_MODELS)}, a .tir "
                             "file, mf:NAME (shipped: " + ", ".join(shipped_tires())
                             + "), a Pacejka89 or MagicFormula object")
        return tire, TIRE_MODELS[tire], Pacejka89(combined=tire == "combined")
    if isinstance(tire, Pacejka89):
        return tire.name, tire.kernel_code, tire
    if isinstance(tire, LinearTire):
        raise InputTypeError("tire: a LinearTire object is for standalone use; in a simulation the "
                        "linear tire takes the vehicle's stiffness fields: pass tire='linear'")
    raise InputTypeError(f"tire must be a name ({', '.join(TIRE_MODELS)}) or a Pacejka89 object, "
                    f"got {type(tire).__name__}")


LINEAR_FIELDS = ("cornering_stiffness_front", "cornering_stiffness_rear",
                 "longitudinal_stiffness_front", "longitudinal_stiffness_rear")
"""The vehicle's optional linear-tire fields that :func:`linearized` derives."""


def linearized(vehicle, tire=None):
    """The vehicle with each absent linear-tire stiffness field derived from a tire: the slope
    at zero slip (dF_y/dalpha, N/rad; dF_x/dkappa, N) at the axle's static load per tire
    (``vehicle.static_wheel_loads``, eq. 15). ``tire``: what :func:`resolve_tire` accepts or its
    (name, code, model) result; None or a linear tire means the vehicle's own tire (its
    ``tire_file``, else the default Pacejka '89), since a linear tire has no slope of its own.
    Fields that are given are kept, and a vehicle with all four given is returned as is."""
    missing = [n for n in LINEAR_FIELDS if getattr(vehicle, n) is None]
    if not missing:
        return vehicle
    if isinstance(tire, tuple):
        code, model = tire[1], tire[2]
    elif tire is not None:
        _, code, model = resolve_tire(tire)
    if tire is None or code in (TIRE_LINEAR, TIRE_LINEAR_FIXED):
        model = (MagicFormula.from_tir(vehicle.tire_file) if vehicle.tire_file
                 else Pacejka89())
    fz = vehicle.static_wheel_loads
    fzf, fzr = 0.5 * (fz[0] + fz[1]), 0.5 * (fz[2] + fz[3])
    slope = {"cornering_stiffness_front": lambda: model.cornering_stiffness(fzf),
             "cornering_stiffness_rear": lambda: model.cornering_stiffness(fzr),
             "longitudinal_stiffness_front": lambda: model.slip_stiffness(fzf),
             "longitudinal_stiffness_rear": lambda: model.slip_stiffness(fzr)}
    return dataclasses.replace(vehicle, **{n: float(slope[n]()) for n in missing})


__all__ = ["LINEAR_FIELDS", "TIRE_DOCS", "TIRE_MF", "TIRE_MODELS", "LinearTire", "MagicFormula",
           "Pacejka89", "linearized", "load_pacejka_coefficients", "resolve_tire",
           "shipped_tires"]


