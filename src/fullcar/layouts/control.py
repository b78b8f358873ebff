"""Layouts of the controllers' vectors: their outputs (held between samples), their packed
parameters (the ESC's block, then the AMC's), their memory and the AMC's preview vectors.

The per-run controller parameter vector is ``[ESC block (CE_*) | AMC block (CA_*) | AMC
deterministic table (n, N_TAB) | AMC rate-mode clip gains]``; the two variable-length tails start
at ``CA_TAB`` (docs/amc.md).
"""

from __future__ import annotations

from .core import Layout
from .core import block
from .core import corner
from .core import scalar
from .plant import DIST
from .plant import N_CORNERS
from .plant import STATE_7V

COUT = Layout("controller outputs", "O_", "COUT", [
    corner("torque", "N m", "wheel torque command (drive +, brake -)"),
    corner("fact", "N", "active suspension force command"),
    corner("fact_cmd", "N", "AMC: the force its law commands, before its actuator model"),
    scalar("yaw_rate_ref", "rad/s", "ESC reference yaw rate"),
    scalar("surface", "rad/s", "ESC sliding surface"),
    scalar("roll_ref", "rad", "AMC desired roll"),
    scalar("pitch_ref", "rad", "AMC desired pitch"),
    scalar("steer", "rad", "driver road-wheel steer command, added to the maneuver's"),
    corner("drive", "N m", "driver speed-control torque (drive +, brake -), added to the "
           "maneuver's"),
])
COUT.export(globals())

ESC_PARAMS = Layout("ESC parameters", "CE_", "CE", [
    scalar("variant", "-", "ESC variant code (ESC_VARIABLE, ESC_CONSTANT, ESC_TV, "
           "ESC_PRODUCTION)"),
    scalar("rho_yaw", "-", "weight of the yaw-rate error in s (eq. 47)"),
    scalar("rho_s", "1/s", "weight of the sideslip in s (eq. 47)"),
    scalar("k", "1/s", "reaching gain K_ESC (eq. 50)"),
    scalar("split", "-", "torque-vectoring ratio"),
    scalar("max_brake", "N m", "brake torque limit per wheel"),
    scalar("max_drive", "N m", "drive torque limit per wheel"),
    scalar("v_fade", "m/s", "full authority above this speed"),
    scalar("v_off", "m/s", "zero torque below this speed"),
    scalar("mu_limit", "-", "f: limit |r_d| <= f mu g / u (0: unlimited)"),
    scalar("kus", "s^2/m", "understeer gradient of the reference, eq. (48): r_d = u delta / (L + "
           "kus u^2)"),
    scalar("mt", "kg", "total mass"),
    scalar("jz", "kg m^2", "yaw inertia of the design model about the composite c.g."),
    scalar("a", "m", "composite c.g. to the right front wheel"),
    scalar("b", "m", "composite c.g. to the left front wheel"),
    scalar("ar", "m", "composite c.g. to the right rear wheel"),
    scalar("br", "m", "composite c.g. to the left rear wheel"),
    scalar("c", "m", "composite c.g. to the front axle"),
    scalar("d", "m", "composite c.g. to the rear axle"),
    scalar("jw", "kg m^2", "wheel inertia"),
    scalar("r0", "m", "unloaded tire radius"),
    scalar("mu", "-", "friction coefficient for the optional limit"),
    scalar("g", "m/s^2", "gravity"),
    corner("xt0", "m", "static tire compression (radius when the plant has no tire states)"),
    scalar("xg", "m", "composite c.g. ahead of the body reference point"),
    scalar("slip_on", "-", "1: wheel-slip control of the commanded torques"),
    scalar("slip_target", "-", "largest |slip ratio| the slip control allows"),
    scalar("slip_bw", "rad/s", "bandwidth of the slip control loop"),
    # the production ESC (ESC_PRODUCTION, docs/control.md "Production ESC")
    scalar("tau_ref", "s", "first-order lag of the reference yaw rate (0: none)"),
    scalar("beta_th", "rad", "sideslip index threshold: the sideslip term acts beyond it"),
    scalar("beta_tau", "s", "sideslip index (beta - beta_d) + beta_tau beta' (phase-plane "
           "weight)"),
    scalar("beta_ref", "-", "desired sideslip beta_d: 0 zero (the thesis's), 1 the linear "
           "bicycle model's steady state at the reference yaw rate"),
    scalar("cr", "N/rad", "rear cornering stiffness per tire of the reference (beta_d)"),
    scalar("yaw_db", "rad/s", "activation threshold on |s|, constant part"),
    scalar("yaw_db_ay", "m/s^2", "activation threshold on |s|, part divided by the speed"),
    scalar("release", "-", "deactivation threshold as a share of the activation threshold"),
    scalar("share", "-", "share of the demand given to the second wheel of the braked side"),
    scalar("brake_lag", "s", "brake actuator: first-order lag"),
    scalar("brake_build", "N m/s", "brake actuator: largest rate of torque build-up"),
    scalar("brake_release", "N m/s", "brake actuator: largest rate of torque release"),
    corner("fzs", "N", "static tire loads (the linear tire model of the allocation)"),
    corner("ct", "N", "linear-tire longitudinal stiffness (the allocation's tire model)"),
    corner("ca", "N/rad", "linear-tire cornering stiffness (the allocation's tire model)"),
])
ESC_PARAMS.export(globals())

