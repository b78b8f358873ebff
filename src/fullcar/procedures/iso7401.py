"""ISO 7401 lateral transient response, open loop (docs/procedures.md): the step
steer (response times, peak response times, overshoots, steady-state gains, TB factor) and the
frequency response from a random steering input (H = G_xy / G_xx with the coherence: yaw-rate
gain at 0 Hz, resonance frequency, peak-to-steady ratio, phases of yaw rate and a_y at 1 Hz).
Steering at the steering wheel (deg); 80 km/h and a_y = 4 m/s^2 by default, both directions for
the step. ISO 7401 has no pass/fail: ``pass`` is True when the runs were measured."""

from __future__ import annotations

import math

import numpy as np

from ..control.protocol import describe_control
from ..errors import Bound
from ..errors import InputError
from ..params import Vehicle
from .common import DT
from .common import LEAD_S
from .common import RunRecord
from .common import Verdict
from .common import held_speed_run
from .common import held_speed_runs
from .swd import SIGN

STEP_RATE_DEG_S = 400.0
"""Steering-wheel rate of the step's ramp (rise 10-90 % well under 0.15 s)."""
TARGET_AY = 4.0
"""m/s^2: the step amplitude is set so that the steady-state a_y is this."""


def step_metrics(t, resp, steer, t_settle: float = 1.0) -> dict:
    """ISO 7401 step metrics of a response ``resp`` to the step ``steer`` (both (n,), times t):
    t0 where the steer reaches 50 % of its final value; x_ss the mean over the last
    ``t_settle`` s; the response time to 90 % of x_ss, the peak response time and the overshoot
    (max - steady) / steady, with signs taken from the steady value."""
    t, resp, steer = (np.asarray(v, dtype=float) for v in (t, resp, steer))
    final = steer[-1]
    t0 = float(np.interp(0.5, steer / final, t)) if np.all(np.diff(steer / final) >= 0) else \
        float(t[np.argmax(steer / final >= 0.5)])
    end = t >= t[-1] - t_settle
    xss = float(resp[end].mean())
    y = resp / xss
    after = t >= t0
    i90 = int(np.argmax(after & (y >= 0.9)))
    j = max(i90 - 1, 0)
    t90 = float(t[j] + (0.9 - y[j]) / (y[i90] - y[j]) * (t[i90] - t[j])) if y[i90] != y[j] \
        else float(t[i90])
    imax = int(np.argmax(np.where(after, y, -np.inf)))
    return {"t0_s": t0, "steady": xss, "response_time_s": t90 - t0,
            "peak_response_time_s": float(t[imax]) - t0, "overshoot": float(y[imax] - 1.0)}


def _step_runs(car, amplitude, directions, control, tire, speed_kph, iterations) -> list:
    """Step runs of ``amplitude`` (deg) in each of ``directions``, one batch; [(result, swa)]."""
    t = np.arange(0.0, LEAD_S + 10.0, DT)
    swas = [SIGN[d] * np.clip((t - LEAD_S) * STEP_RATE_DEG_S, 0.0, amplitude)
            for d in directions]
    return held_speed_runs(car, t, swas, control, tire, speed_kph, iterations)


def frequency_response(t, u, y, nperseg: int) -> tuple:
    """(f, H, coherence) of output y to input u (both (n,), uniform t): H = G_uy / G_uu by
    Welch averaging (Hann windows of ``nperseg`` samples, half overlap)."""
    from scipy import signal as sps  # imported when used: slow (docs/performance.md)
    fs = 1.0 / float(np.mean(np.diff(t)))
    f, guu = sps.welch(u, fs=fs, nperseg=nperseg)
    _, guy = sps.csd(u, y, fs=fs, nperseg=nperseg)
    _, coh = sps.coherence(u, y, fs=fs, nperseg=nperseg)
    return f, guy / guu, coh


def random_steer(t, rms_deg: float, f_max: float = 3.0, seed: int = 0) -> np.ndarray:
    """Band-limited random steering-wheel angle (deg): white noise through a 4th-order
    Butterworth low-pass at ``f_max`` Hz, scaled to ``rms_deg``, faded in over 1 s."""
    from scipy import signal as sps  # imported when used: slow (docs/performance.md)
    rng = np.random.default_rng(seed)
    fs = 1.0 / float(np.mean(np.diff(t)))
    x = sps.sosfiltfilt(sps.butter(4, f_max, fs=fs, output="sos"), rng.standard_normal(t.size))
    x *= rms_deg / x.std()
    return x * np.clip((t - LEAD_S) / 1.0, 0.0, 1.0)


PARTS = ("step", "frequency")
"""The two halves of ISO 7401 fullcar runs: the step input and the random-input frequency
response (``fullcar test iso7401-step`` / ``iso7401-frequency``)."""


