"""The logged signals: names, units, descriptions, and their column in the kernel's output.

Every model writes the same column layout; a result keeps the columns its model provides.
"""

from __future__ import annotations

from ..models.layout import CORNERS

_BASE = [
    ("time", "s", "simulation time"),
    ("x", "m", "global X position of the body reference point"),
    ("y", "m", "global Y position (left positive)"),
    ("u", "m/s", "longitudinal velocity in the yaw frame"),
    ("v", "m/s", "lateral velocity in the yaw frame (left positive)"),
    ("w", "m/s", "vertical velocity of the sprung c.g. (up positive)"),
    ("roll", "rad", "roll angle, positive right side down"),
    ("pitch", "rad", "pitch angle, positive nose down"),
    ("yaw", "rad", "yaw angle, positive to the left"),
    ("roll_rate", "rad/s", "roll rate"),
    ("pitch_rate", "rad/s", "pitch rate"),
    ("yaw_rate", "rad/s", "yaw rate, positive to the left"),
    ("speed", "m/s", "planar speed sqrt(u^2 + v^2)"),
    ("beta", "rad", "vehicle sideslip angle atan(v/u) (eq. 52)"),
    ("ax", "m/s^2", "longitudinal acceleration u' - r v"),
    ("ay", "m/s^2", "lateral acceleration v' + r u"),
    ("steer", "rad", "front road-wheel steer angle, positive to the left"),
    ("roll_moment", "N m", "M_x of eq. (71): h_r m u r, the sprung mass's centripetal force "
     "at the roll centre"),
    ("pitch_moment", "N m", "M_y of eq. (71): -h_p m a_x, the longitudinal force on the sprung "
     "mass at the pitch centre"),
    ("yaw_rate_ref", "rad/s", "ESC reference yaw rate (eq. 48)"),
    ("sliding_surface", "rad/s", "ESC sliding surface s (eq. 47)"),
    ("roll_ref", "rad", "AMC desired roll angle (eq. 80)"),
    ("pitch_ref", "rad", "AMC desired pitch angle (eq. 80)"),
]
_CORNER = [
    ("omega", "rad/s", "wheel spin rate"),
    ("fz", "N", "vertical tire load"),
    ("fx", "N", "longitudinal tire force, wheel frame"),
    ("fy", "N", "lateral tire force, wheel frame (left positive)"),
    ("alpha", "rad", "tire slip angle"),
    ("kappa", "-", "longitudinal slip ratio (eq. 28)"),
    ("susp_defl", "m", "suspension compression"),
    ("tire_defl", "m", "tire compression"),
    ("torque", "N m", "torque applied at the wheel (drive +, brake -)"),
    ("torque_cmd", "N m", "controller torque command"),
    ("f_act", "N", "active suspension force"),
    ("wu", "m/s", "unsprung (wheel) vertical velocity"),
]

SIGNALS: list[tuple[str, str, str]] = list(_BASE)
for _n, _u, _d in _CORNER:
    for _c in CORNERS:
        SIGNALS.append((f"{_n}_{_c}", _u, f"{_d} ({_c})"))

NAMES = [s[0] for s in SIGNALS]
UNITS = {s[0]: s[1] for s in SIGNALS}
DOCS = {s[0]: s[2] for s in SIGNALS}
INDEX = {n: i for i, n in enumerate(NAMES)}
N_SIG = len(NAMES)

G_TIME = INDEX["time"]
G_X = INDEX["x"]
G_Y = INDEX["y"]
G_U = INDEX["u"]
G_V = INDEX["v"]
G_W = INDEX["w"]
G_ROLL = INDEX["roll"]
G_PITCH = INDEX["pitch"]
G_YAW = INDEX["yaw"]
G_ROLL_RATE = INDEX["roll_rate"]
G_PITCH_RATE = INDEX["pitch_rate"]
G_YAW_RATE = INDEX["yaw_rate"]
G_SPEED = INDEX["speed"]
G_BETA = INDEX["beta"]
G_AX = INDEX["ax"]
G_AY = INDEX["ay"]
G_STEER = INDEX["steer"]
G_MX = INDEX["roll_moment"]
G_MY = INDEX["pitch_moment"]
G_YAW_RATE_REF = INDEX["yaw_rate_ref"]
G_SURFACE = INDEX["sliding_surface"]
G_ROLL_REF = INDEX["roll_ref"]
G_PITCH_REF = INDEX["pitch_ref"]
G_OMEGA = INDEX["omega_fl"]
G_FZ = INDEX["fz_fl"]
G_FX = INDEX["fx_fl"]
G_FY = INDEX["fy_fl"]
G_ALPHA = INDEX["alpha_fl"]
G_KAPPA = INDEX["kappa_fl"]
G_SUSP = INDEX["susp_defl_fl"]
G_TIRE = INDEX["tire_defl_fl"]
G_TORQUE = INDEX["torque_fl"]
G_TORQUE_CMD = INDEX["torque_cmd_fl"]
G_FACT = INDEX["f_act_fl"]
G_WU = INDEX["wu_fl"]

_PLANAR = ["x", "y", "u", "v", "yaw", "yaw_rate", "speed", "beta", "ax", "ay", "steer"]
_VERT = ["w", "roll", "pitch", "roll_rate", "pitch_rate"]
_CTRL = ["yaw_rate_ref", "sliding_surface", "roll_ref", "pitch_ref"]


def _corner(*names: str) -> list[str]:
    return [f"{n}_{c}" for n in names for c in CORNERS]


MODEL_SIGNALS = {
    "14dof": ["time", *_PLANAR, *_VERT, "roll_moment", "pitch_moment", *_CTRL]
    + _corner("omega", "fz", "fx", "fy", "alpha", "kappa", "susp_defl", "tire_defl", "torque",
              "torque_cmd", "f_act", "wu"),
    "7dof-h": ["time", *_PLANAR, "roll_moment", "pitch_moment", "yaw_rate_ref",
               "sliding_surface"]
    + _corner("omega", "fz", "fx", "fy", "alpha", "kappa", "torque", "torque_cmd"),
    "7dof-v": ["time", *_VERT, "roll_moment", "pitch_moment", "roll_ref", "pitch_ref"]
    + _corner("fz", "susp_defl", "tire_defl", "f_act", "wu"),
}
"""Signals each model provides, in output order."""
