"""FMVSS 126 (issue 15): the sine-with-dwell metrics on analytic signals, the amplitude series,
A from the SIS against the steady-state formula, the criteria at their limits, and the procedure
end to end."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import fullcar
from fullcar.cli import main
from fullcar.procedures import amplitude_series
from fullcar.procedures import process_swd
from fullcar.procedures import swd as S
from fullcar.procedures import swd_profile
from fullcar.procedures.fmvss126 import sis_a
from fullcar.procedures.fmvss126 import sis_run


def test_profile_timing_continuity_and_rate():
    a = 100.0
    assert swd_profile(S.PERIOD_S / 4, a)[()] == pytest.approx(a)
    assert swd_profile(S.PERIOD_S / 2, a)[()] == pytest.approx(0.0, abs=1e-9)
    for tk in (S.T1, S.T2, S.T3):
        lo, hi = swd_profile([tk - 1e-9, tk + 1e-9], a)
        assert lo == pytest.approx(hi, abs=1e-6)
    t = np.arange(0, 2.5, 1e-5)
    rate = np.abs(np.diff(swd_profile(t, 270.0))).max() / 1e-5
    assert rate == pytest.approx(S.OMEGA * 270.0, rel=1e-4)  # 1,187.5 deg/s
    assert np.all(swd_profile(t, a, "cw") == -swd_profile(t, a, "ccw"))



def test_amplitude_series_examples():
    s20 = amplitude_series(20.0)
    assert s20[0] == 30.0 and s20[-2] == 260.0 and s20[-1] == 270.0 and len(s20) == 25
    s50 = amplitude_series(50.0)
    assert s50[:2] == [75.0, 100.0] and s50[-2:] == [275.0, 300.0]
    assert amplitude_series(46.2)[-1] == 300.0  # 6.5 A = 300.3 > 300
    s42 = amplitude_series(42.0)  # 6.5 A = 273 (between 270 and 300): the last run is 6.5 A
    assert s42[-1] == 273.0 and s42[-2] == 252.0
    s_near = amplitude_series(539.0 / 13.0)  # a step lands 0.5 deg below the last (270)
    assert s_near[-2:] == [269.5, 270.0]
    assert amplitude_series(18.4)[:3] == [27.6, 36.8, 46.0]  # not rounded to whole degrees


def test_profile_and_series_refuse_bad_arguments_by_name():
    for bad in (0.0, -5.0, 1000.5):
        with pytest.raises(fullcar.InputError) as e:
            swd_profile(0.1, bad)
        assert str(e.value) == (f"swd_profile(): amplitude_deg = {bad!r} deg is out of range; "
                                "allowed (0, 1000] deg")
    assert swd_profile(S.PERIOD_S / 4, 0.5)[()] == pytest.approx(0.5)  # small amplitudes pass
    assert swd_profile(S.PERIOD_S / 4, 1000.0)[()] == pytest.approx(1000.0)
    with pytest.raises(fullcar.InputError) as e:
        swd_profile(0.1, 10.0, "left")
    assert str(e.value) == "unknown direction 'left'; valid: ccw, cw"
    with pytest.raises(fullcar.InputError) as e:
        amplitude_series(0.0)
    assert str(e.value) == "amplitude_series(): A = 0.0 deg is out of range; allowed (0, 300] deg"
    assert amplitude_series(300.0) == [300.0]


def test_a_judged_row_carries_the_regulations_quantities():
    m = S.SWDMetrics(t_bos_s=1.2, t_cos_s=2.4, yaw_rate_peak_deg_s=30.0, ratio_cos_1_00=0.2,
                     ratio_cos_1_75=0.1, lateral_displacement_m=2.0)
    row = S.judge_swd(m, 100.0, 20.0, "ccw")
    assert {k: row[k] for k in ("direction", "amplitude_deg", "t_bos_s", "t_cos_s",
                                "ratio_cos_1_00", "ratio_cos_1_75", "lateral_displacement_m")} \
        == {"direction": "ccw", "amplitude_deg": 100.0, "t_bos_s": 1.2, "t_cos_s": 2.4,
            "ratio_cos_1_00": 0.2, "ratio_cos_1_75": 0.1, "lateral_displacement_m": 2.0}
    assert row["yaw_rate_peak_rad_s"] == pytest.approx(math.radians(30.0)) and row["pass"]
    assert row["reason"] is None
    # each criterion failed on purpose gives its reason (the first failed one)
    for kw, reason in (({"ratio_cos_1_00": 0.36}, "stability_1"),
                       ({"ratio_cos_1_75": 0.21}, "stability_2"),
                       ({"lateral_displacement_m": 1.8}, "responsiveness"),
                       ({"ratio_cos_1_00": 0.36, "ratio_cos_1_75": 0.21}, "stability_1")):
        bad = S.judge_swd(dataclasses.replace(m, **kw), 100.0, 20.0, "ccw")
        assert not bad["pass"] and bad["reason"] == reason, kw
    assert row["responsiveness_applies"] and S.judge_swd(m, 99.9, 20.0, "ccw")[
        "responsiveness_applies"] is False  # from 5 A = 100 deg on



@pytest.mark.parametrize("direction", ["ccw", "cw"])
def test_swd_metrics_on_analytic_signals(direction):
    """An ideal SWD, a yaw rate rising to a known second peak then decaying exponentially, and
    a_y growing linearly from BOS: BOS, COS, the peak, both ratios and the displacement come out
    to 1e-3 of their closed forms."""
    s = S.SIGN[direction]
    lead, amp, dt = 1.0, 120.0, 0.001
    t = np.arange(0, 6.0, dt)
    sw = swd_profile(t - lead, amp, direction)
    t_bos = lead + math.asin(5.0 / amp) / S.OMEGA
    t_cos = lead + S.T3
    t_r, t_p, peak, tau = lead + S.PERIOD_S / 2, lead + 1.6, 40.0, 0.8
    yr = np.where(t < t_r, 0.0, -s * peak * np.sin(0.5 * math.pi * (t - t_r) / (t_p - t_r)))
    yr = np.where(t >= t_p, -s * peak * np.exp(-(t - t_p) / tau), yr)
    a0 = 3.0
    ay = np.where(t >= t_bos, s * a0 * (t - t_bos), 0.0)
    m = process_swd(t, sw, yr, ay, direction, filter_signals=False)
    assert m.t_bos_s == pytest.approx(t_bos, abs=1e-3)
    assert m.t_cos_s == pytest.approx(t_cos, abs=1e-3)
    assert m.yaw_rate_peak_deg_s == pytest.approx(-s * peak, rel=1e-3)
    assert m.ratio_cos_1_00 == pytest.approx(math.exp(-(t_cos + 1.0 - t_p) / tau), abs=1e-3)
    assert m.ratio_cos_1_75 == pytest.approx(math.exp(-(t_cos + 1.75 - t_p) / tau), abs=1e-3)
    assert m.lateral_displacement_m == pytest.approx(s * a0 * 1.07**3 / 6, rel=1e-3)
    row = S.judge_swd(m, amp, 20.0, direction)
    assert row["responsiveness_applies"] and row["pass"] is (
        m.ratio_cos_1_00 <= 0.35 and m.ratio_cos_1_75 <= 0.20 and a0 * 1.07**3 / 6 >= 1.83)



@pytest.mark.parametrize("direction", ["ccw", "cw"])
def test_offsets_before_the_steer_are_zeroed_out(direction):
    """A steering-wheel, yaw-rate and a_y offset (a sensor zero error) over the straight lead:
    the processing re-zeroes each signal by its mean over the 1 s before the steer starts, so
    every metric equals the one of the same run without the offsets."""
    lead, amp, dt = 1.5, 120.0, 0.001
    t = np.arange(0, 6.5, dt)
    s = S.SIGN[direction]
    sw = swd_profile(t - lead, amp, direction)
    t_r, t_p = lead + S.PERIOD_S / 2, lead + 1.6
    yr = np.where(t < t_r, 0.0, -s * 40.0 * np.sin(0.5 * math.pi * (t - t_r) / (t_p - t_r)))
    yr = np.where(t >= t_p, -s * 40.0 * np.exp(-(t - t_p) / 0.8), yr)
    ay = np.where(t >= lead, s * 3.0 * (t - lead), 0.0)
    clean = process_swd(t, sw, yr, ay, direction, filter_signals=False)
    shifted = process_swd(t, sw + 0.8, yr + 1.5, ay - 0.3, direction, filter_signals=False)
    for f in dataclasses.fields(S.SWDMetrics):
        assert getattr(shifted, f.name) == pytest.approx(getattr(clean, f.name), rel=1e-9,
                                                         abs=1e-9), f.name


@pytest.mark.parametrize("direction", ["ccw", "cw"])
def test_a_run_without_a_second_peak_is_not_judged(direction):
    """A car that keeps yawing the first way after the steer reverses (a spin, or locked
    wheels) has a 'second peak' of almost nothing: 0.02 deg/s here, then 37 deg/s the first way
    again. The ratios would be about -1850 and pass; the run must instead be refused, with the
    reason, and a second peak just above the floor must still be judged."""
    s = S.SIGN[direction]
    lead, amp, dt = 1.0, 150.0, 0.001
    t = np.arange(0, 6.0, dt)
    sw = swd_profile(t - lead, amp, direction)
    t_r = lead + S.PERIOD_S / 2
    bump = 0.02 * np.exp(-(((t - t_r - 0.1) / 0.03) ** 2))  # the tiny 'peak', second direction
    first = 25.0 * np.sin(math.pi * np.clip(t - lead, 0, None) / S.PERIOD_S) * (t < t_r)
    later = 37.0 * (1.0 - np.exp(-np.clip(t - t_r - 0.3, 0, None) / 0.3))
    yr = s * (first - bump + later)
    ay = np.zeros_like(t)
    with pytest.raises(fullcar.InputError, match="second yaw-rate peak"):
        process_swd(t, sw, yr, ay, direction, filter_signals=False)
    # the same run with a real second peak (a third of the first lobe's) is judged
    real = s * (first - 8.0 * np.exp(-(((t - t_r - 0.4) / 0.2) ** 2)))
    m = process_swd(t, sw, real, ay, direction, filter_signals=False)
    assert m.yaw_rate_peak_deg_s == pytest.approx(-s * 8.0, rel=1e-2)



def test_small_amplitude_zeroing_range_stays_before_the_steer():
    """At 23 deg the first lobe's rate (peak 102 deg/s) stays above 75 deg/s for under 200 ms;
    the zeroing range must still end before the steer (else BOS and COS are lost)."""
    t = np.arange(0, 6.0, 0.005)
    sw = swd_profile(t - 1.0, 23.25)
    yr = 0.3 * np.convolve(swd_profile(t - 1.1, 23.25), np.ones(40) / 40, mode="same")
    m = process_swd(t, sw, yr, np.gradient(np.gradient(yr, t), t), "ccw")
    assert m.t_bos_s == pytest.approx(1.0 + math.asin(5 / 23.25) / S.OMEGA, abs=0.01)
    assert m.t_cos_s == pytest.approx(1.0 + S.T3, abs=0.02)  # the 10 Hz filter rounds the kink



def test_swd_filters_leave_a_smooth_response_alone():
    """The phaseless filters (10 Hz steer, 6 Hz yaw rate) change a 0.7 Hz response's metrics by
    far less than the criteria's resolution."""
    t = np.arange(0, 6.0, 0.005)
    sw = swd_profile(t - 1.0, 80.0)
    yr = 0.5 * np.convolve(swd_profile(t - 1.1, 80.0), np.ones(40) / 40, mode="same")
    ay = np.gradient(np.gradient(yr, t), t)
    raw = process_swd(t, sw, yr, ay, "ccw", filter_signals=False)
    filt = process_swd(t, sw, yr, ay, "ccw")
    assert filt.t_bos_s == pytest.approx(raw.t_bos_s, abs=0.01)
    assert filt.ratio_cos_1_00 == pytest.approx(raw.ratio_cos_1_00, abs=0.01)



