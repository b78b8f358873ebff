"""Layouts of the compiled loop's run vectors: the integer configuration and float settings of a
run, and the per-run record (the event that stopped it and the metrics accumulated at every
sample)."""

from __future__ import annotations

from .core import Layout
from .core import scalar

RUN_CONFIG = Layout("run configuration (int64)", "RC_", "RC", [
    scalar("model", "-", "plant code (fullcar.models.dispatch MODEL_*)"),
    scalar("tire", "-", "tire model code (fullcar.tires.kernels TIRE_*)"),
    scalar("ctrl", "-", "controller bit field (fullcar.control.step CTRL_*)"),
    scalar("nsub", "-", "RK4 steps per sample (0: scheduled per sample)"),
    scalar("nout", "-", "samples to simulate"),
    scalar("dec", "-", "log every dec-th sample (0: metrics only)"),
])
RUN_CONFIG.export(globals())

RUN_SETTINGS = Layout("run settings (float64)", "SET_", "SET", [
    scalar("dt", "s", "sample period"),
    scalar("roll", "rad", "roll limit that stops the run"),
    scalar("pitch", "rad", "pitch limit that stops the run"),
    scalar("liftoff_time", "s", "how long a wheel may stay off the ground"),
    scalar("wheel_speed", "m/s", "largest wheel circumferential speed r_o |omega|"),
    scalar("travel", "m", "largest suspension deflection from the static position"),
    scalar("neg_load", "-", "1: a negative load of the linear vertical plant stops the run"),
    scalar("lat_coef", "m/s^2", "lateral/yaw slip stiffness times speed (sub-step schedule)"),
    scalar("rate0", "1/s", "speed-independent stiffest rate, the wheel hop (sub-step schedule)"),
    scalar("stab", "-", "|h lambda| allowed for RK4 stability"),
])
RUN_SETTINGS.export(globals())

EVENT_KINDS = ("none", "nan", "roll_limit", "pitch_limit", "wheel_liftoff", "negative_load",
               "wheel_overspeed", "suspension_travel")
"""Event kinds by code (0 = none)."""
(EV_NONE, EV_NAN, EV_ROLL, EV_PITCH, EV_LIFTOFF, EV_NEGATIVE_LOAD, EV_OVERSPEED,
 EV_TRAVEL) = range(len(EVENT_KINDS))

RECORD = Layout("per-run record: stopping event, then the metrics", "", "RECORD", [
    scalar("e_kind", "-", "event code (EVENT_KINDS)"),
    scalar("e_time", "s", "event time"),
    scalar("e_value", "-", "what was exceeded: state index, angle (rad) or corner index"),
    scalar("e_nvalid", "-", "samples simulated"),
    scalar("mt_max_roll", "rad", "largest |roll|", label="max_abs_roll"),
    scalar("mt_max_pitch", "rad", "largest |pitch|", label="max_abs_pitch"),
    scalar("mt_max_yaw_rate", "rad/s", "largest |yaw rate|", label="max_abs_yaw_rate"),
    scalar("mt_max_speed", "m/s", "largest planar speed", label="max_speed"),
    scalar("mt_min_speed", "m/s", "smallest planar speed", label="min_speed"),
    scalar("mt_final_u", "m/s", "u at the last sample", label="final_u"),
    scalar("mt_final_v", "m/s", "v at the last sample", label="final_v"),
    scalar("mt_final_yaw_rate", "rad/s", "yaw rate at the last sample",
           label="final_yaw_rate"),
    scalar("mt_sum_beta2", "rad^2", "sum of beta^2 over the samples (for the RMS)",
           label="sum_beta2"),
    scalar("mt_count", "-", "samples accumulated", label="count"),
    scalar("mt_max_beta", "rad", "largest |beta|", label="max_abs_beta"),
    scalar("mt_max_ay", "m/s^2", "largest |a_y|", label="max_abs_ay"),
    scalar("mt_final_time", "s", "time of the last sample", label="final_time"),
])
RECORD.export(globals())
MT_FIRST = RECORD.offset("mt_max_roll")
"""Offset of the first metric in the record."""
METRIC_NAMES = RECORD.names[MT_FIRST:]
METRIC_UNITS = {n: RECORD.units[n] for n in METRIC_NAMES}

# integrator scratch: per wheel (rows), the wheel-spin mode (SC_*) then the step's coefficients
SPIN = Layout("wheel-spin mode of one wheel for the exponential step (per wheel row)", "SC_",
              "SPIN", [
    scalar("lam", "1/s", "local spin stiffness lambda = -d(omega')/d(omega)"),
    scalar("tw", "m", "slip coordinate weight of the wheel speed (rolling radius R_i)"),
    scalar("tu", "-", "weight of u (cos of the corner's steer)"),
    scalar("tv", "-", "weight of v (sin of the corner's steer)"),
    scalar("tr", "m", "weight of r (cos d y_i - sin d x_i)"),
])
SPIN.export(globals())

EXP_WORK = Layout("per-wheel coefficients of the exponential step (after the SC_* columns)",
                  "EW_", "EXPW", [
    scalar("e2", "-", "exp(-lambda h / 2)"),
    scalar("ca", "s", "h/2 phi_1(-lambda h/2): weight of N_1 in stages 2 and 3"),
    scalar("cb", "s", "h phi_2(-lambda h/2): weight of N_2 - N_1 in stage 3"),
    scalar("cc1", "s", "h phi_1(-lambda h): weight of N_1 in stage 4"),
    scalar("cc2", "s", "2 h phi_2(-lambda h): weight of N_3 - N_1 in stage 4"),
    scalar("e1", "-", "exp(-lambda h)"),
    scalar("cf1", "s", "h (phi_1 - 3 phi_2 + 4 phi_3): weight of N_1 in the update"),
    scalar("cf2", "s", "h (phi_2 - 2 phi_3): weight of N_2 + N_3 (times 2)"),
    scalar("cf3", "s", "h (4 phi_3 - phi_2): weight of N_4"),
    scalar("sg0", "m/s", "slip coordinate at the step start"),
    scalar("n1", "m/s^2", "nonlinear part N of stage 1"),
    scalar("n2", "m/s^2", "N of stage 2"),
    scalar("n3", "m/s^2", "N of stage 3"),
    scalar("xa", "m/s", "slip coordinate of stage 2"),
    scalar("xb", "m/s", "slip coordinate of stage 3"),
    scalar("xc", "m/s", "slip coordinate of stage 4"),
    scalar("xw", "m/s", "slip coordinate after the step"),
], start=SPIN.end)
EXP_WORK.export(globals())