def iso7401(car: Vehicle, *, control=None, tire: str = "combined", speed_kph: float = 80.0,
            iterations: int = 6, random_s: float = 120.0, seed: int = 0,
            parts=PARTS) -> Verdict:
    """ISO 7401 step (both directions) and random-input frequency response on ``car`` (``parts``:
    "step", "frequency" or both); the step
    amplitude is scaled (three times, from the kinematic angle) until the steady-state a_y is 4
    m/s^2; the random input has the
    step amplitude / 2 as RMS, content to 3 Hz, ``random_s`` s (seeded); the speed is held by
    the learnt drive torque ("throttle held constant": the models have no engine)."""
    if not isinstance(car, Vehicle):
        raise InputError(f"iso7401(): car must be a fullcar Vehicle, got {type(car).__name__}")
    speed_kph = Bound(20, 200, "km/h").check("speed_kph", speed_kph, "iso7401()")
    parts = (parts,) if isinstance(parts, str) else tuple(parts)
    if not parts or any(p not in PARTS for p in parts):
        raise InputError(f"iso7401(): parts must be among {', '.join(PARTS)}, got {parts!r}")
    random_s = Bound(20, 3600, "s").check("random_s", random_s, "iso7401()")
    # first guess from the kinematic (neutral-steer) angle, then scaled on the measured a_y,ss
    amp = car.steering_ratio * math.degrees(car.wheelbase / (speed_kph / 3.6) ** 2 * TARGET_AY)
    for _ in range(3):
        r, _ = _step_runs(car, amp, ["ccw"], control, tire, speed_kph, iterations)[0]
        ay_ss = abs(float(r["ay"][r.time >= r.time[-1] - 1.0].mean()))
        amp = min(amp * TARGET_AY / max(ay_ss, 0.1), 270.0)
    runs, steps, freq = [], [], None
    dirs = ("ccw", "cw") if "step" in parts else ()
    for direction, (r, swa) in zip(dirs, _step_runs(car, amp, dirs, control, tire, speed_kph,
                                                    iterations) if dirs else [], strict=True):
        if r.events:
            raise InputError(f"iso7401(): the {direction} step stopped: {r.events[0]}")
        yr = step_metrics(r.time, np.degrees(r["yaw_rate"]), swa)
        ay = step_metrics(r.time, r["ay"], swa)
        beta_ss = float(np.degrees(r["beta"][r.time >= r.time[-1] - 1.0].mean()))
        row = {"direction": direction, "amplitude_deg": amp,
               "yaw_rate_response_time_s": yr["response_time_s"],
               "yaw_rate_peak_response_time_s": yr["peak_response_time_s"],
               "yaw_rate_overshoot": yr["overshoot"],
               "ay_response_time_s": ay["response_time_s"],
               "ay_peak_response_time_s": ay["peak_response_time_s"],
               "ay_overshoot": ay["overshoot"],
               "yaw_rate_gain_per_s": yr["steady"] / swa[-1],
               "ay_gain_mps2_per_deg": ay["steady"] / swa[-1],
               "tb_factor_s_deg": yr["peak_response_time_s"] * abs(beta_ss)}
        steps.append(row)
        runs.append(RunRecord(f"iso7401_step_{direction}", r, swa, row))
    if "frequency" in parts:
        freq = _frequency_run(car, amp, control, tire, speed_kph, iterations, random_s, seed)
        runs.append(RunRecord("iso7401_random", freq.pop("_result"), freq.pop("_swa"), freq))
    name = "iso7401" if len(parts) == 2 else f"iso7401-{parts[0]}"
    data = {"procedure": name, "pass": True, "runs": steps, "frequency_response": freq,
            "choices": {"tire": tire, "control": describe_control(control),
                        "speed": f"{speed_kph:g} km/h held by the learnt drive torque",
                        "step": f"{STEP_RATE_DEG_S:g} deg/s ramp to the amplitude giving a_y,ss "
                        f"= {TARGET_AY:g} m/s^2; steady state = mean of the last 1 s of 10 s",
                        "random": f"{random_s:g} s of white noise low-passed at 3 Hz, RMS half "
                        f"the step amplitude, seed {seed}; Welch, 20 s Hann windows",
                        "steering_ratio": car.steering_ratio}}
    headline = (f"yaw-rate response time {steps[0]['yaw_rate_response_time_s']:.3f} s" if steps
                else f"yaw-rate resonance {freq['resonance_frequency_hz']:.2f} Hz")
    return Verdict(name, data, runs, headline=headline)


def _frequency_run(car, amp, control, tire, speed_kph, iterations, random_s, seed) -> dict:
    """The random-input run and its frequency-response characteristics (Welch, 20 s windows)."""
    t = np.arange(0.0, LEAD_S + random_s, DT)
    swa = random_steer(t, amp / 2.0, seed=seed)
    swa *= min(1.0, 0.8 * 45.0 * car.steering_ratio / np.abs(swa).max())  # within the steer range
    r, swa = held_speed_run(car, t, swa, control, tire, speed_kph, iterations)
    if r.events:
        raise InputError(f"iso7401(): the random-input run stopped: {r.events[0]}")
    sel = r.time >= LEAD_S + 1.0
    nper = int(round(20.0 / DT))  # 20 s windows: 0.05 Hz resolution, little leakage
    f, h_r, coh_r = frequency_response(r.time[sel], swa[sel], np.degrees(r["yaw_rate"][sel]), nper)
    _, h_a, coh_a = frequency_response(r.time[sel], swa[sel], r["ay"][sel], nper)
    band = (f > 0) & (f <= 3.0)
    i1 = int(np.argmin(np.abs(f - 1.0)))
    ipk = int(np.argmax(np.where(band, np.abs(h_r), 0.0)))
    g0 = float(np.abs(h_r[1]))
    freq = {"yaw_rate_gain_low_per_s": g0, "low_frequency_hz": float(f[1]),
            "resonance_frequency_hz": float(f[ipk]),
            "peak_to_steady_ratio": float(np.abs(h_r[ipk]) / g0),
            "yaw_rate_phase_1hz_deg": float(np.degrees(np.angle(h_r[i1]))),
            "ay_gain_1hz_mps2_per_deg": float(np.abs(h_a[i1])),
            "ay_phase_1hz_deg": float(np.degrees(np.angle(h_a[i1]))),
            "coherence_min_0_1_to_2hz": float(min(coh_r[(f >= 0.1) & (f <= 2.0)].min(),
                                                  coh_a[(f >= 0.1) & (f <= 2.0)].min()))}
    return freq | {"_result": r, "_swa": swa}