PREVIEW_Z = Layout("AMC preview vector z = [w, theta_d, phi_d]", "Z_", "Z", [
    *DIST.fields,
    scalar("theta", "rad", "desired pitch theta_d (eq. 80)"),
    scalar("phi", "rad", "desired roll phi_d (eq. 80)"),
])
PREVIEW_Z.export(globals())

N_GOV = 4 * N_CORNERS
"""Constraints of the AMC's travel governor: bump travel, rebound travel, force up, force down
per corner."""

AMC_PARAMS = Layout("AMC parameters (after the ESC block)", "CA_", "CA_END", [
    scalar("mode", "-", "preview mode code (AMC_DETERMINISTIC, AMC_RATE, AMC_HOLD)"),
    scalar("np", "-", "preview window, samples"),
    scalar("mghr", "N m", "m g h_r of eq. (80)"),
    scalar("mghp", "N m", "m g h_p of eq. (80)"),
    scalar("roll_lim", "rad", "desired-roll limit"),
    scalar("pitch_lim", "rad", "desired-pitch limit"),
    scalar("fmax", "N", "actuator force limit"),
    scalar("ntab", "-", "rows of the deterministic preview table"),
    scalar("alpha", "-", "moment low-pass factor dt / (tau + dt)"),
    scalar("est", "-", "moment estimate: 0 centripetal h_r m u r, 1 measured lateral "
           "acceleration h_r m a_y"),
    scalar("mhr", "kg m", "m h_r: the roll moment per unit lateral acceleration"),
    scalar("ay_max", "m/s^2", "friction bound of the measured lateral acceleration, mu g"),
    scalar("att_rate", "rad/sample", "largest change of the desired attitude per sample "
           "(0: unshaped)"),
    corner("xs0", "m", "static suspension compression subtracted (eq. 88)"),
    corner("xt0", "m", "static tire compression subtracted (eq. 89)"),
    block("k", N_CORNERS * STATE_7V.size, "N/[x]", "state feedback K1, (4, 17) row-major"),
    block("kw", N_CORNERS * DIST.size, "N/[w]", "disturbance feedback K3, (4, 6) row-major"),
    block("fsum", N_CORNERS * PREVIEW_Z.size, "N/[z]",
          "sum of the preview gains (hold mode: z held over the window), (4, 8)"),
    block("frate", N_CORNERS * PREVIEW_Z.size, "N/[z]",
          "sum of (samples ahead) x gain (rate mode: z + ahead x rate), (4, 8)"),
    # travel governor and actuator (docs/amc.md, "Within the travel")
    scalar("gov", "-", "1: the eq. (80) targets are governed to the travel and force limits"),
    block("gov_g", N_GOV * 2, "[c]/rad", "governor constraint rows on (theta_d, phi_d), "
          "(16, 2)"),
    block("gov_w", N_GOV * 2, "[c]/(N m)", "governor constraint rows on (M_x, M_y), (16, 2)"),
    block("gov_h", N_GOV, "[c]", "governor constraint bounds, (16,)"),
    scalar("slide_beta", "rad", "slide fade: |sideslip| where the AMC's forces start to fade "
           "out (0: no fade)"),
    scalar("slide_ur", "m/s^2", "slide fade: |u r| where the forces start to fade out"),
    scalar("slide_on", "1/sample", "slide fade: largest rise of the force share per sample"),
    scalar("slide_off", "1/sample", "slide fade: largest fall of the force share per sample"),
    scalar("act_a", "-", "actuator lag factor exp(-dt / tau) (0: no lag)"),
    scalar("act_rate", "N/sample", "actuator force-rate limit per sample (0: none)"),
    scalar("act_power", "W", "actuator power limit per corner (0: none)"),
    block("act_zs", N_CORNERS * STATE_7V.size, "1/s",
          "suspension compression rate per state (rows z_s' of the design model), (4, 17)"),
], start=ESC_PARAMS.end)
AMC_PARAMS.export(globals())
CA_BASE = ESC_PARAMS.end
CA_TAB = AMC_PARAMS.end
"""Start of the AMC's variable tails: the deterministic table (N_TAB columns), then the rate-mode
clip gains (per attitude channel C0 and C1, (4, np + 2) each)."""

