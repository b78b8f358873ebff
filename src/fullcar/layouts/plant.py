"""Layouts of the plants' vectors: the state of each model, the maneuver input table, the stage
inputs a right-hand side reads, its auxiliary outputs and the 7-DOF vertical model's matrices.

Constants are generated from the tables (:mod:`fullcar.layouts.core`): ``x[XT + FL]`` is the
front-left tire compression of the 14-DOF state, ``s[S_TORQUE + RR]`` the rear-right wheel
torque of the stage inputs. Per-corner blocks hold four entries in fl, fr, rl, rr order.
"""

from __future__ import annotations

from .core import CORNERS
from .core import Layout
from .core import block
from .core import corner
from .core import scalar

FL, FR, RL, RR = range(4)
"""Corner indices in every per-corner block."""
N_CORNERS = len(CORNERS)
N_FRONT = RL
"""Corners 0 .. N_FRONT - 1 are the steered front ones."""

STATE_14 = Layout("14-DOF state (eq. 25 plus global position)", "", "STATE_14", [
    scalar("u", "m/s", "longitudinal velocity of the body reference point, yaw frame"),
    scalar("v", "m/s", "lateral velocity of the body reference point, yaw frame (left +)"),
    scalar("w", "m/s", "vertical velocity of the sprung c.g. (up +)"),
    scalar("pitch", "rad", "pitch angle, positive nose down"),
    scalar("roll", "rad", "roll angle, positive right side down"),
    scalar("yaw", "rad", "yaw angle, positive to the left"),
    scalar("pitch_rate", "rad/s", "pitch rate"),
    scalar("roll_rate", "rad/s", "roll rate"),
    scalar("yaw_rate", "rad/s", "yaw rate"),
    corner("omega", "rad/s", "wheel spin rate"),
    corner("xs", "m", "suspension compression", label="susp_defl"),
    corner("xt", "m", "tire compression", label="tire_defl"),
    corner("wu", "m/s", "unsprung (wheel) vertical velocity"),
    scalar("pos_x", "m", "global X position", label="x"),
    scalar("pos_y", "m", "global Y position", label="y"),
])
STATE_14.export(globals())

STATE_7H = Layout("7-DOF horizontal state (eqs. 1-5 plus yaw and position)", "H_", "STATE_7H", [
    scalar("u", "m/s", "longitudinal velocity, yaw frame"),
    scalar("v", "m/s", "lateral velocity, yaw frame (left +)"),
    scalar("yaw_rate", "rad/s", "yaw rate"),
    corner("omega", "rad/s", "wheel spin rate"),
    scalar("yaw", "rad", "yaw angle"),
    scalar("x", "m", "global X position"),
    scalar("y", "m", "global Y position"),
])
STATE_7H.export(globals())

STATE_7V = Layout("7-DOF linear vertical state (eq. 13)", "L_", "STATE_7V", [
    scalar("zc_dot", "m/s", "heave rate z_c' of the sprung c.g. (up +)", label="w"),
    scalar("pitch", "rad", "pitch angle"),
    scalar("roll", "rad", "roll angle"),
    scalar("pitch_rate", "rad/s", "pitch rate"),
    scalar("roll_rate", "rad/s", "roll rate"),
    corner("zs", "m", "suspension deflection z_s = z_u - z_corner (eq. 12)", label="susp_defl"),
    corner("zt", "m", "tire deflection z_t = z_o - z_u (eq. 10)", label="tire_defl"),
    corner("zu_dot", "m/s", "unsprung vertical velocity", label="wu"),
])
STATE_7V.export(globals())

