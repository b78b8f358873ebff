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
class Vehicle:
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
    yaw_inertia: float = param(
        unit="kg m^2", doc="sprung-mass yaw inertia about its c.g.", lo=0, lo_open=True,
        symbol="J_z",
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
    cornering_stiffness_front: float = param(
        unit="N/rad", doc="linear-tire cornering stiffness per front tire", lo=0, lo_open=True,
        symbol="C_a1,2",
    )
    cornering_stiffness_rear: float = param(
        unit="N/rad", doc="linear-tire cornering stiffness per rear tire", lo=0, lo_open=True,
        symbol="C_a3,4",
    )
    longitudinal_stiffness_front: float = param(
        unit="N", doc="linear-tire longitudinal stiffness per front tire (per unit slip ratio)",
        lo=0, lo_open=True, symbol="C_t1,2",
    )
    longitudinal_stiffness_rear: float = param(
        unit="N", doc="linear-tire longitudinal stiffness per rear tire (per unit slip ratio)",
        lo=0, lo_open=True, symbol="C_t3,4",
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
        h_ra = self.cg_height - self.cg_to_roll_axis
        ra_cg = self._roll_axis_height_at_cg()
        if abs(ra_cg - h_ra) > 1e-6:
            raise ParameterError(
                f"{src}: the roll axis through the roll centres "
                f"({self.roll_centre_heights[0]:g} m front, {self.roll_centre_heights[1]:g} m "
                f"rear) lies {ra_cg:g} m above ground at the c.g.; cg_height - cg_to_roll_axis "
                f"= {h_ra:g} m. Set cg_to_roll_axis = {self.cg_height - ra_cg:.6g} m or change "
                "the roll-centre heights")
        for axle in ("front", "rear"):
            defl = self.static_tire_deflection[0 if axle == "front" else 2]
            if defl >= self.tire_radius:
                raise ParameterError(
                    f"vehicle '{self.name}': static {axle} tire deflection {defl:g} m exceeds the "
                    f"tire radius {self.tire_radius:g} m; raise tire_stiffness_{axle}"
                )
        self._check_frequencies(src)

    def _check_frequencies(self, src: str) -> None:
        """Refuse suspensions no car has: a body natural frequency sqrt(k_i / m_i) outside
        BODY_HZ (static deflection g / omega^2 between 0.6 mm and 1 m; a spring entered in kN/m
        gives 0.05 Hz) and a wheel-hop frequency sqrt((k_i + k_ti) / m_ui) outside HOP_HZ."""
        g = self.gravity
        defl = self.static_suspension_deflection
        hop = np.sqrt((self.springs + self.tire_stiffnesses) / self.unsprung_masses)
        for i, axle in ((0, "front"), (2, "rear")):
            f_body = math.sqrt(g / defl[i]) / (2 * math.pi)
            if not BODY_HZ[0] <= f_body <= BODY_HZ[1]:
                raise ParameterError(
                    f"{src}: spring_{axle} = {self.springs[i]:g} N/m gives a body natural "
                    f"frequency of {f_body:.3g} Hz (static suspension deflection "
                    f"{defl[i]:.3g} m); allowed [{BODY_HZ[0]:g}, {BODY_HZ[1]:g}] Hz. Springs are "
                    "in N/m (32.5 kN/m = 32500)")
            f_hop = hop[i] / (2 * math.pi)
            if not HOP_HZ[0] <= f_hop <= HOP_HZ[1]:
                raise ParameterError(
                    f"{src}: {axle} wheel-hop frequency sqrt((spring + tire_stiffness) / "
                    f"unsprung_mass) / 2 pi = {f_hop:.3g} Hz is out of range; allowed "
                    f"[{HOP_HZ[0]:g}, {HOP_HZ[1]:g}] Hz (check tire_stiffness_{axle}, "
                    f"unsprung_mass_{axle})")

    # ------------------------------------------------------------------ derived quantities
    @property
    def roll_centre_heights(self) -> tuple[float, float]:
        """(front, rear) roll-centre heights above ground, m. The roll axis through them passes
        cg_to_roll_axis below the c.g.: with neither given both are cg_height - cg_to_roll_axis
        (one horizontal roll axis, as in the thesis); with one given the other follows."""
        h_ra = self.cg_height - self.cg_to_roll_axis
        f, r = self.roll_centre_height_front, self.roll_centre_height_rear
        c, d = self.cg_to_front_axle, self.cg_to_rear_axle
        if f is None and r is None:
            return h_ra, h_ra
        if r is None:
            return f, (h_ra * (c + d) - f * d) / c
        if f is None:
            return (h_ra * (c + d) - r * c) / d, r
        return f, r

    def _roll_axis_height_at_cg(self) -> float:
        f, r = self.roll_centre_heights
        c, d = self.cg_to_front_axle, self.cg_to_rear_axle
        return (f * d + r * c) / (c + d)

    @property
    def roll_axis_height(self) -> float:
        """Height of the roll axis above ground at the c.g., cg_height - cg_to_roll_axis, m."""
        return self.cg_height - self.cg_to_roll_axis

    @property
    def pitch_centre_height(self) -> float:
        """Height of the pitch axis above ground, cg_height - cg_to_pitch_axis, m: the
        longitudinal forces reach the body there (anti-dive / anti-squat geometry)."""
        return self.cg_height - self.cg_to_pitch_axis

    @property
    def corner_roll_centre_heights(self) -> np.ndarray:
        """Roll-centre height of each corner's axle, m, shape (4,)."""
        f, r = self.roll_centre_heights
        return np.array([f, f, r, r])

    @property
    def wheel_centre_heights(self) -> np.ndarray:
        """Static wheel-centre height (loaded radius) per corner, r_o - x_t,static, m, (4,)."""
        return self.tire_radius - self.static_tire_deflection

    @property
    def wheelbase(self) -> float:
        """c + d, m."""
        return self.cg_to_front_axle + self.cg_to_rear_axle

    @property
    def body_corners(self) -> np.ndarray:
        """Plan-view corners of the body (front left, front right, rear left, rear right) from
        the sprung c.g. in the body frame, m, shape (4, 2): x = c + front_overhang or -(d +
        rear_overhang), y = +-width / 2 (ISO 3888's corridor check)."""
        xf = self.cg_to_front_axle + self.front_overhang
        xr = -(self.cg_to_rear_axle + self.rear_overhang)
        w = self.width / 2.0
        return np.array([[xf, w], [xf, -w], [xr, w], [xr, -w]])

    @property
    def track(self) -> float:
        """a + b, m."""
        return self.half_track_right + self.half_track_left

    @property
    def unsprung_masses(self) -> np.ndarray:
        """Unsprung mass per corner, kg, shape (4,) in fl, fr, rl, rr order."""
        f, r = self.unsprung_mass_front, self.unsprung_mass_rear
        return np.array([f, f, r, r])

    @property
    def total_mass(self) -> float:
        """m_T = m + sum(m_u), kg (eq. 1)."""
        return self.sprung_mass + float(self.unsprung_masses.sum())

    @property
    def corner_x(self) -> np.ndarray:
        """Longitudinal corner positions from the sprung c.g., m, shape (4,): c, c, -d, -d."""
        c, d = self.cg_to_front_axle, self.cg_to_rear_axle
        return np.array([c, c, -d, -d])

    @property
    def corner_y(self) -> np.ndarray:
        """Lateral corner positions from the sprung c.g., m, shape (4,): b, -a, b, -a."""
        a, b = self.half_track_right, self.half_track_left
        return np.array([b, -a, b, -a])

    @property
    def yaw_inertia_total(self) -> float:
        """J_z + sum m_u (x_i^2 + y_i^2): the whole vehicle's yaw inertia about the sprung c.g.
        with the unsprung masses as points at the corners, kg m^2 (eqs. 3, 19)."""
        mus, xi, yi = self.unsprung_masses, self.corner_x, self.corner_y
        return self.yaw_inertia + float((mus * (xi**2 + yi**2)).sum())

    @property
    def springs(self) -> np.ndarray:
        """Suspension stiffness per corner, N/m, shape (4,)."""
        return np.array([self.spring_front] * 2 + [self.spring_rear] * 2)

    @property
    def dampers(self) -> np.ndarray:
        """Suspension damping per corner, N s/m, shape (4,)."""
        return np.array([self.damper_front] * 2 + [self.damper_rear] * 2)

    @property
    def tire_stiffnesses(self) -> np.ndarray:
        """Tire vertical stiffness per corner, N/m, shape (4,)."""
        return np.array([self.tire_stiffness_front] * 2 + [self.tire_stiffness_rear] * 2)

    @property
    def cornering_stiffnesses(self) -> np.ndarray:
        """Linear cornering stiffness per tire, N/rad, shape (4,)."""
        return np.array([self.cornering_stiffness_front] * 2 + [self.cornering_stiffness_rear] * 2)

    @property
    def longitudinal_stiffnesses(self) -> np.ndarray:
        """Linear longitudinal stiffness per tire, N, shape (4,)."""
        f, r = self.longitudinal_stiffness_front, self.longitudinal_stiffness_rear
        return np.array([f, f, r, r])

    @property
    def static_sprung_share(self) -> np.ndarray:
        """Sprung weight carried by each corner at rest, N, shape (4,).

        Corner fl carries a*d/((a+b)(c+d)) * m g, fr carries b*d/(...) m g, and so on: the
        sprung part of thesis eqs. (31)-(34).
        """
        a, b = self.half_track_right, self.half_track_left
        c, d = self.cg_to_front_axle, self.cg_to_rear_axle
        w = self.sprung_mass * self.gravity / ((a + b) * (c + d))
        return np.array([a * d, b * d, a * c, b * c]) * w

    @property
    def static_wheel_loads(self) -> np.ndarray:
        """Static vertical tire loads F_zg,static, N, shape (4,) (thesis eqs. 31-34)."""
        return self.static_sprung_share + self.unsprung_masses * self.gravity

    @property
    def static_suspension_deflection(self) -> np.ndarray:
        """Static suspension compression, m, shape (4,): sprung share / k_i.

        Thesis eq. (85) with its label fixed (eqs. 85/86 are swapped, see thesis-notes).
        """
        return self.static_sprung_share / self.springs

    @property
    def static_tire_deflection(self) -> np.ndarray:
        """Static tire compression, m, shape (4,): (sprung share + m_u g) / k_t.

        Thesis eq. (86) with its label fixed.
        """
        return self.static_wheel_loads / self.tire_stiffnesses

    @property
    def composite_cg_x(self) -> float:
        """x of the c.g. of sprung plus unsprung masses, from the sprung c.g., m."""
        return float((self.unsprung_masses * self.corner_x).sum() / self.total_mass)

    @property
    def understeer_gradient(self) -> float:
        """Linear understeer gradient K, rad/(m/s^2), with delta = L/R + K a_y.

        Uses the linear cornering stiffnesses (two tires per axle) and the composite c.g. of
        sprung and unsprung masses. Positive K is understeer. Equivalent to the u^2 term of
        thesis eq. (48): K = m_T (d - c) / (2 L C_alpha) for equal front and rear C_alpha.
        """
        L = self.wheelbase
        xg = self.composite_cg_x
        lf = self.cg_to_front_axle - xg
        lr = self.cg_to_rear_axle + xg
        cf = 2.0 * self.cornering_stiffness_front
        cr = 2.0 * self.cornering_stiffness_rear
        return self.total_mass / L * (lr / cf - lf / cr)

    @property
    def understeer_gradient_deg_per_g(self) -> float:
        """Linear understeer gradient in deg/g (edge unit), positive = understeer."""
        return math.degrees(self.understeer_gradient * self.gravity)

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