FF_TABLE = Layout("AMC deterministic table row", "TB_", "TAB", [
    corner("uff", "N", "preview feed-forward per actuator"),
    scalar("theta", "rad", "desired pitch"),
    scalar("phi", "rad", "desired roll"),
])
FF_TABLE.export(globals())

MEMORY = Layout("controller memory", "CS_", "CSTATE", [
    scalar("init", "-", "ESC: 1 after the first sample"),
    scalar("u0", "m/s", "ESC: speed at the first sample (constant-speed variant)"),
    scalar("rref", "rad/s", "ESC: previous reference yaw rate"),
    corner("omega", "rad/s", "ESC: previous wheel speeds"),
    corner("omega_dot", "rad/s^2", "ESC: wheel accelerations of the previous step"),
    scalar("active", "-", "production ESC: 1 while intervening (hysteresis state)"),
    scalar("rref_f", "rad/s", "production ESC: lagged reference yaw rate"),
    corner("brake", "N m", "production ESC: brake actuator torque magnitude"),
    corner("eff", "1/(N s^2)", "production ESC: allocation effectiveness of each wheel, "
           "d(s')/dF_x with the lateral force it costs (last sample with a demand)"),
    scalar("amc_init", "-", "AMC: 1 after the first sample"),
    block("amc_prev", PREVIEW_Z.size, "[z]", "AMC: previous z (rate mode)"),
    scalar("amc_mx", "N m", "AMC: low-passed roll moment M_x"),
    scalar("amc_my", "N m", "AMC: low-passed pitch moment M_y"),
    scalar("amc_th", "rad", "AMC: shaped desired pitch of the last sample"),
    scalar("amc_ph", "rad", "AMC: shaped desired roll of the last sample"),
    block("amc_rate", PREVIEW_Z.size, "[z]/sample", "AMC: low-passed rate of change of z"),
    corner("amc_f", "N", "AMC: force its actuator delivered at the last sample"),
    scalar("amc_fade", "-", "AMC: share of its force kept at the last sample (slide fade)"),
    scalar("drv_init", "-", "driver: 1 after the first sample"),
    scalar("drv_hint", "-", "driver: path segment of the car's closest point"),
    scalar("drv_int", "m s", "driver: integral of the lateral error (point follower)"),
    scalar("drv_prev", "m", "driver: lateral error of the previous sample"),
    scalar("drv_steer", "rad", "driver: road-wheel steer after the lag and the rate limit"),
    scalar("drv_vint", "m", "driver: integral of the speed error"),
    scalar("drv_v0", "m/s", "driver: speed at the first sample (the held speed by default)"),
    scalar("drv_off", "-", "driver: 1 once the speed control has released"),
])
MEMORY.export(globals())

