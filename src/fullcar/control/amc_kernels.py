"""Compiled attitude motion control (thesis section 3.2): the desired attitude of eq. (80) and the
LQ tracking law with preview, one step per sample. Reads the measured signal row (``G_*``) and
the stage inputs (road velocities), writes the active forces (``O_FACT``), keeps memory in ``cs``
(``CS_AMC_*``); parameters in ``cp`` (``CA_*`` and the tails after ``CA_TAB``)."""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..layouts.control import CA_ACT_A
from ..layouts.control import CA_ACT_POWER
from ..layouts.control import CA_ACT_RATE
from ..layouts.control import CA_ACT_ZS
from ..layouts.control import CA_ALPHA
from ..layouts.control import CA_ATT_RATE
from ..layouts.control import CA_AY_MAX
from ..layouts.control import CA_EST
from ..layouts.control import CA_FMAX
from ..layouts.control import CA_FRATE
from ..layouts.control import CA_FSUM
from ..layouts.control import CA_K
from ..layouts.control import CA_KW
from ..layouts.control import CA_MGHP
from ..layouts.control import CA_MGHR
from ..layouts.control import CA_MHR
from ..layouts.control import CA_MODE
from ..layouts.control import CA_NP
from ..layouts.control import CA_NTAB
from ..layouts.control import CA_PITCH_LIM
from ..layouts.control import CA_ROLL_LIM
from ..layouts.control import CA_SLIDE_BETA
from ..layouts.control import CA_SLIDE_OFF
from ..layouts.control import CA_SLIDE_ON
from ..layouts.control import CA_TAB
from ..layouts.control import CA_XS0
from ..layouts.control import CA_XT0
from ..layouts.control import CS_AMC_F
from ..layouts.control import CS_AMC_FADE
from ..layouts.control import CS_AMC_INIT
from ..layouts.control import CS_AMC_MX
from ..layouts.control import CS_AMC_MY
from ..layouts.control import CS_AMC_PH
from ..layouts.control import CS_AMC_PREV
from ..layouts.control import CS_AMC_RATE
from ..layouts.control import CS_AMC_TH
from ..layouts.control import N_TAB
from ..layouts.control import N_Z
from ..layouts.control import O_FACT
from ..layouts.control import O_FACT_CMD
from ..layouts.control import O_PITCH_REF
from ..layouts.control import O_ROLL_REF
from ..layouts.control import TB_PHI
from ..layouts.control import TB_THETA
from ..layouts.control import TB_UFF
from ..layouts.control import Z_MX
from ..layouts.control import Z_MY
from ..layouts.control import Z_PHI
from ..layouts.control import Z_ROADV
from ..layouts.control import Z_THETA
from ..layouts.plant import L_ZS
from ..layouts.plant import L_ZT
from ..layouts.plant import MODEL_7V
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_DIST
from ..layouts.plant import N_STATE_7V
from ..layouts.plant import S_ROADV
from ..layouts.signals import G_AY
from ..layouts.signals import G_BETA
from ..layouts.signals import G_MX
from ..layouts.signals import G_MY
from ..layouts.signals import G_U
from ..layouts.signals import G_YAW_RATE
from ..layouts.signals import MAP_SIGNAL
from ..layouts.signals import MAP_STATE
from ..layouts.signals import STATE_SIGNALS
from .amc_limits import actuate
from .amc_limits import govern
from .amc_limits import slide_gain

AMC_DETERMINISTIC = 0
AMC_RATE = 1
AMC_HOLD = 2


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
def moment_estimates(mx_centripetal, my, ay, cp):
    """The disturbance moments of eq. (71) the AMC acts on (N m): M_x = h_r m a with a the sprung
    mass's centripetal acceleration u r (``est`` 0, the thesis's reading), the measured lateral
    acceleration a_y (``est`` 1), or u r checked against a_y (``est`` 2: u r where both agree in
    sign and it is the smaller, a_y otherwise); M_y = -h_p m a_x; both bounded by what friction
    allows, |a| <= mu g. mx_centripetal, my: the logged h_r m u r and -h_p m a_x (N m); ay in
    m/s^2 (NaN on the 7-DOF vertical plant, whose moments are inputs: then they are used)."""
    if cp[CA_EST] == 0.0 or ay != ay:  # no measured acceleration: the moment is an input
        mx = mx_centripetal
    elif cp[CA_EST] == 1.0:
        mx = cp[CA_MHR] * ay
    else:  # the centripetal estimate checked against the measured acceleration
        ac = mx_centripetal / cp[CA_MHR]
        mx = cp[CA_MHR] * (ay if ac * ay <= 0.0 else (ac if abs(ac) < abs(ay) else ay))
    lim_x = cp[CA_MHR] * cp[CA_AY_MAX]
    lim_y = cp[CA_MGHP] / cp[CA_MGHR] * lim_x  # m h_p mu g
    return min(max(mx, -lim_x), lim_x), min(max(my, -lim_y), lim_y)


