"""The path-following driver's compiled step (docs/drivers.md):
a lateral law (a point follower on a sentinel, or MacAdam's optimal preview with a linear
bicycle model), a first-order steering lag, a steer-rate and a steer limit, and a PI speed
control that can release at a path station (coasting).

The driver reads the logged signals of the sample (``G_*``: global position, yaw, velocities),
its parameters from the last ``N_CD`` elements of the controller vector (``CD_*``) and the path
table (n, ``N_PATH``) at ``CD_PATH_AT``; it writes the road-wheel steer ``O_STEER`` and the
per-wheel torques ``O_DRIVE``, which the stage inputs add to the maneuver's.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..layouts.control import CD_ACCEL
from ..layouts.control import CD_CF
from ..layouts.control import CD_CR
from ..layouts.control import CD_FMAX_F
from ..layouts.control import CD_FMAX_R
from ..layouts.control import CD_IZ
from ..layouts.control import CD_KD
from ..layouts.control import CD_KI
from ..layouts.control import CD_KIV
from ..layouts.control import CD_KP
from ..layouts.control import CD_KPV
from ..layouts.control import CD_LAG
from ..layouts.control import CD_LAW
from ..layouts.control import CD_LF
from ..layouts.control import CD_LOOKAHEAD
from ..layouts.control import CD_LOOKAHEAD_TIME
from ..layouts.control import CD_LR
from ..layouts.control import CD_MASS
from ..layouts.control import CD_MAX_BRAKE
from ..layouts.control import CD_MAX_DRIVE
from ..layouts.control import CD_MAX_RATE
from ..layouts.control import CD_MAX_SLIP
from ..layouts.control import CD_MAX_STEER
from ..layouts.control import CD_NPATH
from ..layouts.control import CD_NPOINTS
from ..layouts.control import CD_PATH_AT
from ..layouts.control import CD_PEAK_SLIP
from ..layouts.control import CD_PREVIEW
from ..layouts.control import CD_RAMP
from ..layouts.control import CD_RELEASE
from ..layouts.control import CD_SPEED_ON
from ..layouts.control import CD_V_REF
from ..layouts.control import CD_WHEELBASE
from ..layouts.control import CD_XREF
from ..layouts.control import CS_DRV_HINT
from ..layouts.control import CS_DRV_INIT
from ..layouts.control import CS_DRV_INT
from ..layouts.control import CS_DRV_OFF
from ..layouts.control import CS_DRV_PREV
from ..layouts.control import CS_DRV_STEER
from ..layouts.control import CS_DRV_V0
from ..layouts.control import CS_DRV_VINT
from ..layouts.control import N_CD
from ..layouts.control import N_PATH
from ..layouts.control import O_DRIVE
from ..layouts.control import O_STEER
from ..layouts.control import PT_S
from ..layouts.control import PT_X
from ..layouts.control import PT_Y
from ..layouts.plant import N_CORNERS
from ..layouts.signals import G_U
from ..layouts.signals import G_V
from ..layouts.signals import G_X
from ..layouts.signals import G_Y
from ..layouts.signals import G_YAW
from ..layouts.signals import G_YAW_RATE

DRV_POINT = 0
DRV_MACADAM = 1
"""Lateral law codes."""
RK4_PER_POINT = 4
"""RK4 steps of the preview model between two preview points."""
NL_ITERATIONS = 3
"""Gauss-Newton steps of the optimal preview with saturating axle forces."""
NL_SECANT = 0.01
"""rad: the steer change over which the saturating model's sensitivity is taken."""


@njit(cache=True)
def _seg(cp, at, n, k, px, py):
    """Squared distance from (px, py) to path segment k, and the fraction along it (the first
    and last segments extend the path beyond its ends as straight lines)."""
    i = at + k * N_PATH
    ax = cp[i + PT_X]
    ay = cp[i + PT_Y]
    dx = cp[i + N_PATH + PT_X] - ax
    dy = cp[i + N_PATH + PT_Y] - ay
    ll = dx * dx + dy * dy
    f = ((px - ax) * dx + (py - ay) * dy) / ll if ll > 0.0 else 0.0
    if k > 0:
        f = max(f, 0.0)
    if k < n - 2:
        f = min(f, 1.0)
    ex = ax + f * dx - px
    ey = ay + f * dy - py
    return ex * ex + ey * ey, f