INPUTS = Layout("maneuver input table columns", "IN_", "INPUT", [
    scalar("steer", "rad", "front road-wheel steer angle, positive to the left"),
    corner("torque", "N m", "wheel torque (drive +, brake -)"),
    corner("road", "m", "road height under the wheel"),
    corner("mu", "-", "friction multiplier (times the vehicle's)"),
    scalar("mx", "N m", "roll-moment disturbance (7-DOF vertical plant)", label="roll_moment"),
    scalar("my", "N m", "pitch-moment disturbance (7-DOF vertical plant)",
           label="pitch_moment"),
])
INPUTS.export(globals())
INPUT_NAMES = INPUTS.names

STAGE = Layout("stage inputs of a right-hand-side evaluation", "S_", "STAGE", [
    scalar("steer", "rad", "front road-wheel steer angle"),
    corner("torque", "N m", "commanded wheel torque: maneuver plus controller"),
    corner("fact", "N", "active suspension force (pushes body up, wheel down)"),
    corner("roadv", "m/s", "road vertical velocity under the wheel"),
    corner("mu", "-", "friction multiplier"),
    scalar("mx", "N m", "roll-moment disturbance (7-DOF vertical plant)"),
    scalar("my", "N m", "pitch-moment disturbance (7-DOF vertical plant)"),
])
STAGE.export(globals())

AUX = Layout("auxiliary outputs of a right-hand-side evaluation", "A_", "AUX", [
    corner("fz", "N", "vertical tire load"),
    corner("fx", "N", "longitudinal tire force, wheel frame"),
    corner("fy", "N", "lateral tire force, wheel frame"),
    corner("alpha", "rad", "slip angle"),
    corner("kappa", "-", "slip ratio (eq. 28)"),
    corner("torque", "N m", "torque applied at the wheel"),
    corner("fact", "N", "active suspension force"),
    scalar("ax", "m/s^2", "planar acceleration of the reference point, x"),
    scalar("ay", "m/s^2", "planar acceleration of the reference point, y"),
    scalar("mx", "N m", "roll moment of the horizontal forces (eq. 71)"),
    scalar("my", "N m", "pitch moment of the horizontal forces (eq. 71)"),
    scalar("steer", "rad", "steer angle"),
    corner("fxg", "N", "longitudinal force, yaw frame"),
    corner("fyg", "N", "lateral force, yaw frame"),
    corner("dfxw", "N s", "R dFx/domega of each tire (first-stage evaluations only)"),
    scalar("sf_x", "m/s^2", "specific force (acceleration minus gravity) of the sprung c.g., yaw "
           "frame x"),
    scalar("sf_y", "m/s^2", "specific force of the sprung c.g., yaw frame y"),
    scalar("sf_z", "m/s^2", "specific force of the sprung c.g., vertical (g at rest)"),
    corner("phix", "-", "combined-slip input V_sx / u_eff (eq. 45)"),
    corner("phiy", "-", "combined-slip input V_sy / u_eff = tan(alpha) (eq. 45)"),
    corner("mu", "-", "friction scale of the tire (vehicle times road)"),
    corner("dfx", "N", "dFx/d(slip) of each tire: per unit kappa, or of phix (combined)"),
])
AUX.export(globals())

DIST = Layout("disturbance w of the 7-DOF vertical model (eq. 13)", "W_", "DIST", [
    corner("roadv", "m/s", "road vertical velocity z_o'"),
    scalar("mx", "N m", "roll moment M_x"),
    scalar("my", "N m", "pitch moment M_y"),
])
DIST.export(globals())

LIN = Layout("columns of the packed 7-DOF vertical model [A | B | D]", "LIN_", "LIN", [
    block("a", STATE_7V.size, "1/s", "system matrix A (17, 17)"),
    block("b", N_CORNERS, "1/kg", "actuator input matrix B (17, 4)"),
    block("d", DIST.size, "-", "disturbance input matrix D (17, 6)"),
])
LIN.export(globals())

MODEL_14, MODEL_7H, MODEL_7V = range(3)
"""Plant codes of the kernels, in the order of :data:`STATE_LAYOUTS`."""
STATE_LAYOUTS = (STATE_14, STATE_7H, STATE_7V)