@njit(cache=True, inline="always")
def shape_attitude(target, last, cp):
    """The desired attitude moves towards ``target`` by at most ``att_rate`` per sample (rad), so
    that eq. (80)'s saturated reference cannot drive a limit cycle; 0 disables the shaping."""
    step = cp[CA_ATT_RATE]
    if step <= 0.0:
        return target
    return last + min(max(target - last, -step), step)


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


@njit(cache=True, inline="always")
def _rate_attitude_term(cp, i, c, z, rate, m, edge):
    """Actuator i's share of :func:`amc_rate_attitude_ff` for channel c, given the clip count
    ``m`` and the limit ``edge`` of :func:`_clip_count` (the same for the four actuators)."""
    npv = int(cp[CA_NP])
    w = npv + 2
    base = CA_TAB + int(cp[CA_NTAB]) * N_TAB
    o0 = base + (2 * c) * N_CORNERS * w + i * w  # C0 block of channel c, row i
    o1 = o0 + N_CORNERS * w  # C1 block of channel c, row i
    whole = npv + 1  # C0[i, np + 1]: the sum over the whole window
    return z * cp[o0 + m] + rate * cp[o1 + m] + edge * (cp[o0 + whole] - cp[o0 + m])


@njit(cache=True, inline="always")
def _channel_clip(cp, c, z, rate):
    """:func:`_clip_count` of attitude channel c (0: theta_d at the pitch limit, 1: phi_d at the
    roll limit)."""
    lim = cp[CA_PITCH_LIM] if c == 0 else cp[CA_ROLL_LIM]
    return _clip_count(z, rate, lim, int(cp[CA_NP]))


@njit(cache=True)
def amc_rate_attitude_ff(cp, i, c, z, rate):
    """Rate-mode preview feed-forward of actuator i from attitude channel c (0: theta_d, 1:
    phi_d): sum_s F_s[i, Z_THETA + c] clip(z + a_s rate, -lim, lim) over the window, from the
    cumulative gains stored after the deterministic table (O(1); docs/amc.md)."""
    m, edge = _channel_clip(cp, c, z, rate)
    return _rate_attitude_term(cp, i, c, z, rate, m, edge)


