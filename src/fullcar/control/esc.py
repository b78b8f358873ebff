"""Sliding-mode electronic stability control (thesis section 3.1)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..layouts import control as LC
from ..layouts.core import CORNERS
from ..layouts.plant import FL
from ..layouts.plant import FR
from ..layouts.plant import RL
from ..layouts.plant import RR
from ..params.fields import param
from ..params.fields import validate_dataclass
from ..tires import linearized
from .builtin import TORQUES
from .builtin import BuiltinController
from .builtin import PackContext
from .esc_kernels import ESC_CONSTANT
from .esc_kernels import ESC_PRODUCTION
from .esc_kernels import ESC_TV
from .esc_kernels import ESC_VARIABLE
from .esc_kernels import esc_reference
from .step import CTRL_ESC

VARIANTS = {"production": ESC_PRODUCTION, "variable": ESC_VARIABLE, "constant": ESC_CONSTANT,
            "tv": ESC_TV}
"""ESC variants: the production-style ESC (``esc``: the thesis's sliding-mode demand with a
stabilising sideslip term, activation thresholds, four-wheel allocation, ABS-style slip control
and a brake actuator; docs/control.md), and the thesis's laws: the variable-speed law (eqs.
51-64, ``esc-smc``), the constant-speed law (eqs. 65-67, ``esc-cv``) and torque vectoring
(section 3.1.3, ``esc-tv``), all three braking the rear wheels of eq. (64)."""
NAMES = {"production": "esc", "variable": "esc-smc", "constant": "esc-cv", "tv": "esc-tv"}
"""The controller name of each variant (``fullcar.simulate(..., control=NAME)``)."""
VARIANT_OF = {name: variant for variant, name in NAMES.items()}
"""The variant of each controller name (``esc`` -> ``production``, ``esc-smc`` -> ...)."""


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
    friction_limit: float = param(1.0, unit="-", doc="1 limits the reference to |r_d| <= mu g/u "
                                  "(0: unlimited, as the thesis)", lo=0, hi=1)
    slip_control: float = param(1.0, unit="-", doc="1: wheel-slip control keeps each commanded "
                                "wheel's |slip ratio| at or below slip_target (0: the thesis's "
                                "unlimited torques)", lo=0, hi=1)
    slip_target: float | None = param(unit="-", doc="largest |slip ratio| the slip control "
                                      "allows (default: where the tire's pure-slip force peaks "
                                      "at the rear static load; 0.1 for a linear tire)", lo=0,
                                      lo_open=True, hi=1, hi_open=True, optional=True)
    slip_bandwidth: float = param(30.0, unit="rad/s", doc="bandwidth of the slip control loop",
                                  lo=0, lo_open=True, hi=500)
    # --- the production ESC only (docs/control.md, "Production ESC") ---
    reference_lag: float = param(0.0, unit="s", doc="production ESC: first-order lag of the "
                                 "reference yaw rate", lo=0, hi=2)
    beta_threshold: float = param(0.0, unit="rad", doc="production ESC: the sideslip term acts "
                                  "on the sideslip index beyond this", lo=0, hi=0.5)
    beta_rate_weight: float = param(0.0, unit="s", doc="production ESC: sideslip index "
                                    "(beta - beta_d) + w beta' (0: the sideslip error alone; "
                                    "> 0: a beta / beta-rate phase-plane line)", lo=0, hi=2)
    sideslip_reference: float = param(0.0, unit="-", doc="production ESC: desired sideslip "
                                      "beta_d of eq. (47): 1 the linear bicycle model's steady "
                                      "state at the reference yaw rate, 0 zero (the thesis's)",
                                      lo=0, hi=1)
    yaw_deadband: float = param(0.0, unit="rad/s", doc="production ESC: activation threshold "
                                "on |s|, constant part", lo=0, hi=1)
    yaw_deadband_ay: float = param(0.0, unit="m/s^2", doc="production ESC: activation "
                                   "threshold on |s|, part divided by the speed (a lateral-"
                                   "acceleration mismatch)", lo=0, hi=10)
    release: float = param(0.5, unit="-", doc="production ESC: the intervention ends below "
                           "this share of the activation threshold (hysteresis)", lo=0, hi=1)
    secondary_share: float = param(0.0, unit="-", doc="production ESC: share of the demand "
                                   "given to the other wheel of the braked side (outer rear in "
                                   "oversteer, inner front in understeer) when it helps", lo=0,
                                   hi=0.9)
    brake_lag: float = param(0.0, unit="s", doc="production ESC: brake actuator first-order "
                             "lag", lo=0, hi=1)
    brake_build_rate: float = param(1e9, unit="N m/s", doc="production ESC: brake actuator, "
                                    "largest rate of torque build-up", lo=0, lo_open=True)
    brake_release_rate: float = param(1e9, unit="N m/s", doc="production ESC: brake actuator, "
                                      "largest rate of torque release (outside the slip "
                                      "control, which dumps at once)", lo=0, lo_open=True)

    def __post_init__(self) -> None:
        validate_dataclass(self, "ESC")
        if self.rho_yaw == 0 and self.rho_s == 0:
            raise InputError("ESC: rho_yaw and rho_s cannot both be 0")
        if self.off_speed >= self.fade_speed:
            raise InputError(f"ESC: off_speed = {self.off_speed:g} m/s must be below fade_speed "
                             f"= {self.fade_speed:g} m/s")


REFERENCES = ("plant", "thesis")
"""Cornering stiffness of the reference, eq. (48): the plant's tire at the static loads (front and
rear axle apart), or the thesis's single linear C_alpha (the vehicle's
``cornering_stiffness_front``, 26 kN/rad for the presets); a number (N/rad per tire) also works."""


def plant_stiffnesses(vehicle, tire=None) -> tuple[float, float]:
    """(front, rear) cornering stiffness per tire of the simulation's tire (name, code,
    Pacejka89) at the vehicle's static loads, N/rad: the vehicle's linear stiffnesses for a
    linear tire, the slope at zero slip of the Pacejka curve otherwise (default: pacejka)."""
    name, _, model = tire if tire is not None else ("pacejka", None, None)
    if name in ("linear", "linear-fixed"):
        v = linearized(vehicle, tire)
        return v.cornering_stiffness_front, v.cornering_stiffness_rear
    from ..tires import Pacejka89

    model = model or Pacejka89()
    fz = vehicle.static_wheel_loads
    return model.cornering_stiffness(fz[0]), model.cornering_stiffness(fz[2])


PRODUCTION_DEFAULTS = {
    # chosen by tools/tune_esc.py (docs/control.md, "How the gains were chosen")
    "rho_s": 4.0, "beta_threshold": math.radians(2.0), "slip_target": 0.2,
    "beta_rate_weight": 0.0, "sideslip_reference": 0.0,
    # fixed before the search (stated priors; their sensitivity is measured)
    "k_esc": 10.0, "reference_lag": 0.0, "yaw_deadband": math.radians(2.0),
    "yaw_deadband_ay": 0.5, "release": 0.5, "secondary_share": 0.0, "brake_lag": 0.03,
    "brake_build_rate": 2.0e4, "brake_release_rate": 4.0e4,
}
"""Gains of the production ESC where they differ from :class:`ESCGains`' (the thesis law's);
how they were chosen: docs/control.md, "Production ESC"."""


class ESC(BuiltinController):
    """Electronic stability control for ``vehicle``: ``variant`` "production" (the default,
    ``control="esc"``), or the thesis's sliding-mode laws "variable" (``esc-smc``), "constant"
    (``esc-cv``) and "tv" (``esc-tv``); ``reference`` (:data:`REFERENCES` or N/rad); gains as
    keyword arguments (see :class:`ESCGains`; out-of-range values raise ValueError; the
    production ESC's defaults in :data:`PRODUCTION_DEFAULTS`). ``ESC.thesis(vehicle, variant)``
    is the thesis's law: linear C_alpha, no friction bound, no slip control.

    Designed on the 7-DOF horizontal model of the whole vehicle about its composite c.g. (sprung
    plus unsprung masses): m_T, the yaw inertia about that point, the axle distances c and d
    measured from it, and C_alpha per tire (the vehicle's front cornering stiffness) in eq. (48).
    The thesis uses the sprung c.g. distances with m_T; for a car whose wheels do not sit
    symmetrically about the sprung c.g. that mixes two reference points, and the surface then
    settles at an offset instead of zero (docs/control.md).

    Parameters
    ----------
    vehicle : Vehicle
        The car the law is designed for (its reference model and brake limits).
    variant : {"production", "variable", "constant", "tv"}
        The law (:data:`VARIANTS`).
    reference : {"plant", "thesis"} or float
        Cornering stiffness of the yaw-rate reference, eq. (48) (:data:`REFERENCES`), or a
        number in N/rad per tire.
    **gains : float
        Any :class:`ESCGains` field, in its SI unit (the field table gives units and ranges).
    """

    def __init__(self, vehicle, variant: str = "production", *, reference="plant", **gains):
        if variant not in VARIANTS:
            raise InputError(f"unknown ESC variant '{variant}'; valid: {', '.join(VARIANTS)}")
        if isinstance(reference, str):
            if reference not in REFERENCES:
                raise InputError(f"unknown ESC reference '{reference}'; valid: "
                                 f"{', '.join(REFERENCES)} or a cornering stiffness in N/rad")
        elif isinstance(reference, bool) or not isinstance(reference, (int, float)) \
                or not (0 < reference < 1e7):
            raise InputError(f"ESC reference = {reference!r} N/rad is out of range; allowed "
                             "(0, 1e7) or one of " + ", ".join(REFERENCES))
        self.reference = reference
        unknown = set(gains) - {f.name for f in dataclasses.fields(ESCGains)}
        if unknown:
            raise InputError(f"unknown ESC gains {sorted(unknown)}; valid: "
                             f"{', '.join(f.name for f in dataclasses.fields(ESCGains))}")
        gains.setdefault("max_brake_torque", vehicle.max_brake_torque)
        gains.setdefault("max_drive_torque", vehicle.max_drive_torque)
        if variant == "production":
            for k, val in PRODUCTION_DEFAULTS.items():
                gains.setdefault(k, val)
        self.vehicle = vehicle
        self.variant = variant
        self.gains = ESCGains(**gains)

    # the controller protocol (.builtin): every variant reads these, writes the wheel torques
    reads = ("u", "v", "yaw_rate", "steer", "ay") + tuple(
        f"{q}_{c}" for q in ("omega", "fz", "fx", "fy", "alpha", "kappa", "torque", "tire_defl")
        for c in CORNERS)
    writes = TORQUES
    kernel = CTRL_ESC
    slot = "esc"
    kind = "ESC"
    plants = ("14dof", "7dof-h")
    needs = "a horizontal plant (14dof or 7dof-h)"

    def pack(self, ctx: PackContext) -> np.ndarray:
        """The ESC's block for a run (:meth:`params` with the run's tire; the same for every run
        of a composition, so computed once)."""
        return ctx.once(("esc", id(self)), lambda: self.params(ctx.tire))

    @classmethod
    def thesis(cls, vehicle, variant: str = "variable", **gains) -> ESC:
        """The thesis's law: eq. (48) with the linear C_alpha, no friction bound, torques
        applied as the sliding-mode law allocates them (no slip control)."""
        if variant == "production":
            raise InputError("the thesis has no production ESC; ESC.thesis takes variant "
                             "'variable', 'constant' or 'tv'")
        gains.setdefault("friction_limit", 0.0)
        gains.setdefault("slip_control", 0.0)
        return cls(vehicle, variant, reference="thesis", **gains)

    @property
    def name(self) -> str:
        return NAMES[self.variant]

    def describe(self) -> str:
        """The configuration in words (for reports): variant, reference, bound, slip control."""
        ref = (f"C_alpha {self.reference:g} N/rad" if not isinstance(self.reference, str) else
               {"plant": "plant tire C_alpha", "thesis": "thesis C_alpha"}[self.reference])
        g = self.gains
        bound = "friction bound" if g.friction_limit else "no friction bound"
        if self.variant == "production":
            slip = (f"ABS slip control {'(tire peak)' if g.slip_target is None else g.slip_target}"
                    if g.slip_control else "no slip control")
            term = ("sideslip" if g.beta_rate_weight == 0.0 else
                    f"sideslip + {g.beta_rate_weight:g} s x its rate")
            return (f"esc (production: sliding-mode demand, {term} term beyond "
                    f"{math.degrees(g.beta_threshold):g} deg with the stabilising sign, "
                    f"activation at |s| > {math.degrees(g.yaw_deadband):g} deg/s + "
                    f"({g.yaw_deadband_ay:g} m/s^2) / u, four-wheel allocation, {slip}, brake "
                    f"actuator {g.brake_lag * 1e3:g} ms / {g.brake_build_rate:g} N m/s; {ref}; "
                    f"{bound})")
        slip = (f"slip control {'(tire peak)' if g.slip_target is None else g.slip_target}"
                if g.slip_control else "no slip control")
        law = {"variable": "variable-speed law", "constant": "constant-speed law",
               "tv": "variable-speed law, torque vectoring"}[self.variant]
        return f"{self.name} ({law}; {ref}; {bound}; {slip})"

    def stiffnesses(self, tire=None) -> tuple[float, float]:
        """(front, rear) cornering stiffness per tire of the reference, N/rad; ``tire`` the
        simulation's (name, code, Pacejka89) from :func:`fullcar.tires.resolve_tire`."""
        v = linearized(self.vehicle, tire)
        if not isinstance(self.reference, str):
            return float(self.reference), float(self.reference)
        if self.reference == "thesis":
            return v.cornering_stiffness_front, v.cornering_stiffness_front
        return plant_stiffnesses(v, tire)

    def slip_target(self, tire=None) -> float:
        """The slip control's target ``|slip ratio|``: the gain if set, else where the tire's
        pure-slip longitudinal force peaks at the rear static load (0.1 for a linear tire)."""
        if self.gains.slip_target is not None:
            return self.gains.slip_target
        name, _, model = tire if tire is not None else ("pacejka", None, None)
        if name in ("linear", "linear-fixed"):
            return 0.1
        from ..tires import Pacejka89

        model = model or Pacejka89()
        kappa = np.linspace(0.005, 0.6, 1191)
        return float(kappa[np.argmax(model.fx_pure(float(self.vehicle.static_wheel_loads[2]),
                                                   -kappa) * -1.0)])

    def params(self, tire=None) -> np.ndarray:
        """The packed parameter block (layout ``CE_*``), shape (N_CE,), for the simulation's
        tire (name, code, Pacejka89) (the reference stiffness and the slip target may come from
        it)."""
        v, g = linearized(self.vehicle, tire), self.gains
        xg, yg = v.composite_cg_x, v.composite_cg_y
        y = v.corner_y
        cf, cr = self.stiffnesses(tire)
        lf, lr = v.cg_to_front_axle - xg, v.cg_to_rear_axle + xg
        kus = v.total_mass / (lf + lr) * (lr / (2.0 * cf) - lf / (2.0 * cr))
        values = {
            "variant": VARIANTS[self.variant], "rho_yaw": g.rho_yaw, "rho_s": g.rho_s,
            "k": g.k_esc, "split": g.split, "max_brake": g.max_brake_torque,
            "max_drive": g.max_drive_torque, "v_fade": g.fade_speed, "v_off": g.off_speed,
            "mu_limit": g.friction_limit, "kus": kus,
            "mt": v.total_mass,
            # parallel-axis shift of the total yaw inertia to the composite c.g.
            "jz": v.yaw_inertia_total - v.total_mass * xg**2,
            "a": yg - y[FR], "b": y[FL] - yg, "ar": yg - y[RR], "br": y[RL] - yg,
            "c": v.cg_to_front_axle - xg, "d": v.cg_to_rear_axle + xg,
            "jw": v.wheel_inertia, "r0": v.tire_radius, "mu": v.friction, "g": v.gravity,
            "xt0": v.static_tire_deflection, "xg": xg,
            "slip_on": g.slip_control, "slip_target": self.slip_target(tire),
            "slip_bw": g.slip_bandwidth,
            "tau_ref": g.reference_lag, "beta_th": g.beta_threshold,
            "beta_tau": g.beta_rate_weight, "beta_ref": g.sideslip_reference, "cr": cr,
            "yaw_db": g.yaw_deadband,
            "yaw_db_ay": g.yaw_deadband_ay, "release": g.release, "share": g.secondary_share,
            "brake_lag": g.brake_lag, "brake_build": g.brake_build_rate,
            "brake_release": g.brake_release_rate, "fzs": v.static_wheel_loads,
            "ct": v.longitudinal_stiffnesses, "ca": v.cornering_stiffnesses,
        }
        return LC.ESC_PARAMS.pack(values)

    def __repr__(self) -> str:
        return f"ESC(variant={self.variant!r}, reference={self.reference!r}, {self.gains})"


def reference_yaw_rate(vehicle, res, esc=None, tire=None) -> np.ndarray:
    """Eq. (48) evaluated along a result (rad/s, shape (n,)): the desired yaw rate of ``esc``
    (default: ``ESC(vehicle)``) for the speed and steer of any run, passive ones included."""
    cp = (esc or ESC(vehicle)).params(tire)
    u = np.maximum(res["u"], 0.5)
    return np.array([esc_reference(float(ui), float(di), cp)
                     for ui, di in zip(u, res["steer"], strict=True)])