DRIVER_PARAMS = Layout("path-following driver parameters (the last block of the controller "
                       "vector; its path table sits before it)", "CD_", "CD", [
    scalar("law", "-", "lateral law code (DRV_POINT, DRV_MACADAM)"),
    scalar("path_at", "-", "index of the path table (n, N_PATH) in the controller vector"),
    scalar("npath", "-", "rows of the path table"),
    scalar("lookahead", "m", "point follower: least sentinel distance ahead of the reference "
           "point"),
    scalar("lookahead_time", "s", "point follower: sentinel distance per m/s of speed"),
    scalar("wheelbase", "m", "point follower: wheelbase for the default gain"),
    scalar("kp", "rad/m", "point follower: proportional gain on the sentinel's lateral error "
           "(NaN: 2 wheelbase / distance^2)"),
    scalar("ki", "rad/(m s)", "point follower: integral gain"),
    scalar("kd", "rad s/m", "point follower: derivative gain"),
    scalar("preview", "s", "optimal preview: preview time T"),
    scalar("npoints", "-", "optimal preview: error points over (0, T]"),
    scalar("xref", "m", "optimal preview: the steered point's distance ahead of the c.g. "
           "(NaN: the point of zero steady-state sideslip at the current speed)"),
    scalar("ramp", "-", "optimal preview: 1: the steer over the window a ramp d0 + d1 t / T, "
           "0: constant"),
    scalar("mass", "kg", "optimal preview model: total mass"),
    scalar("iz", "kg m^2", "optimal preview model: yaw inertia"),
    scalar("lf", "m", "optimal preview model: c.g. to front axle"),
    scalar("lr", "m", "optimal preview model: c.g. to rear axle"),
    scalar("cf", "N/rad", "optimal preview model: front axle cornering stiffness"),
    scalar("cr", "N/rad", "optimal preview model: rear axle cornering stiffness"),
    scalar("fmax_f", "N", "optimal preview model: front axle force limit (0: linear)"),
    scalar("fmax_r", "N", "optimal preview model: rear axle force limit (0: linear)"),
    scalar("peak_slip", "rad", "optimal preview model: the front tire's peak slip angle (the "
           "saturating law's bound)"),
    scalar("max_slip", "rad", "front slip angle the steer may demand at most (0: no limit)"),
    scalar("lag", "s", "first-order steering lag (0: none)"),
    scalar("max_steer", "rad", "road-wheel steer limit"),
    scalar("max_rate", "rad/s", "road-wheel steer rate limit (0: none)"),
    scalar("speed_on", "-", "1: speed control on"),
    scalar("v_ref", "m/s", "held speed (NaN: the speed at the first sample)"),
    scalar("accel", "m/s^2", "ramp of the speed reference after the start"),
    scalar("kpv", "N m s/m", "speed control: total wheel torque per m/s of speed error"),
    scalar("kiv", "N m/m", "speed control: total wheel torque per m of integrated error"),
    scalar("release", "m", "path station where the speed control releases (coasting)"),
    scalar("max_drive", "N m", "drive torque limit per wheel"),
    scalar("max_brake", "N m", "brake torque limit per wheel"),
])
DRIVER_PARAMS.export(globals())

PATH_ROW = Layout("path table row", "PT_", "PATH", [
    scalar("x", "m", "global X of the path point"),
    scalar("y", "m", "global Y of the path point"),
    scalar("s", "m", "station: arc length from the path's start"),
])
PATH_ROW.export(globals())
