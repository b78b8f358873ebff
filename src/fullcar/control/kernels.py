"""Compiled controller step, called by the runner once per sample and held in between.

Controllers read the measured signal row (the named ``G_*`` columns of
:mod:`fullcar.sim.signals`), so one implementation runs unchanged on every plant that provides
those signals. They write their commands into ``cout`` (layout ``O_*``) and keep memory in ``cs``.
Parameters come in ``cp`` (layout ``CE_*`` for the ESC, ``CA_*`` for the AMC).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..models.layout import S_ROADV
from ..sim.signals import (
    G_FY,
    G_MX,
    G_MY,
    G_OMEGA,
    G_PITCH,
    G_PITCH_RATE,
    G_ROLL,
    G_ROLL_RATE,
    G_STEER,
    G_SUSP,
    G_TIRE,
    G_TORQUE,
    G_U,
    G_V,
    G_W,
    G_WU,
    G_YAW_RATE,
)

# controller codes (bit field)
CTRL_NONE = 0
CTRL_ESC = 1
CTRL_AMC = 2

# controller output layout
O_TORQUE = 0  # 4, wheel torque command, N m
O_FACT = 4  # 4, active suspension force command, N
O_YAW_RATE_REF = 8
O_SURFACE = 9
O_ROLL_REF = 10
O_PITCH_REF = 11
N_COUT = 12

N_CSTATE = 64  # controller memory per run

# ESC variants
ESC_VARIABLE = 0  # eqs. (51)-(64)
ESC_CONSTANT = 1  # eqs. (65)-(67)
ESC_TV = 2  # section 3.1.3

# ESC parameter layout
CE_VARIANT = 0
CE_RHO_YAW = 1  # weight of the yaw-rate error, -
CE_RHO_S = 2  # weight of the sideslip, 1/s
CE_K = 3  # reaching gain K_ESC, 1/s
CE_SPLIT = 4  # torque-vectoring ratio
CE_MAX_BRAKE = 5  # N m
CE_MAX_DRIVE = 6  # N m
CE_V_FADE = 7  # full authority above this speed, m/s
CE_V_OFF = 8  # zero torque below this speed, m/s
CE_MU_LIMIT = 9  # 1: limit |r_d| <= mu g / u
CE_CALPHA = 10  # cornering stiffness per tire for eq. (48), N/rad
CE_MT = 11  # total mass, kg
CE_JZ = 12  # yaw inertia of the design model, kg m^2
CE_A = 13
CE_B = 14
CE_C = 15
CE_D = 16
CE_JW = 17  # wheel inertia, kg m^2
CE_R0 = 18  # unloaded tire radius, m
CE_MU = 19  # friction coefficient for the optional limit
CE_G = 20
CE_XT0 = 21  # 4, static tire compression (radius when the plant has no tire states), m
CE_XG = 25  # composite c.g. ahead of the body reference point, m
N_CE = 26

# ESC memory layout
CS_INIT = 0
CS_U0 = 1  # speed at the first sample (constant-speed variant), m/s
CS_RREF = 2  # previous reference yaw rate, rad/s
CS_OMEGA = 3  # 4, previous wheel speeds, rad/s
CS_OMEGA_DOT = 7  # 4, wheel accelerations of the previous step, rad/s^2
CS_TIME = 11


@njit(cache=True)
def esc_kappas(variant, u, v, d1, d2, rho_yaw, rho_s, mt, jz, a, b, c, d):
    """kappa_Fxt and kappa_Fyt of eq. (62) (variable speed) or eq. (67) (constant speed) for the
    four corners in fl, fr, rl, rr order. Thesis wheel i: 1 = fr, 2 = fl, 3 = rl, 4 = rr.

    Returns (kx_fl, kx_fr, kx_rl, kx_rr, ky_fl, ky_fr, ky_rl, ky_rr). d1, d2 are the right and
    left front steer angles (rad).
    """
    if variant == ESC_CONSTANT:
        g = rho_s / (mt * u)
        kx1 = rho_yaw / jz * (a * math.cos(d1) + c * math.sin(d1)) + math.sin(d1) * g
        kx2 = rho_yaw / jz * (c * math.sin(d2) - b * math.cos(d2)) + math.sin(d2) * g
        kx3 = -b * rho_yaw / jz
        kx4 = a * rho_yaw / jz
        ky1 = rho_yaw / jz * (c * math.cos(d1) - a * math.sin(d1)) + math.cos(d1) * g
        ky2 = rho_yaw / jz * (c * math.cos(d2) + b * math.sin(d2)) + math.cos(d2) * g
        ky3 = -d * rho_yaw / jz + g
        ky4 = ky3
    else:
        vv = mt * (u * u + v * v)
        gu = rho_s * u / vv
        gv = rho_s * v / vv
        kx1 = math.cos(d1) * (a * rho_yaw / jz - gv) + math.sin(d1) * (c * rho_yaw / jz + gu)
        kx2 = math.cos(d2) * (-b * rho_yaw / jz - gv) + math.sin(d2) * (c * rho_yaw / jz + gu)
        kx3 = -b * rho_yaw / jz - gv
        kx4 = a * rho_yaw / jz - gv
        ky1 = math.cos(d1) * (c * rho_yaw / jz + gu) + math.sin(d1) * (-a * rho_yaw / jz + gv)
        ky2 = math.cos(d2) * (c * rho_yaw / jz + gu) + math.sin(d2) * (b * rho_yaw / jz + gv)
        ky3 = -d * rho_yaw / jz + gu
        ky4 = ky3
    # thesis 1 = fr, 2 = fl, 3 = rl, 4 = rr -> fl, fr, rl, rr
    return kx2, kx1, kx3, kx4, ky2, ky1, ky3, ky4


@njit(cache=True)
def esc_allocate(t_total, variant, split, max_brake, max_drive, kx_rl, kx_rr, r_rl, r_rr):
    """Rear-wheel torques (rl, rr), N m, from chi = chi_1 - chi_2 + chi_3 (``t_total``), eq. (64).

    The rear-left torque r_3 chi / kappa_3 is tried first; if it would drive (> 0) the rear-right
    torque r_4 chi / kappa_4 is used instead, so only one rear wheel brakes. Brake torques are
    negative and clipped to ``max_brake``. With the torque-vectoring variant the braked wheel keeps
    (1 - split) of the torque and the opposite rear wheel gets split times its magnitude as drive
    (clipped to ``max_drive``).
    """
    t_rl = 0.0
    t_rr = 0.0
    tau = r_rl * t_total / kx_rl if kx_rl != 0.0 else 0.0
    if tau > 0.0:
        tau = r_rr * t_total / kx_rr if kx_rr != 0.0 else 0.0
        if tau > 0.0:
            tau = 0.0
        t_rr = max(tau, -max_brake)
    else:
        t_rl = max(tau, -max_brake)
    if variant == ESC_TV:
        if t_rl < 0.0:
            t_rr = min(-split * t_rl, max_drive)
            t_rl = (1.0 - split) * t_rl
        elif t_rr < 0.0:
            t_rl = min(-split * t_rr, max_drive)
            t_rr = (1.0 - split) * t_rr
    return t_rl, t_rr


@njit(cache=True)
def esc_reference(u, delta, cp):
    """Desired yaw rate, eq. (48), rad/s: u delta / (L + m_T (d - c) u^2 / (2 L C_alpha)),
    optionally limited to |r_d| <= mu g / u."""
    L = cp[CE_C] + cp[CE_D]
    den = L + cp[CE_MT] * (cp[CE_D] - cp[CE_C]) * u * u / (2.0 * L * cp[CE_CALPHA])
    rd = u * delta / den
    if cp[CE_MU_LIMIT] > 0.0 and u > 0.1:
        lim = cp[CE_MU] * cp[CE_G] / u
        if rd > lim:
            rd = lim
        elif rd < -lim:
            rd = -lim
    return rd


@njit(cache=True)
def esc_step(t, dt, row, cp, cs, cout):
    """Sliding-mode ESC (section 3.1): surface s = rho_yaw (r - r_d) + rho_s beta (eq. 47,
    beta_d = 0), reaching law s' = -K s (eq. 50), torque from eqs. (59)-(64). The desired yaw
    acceleration and the wheel accelerations of chi_3 come from the previous control step."""
    variant = int(cp[CE_VARIANT])
    u_meas = row[G_U]
    r = row[G_YAW_RATE]
    v = row[G_V] + cp[CE_XG] * r  # lateral velocity at the composite c.g.
    delta = row[G_STEER]
    if cs[CS_INIT] == 0.0:
        cs[CS_INIT] = 1.0
        cs[CS_U0] = u_meas
        for i in range(4):
            cs[CS_OMEGA + i] = row[G_OMEGA + i]
            cs[CS_OMEGA_DOT + i] = 0.0
        cs[CS_RREF] = math.nan
    else:
        for i in range(4):
            w = row[G_OMEGA + i]
            cs[CS_OMEGA_DOT + i] = (w - cs[CS_OMEGA + i]) / dt
            cs[CS_OMEGA + i] = w
    u = cs[CS_U0] if variant == ESC_CONSTANT else u_meas
    vmin = cp[CE_V_OFF] if cp[CE_V_OFF] > 0.5 else 0.5
    u_safe = u if u > vmin else vmin
    rho_yaw = cp[CE_RHO_YAW]
    rho_s = cp[CE_RHO_S]
    rd = esc_reference(u_safe, delta, cp)
    rd_dot = 0.0
    if cs[CS_RREF] == cs[CS_RREF]:
        rd_dot = (rd - cs[CS_RREF]) / dt
    cs[CS_RREF] = rd
    if variant == ESC_CONSTANT:
        beta = v / u_safe  # eq. (65)
    else:
        beta = math.atan2(v, u_safe)  # eq. (52)
    s = rho_yaw * (r - rd) + rho_s * beta
    cout[O_YAW_RATE_REF] = rd
    cout[O_SURFACE] = s
    kx0, kx1, kx2, kx3, ky0, ky1, ky2, ky3 = esc_kappas(
        variant, u_safe, v, delta, delta, rho_yaw, rho_s, cp[CE_MT], cp[CE_JZ], cp[CE_A],
        cp[CE_B], cp[CE_C], cp[CE_D])
    chi1 = rho_yaw * rd_dot - cp[CE_K] * s
    chi2 = (ky0 * row[G_FY] + ky1 * row[G_FY + 1] + ky2 * row[G_FY + 2] + ky3 * row[G_FY + 3]
            - rho_s * r)
    kx = (kx0, kx1, kx2, kx3)
    chi3 = 0.0
    other = 0.0
    for i in range(4):
        xt = row[G_TIRE + i]
        radius = cp[CE_R0] - (xt if xt == xt else cp[CE_XT0 + i])
        if variant != ESC_CONSTANT:
            chi3 += kx[i] * cp[CE_JW] * cs[CS_OMEGA_DOT + i] / radius
        # torques already acting that the ESC did not command (e.g. the driver's)
        other += kx[i] * (row[G_TORQUE + i] - cout[O_TORQUE + i]) / radius
    if variant == ESC_CONSTANT:
        # constant-speed law: F_xt = tau / r (wheel accelerations neglected, section 3.1.2)
        chi3 = 0.0
    total = chi1 - chi2 + chi3 - other
    xt2 = row[G_TIRE + 2]
    xt3 = row[G_TIRE + 3]
    r_rl = cp[CE_R0] - (xt2 if xt2 == xt2 else cp[CE_XT0 + 2])
    r_rr = cp[CE_R0] - (xt3 if xt3 == xt3 else cp[CE_XT0 + 3])
    t_rl, t_rr = esc_allocate(total, variant, cp[CE_SPLIT], cp[CE_MAX_BRAKE],
                              cp[CE_MAX_DRIVE], kx2, kx3, r_rl, r_rr)
    # fade out at low speed (no division by a vanishing speed)
    fade = (u_meas - cp[CE_V_OFF]) / (cp[CE_V_FADE] - cp[CE_V_OFF])
    if fade < 0.0:
        fade = 0.0
    elif fade > 1.0:
        fade = 1.0
    cout[O_TORQUE + 0] = 0.0
    cout[O_TORQUE + 1] = 0.0
    cout[O_TORQUE + 2] = fade * t_rl
    cout[O_TORQUE + 3] = fade * t_rr




# ---------------------------------------------------------------------------------------------
# Attitude motion control (section 3.2)
# ---------------------------------------------------------------------------------------------
AMC_DETERMINISTIC = 0
AMC_RATE = 1
AMC_HOLD = 2

CA_BASE = N_CE
CA_MODE = CA_BASE + 0
CA_NP = CA_BASE + 1  # preview steps
CA_MGHR = CA_BASE + 2  # m g h_r, N m
CA_MGHP = CA_BASE + 3  # m g h_p, N m
CA_ROLL_LIM = CA_BASE + 4  # rad
CA_PITCH_LIM = CA_BASE + 5  # rad
CA_FMAX = CA_BASE + 6  # N
CA_NTAB = CA_BASE + 7  # rows of the deterministic preview table
CA_ALPHA = CA_BASE + 20  # moment low-pass factor dt / (tau + dt) (hold and rate modes)
CA_XS0 = CA_BASE + 8  # 4, static suspension compression subtracted (eq. 88), m
CA_XT0 = CA_BASE + 12  # 4, static tire compression subtracted (eq. 89), m
CA_K = CA_BASE + 24  # (4, 17) state feedback K1
CA_KW = CA_K + 68  # (4, 6) disturbance feedback K3
CA_FSUM = CA_KW + 24  # (4, 8) sum of the preview gains (hold: z held over the window)
CA_FRATE = CA_FSUM + 32  # (4, 8) sum of (samples ahead) x gain (rate: z + ahead * rate)
CA_TAB = CA_FRATE + 32  # deterministic table, (ntab, 6): feed-forward u_ff (4), theta_d, phi_d
# after the table (offset CA_TAB + 6 ntab): for the rate mode, the cumulative preview gains of the
# attitude channels theta_d, phi_d: per channel C0 (4, np + 2) and C1 (4, np + 2), the sums of
# F_s and of (samples ahead) x F_s over the first m window entries, m = 0 .. np + 1
N_Z = 8  # preview vector z = [road velocities (4), M_x, M_y, theta_d, phi_d]
N_TAB = 6

CSA_INIT = 32
CSA_PREV = 33  # 8, previous z (rate mode)
CSA_M = 41  # 2, filtered moments
CSA_RATE = 43  # 8, low-passed rate of change of z per sample (rate mode)


@njit(cache=True)
def amc_desired(mx, my, cp):
    """Desired pitch and roll, eq. (80): asin(-M/(m g h)) with the argument clipped to [-1, 1],
    then the angles clipped to the pitch and roll limits. Returns (theta_d, phi_d), rad."""
    ar = -mx / cp[CA_MGHR]
    ap = -my / cp[CA_MGHP]
    ar = min(max(ar, -1.0), 1.0)
    ap = min(max(ap, -1.0), 1.0)
    phi = math.asin(ar)
    th = math.asin(ap)
    lim_r = cp[CA_ROLL_LIM]
    lim_p = cp[CA_PITCH_LIM]
    return min(max(th, -lim_p), lim_p), min(max(phi, -lim_r), lim_r)


@njit(cache=True, inline="always")
def _clip_count(z, rate, lim, npv):
    """Rate-mode preview of a desired angle z + a_s rate over the window entries s = 0 .. np
    (samples ahead a_s = s + 1, the tail entry a_np = np), clipped to +-lim: returns how many
    leading entries stay inside (m) and the limit value the others take (rad)."""
    if rate == 0.0:
        return npv + 1, 0.0
    edge = lim if rate > 0.0 else -lim
    a_max = (edge - z) / rate  # samples ahead at which the extrapolation reaches the limit
    if a_max >= npv:
        return npv + 1, edge
    if a_max < 1.0:
        return 0, edge
    return int(a_max), edge


@njit(cache=True)
def amc_rate_attitude_ff(cp, i, c, z, rate):
    """Rate-mode preview feed-forward of actuator i from attitude channel c (0: theta_d, 1:
    phi_d): sum_s F_s[i, 6 + c] clip(z + a_s rate, -lim, lim) over the window, from the
    cumulative gains stored after the deterministic table (O(1); docs/amc.md)."""
    npv = int(cp[CA_NP])
    w = npv + 2
    base = CA_TAB + int(cp[CA_NTAB]) * N_TAB
    lim = cp[CA_PITCH_LIM] if c == 0 else cp[CA_ROLL_LIM]
    m, edge = _clip_count(z, rate, lim, npv)
    o0 = base + (2 * c) * 4 * w + i * w
    o1 = base + (2 * c + 1) * 4 * w + i * w
    return z * cp[o0 + m] + rate * cp[o1 + m] + edge * (cp[o0 + npv + 1] - cp[o0 + m])


@njit(cache=True)
def amc_step(k, row, s, cp, cs, cout):
    """LQ tracking with preview (eqs. 73-76, derivation in docs/amc.md):
    u = K1 x + K3 w + sum_j F_j z(k+1+j) + F_tail z(k+Np), clipped to the actuator limit.
    With known future disturbances the preview sum is precomputed per sample (table); with held
    or extrapolated ones it reduces to two 4 x 8 products, so a step costs O(4 x 17). The
    extrapolated desired attitude (rate mode) is clipped to the roll and pitch limits, through
    cumulative sums of the gains (O(1) per channel).

    x is the 17-state of eq. (13) measured from the plant, with the static suspension and tire
    compressions removed (eqs. 88-89); w = [road velocities, M_x, M_y] (eq. 71).
    """
    ntab = int(cp[CA_NTAB])
    mode = int(cp[CA_MODE])
    x = np.empty(17)
    x[0] = row[G_W]
    x[1] = row[G_PITCH]
    x[2] = row[G_ROLL]
    x[3] = row[G_PITCH_RATE]
    x[4] = row[G_ROLL_RATE]
    for i in range(4):
        x[5 + i] = row[G_SUSP + i] - cp[CA_XS0 + i]
        x[9 + i] = row[G_TIRE + i] - cp[CA_XT0 + i]
        x[13 + i] = row[G_WU + i]
    z = np.empty(N_Z)
    for i in range(4):
        z[i] = s[S_ROADV + i]
    # measured moments through a first-order low-pass (the moment estimate): the tire forces
    # also react to the body's own tilting, which must not feed back into eq. (80) at once
    if cs[CSA_INIT] == 0.0:
        cs[CSA_M] = row[G_MX]
        cs[CSA_M + 1] = row[G_MY]
    al = cp[CA_ALPHA]
    cs[CSA_M] += al * (row[G_MX] - cs[CSA_M])
    cs[CSA_M + 1] += al * (row[G_MY] - cs[CSA_M + 1])
    z[4] = cs[CSA_M]
    z[5] = cs[CSA_M + 1]
    th_d, ph_d = amc_desired(z[4], z[5], cp)
    z[6] = th_d
    z[7] = ph_d
    deterministic = mode == AMC_DETERMINISTIC and ntab > 0
    kk = k if k < ntab else ntab - 1
    if deterministic:
        th_d = cp[CA_TAB + kk * N_TAB + 4]
        ph_d = cp[CA_TAB + kk * N_TAB + 5]
        z[6] = th_d
        z[7] = ph_d
    if cs[CSA_INIT] == 0.0:
        cs[CSA_INIT] = 1.0
        for j in range(N_Z):
            cs[CSA_PREV + j] = z[j]
    rate = np.empty(N_Z)
    for j in range(N_Z):
        # rate of change per sample, through the same low-pass as the moments
        cs[CSA_RATE + j] += al * (z[j] - cs[CSA_PREV + j] - cs[CSA_RATE + j])
        rate[j] = cs[CSA_RATE + j]
        cs[CSA_PREV + j] = z[j]
    rate_mode = mode == AMC_RATE and not deterministic
    for i in range(4):
        acc = 0.0
        for j in range(17):
            acc += cp[CA_K + i * 17 + j] * x[j]
        for j in range(6):
            acc += cp[CA_KW + i * 6 + j] * z[j]
        if deterministic:
            # exact preview sum over the window, precomputed from the known future
            acc += cp[CA_TAB + kk * N_TAB + i]
        elif rate_mode:
            for j in range(6):
                acc += cp[CA_FSUM + i * N_Z + j] * z[j] + cp[CA_FRATE + i * N_Z + j] * rate[j]
            # the extrapolated desired attitude, clipped to the limits of eq. (80)
            acc += amc_rate_attitude_ff(cp, i, 0, z[6], rate[6])
            acc += amc_rate_attitude_ff(cp, i, 1, z[7], rate[7])
        else:
            for j in range(N_Z):
                acc += cp[CA_FSUM + i * N_Z + j] * z[j]
        fmax = cp[CA_FMAX]
        cout[O_FACT + i] = min(max(acc, -fmax), fmax)
    cout[O_ROLL_REF] = ph_d
    cout[O_PITCH_REF] = th_d


@njit(cache=True)
def control_step(ctrl, k, t, dt, row, s, p, cp, cs, cout):
    """Update the held controller outputs ``cout`` at sample k (time t) from the measured signal
    ``row`` and the stage inputs ``s``. ESC and AMC run side by side when both bits are set."""
    if ctrl & CTRL_ESC:
        esc_step(t, dt, row, cp, cs, cout)
    if ctrl & CTRL_AMC:
        amc_step(k, row, s, cp, cs, cout)


@njit(cache=True)
def amc_desired_series(mx, my, cp, th_out, ph_out):
    """Eq. (80) along arrays of moments (N m) into th_out, ph_out (rad)."""
    for i in range(mx.size):
        th_out[i], ph_out[i] = amc_desired(mx[i], my[i], cp)


@njit(cache=True)
def lowpass_zero_lag(y, alpha):
    """Forward then backward first-order low-pass with factor ``alpha`` (in place)."""
    for i in range(1, y.size):
        y[i] = y[i - 1] + alpha * (y[i] - y[i - 1])
    for i in range(y.size - 2, -1, -1):
        y[i] = y[i + 1] + alpha * (y[i] - y[i + 1])


@njit(cache=True, parallel=True)
def amc_feedforward_batch(K4, A, G, ANp, S, Ft, npv, Z, OUT):
    """:func:`amc_feedforward` for every run b of Z (nb, n, 8) into OUT (nb, n, 4), in
    parallel (each run independent, so the result equals the single calls bit for bit)."""
    for b in prange(Z.shape[0]):
        amc_feedforward(K4, A, G, ANp, S, Ft, npv, Z[b], OUT[b])


@njit(cache=True)
def amc_feedforward(K4, A, G, ANp, S, Ft, npv, z, out):
    """Preview feed-forward along a known disturbance table z (n, 8) into out (n, 4):
    u_ff(k) = sum_{s < np} F_s z(k+1+s) + F_np z(k+np), F_s = K4 A^s G, samples past the end
    held (docs/amc.md). Evaluated by the backward recursion c(k) = G z(k+1) + A c(k+1) -
    A^np G z(k+1+np), u_ff(k) = K4 c(k) + F_np z(k+np), so a sample costs O(n_c^2) instead of
    O(np x 4 x 8). K4 (4, n_c), A = Acl' (n_c, n_c), G (n_c, 8), ANp = A^np, S = sum_{s<np} A^s,
    Ft = F_np (4, 8)."""
    n = z.shape[0]
    nc = A.shape[0]
    c = np.zeros(nc)
    cn = np.empty(nc)
    y = np.empty(nc)
    yl = np.empty(nc)
    for k in range(n - 1, -1, -1):
        if npv > 0:
            if k == n - 1:
                # every window sample is past the end: c = S G z(n-1)
                for i in range(nc):
                    acc = 0.0
                    for j in range(N_Z):
                        acc += G[i, j] * z[n - 1, j]
                    y[i] = acc
                for i in range(nc):
                    acc = 0.0
                    for j in range(nc):
                        acc += S[i, j] * y[j]
                    c[i] = acc
            else:
                kl = min(k + 1 + npv, n - 1)
                for i in range(nc):
                    a1 = 0.0
                    a2 = 0.0
                    for j in range(N_Z):
                        a1 += G[i, j] * z[k + 1, j]
                        a2 += G[i, j] * z[kl, j]
                    y[i] = a1
                    yl[i] = a2
                for i in range(nc):
                    acc = y[i]
                    for j in range(nc):
                        acc += A[i, j] * c[j] - ANp[i, j] * yl[j]
                    cn[i] = acc
                for i in range(nc):
                    c[i] = cn[i]
        kk = min(k + npv, n - 1)
        for i in range(4):
            acc = 0.0
            for j in range(nc):
                acc += K4[i, j] * c[j]
            for j in range(N_Z):
                acc += Ft[i, j] * z[kk, j]
            out[k, i] = acc


@njit(cache=True, parallel=True)
def amc_preview_tables(OUT, NVALID, rows, col_mx, col_my, dec, dt, roadv, alpha, mghr, mghp,
                       lim_r, lim_p, Z):
    """Deterministic preview tables from the logged signals of a previous pass, for the runs
    ``rows`` of OUT (nb, nrec, N_SIG) logged every ``dec`` samples, into Z (len(rows), n, 8):
    z = [road velocities (roadv, (n, 4)), M_x, M_y, theta_d, phi_d] per sample (eq. 71). The
    moments are interpolated linearly onto the samples (held after the run's last valid sample
    NVALID[b]), smoothed forward and backward by the AMC's first-order low-pass (factor alpha: no
    lag) and mapped to the desired attitude by eq. (80) (docs/amc.md)."""
    n = Z.shape[1]
    cp = np.zeros(CA_PITCH_LIM + 1)
    cp[CA_MGHR] = mghr
    cp[CA_MGHP] = mghp
    cp[CA_ROLL_LIM] = lim_r
    cp[CA_PITCH_LIM] = lim_p
    for q in prange(rows.size):
        b = rows[q]
        nrec = (int(NVALID[b]) - 1) // dec + 1
        if nrec < 1:
            nrec = 1
        z = Z[q]
        for k in range(n):
            for i in range(4):
                z[k, i] = roadv[k, i]
            pos = k / dec
            j = int(pos)
            if j >= nrec - 1:
                mx = OUT[b, nrec - 1, col_mx]
                my = OUT[b, nrec - 1, col_my]
            else:
                f = pos - j
                mx = OUT[b, j, col_mx] + f * (OUT[b, j + 1, col_mx] - OUT[b, j, col_mx])
                my = OUT[b, j, col_my] + f * (OUT[b, j + 1, col_my] - OUT[b, j, col_my])
            z[k, 4] = mx
            z[k, 5] = my
        for c in (4, 5):
            for k in range(1, n):
                z[k, c] = z[k - 1, c] + alpha * (z[k, c] - z[k - 1, c])
            for k in range(n - 2, -1, -1):
                z[k, c] = z[k + 1, c] + alpha * (z[k, c] - z[k + 1, c])
        for k in range(n):
            z[k, 6], z[k, 7] = amc_desired(z[k, 4], z[k, 5], cp)