@njit(cache=True)
def closest(cp, at, n, px, py, k0):
    """The path segment (0 .. n - 2) whose closest point to (px, py) is a local minimum of the
    distance, searched from segment k0 forward, then backward; returns (k, fraction; beyond
    [0, 1] past the path's ends). A local
    search: the path may cross itself or lap (a circle driven many times)."""
    k = min(max(k0, 0), n - 2)
    d, f = _seg(cp, at, n, k, px, py)
    while k < n - 2:
        d2, f2 = _seg(cp, at, n, k + 1, px, py)
        if d2 > d:
            break
        k += 1
        d, f = d2, f2
    while k > 0:
        d2, f2 = _seg(cp, at, n, k - 1, px, py)
        if d2 >= d:
            break
        k -= 1
        d, f = d2, f2
    return k, f


@njit(cache=True)
def point_at(cp, at, n, k, f):
    """(x, y, station) of the point at fraction f of path segment k."""
    i = at + k * N_PATH
    j = i + N_PATH
    return (cp[i + PT_X] + f * (cp[j + PT_X] - cp[i + PT_X]),
            cp[i + PT_Y] + f * (cp[j + PT_Y] - cp[i + PT_Y]),
            cp[i + PT_S] + f * (cp[j + PT_S] - cp[i + PT_S]))


@njit(cache=True)
def at_station(cp, at, n, s, k0):
    """(x, y, segment) of the path point at station s (m), searched forward from segment k0;
    beyond the path's end, on the extension of its last segment."""
    k = min(max(k0, 0), n - 2)
    while k < n - 2 and cp[at + k * N_PATH + N_PATH + PT_S] < s:
        k += 1
    i = at + k * N_PATH
    s0 = cp[i + PT_S]
    s1 = cp[i + N_PATH + PT_S]
    f = max((s - s0) / (s1 - s0), 0.0)
    if k < n - 2:
        f = min(f, 1.0)
    x, y, _ = point_at(cp, at, n, k, f)
    return x, y, k


@njit(cache=True)
def _bicycle(lat, psi, vy, r, delta, mdl):
    """Derivatives of the single-track model in the frame of the car at the preview's start:
    lateral position lat (m), heading psi (rad), lateral velocity vy (m/s) and yaw rate r
    (rad/s); front steer delta (rad); ``mdl`` = (speed u (m/s) held, mass m (kg), yaw inertia
    iz (kg m^2), c.g. to the axles lf, lr (m), axle cornering stiffnesses cf, cr (N/rad), axle
    force limits ff, fr (N; 0: linear)). An axle's force is c alpha, or ff tanh(c alpha / ff)
    with a limit (a force that saturates at the tire's peak)."""
    u, m, iz, lf, lr, cf, cr, ff, fr = mdl
    af = delta - (vy + lf * r) / u
    ar = -(vy - lr * r) / u
    fyf = cf * af if ff <= 0.0 else ff * math.tanh(cf * af / ff)
    fyr = cr * ar if fr <= 0.0 else fr * math.tanh(cr * ar / fr)
    return vy + u * psi, r, (fyf + fyr) / m - u * r, (lf * fyf - lr * fyr) / iz


@njit(cache=True)
def _rk4(lat, psi, vy, r, steer, h, mdl):
    """One classical RK4 step of :func:`_bicycle` over h (s); ``steer`` = the steer (rad) at
    the step's start, middle and end."""
    da, dm, db = steer
    a1, a2, a3, a4 = _bicycle(lat, psi, vy, r, da, mdl)
    b1, b2, b3, b4 = _bicycle(lat + 0.5 * h * a1, psi + 0.5 * h * a2, vy + 0.5 * h * a3,
                              r + 0.5 * h * a4, dm, mdl)
    c1, c2, c3, c4 = _bicycle(lat + 0.5 * h * b1, psi + 0.5 * h * b2, vy + 0.5 * h * b3,
                              r + 0.5 * h * b4, dm, mdl)
    d1, d2, d3, d4 = _bicycle(lat + h * c1, psi + h * c2, vy + h * c3, r + h * c4, db,
                              mdl)
    return (lat + h / 6.0 * (a1 + 2.0 * b1 + 2.0 * c1 + d1),
            psi + h / 6.0 * (a2 + 2.0 * b2 + 2.0 * c2 + d2),
            vy + h / 6.0 * (a3 + 2.0 * b3 + 2.0 * c3 + d3),
            r + h / 6.0 * (a4 + 2.0 * b4 + 2.0 * c4 + d4))