def _bicycle_lag(car, u: float) -> float:
    """Ramp-response lag (s) of a_y to the steer of the linear bicycle model (total mass and
    yaw inertia, axle stiffnesses 2 C_alpha): -H'(0) / H(0) of H(s) = C (sI - A)^-1 B + D."""
    m, iz = car.total_mass, car.yaw_inertia_total
    a, b = car.cg_to_front_axle, car.cg_to_rear_axle
    cf, cr = 2 * car.cornering_stiffness_front, 2 * car.cornering_stiffness_rear
    A = np.array([[-(cf + cr) / (m * u), -u - (a * cf - b * cr) / (m * u)],
                  [-(a * cf - b * cr) / (iz * u), -(a * a * cf + b * b * cr) / (iz * u)]])
    B = np.array([cf / m, a * cf / iz])
    C = A[0] + np.array([0.0, u])
    ai = np.linalg.inv(A)
    return float((C @ ai @ ai @ B) / (-C @ ai @ B + B[0]))



def test_sis_a_against_the_steady_state_formula_and_the_ramp_lag():
    """Neutral set on fixed-stiffness linear tires (a near-linear car), speed held at 80 km/h:
    on a slow 0.5 deg/s ramp A is the steady-state i_s (L a_y / v^2 + K_us a_y) at 0.3 g within
    3 %; at the regulation's 13.5 deg/s it exceeds it by 13.5 deg/s times the bicycle model's
    ramp lag (0.69 s for these soft tires) within 10 %: the SIS's A is not a steady-state
    angle (docs/procedures.md)."""
    car = fullcar.vehicle("neutral")
    ay = 0.3 * car.gravity
    v = 80 / 3.6
    steady = car.steering_ratio * math.degrees(car.wheelbase * ay / v**2
                                               + car.understeer_gradient * ay)
    slow, swa = sis_run(car, "ccw", None, "linear-fixed", 0.4, 8, rate_deg_s=0.5)
    a_slow = sis_a(slow, swa, car.gravity)
    assert a_slow["A_deg"] == pytest.approx(steady, rel=0.03)
    fast, swa = sis_run(car, "ccw", None, "linear-fixed", 0.4, 8)
    a_fast = sis_a(fast, swa, car.gravity)
    assert a_fast["A_deg"] - steady == pytest.approx(13.5 * _bicycle_lag(car, v), rel=0.10)
    assert a_fast["r2"] > 0.99
    n = int(np.searchsorted(fast.time, 1.0 + a_fast["A_deg"] / 13.5))
    assert np.abs(fast["u"][:n] * 3.6 - 80.0).max() < 0.1  # 80 +- 2 km/h required



