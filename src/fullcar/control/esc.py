"""Sliding-mode electronic stability control (thesis section 3.1)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..params.fields import param, validate_dataclass
from ..params.vehicle import GRAVITY
from . import kernels as K

VARIANTS = {"variable": K.ESC_VARIABLE, "constant": K.ESC_CONSTANT, "tv": K.ESC_TV}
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
        cp = np.zeros(K.N_CE)
        cp[K.CE_VARIANT] = VARIANTS[self.variant]
        cp[K.CE_RHO_YAW], cp[K.CE_RHO_S], cp[K.CE_K] = g.rho_yaw, g.rho_s, g.k_esc
        cp[K.CE_SPLIT] = g.split
        cp[K.CE_MAX_BRAKE], cp[K.CE_MAX_DRIVE] = g.max_brake_torque, g.max_drive_torque
        cp[K.CE_V_FADE], cp[K.CE_V_OFF] = g.fade_speed, g.off_speed
        cp[K.CE_MU_LIMIT] = g.friction_limit
        cp[K.CE_CALPHA] = v.cornering_stiffness_front
        cp[K.CE_MT] = v.total_mass
        mus, xi, yi = v.unsprung_masses, v.corner_x, v.corner_y
        xg = v.composite_cg_x
        jzt = v.yaw_inertia + float((mus * (xi**2 + yi**2)).sum())
        cp[K.CE_JZ] = jzt - v.total_mass * xg**2  # parallel-axis shift to the composite c.g.
        cp[K.CE_A], cp[K.CE_B] = v.half_track_right, v.half_track_left
        cp[K.CE_C], cp[K.CE_D] = v.cg_to_front_axle - xg, v.cg_to_rear_axle + xg
        cp[K.CE_XG] = xg
        cp[K.CE_JW], cp[K.CE_R0] = v.wheel_inertia, v.tire_radius
        cp[K.CE_MU], cp[K.CE_G] = v.friction, GRAVITY
        cp[K.CE_XT0 : K.CE_XT0 + 4] = v.static_tire_deflection
        return cp

    def __repr__(self) -> str:
        return f"ESC(variant={self.variant!r}, {self.gains})"


def reference_yaw_rate(vehicle, res) -> np.ndarray:
    """Eq. (48) evaluated along a result (rad/s, shape (n,)): the ESC's desired yaw rate for the
    speed and steer of any run, passive ones included."""
    cp = ESC(vehicle).params()
    u = np.maximum(res["u"], 0.5)
    return np.array([K.esc_reference(float(ui), float(di), cp)
                     for ui, di in zip(u, res["steer"], strict=True)])
