"""Named index constants for the packed arrays that the compiled kernels read.

Model code never indexes with bare numbers: states, inputs, parameters and logged signals are all
addressed through the constants below. Per-corner blocks hold four entries in ``fl, fr, rl, rr``
order, e.g. ``x[XT + FL]`` is the front-left tire deflection.
"""

from __future__ import annotations

import numpy as np

# corners -------------------------------------------------------------------------------------
FL, FR, RL, RR = 0, 1, 2, 3
CORNERS = ("fl", "fr", "rl", "rr")

# 14-DOF state (thesis eq. 25, plus global position) ---------------------------------------------
# u, v: longitudinal/lateral velocity of the body reference point in the yaw frame, m/s
# w: vertical velocity of the sprung c.g., m/s (up positive)
# pitch, roll, yaw: rad; *_rate: rad/s; omega: wheel spin, rad/s
# xs: suspension compression, m; xt: tire compression, m; wu: unsprung vertical velocity, m/s
U, V, W, PITCH, ROLL, YAW, PITCH_RATE, ROLL_RATE, YAW_RATE = range(9)
OMEGA = 9  # 4 entries
XS = 13  # 4 entries
XT = 17  # 4 entries
WU = 21  # 4 entries
POS_X, POS_Y = 25, 26
N_STATE_14 = 27

STATE_NAMES_14 = (
    ["u", "v", "w", "pitch", "roll", "yaw", "pitch_rate", "roll_rate", "yaw_rate"]
    + [f"omega_{c}" for c in CORNERS]
    + [f"susp_defl_{c}" for c in CORNERS]
    + [f"tire_defl_{c}" for c in CORNERS]
    + [f"wu_{c}" for c in CORNERS]
    + ["x", "y"]
)

# 7-DOF horizontal state (thesis eqs. 1-5, plus yaw angle and position) -------------------------
H_U, H_V, H_YAW_RATE = 0, 1, 2
H_OMEGA = 3  # 4 entries
H_YAW, H_X, H_Y = 7, 8, 9
N_STATE_7H = 10
STATE_NAMES_7H = ["u", "v", "yaw_rate"] + [f"omega_{c}" for c in CORNERS] + ["yaw", "x", "y"]

# 7-DOF linear vertical state (thesis eq. 13) ------------------------------------------------------
L_ZC_DOT, L_PITCH, L_ROLL, L_PITCH_RATE, L_ROLL_RATE = range(5)
L_ZS = 5  # 4 entries, suspension deflection z_s = z_u - z_corner (eq. 12)
L_ZT = 9  # 4 entries, tire deflection z_t = z_o - z_u (eq. 10)
L_ZU_DOT = 13  # 4 entries
N_STATE_7V = 17
STATE_NAMES_7V = (
    ["heave_rate", "pitch", "roll", "pitch_rate", "roll_rate"]
    + [f"susp_defl_{c}" for c in CORNERS]
    + [f"tire_defl_{c}" for c in CORNERS]
    + [f"wu_{c}" for c in CORNERS]
)

# maneuver input table columns ---------------------------------------------------------------
IN_STEER = 0  # front road-wheel steer angle, rad
IN_TORQUE = 1  # 4 entries, wheel torque, N m (drive +, brake -)
IN_ROAD = 5  # 4 entries, road height under each wheel, m
IN_MU = 9  # 4 entries, friction coefficient per wheel (multiplies the vehicle's)
IN_MX = 13  # roll moment disturbance for the 7-DOF vertical plant, N m
IN_MY = 14  # pitch moment disturbance for the 7-DOF vertical plant, N m
N_INPUT = 15
INPUT_NAMES = (
    ["steer"]
    + [f"torque_{c}" for c in CORNERS]
    + [f"road_{c}" for c in CORNERS]
    + [f"mu_{c}" for c in CORNERS]
    + ["roll_moment", "pitch_moment"]
)

# stage input vector seen by a right-hand side -------------------------------------------------
S_STEER = 0
S_TORQUE = 1  # 4
S_FACT = 5  # 4, active suspension force, N (pushes body up, wheel down)
S_ROADV = 9  # 4, road vertical velocity, m/s
S_MU = 13  # 4
S_MX = 17
S_MY = 18
N_STAGE = 19