@njit(cache=True)
def amc_step(k, row, s, cp, cs, cout):
    """LQ tracking with preview (eqs. 73-76, derivation in docs/amc.md):
    u = K1 x + K3 w + sum_j F_j z(k+1+j) + F_tail z(k+Np), clipped to the actuator limit and
    passed through the actuator model (:func:`~.amc_limits.actuate`; ideal for the thesis's
    AMC); eq. (80)'s targets pass the travel governor (:func:`~.amc_limits.govern`; off for
    the thesis's AMC).
    With known future disturbances the preview sum is precomputed per sample (table); with held
    or extrapolated ones it reduces to two 4 x 8 products, so a step costs O(4 x 17). The
    extrapolated desired attitude (rate mode) is clipped to the roll and pitch limits, through
    cumulative sums of the gains (O(1) per channel).

    x is the 17-state of eq. (13) measured from the plant, with the static suspension and tire
    compressions removed (eqs. 88-89); w = [road velocities, M_x, M_y] (eq. 71).
    """
    ntab = int(cp[CA_NTAB])
    mode = int(cp[CA_MODE])
    x = np.empty(N_STATE_7V)
    for q in range(STATE_SIGNALS.shape[1]):  # the 7-DOF vertical state is measured by name
        j = STATE_SIGNALS[MODEL_7V, q, MAP_STATE]
        if j < 0:
            break
        x[j] = row[STATE_SIGNALS[MODEL_7V, q, MAP_SIGNAL]]
    for i in range(N_CORNERS):
        x[L_ZS + i] -= cp[CA_XS0 + i]
        x[L_ZT + i] -= cp[CA_XT0 + i]
    z = np.empty(N_Z)
    for i in range(N_CORNERS):
        z[Z_ROADV + i] = s[S_ROADV + i]
    # measured moments through a first-order low-pass (the moment estimate): the tire forces
    # also react to the body's own tilting, which must not feed back into eq. (80) at once
    mx, my = moment_estimates(row[G_MX], row[G_MY], row[G_AY], cp)
    if cs[CS_AMC_INIT] == 0.0:
        cs[CS_AMC_MX] = mx
        cs[CS_AMC_MY] = my
    al = cp[CA_ALPHA]
    cs[CS_AMC_MX] += al * (mx - cs[CS_AMC_MX])
    cs[CS_AMC_MY] += al * (my - cs[CS_AMC_MY])
    z[Z_MX] = cs[CS_AMC_MX]
    z[Z_MY] = cs[CS_AMC_MY]
    deterministic = mode == AMC_DETERMINISTIC and ntab > 0
    kk = k if k < ntab else ntab - 1
    if deterministic:  # eq. (80), governed and shaped, is in the table
        th_d = cp[CA_TAB + kk * N_TAB + TB_THETA]
        ph_d = cp[CA_TAB + kk * N_TAB + TB_PHI]
    else:
        th_d, ph_d = amc_desired(z[Z_MX], z[Z_MY], cp)
        th_d, ph_d = govern(th_d, ph_d, z[Z_MX], z[Z_MY], cp)
        if cs[CS_AMC_INIT] == 0.0:
            cs[CS_AMC_TH] = th_d
            cs[CS_AMC_PH] = ph_d
        th_d = shape_attitude(th_d, cs[CS_AMC_TH], cp)
        ph_d = shape_attitude(ph_d, cs[CS_AMC_PH], cp)
        cs[CS_AMC_TH] = th_d
        cs[CS_AMC_PH] = ph_d
    z[Z_THETA] = th_d
    z[Z_PHI] = ph_d
    if cs[CS_AMC_INIT] == 0.0:
        cs[CS_AMC_INIT] = 1.0
        for j in range(N_Z):
            cs[CS_AMC_PREV + j] = z[j]
    rate = np.empty(N_Z)
    for j in range(N_Z):
        # rate of change per sample, through the same low-pass as the moments
        cs[CS_AMC_RATE + j] += al * (z[j] - cs[CS_AMC_PREV + j] - cs[CS_AMC_RATE + j])
        rate[j] = cs[CS_AMC_RATE + j]
        cs[CS_AMC_PREV + j] = z[j]
    rate_mode = mode == AMC_RATE and not deterministic
    m_th, e_th, m_ph, e_ph = 0, 0.0, 0, 0.0
    if rate_mode:  # where each attitude channel's extrapolation meets its limit
        m_th, e_th = _channel_clip(cp, 0, z[Z_THETA], rate[Z_THETA])
        m_ph, e_ph = _channel_clip(cp, 1, z[Z_PHI], rate[Z_PHI])
    fade = slide_gain(row[G_BETA], row[G_U], row[G_YAW_RATE], cp)
    if cp[CA_SLIDE_BETA] > 0.0:  # the share falls by slide_off, rises by slide_on per sample
        if cs[CS_AMC_FADE] == 0.0 and k == 0:
            cs[CS_AMC_FADE] = fade
        fade = min(max(fade, cs[CS_AMC_FADE] - cp[CA_SLIDE_OFF]),
                   cs[CS_AMC_FADE] + cp[CA_SLIDE_ON])
        cs[CS_AMC_FADE] = fade
    for i in range(N_CORNERS):
        acc = 0.0
        for j in range(N_STATE_7V):
            acc += cp[CA_K + i * N_STATE_7V + j] * x[j]
        for j in range(N_DIST):  # z starts with w
            acc += cp[CA_KW + i * N_DIST + j] * z[j]
        if deterministic:
            # exact preview sum over the window, precomputed from the known future
            acc += cp[CA_TAB + kk * N_TAB + TB_UFF + i]
        elif rate_mode:
            for j in range(N_DIST):
                acc += cp[CA_FSUM + i * N_Z + j] * z[j] + cp[CA_FRATE + i * N_Z + j] * rate[j]
            # the extrapolated desired attitude, clipped to the limits of eq. (80)
            acc += _rate_attitude_term(cp, i, 0, z[Z_THETA], rate[Z_THETA], m_th, e_th)
            acc += _rate_attitude_term(cp, i, 1, z[Z_PHI], rate[Z_PHI], m_ph, e_ph)
        else:
            for j in range(N_Z):
                acc += cp[CA_FSUM + i * N_Z + j] * z[j]
        fmax = cp[CA_FMAX]
        cmd = min(max(acc, -fmax), fmax) * fade
        cout[O_FACT_CMD + i] = cmd
        if cp[CA_ACT_A] > 0.0 or cp[CA_ACT_RATE] > 0.0 or cp[CA_ACT_POWER] > 0.0:
            xs_dot = 0.0  # the suspension's compression rate, from the measured state
            for j in range(N_STATE_7V):
                xs_dot += cp[CA_ACT_ZS + i * N_STATE_7V + j] * x[j]
            cmd = actuate(cmd, cs[CS_AMC_F + i], xs_dot, cp)
        cs[CS_AMC_F + i] = cmd
        cout[O_FACT + i] = cmd
    cout[O_ROLL_REF] = ph_d
    cout[O_PITCH_REF] = th_d
