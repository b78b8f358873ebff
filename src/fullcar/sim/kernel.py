"""The compiled simulation loop: fixed-step RK4 (eqs. 83-84) over any plant, with sampled
controllers, event detection and logging. A single run is a batch of one (:func:`run_batch`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..control.kernels import (
    N_COUT,
    N_CSTATE,
    O_FACT,
    O_PITCH_REF,
    O_ROLL_REF,
    O_SURFACE,
    O_TORQUE,
    O_YAW_RATE_REF,
    control_step,
)
from ..models.corner import wheel_torque_slope
from ..models.full14 import rhs14
from ..models.horizontal7 import rhs7h
from ..models.layout import (
    A_ALPHA,
    A_AX,
    A_AY,
    A_DFXW,
    A_FACT,
    A_FX,
    A_FY,
    A_FZ,
    A_KAPPA,
    A_MX,
    A_MY,
    A_STEER,
    A_TORQUE,
    H_OMEGA,
    H_U,
    H_V,
    H_X,
    H_Y,
    H_YAW,
    H_YAW_RATE,
    IN_MU,
    IN_MX,
    IN_MY,
    IN_ROAD,
    IN_STEER,
    IN_TORQUE,
    L_PITCH,
    L_PITCH_RATE,
    L_ROLL,
    L_ROLL_RATE,
    L_ZC_DOT,
    L_ZS,
    L_ZT,
    L_ZU_DOT,
    N_AUX,
    N_STAGE,
    OMEGA,
    P_JW,
    P_RO,
    P_VLOW,
    P_XI,
    P_XT0,
    P_YI,
    PITCH,
    PITCH_RATE,
    POS_X,
    POS_Y,
    ROLL,
    ROLL_RATE,
    S_FACT,
    S_MU,
    S_MX,
    S_MY,
    S_ROADV,
    S_STEER,
    S_TORQUE,
    WU,
    XS,
    XT,
    YAW,
    YAW_RATE,
    U,
    V,
    W,
)
from ..models.vertical7 import rhs7v
from .signals import (
    G_ALPHA,
    G_AX,
    G_AY,
    G_BETA,
    G_FACT,
    G_FX,
    G_FY,
    G_FZ,
    G_KAPPA,
    G_MX,
    G_MY,
    G_OMEGA,
    G_PITCH,
    G_PITCH_RATE,
    G_PITCH_REF,
    G_ROLL,
    G_ROLL_RATE,
    G_ROLL_REF,
    G_SPEED,
    G_STEER,
    G_SURFACE,
    G_SUSP,
    G_TIME,
    G_TIRE,
    G_TORQUE,
    G_TORQUE_CMD,
    G_U,
    G_V,
    G_W,
    G_WU,
    G_X,
    G_Y,
    G_YAW,
    G_YAW_RATE,
    G_YAW_RATE_REF,
    N_SIG,
)

MODEL_14 = 0
MODEL_7H = 1
MODEL_7V = 2

EV_NONE = 0
EV_NAN = 1
EV_ROLL = 2
EV_PITCH = 3
EV_LIFTOFF = 4
EVENT_KINDS = {EV_NAN: "nan", EV_ROLL: "roll_limit", EV_PITCH: "pitch_limit",
               EV_LIFTOFF: "wheel_liftoff"}

# limits array layout: roll and pitch limits (rad), lift-off time (s), the lateral/yaw slip
# stiffness coefficient (lambda * speed, m/s^2), the speed-independent stiffest rate (wheel hop,
# 1/s) used to schedule sub-steps, and the |h lambda| allowed for RK4 stability
LIM_ROLL, LIM_PITCH, LIM_LIFTOFF_TIME, LIM_LAT_COEF, LIM_RATE0, LIM_STAB = range(6)
N_LIMITS = 6

# event record layout: kind, time, value, samples simulated
E_KIND, E_TIME, E_VALUE, E_NVALID = 0, 1, 2, 3
N_EVENT = 4

# per-run metrics, accumulated at every sample whatever is logged
(MT_MAX_ROLL, MT_MAX_PITCH, MT_MAX_YAW_RATE, MT_MAX_SPEED, MT_MIN_SPEED, MT_FINAL_U, MT_FINAL_V,
 MT_FINAL_YAW_RATE, MT_SUM_BETA2, MT_COUNT, MT_MAX_BETA, MT_MAX_AY, MT_FINAL_TIME) = range(13)
N_METRIC = 13
METRIC_NAMES = ("max_abs_roll", "max_abs_pitch", "max_abs_yaw_rate", "max_speed", "min_speed",
                "final_u", "final_v", "final_yaw_rate", "sum_beta2", "count", "max_abs_beta",
                "max_abs_ay", "final_time")


@njit(cache=True)
def _rhs(model, x, s, p, tire, tc, lin, dx, aux, reuse=False, full=False):
    if model == MODEL_14:
        rhs14(x, s, p, tire, tc, dx, aux, reuse, full)
    elif model == MODEL_7H:
        rhs7h(x, s, p, tire, tc, dx, aux, reuse, full)
    else:
        rhs7v(x, s, p, lin, dx, aux)


@njit(cache=True)
def _stage_inputs(t, tt, tab, hint, cout, s):
    """Interpolate the maneuver table at time t into the stage vector s, add held commands.

    Linear interpolation between table rows, held at the ends; the road velocity is the slope of
    the piecewise-linear road height. Returns the row index for the next call.
    """
    nk = tt.size
    k = hint
    while k < nk - 2 and tt[k + 1] <= t:
        k += 1
    while k > 0 and tt[k] > t:
        k -= 1
    t0 = tt[k]
    t1 = tt[k + 1]
    inside = t >= t0 and t < t1
    f = (t - t0) / (t1 - t0)
    if f < 0.0:
        f = 0.0
    elif f > 1.0:
        f = 1.0
    g = 1.0 - f
    s[S_STEER] = g * tab[k, IN_STEER] + f * tab[k + 1, IN_STEER]
    for i in range(4):
        s[S_TORQUE + i] = g * tab[k, IN_TORQUE + i] + f * tab[k + 1, IN_TORQUE + i] + cout[
            O_TORQUE + i
        ]
        s[S_FACT + i] = cout[O_FACT + i]
        s[S_MU + i] = g * tab[k, IN_MU + i] + f * tab[k + 1, IN_MU + i]
        if inside:
            s[S_ROADV + i] = (tab[k + 1, IN_ROAD + i] - tab[k, IN_ROAD + i]) / (t1 - t0)
        else:
            s[S_ROADV + i] = 0.0
    s[S_MX] = g * tab[k, IN_MX] + f * tab[k + 1, IN_MX]
    s[S_MY] = g * tab[k, IN_MY] + f * tab[k + 1, IN_MY]
    return k


@njit(cache=True)
def _fill_row(model, t, x, dx, aux, p, cout, row):
    """Write the logged signals of one sample (layout of :mod:`.signals`)."""
    for j in range(N_SIG):
        row[j] = math.nan
    row[G_TIME] = t
    if model == MODEL_14:
        u = x[U]
        v = x[V]
        row[G_X] = x[POS_X]
        row[G_Y] = x[POS_Y]
        row[G_W] = x[W]
        row[G_ROLL] = x[ROLL]
        row[G_PITCH] = x[PITCH]
        row[G_YAW] = x[YAW]
        row[G_ROLL_RATE] = x[ROLL_RATE]
        row[G_PITCH_RATE] = x[PITCH_RATE]
        row[G_YAW_RATE] = x[YAW_RATE]
        for i in range(4):
            row[G_OMEGA + i] = x[OMEGA + i]
            row[G_SUSP + i] = x[XS + i]
            row[G_TIRE + i] = x[XT + i]
            row[G_WU + i] = x[WU + i]
    elif model == MODEL_7H:
        u = x[H_U]
        v = x[H_V]
        row[G_X] = x[H_X]
        row[G_Y] = x[H_Y]
        row[G_YAW] = x[H_YAW]
        row[G_YAW_RATE] = x[H_YAW_RATE]
        for i in range(4):
            row[G_OMEGA + i] = x[H_OMEGA + i]
    else:
        u = math.nan
        v = math.nan
        row[G_W] = x[L_ZC_DOT]
        row[G_ROLL] = x[L_ROLL]
        row[G_PITCH] = x[L_PITCH]
        row[G_ROLL_RATE] = x[L_ROLL_RATE]
        row[G_PITCH_RATE] = x[L_PITCH_RATE]
        for i in range(4):
            row[G_SUSP + i] = x[L_ZS + i]
            row[G_TIRE + i] = x[L_ZT + i]
            row[G_WU + i] = x[L_ZU_DOT + i]
    row[G_U] = u
    row[G_V] = v
    row[G_SPEED] = math.sqrt(u * u + v * v)
    row[G_BETA] = math.atan2(v, abs(u)) if u == u else math.nan
    row[G_AX] = aux[A_AX]
    row[G_AY] = aux[A_AY]
    row[G_STEER] = aux[A_STEER]
    row[G_MX] = aux[A_MX]
    row[G_MY] = aux[A_MY]
    for i in range(4):
        row[G_FZ + i] = aux[A_FZ + i]
        row[G_FX + i] = aux[A_FX + i]
        row[G_FY + i] = aux[A_FY + i]
        row[G_ALPHA + i] = aux[A_ALPHA + i]
        row[G_KAPPA + i] = aux[A_KAPPA + i]
        row[G_TORQUE + i] = aux[A_TORQUE + i]
        row[G_TORQUE_CMD + i] = cout[O_TORQUE + i]
        row[G_FACT + i] = aux[A_FACT + i]
    row[G_YAW_RATE_REF] = cout[O_YAW_RATE_REF]
    row[G_SURFACE] = cout[O_SURFACE]
    row[G_ROLL_REF] = cout[O_ROLL_REF]
    row[G_PITCH_REF] = cout[O_PITCH_REF]


@njit(cache=True)
def _accumulate(k, row, mt):
    """Running metrics of one sample (NaN signals of a plant are skipped)."""
    a = abs(row[G_ROLL])
    if a > mt[MT_MAX_ROLL]:
        mt[MT_MAX_ROLL] = a
    a = abs(row[G_PITCH])
    if a > mt[MT_MAX_PITCH]:
        mt[MT_MAX_PITCH] = a
    a = abs(row[G_YAW_RATE])
    if a > mt[MT_MAX_YAW_RATE]:
        mt[MT_MAX_YAW_RATE] = a
    sp = row[G_SPEED]
    if sp > mt[MT_MAX_SPEED]:
        mt[MT_MAX_SPEED] = sp
    if sp < mt[MT_MIN_SPEED]:
        mt[MT_MIN_SPEED] = sp
    b = row[G_BETA]
    if b == b:
        mt[MT_SUM_BETA2] += b * b
        if abs(b) > mt[MT_MAX_BETA]:
            mt[MT_MAX_BETA] = abs(b)
    a = abs(row[G_AY])
    if a > mt[MT_MAX_AY]:
        mt[MT_MAX_AY] = a
    mt[MT_COUNT] = k + 1
    mt[MT_FINAL_U] = row[G_U]
    mt[MT_FINAL_V] = row[G_V]
    mt[MT_FINAL_YAW_RATE] = row[G_YAW_RATE]
    mt[MT_FINAL_TIME] = row[G_TIME]


@njit(cache=True)
def auto_substeps(dt, x, model, p, limits):
    """Number of RK4 sub-steps for the next sample so that h * lambda <= LIM_STAB.

    The wheel spins are integrated exponentially with their local stiffness
    (:func:`_spin_rates`), stable and accurate at any step, so the stiffest modes left to classic
    RK4 are the lateral and yaw slip modes, lambda ~ C_y,total (1/m_T + x_i^2/J_z) /
    max(u_min, v_low) (LIM_LAT_COEF / speed), and the wheel hop (LIM_RATE0). A 5 ms sample is one
    step at any speed for the presets (docs/models.md).
    """
    if model == MODEL_7V:
        return max(1, int(math.ceil(dt * limits[LIM_RATE0] / limits[LIM_STAB])))
    if model == MODEL_14:
        u_min = abs(x[U]) - abs(x[YAW_RATE]) * 1.0
    else:
        u_min = abs(x[H_U]) - abs(x[H_YAW_RATE]) * 1.0
    vlow = p[P_VLOW]
    if not (u_min > vlow):
        u_min = vlow
    lam = limits[LIM_LAT_COEF] / u_min + limits[LIM_RATE0]
    n = int(math.ceil(dt * lam / limits[LIM_STAB]))
    if n < 1:
        n = 1
    return n


@njit(cache=True)
def _phis(z):
    """phi_1, phi_2, phi_3 of the exponential integrators, phi_k(z) = sum_j z^j / (j + k)!,
    and exp(z); Taylor series for |z| < 1 (no cancellation), closed forms otherwise."""
    if abs(z) < 1.0:
        # phi_3 = sum_j z^j / (j + 3)!, j = 0..16 (terms fall below 1e-16), then
        # phi_k = 1/k! + z phi_(k+1)
        term = 1.0 / 6.0
        p3 = term
        for j in range(1, 17):
            term *= z / (j + 3)
            p3 += term
        p2 = 0.5 + z * p3
        p1 = 1.0 + z * p2
        ez = 1.0 + z * p1
    else:
        ez = math.exp(z)
        p1 = (ez - 1.0) / z
        p2 = (p1 - 1.0) / z
        p3 = (p2 - 0.5) / z
    return p1, p2, p3, ez


@njit(cache=True)
def _spin_rates(model, x, s, p, aux, widx, lam, tw, tu, tv, tr):
    """Linear parts and coordinates of the four wheel-spin modes for the exponential step.

    The stiff coordinate of wheel i is its slip velocity with the geometry frozen at the step
    start, sigma_i = R_i omega_i - (cos d_i (u - r y_i) + sin d_i (v + r x_i)), i.e.
    sigma_i = tw_i omega_i - tu_i u - tv_i v + tr_i r (eqs. 28, 45: R_i the loaded radius, d_i the
    steer angle of the corner). It is a linear change of variables, constant over the step, so the
    method stays one Runge-Kutta scheme; in sigma the forcing of the stiff mode is the slowly
    varying slip equilibrium rather than the vehicle's deceleration, which keeps the stages
    accurate in quasi-static braking. lambda_i is the wheel's local spin stiffness
    -d(omega_i')/d(omega_i) at the step start: the tire's R dFx/domega stored by the first-stage
    evaluation (aux, ``full=True``) minus the brake fade (:func:`wheel_torque_slope`).
    Writes widx (4,) state indices of the wheel speeds, lam (4,) 1/s, tw, tu, tv, tr (4,).
    Returns the state indices (iu, iv, ir) of u, v, r, or iu = -1 for a plant without wheels.
    """
    if model == MODEL_7V:
        return -1, -1, -1
    if model == MODEL_14:
        iu = U
        iv = V
        ir = YAW_RATE
        o = OMEGA
    else:
        iu = H_U
        iv = H_V
        ir = H_YAW_RATE
        o = H_OMEGA
    delta = s[S_STEER]
    cd = math.cos(delta)
    sd = math.sin(delta)
    for i in range(4):
        widx[i] = o + i
        xi = p[P_XI + i]
        yi = p[P_YI + i]
        c = cd if i < 2 else 1.0
        sn = sd if i < 2 else 0.0
        radius = p[P_RO] - (x[XT + i] if model == MODEL_14 and x[XT + i] > 0.0 else 0.0)
        if model == MODEL_7H:
            radius = p[P_RO] - p[P_XT0 + i]
        tw[i] = radius
        tu[i] = c
        tv[i] = sn
        tr[i] = c * yi - sn * xi
        # lambda = -d(omega')/d(omega) of eq. (21): tire slope (from the first-stage
        # evaluation, aux) minus the brake fade
        dtau = wheel_torque_slope(s[S_TORQUE + i], x[o + i], aux[A_FZ + i], radius, p)
        lam[i] = (aux[A_DFXW + i] - dtau) / p[P_JW]
    return iu, iv, ir


@njit(cache=True, inline="always")
def _sigma(y, i, widx, tw, tu, tv, tr, iu, iv, ir):
    """Slip-velocity coordinate of wheel i (see :func:`_spin_rates`) of a state or derivative."""
    return tw[i] * y[widx[i]] - tu[i] * y[iu] - tv[i] * y[iv] + tr[i] * y[ir]


@njit(cache=True, inline="always")
def _set_omega(y, i, sig, widx, tw, tu, tv, tr, iu, iv, ir):
    """Write the wheel speed of wheel i into y so that its slip coordinate equals sig."""
    y[widx[i]] = (sig + tu[i] * y[iu] + tv[i] * y[iv] - tr[i] * y[ir]) / tw[i]


@njit(cache=True)
def run_single(model, tire, ctrl, x0, p, tc, lin, tt, tab, dt, nsub, nout, cp, limits,
               out, xout, ev, mt, dec):
    """Integrate one run of ``nout`` samples spaced ``dt`` apart; log every ``dec``-th sample
    into out/xout (``dec`` = 0 logs nothing: metrics only) and accumulate metrics in mt.

    RK4 with ``nsub`` sub-steps per sample (h = dt / nsub; 0: scheduled by :func:`auto_substeps`),
    exponential (ETDRK4) on the stiff wheel-spin modes; the maneuver inputs are interpolated at
    every stage time, controller commands are computed at each sample and held. out: (nout, N_SIG)
    signals; xout: (nout, nx) states; ev: (N_EVENT,) event record. Rows after an event stay NaN.
    mt: (N_METRIC,) metrics (maxima, final values, sum of beta^2 for the RMS).
    """
    nx = x0.size
    x = x0.copy()
    xt = np.empty(nx)
    k1 = np.empty(nx)
    k2 = np.empty(nx)
    k3 = np.empty(nx)
    k4 = np.empty(nx)
    aux = np.zeros(N_AUX)
    s = np.zeros(N_STAGE)
    cs = np.zeros(N_CSTATE)
    cout = np.zeros(N_COUT)
    row = np.empty(N_SIG)
    widx = np.zeros(4, dtype=np.int64)
    lam = np.zeros(4)
    ce1 = np.zeros(4)
    ce2 = np.zeros(4)
    ca = np.zeros(4)
    cb = np.zeros(4)
    cc1 = np.zeros(4)
    cc2 = np.zeros(4)
    cf1 = np.zeros(4)
    cf2 = np.zeros(4)
    cf3 = np.zeros(4)
    n1 = np.zeros(4)
    n2 = np.zeros(4)
    n3 = np.zeros(4)
    xa = np.zeros(4)
    xb = np.zeros(4)
    xc = np.zeros(4)
    xw = np.zeros(4)
    sg0 = np.zeros(4)
    tw = np.ones(4)
    tu = np.zeros(4)
    tv = np.zeros(4)
    tr = np.zeros(4)
    h = dt
    hint = 0
    lift = 0
    ev[E_KIND] = EV_NONE
    ev[E_TIME] = math.nan
    ev[E_VALUE] = math.nan
    ev[E_NVALID] = nout
    for c in range(N_METRIC):
        mt[c] = 0.0
    mt[MT_MIN_SPEED] = math.inf
    for j in range(out.shape[0]):
        for c in range(out.shape[1]):
            out[j, c] = math.nan
    for k in range(nout):
        t = k * dt
        hint = _stage_inputs(t, tt, tab, hint, cout, s)
        _rhs(model, x, s, p, tire, tc, lin, k1, aux, False, True)
        if ctrl != 0:
            _fill_row(model, t, x, k1, aux, p, cout, row)
            control_step(ctrl, k, t, dt, row, s, p, cp, cs, cout)
            hint = _stage_inputs(t, tt, tab, hint, cout, s)
            _rhs(model, x, s, p, tire, tc, lin, k1, aux, True, True)
        _fill_row(model, t, x, k1, aux, p, cout, row)
        if dec > 0 and k % dec == 0:
            kr = k // dec
            for c in range(N_SIG):
                out[kr, c] = row[c]
            for c in range(nx):
                xout[kr, c] = x[c]
        _accumulate(k, row, mt)
        # validity checks
        kind = EV_NONE
        value = 0.0
        for c in range(nx):
            if not math.isfinite(x[c]):
                kind = EV_NAN
                value = c
                break
        if kind == EV_NONE and abs(row[G_ROLL]) > limits[LIM_ROLL]:
            kind = EV_ROLL
            value = row[G_ROLL]
        if kind == EV_NONE and abs(row[G_PITCH]) > limits[LIM_PITCH]:
            kind = EV_PITCH
            value = row[G_PITCH]
        if kind == EV_NONE and model == MODEL_14:
            airborne = False
            for i in range(4):
                if row[G_FZ + i] <= 0.0:
                    airborne = True
                    value = i
            lift = lift + 1 if airborne else 0
            if lift * dt > limits[LIM_LIFTOFF_TIME]:
                kind = EV_LIFTOFF
        if kind != EV_NONE:
            ev[E_KIND] = kind
            ev[E_TIME] = t
            ev[E_VALUE] = value
            ev[E_NVALID] = k + 1
            return
        if k == nout - 1:
            break
        ns = nsub
        if ns <= 0:
            ns = auto_substeps(dt, x, model, p, limits)
        h = dt / ns
        for jsub in range(ns):
            ts = t + jsub * h
            if jsub > 0:
                hint = _stage_inputs(ts, tt, tab, hint, cout, s)
                _rhs(model, x, s, p, tire, tc, lin, k1, aux, False, True)
            # exponential RK4 (Krogstad 2005) on the wheels' slip coordinates sigma with the
            # linear part -lambda_i; classic RK4 on every other state (the same method with a
            # zero linear part); the wheel speeds follow from sigma and the stage's u, v, r
            iu, iv, ir = _spin_rates(model, x, s, p, aux, widx, lam, tw, tu, tv, tr)
            spin = iu >= 0
            if spin:
                for i in range(4):
                    z = -lam[i] * h
                    p1h, p2h, _, e2 = _phis(0.5 * z)
                    p1, p2, p3, e1 = _phis(z)
                    ce2[i] = e2
                    ca[i] = 0.5 * h * p1h
                    cb[i] = h * p2h
                    cc1[i] = h * p1
                    cc2[i] = 2.0 * h * p2
                    ce1[i] = e1
                    cf1[i] = h * (p1 - 3.0 * p2 + 4.0 * p3)
                    cf2[i] = h * (p2 - 2.0 * p3)
                    cf3[i] = h * (4.0 * p3 - p2)
                    sg0[i] = _sigma(x, i, widx, tw, tu, tv, tr, iu, iv, ir)
            hint = _stage_inputs(ts + 0.5 * h, tt, tab, hint, cout, s)
            for c in range(nx):
                xt[c] = x[c] + 0.5 * h * k1[c]
            if spin:
                for i in range(4):
                    n1[i] = _sigma(k1, i, widx, tw, tu, tv, tr, iu, iv, ir) + lam[i] * sg0[i]
                    xa[i] = ce2[i] * sg0[i] + ca[i] * n1[i]
                    _set_omega(xt, i, xa[i], widx, tw, tu, tv, tr, iu, iv, ir)
            _rhs(model, xt, s, p, tire, tc, lin, k2, aux)
            for c in range(nx):
                xt[c] = x[c] + 0.5 * h * k2[c]
            if spin:
                for i in range(4):
                    n2[i] = _sigma(k2, i, widx, tw, tu, tv, tr, iu, iv, ir) + lam[i] * xa[i]
                    xb[i] = ce2[i] * sg0[i] + ca[i] * n1[i] + cb[i] * (n2[i] - n1[i])
                    _set_omega(xt, i, xb[i], widx, tw, tu, tv, tr, iu, iv, ir)
            _rhs(model, xt, s, p, tire, tc, lin, k3, aux)
            hint = _stage_inputs(ts + h, tt, tab, hint, cout, s)
            for c in range(nx):
                xt[c] = x[c] + h * k3[c]
            if spin:
                for i in range(4):
                    n3[i] = _sigma(k3, i, widx, tw, tu, tv, tr, iu, iv, ir) + lam[i] * xb[i]
                    xc[i] = ce1[i] * sg0[i] + cc1[i] * n1[i] + cc2[i] * (n3[i] - n1[i])
                    _set_omega(xt, i, xc[i], widx, tw, tu, tv, tr, iu, iv, ir)
            _rhs(model, xt, s, p, tire, tc, lin, k4, aux)
            if spin:
                for i in range(4):
                    n4 = _sigma(k4, i, widx, tw, tu, tv, tr, iu, iv, ir) + lam[i] * xc[i]
                    xw[i] = ce1[i] * sg0[i] + cf1[i] * n1[i] + 2.0 * cf2[i] * (n2[i] + n3[i]) \
                        + cf3[i] * n4
            for c in range(nx):
                x[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c])
            if spin:
                for i in range(4):
                    _set_omega(x, i, xw[i], widx, tw, tu, tv, tr, iu, iv, ir)


@njit(cache=True, parallel=True)
def run_batch(model, tire, ctrl, X0, P, tc, lin, tt, tab, dt, nsub, nout, CP, limits,
              OUT, XOUT, EV, MT, dec):
    """Run every row of X0 (nb, nx) with parameters P (nb, N_PARAM) and controller parameters
    CP (nb, ncp) in parallel; outputs OUT (nb, nrec, N_SIG), XOUT (nb, nrec, nx),
    EV (nb, N_EVENT), MT (nb, N_METRIC). Each run is independent and deterministic, so the
    results do not depend on the thread count."""
    for b in prange(X0.shape[0]):
        run_single(model, tire, ctrl, X0[b], P[b], tc, lin, tt, tab, dt, nsub, nout, CP[b],
                   limits, OUT[b], XOUT[b], EV[b], MT[b], dec)


@njit(cache=True)
def rhs_eval(model, tire, x, s, p, tc, lin):
    """Derivative and auxiliary outputs at one state, for equilibrium solving and solve_ivp."""
    dx = np.empty(x.size)
    aux = np.zeros(N_AUX)
    _rhs(model, x, s, p, tire, tc, lin, dx, aux, False, True)
    return dx, aux