def test_sis_a_of_a_near_linear_car_is_the_steady_state_angle():
    """The acceptance line as written: a near-linear car, fixed linear tires ten times as stiff
    (260 kN/rad: a ramp lag of 0.018 s, so 13.5 deg/s x lag is 2 % of A), at the regulation's
    13.5 deg/s: A is i_s (L a_y / v^2 + K_us a_y) at 0.3 g within 3 %."""
    base = fullcar.vehicle("neutral")
    car = dataclasses.replace(base, cornering_stiffness_front=10 * base.cornering_stiffness_front,
                              cornering_stiffness_rear=10 * base.cornering_stiffness_rear)
    ay, v = 0.3 * car.gravity, 80 / 3.6
    steady = car.steering_ratio * math.degrees(car.wheelbase * ay / v**2
                                               + car.understeer_gradient * ay)
    assert 13.5 * _bicycle_lag(car, v) < 0.02 * steady
    r, swa = sis_run(car, "ccw", None, "linear-fixed", 0.4, 8)
    assert sis_a(r, swa, car.gravity)["A_deg"] == pytest.approx(steady, rel=0.03)



def test_fmvss126_end_to_end_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "t"
    code = main(["test", "fmvss126", "--vehicle", "understeer", "--out", str(out)])
    v = json.loads((out / "verdict.json").read_text())
    assert code == (0 if v["pass"] else 1)
    assert v["A_deg"] == round(np.mean([abs(x["A_deg"]) for x in v["sis"]]), 1)
    assert len(v["sis"]) == 6 and {x["direction"] for x in v["sis"]} == {"ccw", "cw"}
    amps = amplitude_series(v["A_deg"])
    assert [x["amplitude_deg"] for x in v["swd"]] == amps + amps
    for x in v["swd"]:
        if "event" not in x:
            assert x["pass"] == (x["ratio_cos_1_00"] <= 0.35 and x["ratio_cos_1_75"] <= 0.20
                                 and x["responsiveness_pass"])
        else:
            assert x["pass"] is False
    assert v["pass"] == all(x["pass"] for x in v["swd"])
    header = (out / f"swd_ccw_{amps[0]:.1f}.csv").read_text().splitlines()[0]
    assert header.startswith("time [s],steering_wheel_angle_deg [deg],yaw_rate")
    assert "Sine with dwell" in (out / "index.html").read_text()
    assert main(["test", "--list"]) == 0 and "fmvss126" in capsys.readouterr().out
    assert main(["test", "iso9999", "--out", str(tmp_path / "x")]) == 2



