"""ISO 7401 transient response: step metrics on analytic responses, the frequency-response
estimator on a known system, a preset against the bicycle model."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import fullcar
from fullcar.cli import main


def test_iso7401_step_metrics_on_analytic_responses():
    """First order: T90 = tau ln 10 and no overshoot; second order: overshoot
    exp(-zeta pi / sqrt(1 - zeta^2)) at the peak time pi / omega_d (times from t0, the steer's
    50 % point)."""
    from fullcar.procedures.iso7401 import step_metrics

    t = np.arange(0, 12.0, 0.0005)
    steer = np.clip((t - 1.0) / 0.05, 0, 1) * 30.0
    t0 = 1.025
    tau = 0.3
    x1 = np.where(t > t0, 1.0 - np.exp(-(t - t0) / tau), 0.0)
    m1 = step_metrics(t, x1, steer)
    assert m1["t0_s"] == pytest.approx(t0, abs=1e-6)
    assert m1["response_time_s"] == pytest.approx(tau * math.log(10), abs=1e-3)
    assert m1["overshoot"] == pytest.approx(0.0, abs=1e-4)
    zeta, wn = 0.4, 8.0
    wd = wn * math.sqrt(1 - zeta**2)
    tt = np.clip(t - t0, 0, None)
    x2 = 2.0 * (1 - np.exp(-zeta * wn * tt) * (np.cos(wd * tt)
                                              + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * tt)))
    m2 = step_metrics(t, x2, steer)
    assert m2["overshoot"] == pytest.approx(math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)),
                                            abs=1e-3)
    assert m2["peak_response_time_s"] == pytest.approx(math.pi / wd, abs=1e-3)



def test_frequency_response_estimator_on_a_known_system():
    """Welch H = G_uy / G_uu of a known second-order system driven by the random steer: gain
    and phase at 1 Hz within 2 % and 2 deg of the transfer function (a second method)."""
    from scipy import signal as sps

    from fullcar.procedures.iso7401 import frequency_response
    from fullcar.procedures.iso7401 import random_steer

    t = np.arange(0, 300.0, 0.005)
    u = random_steer(t, 10.0, seed=3)
    sys_ = sps.lti([2.0 * 9.0], [1.0, 2 * 0.5 * 3.0, 9.0])
    _, y, _ = sps.lsim(sys_, u, t)
    f, h, coh = frequency_response(t[400:], u[400:], y[400:], 4000)
    _, want = sps.freqresp(sys_, [2 * np.pi * 1.0])
    i = int(np.argmin(np.abs(f - 1.0)))
    assert abs(h[i]) == pytest.approx(abs(want[0]), rel=0.02)
    assert np.degrees(np.angle(h[i])) == pytest.approx(np.degrees(np.angle(want[0])), abs=2.0)
    assert coh[(f > 0.1) & (f < 2)].min() > 0.95



def test_iso7401_on_a_preset_agrees_with_itself_and_the_bicycle_model(tmp_path):
    """The step's steady yaw-rate gain equals the random input's low-frequency gain within 3 %;
    a_y,ss is 4 m/s^2; on fixed linear tires the gain is the bicycle model's v / (i_s (L + K_us
    v^2)) within 5 %; the CLI writes the verdict."""
    car = fullcar.vehicle("oversteer")
    out = tmp_path / "s"
    assert main(["test", "iso7401", "--vehicle", "oversteer", "--tire", "linear-fixed",
                 "--out", str(out)]) == 0
    v = json.loads((out / "verdict.json").read_text())
    step = v["runs"][0]
    fr = v["frequency_response"]
    assert step["yaw_rate_gain_per_s"] == pytest.approx(fr["yaw_rate_gain_low_per_s"], rel=0.03)
    assert step["ay_gain_mps2_per_deg"] * step["amplitude_deg"] == pytest.approx(4.0, rel=0.05)
    u = 80 / 3.6
    want = u / (car.steering_ratio * (car.wheelbase + car.understeer_gradient * u**2))
    assert step["yaw_rate_gain_per_s"] == pytest.approx(want, rel=0.05)
    assert v["runs"][1]["yaw_rate_gain_per_s"] == pytest.approx(step["yaw_rate_gain_per_s"],
                                                               rel=1e-6)
    assert fr["coherence_min_0_1_to_2hz"] > 0.9 and (out / "iso7401_step_yaw_rate.png").is_file()

