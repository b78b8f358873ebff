"""Sliding-mode electronic stability control (thesis section 3.1)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..layouts import control as LC
from ..params.fields import param
from ..params.fields import validate_dataclass
from ..units import STANDARD_GRAVITY
from .esc_kernels import ESC_CONSTANT
from .esc_kernels import ESC_TV
from .esc_kernels import ESC_VARIABLE
from .esc_kernels import esc_reference

VARIANTS = {"variable": ESC_VARIABLE, "constant": ESC_CONSTANT, "tv": ESC_TV}
"""ESC variants: the variable-speed law (eqs. 51-64), the constant-speed law (eqs. 65-67) and
torque vectoring (section 3.1.3, built on the variable-speed law)."""


@dataclass(frozen=True, kw_only=True)
class ESCGains:
    """Tunable ESC settings with units and bounds (defaults: docs/control.md)."""

    rho_yaw: float = param(1.0, unit="-", doc="weight of the yaw-rate error in s (eq. 47)", lo=0)
    rho_s: float = param(0.5, unit="1/s", doc="weight of the sideslip in s (eq. 47)", lo=0)
    k_esc: float = param(10.0, unit="1/s", doc="reaching-law gain K_ESC (eq. 50)", lo=0,
                         lo_open=True, hi=1e4)
    split: float = param(0.5, unit="-", doc="torque-vectoring ratio: share of T sent to the "
                         "opposite rear wheel as drive (section 3.1.3)", lo=0, hi=1)
    max_brake_torque: float = param(3000.0, unit="N m", doc="brake torque limit per wheel",
                                    lo=0, lo_open=True)
    max_drive_torque: float = param(1500.0, unit="N m", doc="drive torque limit per wheel "
                                    "(torque vectoring)", lo=0)
    fade_speed: float = param(5.0, unit="m/s", doc="full authority above this speed", lo=0,
                              lo_open=True)
    off_speed: float = param(2.0, unit="m/s", doc="zero torque below this speed", lo=0)
    friction_limit: float = param(0.0, unit="-", doc="1 limits the reference to |r_d| <= mu g/u",
                                  lo=0, hi=1)

    def __post_init__(self) -> None:
        validate_dataclass(self, "ESC")
        if self.rho_yaw == 0 and self.rho_s == 0:
            raise ValueError("ESC: rho_yaw and rho_s cannot both be 0")
        if self.off_speed >= self.fade_speed:
            raise ValueError(f"ESC: off_speed = {self.off_speed:g} m/s must be below fade_speed "
                             f"= {self.fade_speed:g} m/s")


class ESC:
    """Sliding-mode ESC for ``vehicle``, ``variant`` in {"variable", "constant", "tv"}, with
    gains as keyword arguments (see :class:`ESCGains`; out-of-range values raise ValueError).

    Designed on the 7-DOF horizontal model of the whole vehicle about its composite c.g. (sprung
    plus unsprung masses): m_T, the yaw inertia about that point, the axle distances c and d
    measured from it, and C_alpha per tire (the vehicle's front cornering stiffness) in eq. (48).
    The thesis uses the sprung c.g. distances with m_T; for a car whose wheels do not sit
    symmetrically about the sprung c.g. that mixes two reference points, and the surface then
    settles at an offset instead of zero (docs/control.md).
    """

    def __init__(self, vehicle, variant: str = "variable", **gains):
        if variant not in VARIANTS:
            raise ValueError(f"unknown ESC variant '{variant}'; valid: {', '.join(VARIANTS)}")
        unknown = set(gains) - {f.name for f in dataclasses.fields(ESCGains)}
        if unknown:
            raise ValueError(f"unknown ESC gains {sorted(unknown)}; valid: "
                             f"{', '.join(f.name for f in dataclasses.fields(ESCGains))}")
        gains.setdefault("max_brake_torque", vehicle.max_brake_torque)
        gains.setdefault("max_drive_torque", vehicle.max_drive_torque)
        self.vehicle = vehicle
        self.variant = variant
        self.gains = ESCGains(**gains)

    @property
    def name(self) -> str:
        return {"variable": "esc", "constant": "esc-cv", "tv": "esc-tv"}[self.variant]

    def params(self) -> np.ndarray:
        """The packed parameter block (layout ``CE_*``), shape (N_CE,)."""
        v, g = self.vehicle, self.gains
        xg = v.composite_cg_x
        values = {
            "variant": VARIANTS[self.variant], "rho_yaw": g.rho_yaw, "rho_s": g.rho_s,
            "k": g.k_esc, "split": g.split, "max_brake": g.max_brake_torque,
            "max_drive": g.max_drive_torque, "v_fade": g.fade_speed, "v_off": g.off_speed,
            "mu_limit": g.friction_limit, "calpha": v.cornering_stiffness_front,
            "mt": v.total_mass,
            # parallel-axis shift of the total yaw inertia to the composite c.g.
            "jz": v.yaw_inertia_total - v.total_mass * xg**2,
            "a": v.half_track_right, "b": v.half_track_left,
            "c": v.cg_to_front_axle - xg, "d": v.cg_to_rear_axle + xg,
            "jw": v.wheel_inertia, "r0": v.tire_radius, "mu": v.friction, "g": STANDARD_GRAVITY,
            "xt0": v.static_tire_deflection, "xg": xg,
        }
        return LC.ESC_PARAMS.pack(values)

    def __repr__(self) -> str:
        return f"ESC(variant={self.variant!r}, {self.gains})"


def reference_yaw_rate(vehicle, res) -> np.ndarray:
    """Eq. (48) evaluated along a result (rad/s, shape (n,)): the ESC's desired yaw rate for the
    speed and steer of any run, passive ones included."""
    cp = ESC(vehicle).params()
    u = np.maximum(res["u"], 0.5)
    return np.array([esc_reference(float(ui), float(di), cp)
                     for ui, di in zip(u, res["steer"], strict=True)])