@njit(cache=True)
def model_tuple(block, u):
    """The single-track model's tuple (u, m, iz, lf, lr, cf, cr, ff, fr) of :func:`_bicycle` at
    speed u (m/s) from a driver block (``CD_*``)."""
    return (u, block[CD_MASS], block[CD_IZ], block[CD_LF], block[CD_LR], block[CD_CF],
            block[CD_CR], block[CD_FMAX_F], block[CD_FMAX_R])


@njit(cache=True)
def neutral_point(u, mdl):
    """Distance (m) ahead of the c.g. of the body point with no steady-state sideslip at speed
    u in the linear single-track model ``mdl``: -lr + m lf u^2 / (L cr), within [-lr, lf] (the
    rear axle at low speed)."""
    m, lf, lr, cr = mdl[1], mdl[3], mdl[4], mdl[6]
    return min(max(-lr + m * lf * u * u / ((lf + lr) * cr), -lr), lf)


@njit(cache=True)
def _response(vy, r, d0, d1, h, npt, mdl, xr, out):
    """The model's lateral position (m, car frame at the start) of the point ``xr`` m ahead of
    the c.g. at the ``npt`` preview points (``RK4_PER_POINT`` steps of h s apart) into ``out``,
    from lateral velocity vy and yaw rate r with the steer d0 + d1 t / T (rad; T the window)."""
    rate = d1 / (npt * RK4_PER_POINT * h)
    y, p = 0.0, 0.0
    for i in range(npt):
        for j in range(RK4_PER_POINT):
            t0 = (i * RK4_PER_POINT + j) * h
            y, p, vy, r = _rk4(y, p, vy, r, (d0 + rate * t0, d0 + rate * (t0 + 0.5 * h),
                                             d0 + rate * (t0 + h)), h, mdl)
        out[i] = y + xr * p


@njit(cache=True)
def _normal(f, y0, ya, yb, step, ramp):
    """The preview least squares' normal equations (g1, g2, s11, s12, s22) from the responses
    y0 (at the current steer), ya (d0 + step), yb (d1 + step; unused without the ramp): J^T e
    and J^T J with J the secant sensitivities."""
    s11 = 0.0
    s12 = 0.0
    s22 = 0.0
    g1 = 0.0
    g2 = 0.0
    for i in range(f.size):
        ja = (ya[i] - y0[i]) / step
        jb = (yb[i] - y0[i]) / step if ramp else 0.0
        e = f[i] - y0[i]
        g1 += ja * e
        g2 += jb * e
        s11 += ja * ja
        s12 += ja * jb
        s22 += jb * jb
    return g1, g2, s11, s12, s22


@njit(cache=True)
def _gauss_newton(eq, ramp, free0, free1):
    """The Gauss-Newton step (d0, d1) of the normal equations ``eq`` over the free unknowns
    (a bound one held: its step 0)."""
    g1, g2, s11, s12, s22 = eq
    if not ramp or not free1:
        return ((g1 / s11 if s11 > 0.0 else 0.0) if free0 else 0.0), 0.0
    if not free0:
        return 0.0, (g2 / s22 if s22 > 0.0 else 0.0)
    det = s11 * s22 - s12 * s12
    if det > 1e-12 * s11 * s22:
        return (s22 * g1 - s12 * g2) / det, (s11 * g2 - s12 * g1) / det
    return (g1 / s11 if s11 > 0.0 else 0.0), 0.0