@pytest.mark.parametrize(("field", "limit", "criterion"), [
    ("ratio_cos_1_00", 0.35, "stability_1_pass"), ("ratio_cos_1_75", 0.20, "stability_2_pass")])
def test_the_lateral_stability_criteria_at_their_limits(field, limit, criterion):
    """S5.2.1 / S5.2.2 (docs/procedures.md): a ratio at the limit passes, 0.1 % above it fails,
    in either steering direction, whatever the other criteria say."""
    from fullcar.procedures.swd import SWDMetrics
    from fullcar.procedures.swd import judge_swd

    for direction, sign in (("ccw", 1.0), ("cw", -1.0)):
        for value, ok in ((limit, True), (limit * 0.999, True), (limit * 1.001, False)):
            m = SWDMetrics(t_bos_s=1.0, t_cos_s=2.9, yaw_rate_peak_deg_s=30.0 * sign,
                           ratio_cos_1_00=0.1, ratio_cos_1_75=0.05,
                           lateral_displacement_m=2.5 * sign)
            m = dataclasses.replace(m, **{field: value})
            row = judge_swd(m, 100.0, 18.0, direction)
            assert row[criterion] is ok and row["pass"] is ok, (direction, value)



@pytest.mark.parametrize(("mass_class", "limit"), [("light", 1.83), ("heavy", 1.52)])
def test_the_responsiveness_criterion_at_its_limit_and_where_it_applies(mass_class, limit):
    """S5.3: |Y(BOS + 1.07 s)| >= 1.83 m (1.52 m above 3,500 kg) in the first lobe's direction,
    judged only from 5 A: at the limit it passes, 1 mm short fails, the wrong way fails, and
    below 5 A it does not count."""
    from fullcar.procedures.swd import SWDMetrics
    from fullcar.procedures.swd import judge_swd

    a = 18.0
    for direction, sign in (("ccw", 1.0), ("cw", -1.0)):
        for y, amp, ok in ((limit, 5 * a, True), (limit - 0.001, 5 * a, False),
                           (-limit * 1.5, 5 * a, False), (limit - 0.5, 5 * a - 0.1, True)):
            m = SWDMetrics(1.0, 2.9, 30.0 * sign, 0.1, 0.05, y * sign)
            row = judge_swd(m, amp, a, direction, mass_class)
            assert row["responsiveness_pass"] is ok and row["pass"] is ok, (direction, y, amp)
            assert row["responsiveness_applies"] is (amp >= 5 * a)