# packed vehicle parameters ---------------------------------------------------------------------
P_M = 0  # sprung mass, kg
P_JX, P_JY, P_JZ = 1, 2, 3  # sprung inertias, kg m^2
P_HR, P_HP = 4, 5  # c.g. above roll / pitch axis, m
P_RO = 6  # unloaded tire radius, m
P_JW = 7  # wheel inertia, kg m^2
P_FRICTION = 8  # friction scale
P_VLOW = 9  # low-speed slip regularisation speed, m/s
P_G = 10  # gravity, m/s^2
P_CRR = 11  # rolling resistance coefficient
P_DRAG = 12  # 0.5 rho C_d A, kg/m
P_MT = 13  # total mass, kg
P_SX = 14  # sum m_u x_i, kg m
P_SY = 15  # sum m_u y_i, kg m
P_JZT = 16  # J_z + sum m_u (x_i^2 + y_i^2), kg m^2
P_MAXBRAKE = 17
P_MAXDRIVE = 18
P_MAXFACT = 19
P_MUS = 20  # 4, unsprung masses, kg
P_XI = 24  # 4, corner x, m
P_YI = 28  # 4, corner y, m
P_KS = 32  # 4, spring, N/m
P_BS = 36  # 4, damper, N s/m
P_KT = 40  # 4, tire stiffness, N/m
P_FZS = 44  # 4, static load, N
P_CT = 48  # 4, linear longitudinal stiffness, N
P_CA = 52  # 4, linear cornering stiffness, N/rad
P_XS0 = 56  # 4, static suspension compression, m
P_XT0 = 60  # 4, static tire compression, m
N_PARAM = 64


def pack_vehicle(vehicle, v_low: float = 2.0) -> np.ndarray:
    """Pack a :class:`fullcar.Vehicle` into the float64 array the kernels read, shape (N_PARAM,).

    ``v_low`` (m/s) is the speed below which slip quantities use ``v_low`` as their denominator
    (documented low-speed regularisation, docs/models.md).
    """
    from ..params.vehicle import GRAVITY

    p = np.zeros(N_PARAM)
    v = vehicle
    p[P_M] = v.sprung_mass
    p[P_JX], p[P_JY], p[P_JZ] = v.roll_inertia, v.pitch_inertia, v.yaw_inertia
    p[P_HR], p[P_HP] = v.cg_to_roll_axis, v.cg_to_pitch_axis
    p[P_RO] = v.tire_radius
    p[P_JW] = v.wheel_inertia
    p[P_FRICTION] = v.friction
    p[P_VLOW] = v_low
    p[P_G] = GRAVITY
    p[P_CRR] = v.rolling_resistance
    p[P_DRAG] = 0.5 * v.air_density * v.drag_area
    mus, xi, yi = v.unsprung_masses, v.corner_x, v.corner_y
    p[P_MT] = v.total_mass
    p[P_SX] = float((mus * xi).sum())
    p[P_SY] = float((mus * yi).sum())
    p[P_JZT] = v.yaw_inertia + float((mus * (xi**2 + yi**2)).sum())
    p[P_MAXBRAKE], p[P_MAXDRIVE] = v.max_brake_torque, v.max_drive_torque
    p[P_MAXFACT] = v.max_active_force
    p[P_MUS : P_MUS + 4] = mus
    p[P_XI : P_XI + 4] = xi
    p[P_YI : P_YI + 4] = yi
    p[P_KS : P_KS + 4] = v.springs
    p[P_BS : P_BS + 4] = v.dampers
    p[P_KT : P_KT + 4] = v.tire_stiffnesses
    p[P_FZS : P_FZS + 4] = v.static_wheel_loads
    p[P_CT : P_CT + 4] = v.longitudinal_stiffnesses
    p[P_CA : P_CA + 4] = v.cornering_stiffnesses
    p[P_XS0 : P_XS0 + 4] = v.static_suspension_deflection
    p[P_XT0 : P_XT0 + 4] = v.static_tire_deflection
    return p

# auxiliary outputs of a right-hand-side evaluation ------------------------------------------------
A_FZ = 0  # 4, vertical tire load, N
A_FX = 4  # 4, longitudinal tire force (wheel frame), N
A_FY = 8  # 4, lateral tire force (wheel frame), N
A_ALPHA = 12  # 4, slip angle, rad
A_KAPPA = 16  # 4, slip ratio (eq. 28)
A_TORQUE = 20  # 4, torque applied at the wheel, N m
A_FACT = 24  # 4, active suspension force, N
A_AX, A_AY = 28, 29  # planar acceleration of the reference point, m/s^2
A_MX, A_MY = 30, 31  # roll / pitch moments of the horizontal forces about the c.g., N m
A_STEER = 32
A_FXG = 33  # 4, ground-frame longitudinal force, N
A_FYG = 37  # 4, ground-frame lateral force, N
A_DFXW = 41  # 4, R dFx/domega of each tire (only when asked for), N s
N_AUX = 45