@njit(cache=True)
def macadam_steer(cp, base, at, n, row, k_car, s_car):
    """MacAdam's optimal preview (IEEE SMC-11(6), 1981): the steer over the preview window, a
    constant d0 or a ramp d0 + d1 t / T (``CD_RAMP``), minimising sum_i (f_i - y_i(d))^2 over
    the points eta_i = i T / N, i = 1 .. N, where y_i is the single-track model's lateral
    position of the steered point (``CD_XREF`` m ahead of the c.g.; NaN: :func:`neutral_point`)
    in the car's frame from the measured v, r, and f_i the lateral position, in the same frame,
    of the path point u eta_i ahead of the steered point's closest point along the path.

    With the linear model y is affine in d and one Gauss-Newton step (responses to unit
    steers) is MacAdam's exact least squares. With saturating axle forces (``CD_FMAX_F``,
    ``CD_FMAX_R``): :data:`NL_ITERATIONS` projected Gauss-Newton steps from d = 0 with secant
    sensitivities over :data:`NL_SECANT` rad on the box d0 within the front tire's peak slip
    ``CD_PEAK_SLIP`` of the front axle's kinematic angle atan((v + lf r) / u), abs(d1) within
    twice it (beyond the peak a saturating force gives nothing and the cost no gradient); an
    unknown on its bound and pushed outward is held there. Returns d0 (rad); N = 1 with a
    constant is the classic single-point preview driver."""
    u = max(row[G_U], 1.0)
    mdl = model_tuple(cp[base:], u)
    npt = int(cp[base + CD_NPOINTS])
    h = cp[base + CD_PREVIEW] / (npt * RK4_PER_POINT)
    c = math.cos(row[G_YAW])
    sn = math.sin(row[G_YAW])
    xr = cp[base + CD_XREF]
    if not math.isfinite(xr):
        xr = neutral_point(u, mdl)
    if xr != 0.0:
        k_car, fq = closest(cp, at, n, row[G_X] + xr * c, row[G_Y] + xr * sn, k_car)
        s_car = point_at(cp, at, n, k_car, fq)[2]
    f = np.empty(npt)
    kk = k_car
    for i in range(npt):
        qx, qy, kk = at_station(cp, at, n, s_car + u * h * RK4_PER_POINT * (i + 1), kk)
        f[i] = -sn * (qx - row[G_X]) + c * (qy - row[G_Y])
    ramp = cp[base + CD_RAMP] != 0.0
    linear = cp[base + CD_FMAX_F] <= 0.0 and cp[base + CD_FMAX_R] <= 0.0
    step = 1.0 if linear else NL_SECANT
    peak = cp[base + CD_PEAK_SLIP]
    kin = math.atan2(row[G_V] + cp[base + CD_LF] * row[G_YAW_RATE], u)
    y0 = np.empty(npt)
    ya = np.empty(npt)
    yb = np.empty(npt)
    d0 = 0.0
    d1 = 0.0
    _response(row[G_V], row[G_YAW_RATE], d0, d1, h, npt, mdl, xr, y0)
    for _ in range(1 if linear else NL_ITERATIONS):
        _response(row[G_V], row[G_YAW_RATE], d0 + step, d1, h, npt, mdl, xr, ya)
        if ramp:
            _response(row[G_V], row[G_YAW_RATE], d0, d1 + step, h, npt, mdl, xr, yb)
        eq = _normal(f, y0, ya, yb, step, ramp)
        if linear:
            return d0 + _gauss_newton(eq, ramp, True, True)[0]
        # projected Gauss-Newton on the box (d0 within the peak slip of the front axle's
        # kinematic angle, the ramp's change d1 within twice the peak slip), an unknown on its
        # bound and pushed outward held there (the active set)
        lo0, hi0, lim1 = kin - peak, kin + peak, 2.0 * peak
        free0, free1 = True, True
        step0, step1 = _gauss_newton(eq, ramp, True, True)
        for _ in range(2):
            out0 = (d0 >= hi0 and step0 > 0.0) or (d0 <= lo0 and step0 < 0.0)
            out1 = (d1 >= lim1 and step1 > 0.0) or (d1 <= -lim1 and step1 < 0.0)
            if not (out0 or out1):
                break
            free0, free1 = free0 and not out0, free1 and not out1
            step0, step1 = _gauss_newton(eq, ramp, free0, free1)
        d0 = min(max(d0 + step0, lo0), hi0)
        d1 = min(max(d1 + step1, -lim1), lim1)
        _response(row[G_V], row[G_YAW_RATE], d0, d1, h, npt, mdl, xr, y0)
    return d0


