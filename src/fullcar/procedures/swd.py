"""FMVSS 126 / UN GTR 8 / UN R140 sine-with-dwell: the steering profile, the amplitude series and
the regulation's data processing (docs/procedures.md: filters, zeroing, BOS, COS, the second
yaw-rate peak, the yaw-rate ratios and the lateral displacement), on sampled signals in
the regulation's units at the interface (steering-wheel angle in deg, yaw rate in deg/s).

The sign convention is ISO 8855 (counter-clockwise, i.e. a left turn, positive) throughout; the
regulation's "counter-clockwise first half-cycle" is ``direction = "ccw"`` (s = +1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..errors import choice

FREQUENCY_HZ = 0.7
DWELL_S = 0.5
OMEGA = 2 * math.pi * FREQUENCY_HZ
PERIOD_S = 1.0 / FREQUENCY_HZ
T1 = 0.75 * PERIOD_S
"""Second peak of the sine, s after the start of steer."""
T2 = T1 + DWELL_S
T3 = PERIOD_S + DWELL_S
"""Completion of steer of the ideal profile, s."""
SIGN = {"ccw": 1.0, "cw": -1.0}
RATIO_1_00_MAX = 0.35
RATIO_1_75_MAX = 0.20
SECOND_PEAK_MIN_SHARE = 0.25
SECOND_PEAK_MIN_DEG_S = 1.0
"""A run is judged only if its second yaw-rate peak reaches this share of the first lobe's
peak and this many deg/s (the regulation presumes a peak; docs/procedures.md)."""
DISPLACEMENT_MIN_M = {"light": 1.83, "heavy": 1.52}
"""Responsiveness limit by mass: GVWR <= 3,500 kg ("light") or above."""
COS_ZERO_TOLERANCE_DEG = 1e-6
"""COS is where the steer, back from the second lobe, crosses zero; a steer that comes back to
within this of zero and stays there without crossing (rounding after re-zeroing an offset)
reaches zero where it comes within it, deg."""
STEER_FILTER_HZ = 10.0
"""Cut-off of the regulation's phaseless low-pass (:func:`phaseless`) on the steering-wheel
angle, Hz (docs/procedures.md, "Processing")."""
RESPONSE_FILTER_HZ = 6.0
"""The same on the yaw rate and the lateral acceleration, Hz (also the SIS's a_y, and ISO
4138's)."""


def swd_profile(t, amplitude_deg: float, direction: str = "ccw") -> np.ndarray:
    """Steering-wheel angle (deg) of the ideal sine with dwell at times t (s) from the start of
    steer: s A sin(w t) to the second peak, -s A for 0.5 s, s A sin(w (t - 0.5)) to T + 0.5 s,
    then 0 (procedures.md 1.4; zero before t = 0)."""
    s = SIGN[choice("direction", direction, SIGN)]
    a = Bound(0, 1000, "deg", lo_open=True).check("amplitude_deg", amplitude_deg, "swd_profile()")
    t = np.asarray(t, dtype=float)
    out = np.where(t < T1, s * a * np.sin(OMEGA * t), -s * a)
    out = np.where(t >= T2, s * a * np.sin(OMEGA * (t - DWELL_S)), out)
    return np.where((t < 0) | (t > T3), 0.0, out)


def amplitude_series(a_deg: float) -> list[float]:
    """SWD amplitudes (deg) from A: 1.5 A in steps of 0.5 A up to the last run, max(6.5 A, 270)
    if 6.5 A <= 300, else 300 (procedures.md 1.4)."""
    a = Bound(0, 300, "deg", lo_open=True).check("A", a_deg, "amplitude_series()")
    last = 300.0 if 6.5 * a > 300 else max(6.5 * a, 270.0)
    amps = []
    k = 0
    while 1.5 * a + 0.5 * a * k < last - 1e-9:
        amps.append(round(1.5 * a + 0.5 * a * k, 6))
        k += 1
    return amps + [last]


def phaseless(x, fs: float, cutoff_hz: float) -> np.ndarray:
    """The regulation's 12-pole phaseless Butterworth low-pass: a 6th-order filter run forward
    and backward (sosfiltfilt), at ``cutoff_hz``."""
    from scipy import signal as sps  # imported when used: slow (docs/performance.md)
    sos = sps.butter(6, cutoff_hz, fs=fs, output="sos")
    return sps.sosfiltfilt(sos, np.asarray(x, dtype=float))


def _cross(t, y, level, start: int, rising: bool) -> float:
    """First time at or after index ``start`` where y crosses ``level`` (linear interpolation)."""
    d = y[start:] - level
    idx = np.nonzero((d[:-1] < 0) & (d[1:] >= 0) if rising else (d[:-1] > 0) & (d[1:] <= 0))[0]
    if idx.size == 0:
        return math.nan
    i = start + int(idx[0])
    f = (level - y[i]) / (y[i + 1] - y[i])
    return float(t[i] + f * (t[i + 1] - t[i]))


@dataclass(frozen=True)
class SWDMetrics:
    """The measured quantities of one SWD run (procedures.md 1.5), SI except where named."""

    t_bos_s: float
    t_cos_s: float
    yaw_rate_peak_deg_s: float
    ratio_cos_1_00: float
    ratio_cos_1_75: float
    lateral_displacement_m: float


def process_swd(time, swa_deg, yaw_rate_deg_s, ay_mps2, direction: str,
                filter_signals: bool = True) -> SWDMetrics:
    """Process one SWD run as procedures.md 1.5: filter (steer 10 Hz, yaw rate and a_y 6 Hz;
    ``filter_signals=False`` for ideal test signals), find the zeroing range (1 s before the
    steering rate first exceeds 75 deg/s for >= 200 ms, or first exceeds it when the steer has
    already moved by then) and re-zero, then BOS (the steer reaches
    5 deg in the first lobe's direction), COS (the steer back at zero after the dwell), the
    second yaw-rate peak, the ratios at COS + 1.00 s and + 1.75 s (signed by the peak) and the
    lateral displacement at BOS + 1.07 s by double integration of a_y from BOS."""
    s = SIGN[choice("direction", direction, SIGN)]
    t = np.asarray(time, dtype=float)
    fs = 1.0 / float(np.mean(np.diff(t)))
    sw, yr, ay = (np.asarray(v, dtype=float) for v in (swa_deg, yaw_rate_deg_s, ay_mps2))
    if filter_signals:
        sw = phaseless(sw, fs, STEER_FILTER_HZ)
        yr = phaseless(yr, fs, RESPONSE_FILTER_HZ)
        ay = phaseless(ay, fs, RESPONSE_FILTER_HZ)
    rate = np.convolve(np.gradient(sw, t), np.ones(max(1, round(0.1 * fs))) / round(0.1 * fs),
                       mode="same")
    fast = np.abs(rate) > 75.0
    hold = max(1, round(0.2 * fs))
    if fast.any():
        first = int(np.argmax(fast))
    elif (np.abs(sw) > 0.5).any():  # an amplitude below 75 deg/s / omega = 17 deg: the range
        first = int(np.argmax(np.abs(sw) > 0.5))  # ends where the steer starts to move
    else:
        raise InputError("process_swd(): the steering wheel never moves")
    start = next((i for i in range(fast.size - hold) if fast[i : i + hold].all()), first)
    # a first lobe too slow to stay above 75 deg/s for 200 ms (amplitudes below about 25 deg)
    # would put the regulation's 'next crossing' after the steer began and the first lobe
    # inside the zeroing range: the first crossing ends the range then (docs/procedures.md)
    if np.abs(sw[first:start]).max(initial=0.0) > 1.0:
        start = first
    z0 = max(0, start - round(1.0 * fs))
    for arr in (sw, yr, ay):
        arr -= arr[z0:start].mean() if start > z0 else 0.0
    t_bos = _cross(t, s * sw, 5.0, z0, rising=True)
    i_bos = int(np.searchsorted(t, t_bos))
    # COS: after the dwell the steer returns (from the second lobe's side, -s) to zero
    i_dwell = i_bos + int(np.argmax(-s * sw[i_bos:]))  # deepest point of the second lobe
    t_cos = _cross(t, -s * sw, 0.0, i_dwell, rising=False)
    if not math.isfinite(t_cos):  # back at zero from above without crossing it (a re-zeroed
        # ideal steer lands within rounding of zero and stays): where it reaches zero
        t_cos = _cross(t, -s * sw, COS_ZERO_TOLERANCE_DEG, i_dwell, rising=False)
    # second peak: the first local extremum of the yaw rate in the second lobe's direction
    # after the steer reverses (sign change of the steer)
    t_rev = _cross(t, s * sw, 0.0, i_bos, rising=False)
    i_rev = int(np.searchsorted(t, t_rev))
    y2 = -s * yr[i_rev:]
    peaks = np.nonzero((y2[1:-1] >= y2[:-2]) & (y2[1:-1] > y2[2:]) & (y2[1:-1] > 0))[0]
    if peaks.size == 0:
        raise InputError("process_swd(): no yaw-rate peak after the steering reversal")
    peak = float(yr[i_rev + 1 + int(peaks[0])])
    # a second peak of (almost) nothing makes the ratios meaningless (a spun or locked car
    # gives ratios such as -1856 that would pass): such a run cannot be judged
    first = float(np.max(s * yr[i_bos:i_rev + 1], initial=0.0))
    least = max(SECOND_PEAK_MIN_SHARE * first, SECOND_PEAK_MIN_DEG_S)
    if abs(peak) < least:
        raise InputError(f"process_swd(): the second yaw-rate peak ({abs(peak):.3g} deg/s) is "
                         f"below {least:.3g} deg/s ({SECOND_PEAK_MIN_SHARE:.0%} of the first "
                         f"lobe's {first:.3g} deg/s, at least {SECOND_PEAK_MIN_DEG_S:g} deg/s): "
                         "the yaw-rate ratios are not defined")
    if not (math.isfinite(t_bos) and math.isfinite(t_cos) and t_cos + 1.75 <= t[-1]):
        raise InputError("process_swd(): BOS, COS or COS + 1.75 s not within the record")
    r100 = float(np.interp(t_cos + 1.0, t, yr)) / peak
    r175 = float(np.interp(t_cos + 1.75, t, yr)) / peak
    sel = t >= t_bos
    tt = np.concatenate([[t_bos], t[sel]])
    aa = np.concatenate([[float(np.interp(t_bos, t, ay))], ay[sel]])
    vy = np.concatenate([[0.0], np.cumsum(0.5 * (aa[1:] + aa[:-1]) * np.diff(tt))])
    y = np.concatenate([[0.0], np.cumsum(0.5 * (vy[1:] + vy[:-1]) * np.diff(tt))])
    disp = float(np.interp(t_bos + 1.07, tt, y))
    return SWDMetrics(t_bos, t_cos, peak, r100, r175, disp)


def judge_swd(m: SWDMetrics, amplitude_deg: float, a_deg: float, direction: str,
              mass_class: str = "light") -> dict:
    """The three criteria of procedures.md 1.6 for one run: both yaw-rate ratios <= their limits
    (every run) and, for amplitudes >= 5 A, |Y(BOS + 1.07 s)| >= 1.83 m (1.52 m above 3,500 kg)
    in the first lobe's direction. ``reason``: None when the run passes, else the first
    criterion it fails ("stability_1": r(COS + 1.00 s), "stability_2": r(COS + 1.75 s),
    "responsiveness")."""
    s = SIGN[direction]
    applies = amplitude_deg >= 5.0 * a_deg - 1e-9
    lim = DISPLACEMENT_MIN_M[choice("mass class", mass_class, DISPLACEMENT_MIN_M)]
    ok1 = m.ratio_cos_1_00 <= RATIO_1_00_MAX
    ok2 = m.ratio_cos_1_75 <= RATIO_1_75_MAX
    ok3 = (s * m.lateral_displacement_m >= lim) if applies else True
    return {"direction": direction, "amplitude_deg": amplitude_deg, "t_bos_s": m.t_bos_s,
            "t_cos_s": m.t_cos_s, "yaw_rate_peak_rad_s": math.radians(m.yaw_rate_peak_deg_s),
            "ratio_cos_1_00": m.ratio_cos_1_00, "ratio_cos_1_75": m.ratio_cos_1_75,
            "lateral_displacement_m": m.lateral_displacement_m,
            "responsiveness_applies": bool(applies), "stability_1_pass": bool(ok1),
            "stability_2_pass": bool(ok2), "responsiveness_pass": bool(ok3),
            "pass": bool(ok1 and ok2 and ok3),
            "reason": (None if ok1 and ok2 and ok3 else
                       "stability_1" if not ok1 else "stability_2" if not ok2 else
                       "responsiveness")}
