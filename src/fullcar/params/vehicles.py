"""Vehicle parameters: a frozen dataclass whose fields carry unit, description, bounds and the
thesis symbol (Table 4.1), plus the values the thesis leaves open.

Corners are ordered ``fl, fr, rl, rr`` in every array. The thesis numbers them 1 = right front,
2 = left front, 3 = left rear, 4 = right rear; ``a`` is the c.g. to the right wheels, ``b`` to the
left wheels, ``c`` to the front axle and ``d`` to the rear axle.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..fileio import write_text
from ..units import STANDARD_GRAVITY as GRAVITY
from .derived import VehicleDerived
from .fields import ParameterError
from .fields import describe
from .fields import param
from .fields import validate_dataclass

THESIS_WHEEL_NUMBER = {"fr": 1, "fl": 2, "rl": 3, "rr": 4}
"""Thesis wheel numbering of each corner (section 2.1)."""
BODY_HZ = (0.5, 20.0)
"""Allowed sprung-mass natural frequency per corner, Hz (passenger cars 1-1.5, race cars 3-5,
rigid test idealisations to 20)."""
HOP_HZ = (2.0, 200.0)
"""Allowed wheel-hop frequency per corner, Hz (passenger cars 10-15)."""


@dataclass(frozen=True, kw_only=True)
class Vehicle(VehicleDerived):
    """Parameters of the 14-DOF vehicle (thesis Table 4.1 and section 2).

    All values SI. Quantities that differ front/rear on real cars are given per axle.
    Build with :func:`fullcar.vehicle`, :func:`fullcar.load_vehicle`, or directly; use
    ``dataclasses.replace(v, spring_front=40e3)`` for sweeps (validation runs again).
    """

    name: str = "custom"
    description: str = ""
    tire_file: str = ""
    """A .tir property file (absolute path, or ``mf:NAME`` for a shipped one) the simulation
    uses when ``simulate(..., tire=)`` is not given; empty: the Pacejka '89 tire."""
    # --- masses and inertias (Table 4.1) ---
    sprung_mass: float = param(unit="kg", doc="sprung mass", lo=0, lo_open=True, symbol="m")
    unsprung_mass_front: float = param(
        unit="kg", doc="unsprung (wheel) mass per front corner", lo=0, lo_open=True, symbol="m_u1,2"
    )
    unsprung_mass_rear: float = param(
        unit="kg", doc="unsprung (wheel) mass per rear corner", lo=0, lo_open=True, symbol="m_u3,4"
    )
    roll_inertia: float = param(
        unit="kg m^2", doc="sprung-mass roll inertia about its c.g.", lo=0, lo_open=True,
        symbol="J_x",
    )
    pitch_inertia: float = param(
        unit="kg m^2", doc="sprung-mass pitch inertia about its c.g.", lo=0, lo_open=True,
        symbol="J_y",
    )
    yaw_inertia: float | None = param(
        unit="kg m^2", doc="sprung-mass yaw inertia about its c.g. (give it or "
        "vehicle_yaw_inertia)", lo=0, lo_open=True, symbol="J_z", optional=True,
    )
    vehicle_yaw_inertia: float | None = param(
        unit="kg m^2", doc="yaw inertia of the whole vehicle (sprung plus unsprung masses) "
        "about its own c.g., as published data sets give it (instead of yaw_inertia)", lo=0,
        lo_open=True, optional=True, symbol="I_z",
    )
    # --- geometry ---
    cg_to_front_axle: float = param(
        unit="m", doc="c.g. to front axle", lo=0, lo_open=True, hi=5, symbol="c"
    )
    cg_to_rear_axle: float = param(
        unit="m", doc="c.g. to rear axle", lo=0, lo_open=True, hi=5, symbol="d"
    )
    half_track_right: float = param(
        unit="m", doc="c.g. to the right wheels", lo=0, lo_open=True, hi=2, symbol="a"
    )
    half_track_left: float = param(
        unit="m", doc="c.g. to the left wheels", lo=0, lo_open=True, hi=2, symbol="b"
    )
    track_front: float | None = param(
        unit="m", doc="front track, wheel centre to wheel centre (default: a + b; the wheels "
        "sit at +-track/2 about the line (b - a)/2 left of the c.g.)", lo=0.3, hi=4,
        optional=True, symbol="t_f",
    )
    track_rear: float | None = param(
        unit="m", doc="rear track, wheel centre to wheel centre (default: a + b)", lo=0.3, hi=4,
        optional=True, symbol="t_r",
    )
    cg_height: float = param(
        unit="m", doc="sprung-mass c.g. height above ground", lo=0, lo_open=True, hi=3,
        symbol="h",
    )
    cg_to_roll_axis: float = param(
        unit="m", doc="c.g. height above the roll axis", lo=0, hi=3, symbol="h_r"
    )
    cg_to_pitch_axis: float = param(
        unit="m", doc="c.g. height above the pitch axis", lo=0, hi=3, symbol="h_p"
    )
    roll_centre_height_front: float | None = param(
        unit="m", doc="front roll-centre height above ground (default: cg_height - "
        "cg_to_roll_axis, the thesis's single roll axis)", lo=-1, hi=3, optional=True,
        symbol="h_rc,f",
    )
    roll_centre_height_rear: float | None = param(
        unit="m", doc="rear roll-centre height above ground (default: cg_height - "
        "cg_to_roll_axis)", lo=-1, hi=3, optional=True, symbol="h_rc,r",
    )
    # --- suspension ---
    spring_front: float = param(
        unit="N/m", doc="front suspension stiffness per corner", lo=0, lo_open=True, hi=1e7,
        symbol="k_1,2",
    )
    spring_rear: float = param(
        unit="N/m", doc="rear suspension stiffness per corner", lo=0, lo_open=True, hi=1e7,
        symbol="k_3,4",
    )
    damper_front: float = param(
        unit="N s/m", doc="front suspension damping per corner", lo=0, symbol="b_1,2"
    )
    damper_rear: float = param(
        unit="N s/m", doc="rear suspension damping per corner", lo=0, symbol="b_3,4"
    )
    anti_roll_front: float = param(
        0.0, unit="N m/rad", doc="front anti-roll bar: roll moment per radian of body roll "
        "relative to the front axle (at the wheels; no preload at the static ride height)",
        lo=0, hi=1e7, symbol="K_arb,f",
    )
    anti_roll_rear: float = param(
        0.0, unit="N m/rad", doc="rear anti-roll bar roll stiffness (as anti_roll_front)", lo=0,
        hi=1e7, symbol="K_arb,r",
    )
    # --- travel and stops (not in the thesis; defaults assumed, docs/models.md "Bump stops") ---
    bump_travel_front: float = param(
        0.10, unit="m", doc="front suspension compression from the static ride height to the "
        "bump stop", lo=0, lo_open=True, hi=1,
    )
    bump_travel_rear: float = param(
        0.10, unit="m", doc="rear suspension compression from the static ride height to the "
        "bump stop", lo=0, lo_open=True, hi=1,
    )
    rebound_travel_front: float = param(
        0.10, unit="m", doc="front suspension extension from the static ride height to the "
        "rebound stop", lo=0, lo_open=True, hi=1,
    )
    rebound_travel_rear: float = param(
        0.10, unit="m", doc="rear suspension extension from the static ride height to the "
        "rebound stop", lo=0, lo_open=True, hi=1,
    )
    stop_rate: float = param(
        1.0e5, unit="N/m", doc="rate of a bump or rebound stop at contact; progressive, "
        "k (1 + 9 (e/L)^2) at penetration e, L = stop_length (0: no stops, as the thesis)",
        lo=0, hi=1e8, symbol="k_stop",
    )
    stop_length: float = param(
        0.03, unit="m", doc="compressible length of a stop: beyond it the stop is solid and the "
        "run ends with a suspension_travel event", lo=0, lo_open=True, hi=0.5, symbol="L_stop",
    )
    stop_damping: float = param(
        1000.0, unit="N s/m", doc="damping of a stop at full compression, growing linearly "
        "from zero at contact", lo=0, hi=1e6, symbol="c_stop",
    )
    # --- tires ---
    tire_radius: float = param(
        unit="m", doc="unloaded tire radius", lo=0, lo_open=True, hi=2, symbol="r_o"
    )
    tire_stiffness_front: float = param(
        unit="N/m", doc="front tire vertical stiffness", lo=0, lo_open=True, hi=1e8,
        symbol="k_t1,2",
    )
    tire_stiffness_rear: float = param(
        unit="N/m", doc="rear tire vertical stiffness", lo=0, lo_open=True, hi=1e8,
        symbol="k_t3,4",
    )
    # linear-tire stiffnesses: optional; absent, each is the slope at zero slip of the tire the
    # simulation uses (for the linear tire: the vehicle's tire_file, else the default Pacejka
    # '89) at the axle's static load per tire (fullcar.tires.linearized)
    cornering_stiffness_front: float | None = param(
        unit="N/rad", doc="linear-tire cornering stiffness per front tire (absent: the tire's "
        "slope at the static load)", lo=0, lo_open=True, symbol="C_a1,2", optional=True,
    )
    cornering_stiffness_rear: float | None = param(
        unit="N/rad", doc="linear-tire cornering stiffness per rear tire (absent: the tire's "
        "slope at the static load)", lo=0, lo_open=True, symbol="C_a3,4", optional=True,
    )
    longitudinal_stiffness_front: float | None = param(
        unit="N", doc="linear-tire longitudinal stiffness per front tire, per unit slip ratio "
        "(absent: the tire's slope at the static load)", lo=0, lo_open=True, symbol="C_t1,2",
        optional=True,
    )
    longitudinal_stiffness_rear: float | None = param(
        unit="N", doc="linear-tire longitudinal stiffness per rear tire, per unit slip ratio "
        "(absent: the tire's slope at the static load)", lo=0, lo_open=True, symbol="C_t3,4",
        optional=True,
    )
    # --- values the thesis leaves open (see docs/parameters.md) ---
    wheel_inertia: float = param(
        1.0, unit="kg m^2", doc="wheel spin inertia per corner", lo=0, lo_open=True, symbol="J_w"
    )
    friction: float = param(
        1.0, unit="-", doc="tire-road friction coefficient scale", lo=0, lo_open=True, hi=3,
        symbol="mu",
    )
    max_brake_torque: float = param(
        3000.0, unit="N m", doc="largest brake torque per wheel", lo=0, lo_open=True
    )
    max_drive_torque: float = param(
        1500.0, unit="N m", doc="largest drive torque per wheel (torque vectoring)", lo=0
    )
    max_active_force: float = param(
        10000.0, unit="N", doc="largest active-suspension actuator force per corner", lo=0
    )
    steering_ratio: float = param(
        16.0, unit="-", doc="steering-wheel to road-wheel angle ratio", lo=1, hi=50
    )
    width: float = param(1.8, unit="m", doc="overall vehicle width", lo=0, lo_open=True, hi=5)
    front_overhang: float = param(
        0.9, unit="m", doc="front axle to the front bumper (body corner points for course checks)",
        lo=0, hi=5,
    )
    rear_overhang: float = param(
        1.0, unit="m", doc="rear axle to the rear bumper (body corner points for course checks)",
        lo=0, hi=5,
    )
    rolling_resistance: float = param(
        0.0, unit="-", doc="rolling-resistance coefficient (force / vertical load)", lo=0, hi=0.1
    )
    drag_area: float = param(
        0.0, unit="m^2", doc="aerodynamic drag coefficient times frontal area (C_d A)", lo=0, hi=5
    )
    air_density: float = param(1.2, unit="kg/m^3", doc="air density", lo=0, lo_open=True, hi=2)
    gravity: float = param(
        GRAVITY, unit="m/s^2", doc="gravitational acceleration", lo=0, lo_open=True, hi=30,
        symbol="g",
    )
    # --- where the passenger sits (ride comfort, docs/comfort.md) ---
    seat_x: float = param(
        0.0, unit="m", doc="seat surface ahead of the sprung c.g. (body x; default: beside it)",
        lo=-5, hi=5,
    )
    seat_y: float = param(
        0.37, unit="m", doc="seat surface left of the sprung c.g. (body y; default: a left-hand-"
        "drive driver's seat)", lo=-2, hi=2,
    )
    seat_z: float = param(
        -0.2, unit="m", doc="seat surface above the sprung c.g. (body z; default: 0.2 m below)",
        lo=-3, hi=3,
    )

    def __post_init__(self) -> None:
        validate_dataclass(self, f"vehicle '{self.name}'")
        src = f"vehicle '{self.name}'"
        if (self.yaw_inertia is None) == (self.vehicle_yaw_inertia is None):
            raise ParameterError(f"{src}: give exactly one of yaw_inertia (sprung mass about "
                                 "its c.g.) and vehicle_yaw_inertia (whole vehicle about its "
                                 "c.g.), kg m^2")
        if self.sprung_yaw_inertia <= 0.0:
            raise ParameterError(
                f"{src}: vehicle_yaw_inertia = {self.vehicle_yaw_inertia:g} kg m^2 is smaller "
                "than the unsprung masses' own share sum m_u (x_i^2 + y_i^2) - m_T |r_g|^2 = "
                f"{self.vehicle_yaw_inertia - self.sprung_yaw_inertia:g} kg m^2")
        h_ra = self.cg_height - self.cg_to_roll_axis
        ra_cg = self._roll_axis_height_at_cg()
        if abs(ra_cg - h_ra) > 1e-6:
            raise ParameterError(
                f"{src}: the roll axis through the roll centres "
                f"({self.roll_centre_heights[0]:g} m front, {self.roll_centre_heights[1]:g} m "
                f"rear) lies {ra_cg:g} m above ground at the c.g.; cg_height - cg_to_roll_axis "
                f"= {h_ra:g} m. Set cg_to_roll_axis = {self.cg_height - ra_cg:.6g} m or change "
                "the roll-centre heights")
        yc = 0.5 * (self.half_track_left - self.half_track_right)
        for axle, t in zip(("front", "rear"), self.axle_tracks, strict=True):
            if abs(yc) >= 0.5 * t:
                raise ParameterError(
                    f"{src}: track_{axle} = {t:g} m puts both {axle} wheels on one side of the "
                    f"c.g. (centre line {yc:g} m from it, from half_track_left - "
                    "half_track_right); allowed: track > |b - a|")
        for axle in ("front", "rear"):
            i = 0 if axle == "front" else 2
            defl = self.static_tire_deflection[i]
            if defl >= self.tire_radius:
                raise ParameterError(
                    f"{src}: static {axle} tire deflection {defl:g} m exceeds tire_radius = "
                    f"{self.tire_radius:g} m: (sprung weight on the wheel {self._corner_load(i)} "
                    f"+ unsprung_mass_{axle} = {self.unsprung_masses[i]:g} kg x g) / "
                    f"tire_stiffness_{axle} = {self.tire_stiffnesses[i]:g} N/m; masses in kg, "
                    "stiffnesses in N/m")
        self._check_frequencies(src)

    def _corner_load(self, i: int) -> str:
        """The sprung weight on corner i in words, with every field it comes from."""
        share = self.static_sprung_share[i]
        return (f"{share:.4g} N = sprung_mass {self.sprung_mass:g} kg x g x "
                f"{share / (self.sprung_mass * self.gravity):.3f}, the corner's share by "
                f"cg_to_front_axle = {self.cg_to_front_axle:g} m, cg_to_rear_axle = "
                f"{self.cg_to_rear_axle:g} m and the {'front' if i < 2 else 'rear'} track "
                f"{self.axle_tracks[0 if i < 2 else 1]:g} m")

    def _check_frequencies(self, src: str) -> None:
        """Refuse suspensions no car has: a body natural frequency sqrt(k_i / m_i) outside
        BODY_HZ (static deflection g / omega^2 between 0.6 mm and 1 m; a spring entered in kN/m
        gives 0.05 Hz) and a wheel-hop frequency sqrt((k_i + k_ti) / m_ui) outside HOP_HZ. The
        message names every field that enters the frequency, with its value and unit."""
        g = self.gravity
        defl = self.static_suspension_deflection
        hop = np.sqrt((self.springs + self.tire_stiffnesses) / self.unsprung_masses)
        for i, axle in ((0, "front"), (2, "rear")):
            f_body = math.sqrt(g / defl[i]) / (2 * math.pi)
            if not BODY_HZ[0] <= f_body <= BODY_HZ[1]:
                raise ParameterError(
                    f"{src}: body natural frequency {f_body:.3g} Hz at the {axle} axle is out of "
                    f"range; allowed [{BODY_HZ[0]:g}, {BODY_HZ[1]:g}] Hz. It is sqrt(spring_"
                    f"{axle} / m) / 2 pi with spring_{axle} = {self.springs[i]:g} N/m and the "
                    f"corner's sprung weight m g = {self._corner_load(i)} (static suspension "
                    f"deflection {defl[i]:.3g} m). Units: springs in N/m (32.5 kN/m = 32500), "
                    "masses in kg (1.44 t = 1440)")
            f_hop = hop[i] / (2 * math.pi)
            if not HOP_HZ[0] <= f_hop <= HOP_HZ[1]:
                raise ParameterError(
                    f"{src}: {axle} wheel-hop frequency {f_hop:.3g} Hz is out of range; allowed "
                    f"[{HOP_HZ[0]:g}, {HOP_HZ[1]:g}] Hz. It is sqrt((spring_{axle} + "
                    f"tire_stiffness_{axle}) / unsprung_mass_{axle}) / 2 pi with spring_{axle} "
                    f"= {self.springs[i]:g} N/m, tire_stiffness_{axle} = "
                    f"{self.tire_stiffnesses[i]:g} N/m, unsprung_mass_{axle} = "
                    f"{self.unsprung_masses[i]:g} kg")

    # ------------------------------------------------------------------ I/O
    def to_dict(self) -> dict:
        """All fields as a plain dict (SI values)."""
        return dataclasses.asdict(self)

    def to_toml(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write the vehicle as TOML. Refuses to overwrite an existing file unless asked."""
        return write_text(path, _to_toml_text(self), overwrite=overwrite)

    @classmethod
    def parameters(cls) -> list[dict]:
        """Documentation rows (name, symbol, unit, doc, range, default) of every parameter."""
        return describe(cls)


def _toml_str(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _to_toml_text(v: Vehicle) -> str:
    lines = ["# fullcar vehicle parameters (SI units)", f"name = {_toml_str(v.name)}"]
    lines.append(f"description = {_toml_str(v.description)}")
    if v.tire_file:
        lines.append(f"tire_file = {_toml_str(v.tire_file)}")
    lines.append("")
    lines.append("[vehicle]")
    for f in dataclasses.fields(v):
        if "unit" not in f.metadata or getattr(v, f.name) is None:
            continue
        lines.append(f"{f.name} = {float(getattr(v, f.name))!r}  # {f.metadata['unit']}")
    return "\n".join(lines) + "\n"