@njit(cache=True)
def driver_step(k, dt, row, cp, cs, cout):
    """One sample (k, period dt) of the driver: steer ``cout[O_STEER]`` (rad) and per-wheel
    torques ``cout[O_DRIVE + i]`` (N m) from the signals ``row`` (``G_*``), the parameters at
    the end of ``cp`` and the memory ``cs`` (``CS_DRV_*``)."""
    base = cp.size - N_CD
    at = int(cp[base + CD_PATH_AT])
    n = int(cp[base + CD_NPATH])
    px = row[G_X]
    py = row[G_Y]
    first = cs[CS_DRV_INIT] == 0.0
    if first:
        cs[CS_DRV_INIT] = 1.0
        cs[CS_DRV_HINT] = 0.0
        cs[CS_DRV_V0] = row[G_U]
        cs[CS_DRV_STEER] = 0.0
    k_car, f_car = closest(cp, at, n, px, py, int(cs[CS_DRV_HINT]))
    cs[CS_DRV_HINT] = k_car
    s_car = point_at(cp, at, n, k_car, f_car)[2]
    if int(cp[base + CD_LAW]) == DRV_MACADAM:
        delta = macadam_steer(cp, base, at, n, row, k_car, s_car)
    else:
        c = math.cos(row[G_YAW])
        sn = math.sin(row[G_YAW])
        ld = max(cp[base + CD_LOOKAHEAD], cp[base + CD_LOOKAHEAD_TIME] * row[G_U])
        kp = cp[base + CD_KP]
        if not math.isfinite(kp):
            kp = 2.0 * cp[base + CD_WHEELBASE] / (ld * ld)
        sx = px + ld * c
        sy = py + ld * sn
        ks, fs = closest(cp, at, n, sx, sy, k_car)
        qx, qy, _ = point_at(cp, at, n, ks, fs)
        e = -sn * (qx - sx) + c * (qy - sy)
        if first:
            cs[CS_DRV_PREV] = e
        cs[CS_DRV_INT] += e * dt
        delta = (kp * e + cp[base + CD_KI] * cs[CS_DRV_INT]
                 + cp[base + CD_KD] * (e - cs[CS_DRV_PREV]) / dt)
        cs[CS_DRV_PREV] = e
    slip = cp[base + CD_MAX_SLIP]
    if slip > 0.0:
        lf = cp[base + CD_LF]
        kin = math.atan2(row[G_V] + lf * row[G_YAW_RATE], max(row[G_U], 1.0))
        delta = min(max(delta, kin - slip), kin + slip)
    prev = cs[CS_DRV_STEER]
    lag = cp[base + CD_LAG]
    if lag > 0.0:
        delta = prev + (delta - prev) * dt / (lag + dt)
    rate = cp[base + CD_MAX_RATE]
    if rate > 0.0:
        delta = min(max(delta, prev - rate * dt), prev + rate * dt)
    lim = cp[base + CD_MAX_STEER]
    delta = min(max(delta, -lim), lim)
    cs[CS_DRV_STEER] = delta
    cout[O_STEER] = delta
    per_wheel = 0.0
    if cp[base + CD_SPEED_ON] != 0.0 and cs[CS_DRV_OFF] == 0.0:
        if s_car >= cp[base + CD_RELEASE]:
            cs[CS_DRV_OFF] = 1.0
        else:
            v_ref = cp[base + CD_V_REF]
            if not math.isfinite(v_ref):
                v_ref = cs[CS_DRV_V0]
            e_v = v_ref + cp[base + CD_ACCEL] * k * dt - row[G_U]
            vint = cs[CS_DRV_VINT] + e_v * dt
            total = cp[base + CD_KPV] * e_v + cp[base + CD_KIV] * vint
            hi = cp[base + CD_MAX_DRIVE]
            lo = -cp[base + CD_MAX_BRAKE]
            per_wheel = total / N_CORNERS
            if lo < per_wheel < hi:
                cs[CS_DRV_VINT] = vint  # integrate only while unsaturated (anti-windup)
            per_wheel = min(max(per_wheel, lo), hi)
    for i in range(N_CORNERS):
        cout[O_DRIVE + i] = per_wheel
