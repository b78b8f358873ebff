"""Issue 20: seat signals against rigid-body kinematics, the ISO 2631-1 weightings against the
standard's tabulated values, the ISO 8608 road against its class PSD, and the report's comfort
experiments."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import signal as sps

import fullcar
from fullcar import maneuvers as M
from fullcar.analysis import comfort as C
from fullcar.cli import main
from fullcar.layouts.plant import IN_ROAD
from fullcar.maneuvers import roads as R

F = np.array([0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25,
              31.5, 40, 50, 63, 80])
"""One-third-octave centre frequencies of ISO 2631-1 Table 3, Hz."""
TABLE_WK = np.array([0.418, 0.459, 0.477, 0.482, 0.484, 0.494, 0.531, 0.631, 0.804, 0.967,
                     1.039, 1.054, 1.036, 0.988, 0.902, 0.768, 0.636, 0.513, 0.405, 0.314,
                     0.246, 0.186, 0.132])
"""W_k of ISO 2631-1 Table 3 (factor, 0.5-80 Hz)."""
TABLE_WD = np.array([0.853, 0.944, 0.992, 1.011, 1.008, 0.968, 0.890, 0.776, 0.642, 0.512,
                     0.409, 0.323, 0.253, 0.201, 0.160, 0.125, 0.099, 0.079, 0.062, 0.048,
                     0.037, 0.0295, 0.0211])
"""W_d of ISO 2631-1 Table 3 as transcribed here; 63 and 80 Hz are from the Annex A definition
(the transcription at hand reads 0.026 and 0.016 there, which the normative filter does not
give: docs/comfort.md)."""


@pytest.mark.parametrize(("kind", "table"), [("Wk", TABLE_WK), ("Wd", TABLE_WD)])
def test_weighting_filters_match_the_tabulated_values(kind, table):
    """Each tabulated factor within its own rounding (three significant figures: half a unit of
    the last digit, 0.004-0.033 dB for W_k) plus 0.005 dB: a 5 % error in any filter parameter
    fails. W_d above 8 Hz: within 0.5 dB only; the transcription at hand departs from the
    normative filter there by 0.03-0.42 dB, more than its rounding (docs/comfort.md)."""
    gain = C.weighting_gain(kind, F)
    err_db = 20 * np.log10(gain / table)
    tol = 20 * np.log10(1 + 0.0005 / table) + 0.005
    if kind == "Wd":
        tol = np.where(F > 8.0, 0.5, tol)
    assert np.all(np.abs(err_db) <= tol), dict(zip(F, (err_db - tol).round(3), strict=True))


@pytest.mark.parametrize("key", ["f1", "f3", "f4", "q4", "f5", "q5", "f6", "q6"])
def test_a_5_percent_filter_parameter_error_leaves_the_wk_table(monkeypatch, key):
    """The check above is sharp enough to see any W_k parameter 5 % off."""
    wk = dict(C.WEIGHTINGS["Wk"], **{key: C.WEIGHTINGS["Wk"][key] * 1.05})
    monkeypatch.setitem(C.WEIGHTINGS, "Wk", wk)
    err_db = 20 * np.log10(C.weighting_gain("Wk", F) / TABLE_WK)
    assert np.any(np.abs(err_db) > 20 * np.log10(1 + 0.0005 / TABLE_WK) + 0.005), key


@pytest.mark.parametrize("kind", ["Wk", "Wd"])
@pytest.mark.parametrize("f", [1.0, 4.0, 12.5, 40.0])
def test_sampled_weighting_matches_the_analog_gain(kind, f):
    """The bilinear discretisation of the upsampled signal (a second method) gives the analog
    gain for a sine sampled at 200 Hz: weighted RMS = |W(f)| A / sqrt(2) within 1 %."""
    t = np.arange(0, 40, 0.005)
    x = 2.0 * np.sin(2 * np.pi * f * t)
    aw, fs = C.weighted(t, x, kind)
    steady = aw[int(10 * fs):]  # past the start-up transient of the 0.4 Hz band limit
    got = float(np.sqrt(np.mean(steady**2)))
    assert got == pytest.approx(C.weighting_gain(kind, f)[()] * 2.0 / math.sqrt(2), rel=0.01)
    assert C.rms(t, x, kind) == pytest.approx(got, rel=0.1)  # the transient counts a little


def test_mtvv_of_a_steady_sine_is_its_rms_and_sees_a_transient():
    t = np.arange(0, 40, 0.005)
    x = np.sin(2 * np.pi * 5 * t)
    aw, fs = C.weighted(t, x, "Wk")
    assert C.mtvv(t, x, "Wk") == pytest.approx(float(np.sqrt(np.mean(aw[int(10 * fs):] ** 2))),
                                               rel=0.05)


def test_mtvv_sees_a_transient_the_rms_averages_away():
    t = np.arange(0, 20, 0.005)
    x = np.where((t > 10) & (t < 10.5), 3.0 * np.sin(2 * np.pi * 5 * t), 0.0)
    assert C.mtvv(t, x, "Wk") > 3 * C.rms(t, x, "Wk")
    with pytest.raises(fullcar.InputError, match="uniformly sampled"):
        C.rms(np.r_[t[:5], t[6:]], np.r_[x[:5], x[6:]], "Wk")


def test_tilted_body_at_rest_reads_g_sin_phi(neutral):
    """Left wheels on a 5 cm step, standing still: the body rolls right side down and the seat
    (at rest, no rotation) reads g sin(phi) cos(theta) sideways, like the c.g. (to 0.01 m/s^2:
    the car is not quite still, its tires creep at 5e-5 m/s under the rolled body's link
    forces)."""
    t = np.array([0.0, 0.2, 0.5, 4.0])
    road = np.zeros((4, 4))
    road[2:, [0, 2]] = 0.05
    r = fullcar.simulate(neutral, M.from_table(t, road_m=road, speed_kph=0.0))
    phi, th = r["roll"][-1], r["pitch"][-1]
    assert phi > 0.005
    g = neutral.gravity
    assert r["seat_ay"][-1] == pytest.approx(g * math.sin(phi) * math.cos(th), abs=0.01)
    assert r["seat_az"][-1] == pytest.approx(g * math.cos(phi) * math.cos(th), abs=0.01)
    assert abs(r["roll_rate"][-1]) < 1e-3 and r["seat_ay"][-1] == pytest.approx(
        r["ay_imu"][-1], abs=0.005)


def test_steady_turn_without_roll_reads_ay_plus_the_seat_offset(neutral):
    """7-DOF horizontal car (no roll) in a steady turn: seat_ay = a_y - r^2 seat_y, and at the
    c.g. the seat reads exactly the c.g.'s specific force."""
    m = M.steady_curve(60, 2.0, duration=8.0)
    r = fullcar.simulate(neutral, m, model="7dof-h")
    yr = r["yaw_rate"][-1]
    assert r["seat_ay"][-1] == pytest.approx(r["ay"][-1] - yr**2 * neutral.seat_y, rel=1e-3)
    cg = fullcar.vehicle("neutral", seat_x=0.0, seat_y=0.0, seat_z=0.0)
    rc = fullcar.simulate(cg, m, model="7dof-h")
    np.testing.assert_allclose(rc["seat_ay"], rc["ay_imu"], rtol=0, atol=1e-12)
    assert rc["seat_ay"][-1] == pytest.approx(rc["ay"][-1], rel=1e-9)


def test_seat_rotation_terms_match_numerical_differentiation(oversteer):
    """14-DOF S-turn: seat minus c.g. specific force equals alpha x r + omega x (omega x r)
    with alpha from finite differences of the logged body rates (a second method; passive, since
    a sampled controller's held commands make alpha jump at every sample)."""
    r = fullcar.simulate(oversteer, M.get("s-turn"), tire="combined")
    t = r.time
    p, q, w = r["roll_rate_body"], r["pitch_rate_body"], r["yaw_rate_body"]
    ap, aq, aw = (np.gradient(a, t) for a in (p, q, w))
    rx, ry, rz = oversteer.seat_x, oversteer.seat_y, oversteer.seat_z
    c1, c2, c3 = q * rz - w * ry, w * rx - p * rz, p * ry - q * rx
    want = {"seat_ax": r["ax_imu"] + aq * rz - aw * ry + q * c3 - w * c2,
            "seat_ay": r["ay_imu"] + aw * rx - ap * rz + w * c1 - p * c3,
            "seat_az": r["az_imu"] + ap * ry - aq * rx + p * c2 - q * c1}
    imu = {"seat_ax": "ax_imu", "seat_ay": "ay_imu", "seat_az": "az_imu"}
    for name, w_ in want.items():
        d = r[name] - r[imu[name]]
        assert np.abs(d).max() > 0.05, name  # the offset matters
        err = np.abs(r[name] - w_)[2:-2].max()
        assert err < 0.02 * np.abs(d).max(), (name, err)


def test_road_psd_matches_the_class_in_each_octave_band():
    bands = [(0.05 * 2**i, min(0.05 * 2 ** (i + 1), 5.0)) for i in range(7)]
    ratio = np.zeros(len(bands))
    seeds = range(6)
    for seed in seeds:
        _, zl, zr = R.iso8608_profile("C", length=2000.0, seed=seed, spacing=0.02)
        for z in (zl, zr):
            f, pxx = sps.welch(z, fs=50.0, nperseg=2**15)
            for i, (a, b) in enumerate(bands):
                sel = (f >= a) & (f < b)
                ratio[i] += (np.trapezoid(pxx[sel], f[sel])
                             / np.trapezoid(R.iso8608_psd("C", f[sel]), f[sel]))
    ratio /= 2 * len(seeds)
    assert np.abs(ratio - 1).max() < 0.10, ratio.round(3)


def test_road_classes_seeds_coherence_and_rear_delay():
    assert R.ISO8608_GD0["C"] == pytest.approx(256e-6) and R.ISO8608_GD0["H"] == 262144e-6
    a = R.iso8608_profile("D", length=500.0, seed=3)
    b = R.iso8608_profile("D", length=500.0, seed=3)
    c = R.iso8608_profile("D", length=500.0, seed=4)
    np.testing.assert_array_equal(a[1], b[1])
    assert not np.allclose(a[1], c[1])
    # long waves shared by both tracks, short ones not
    x, zl, zr = R.iso8608_profile("C", length=1000.0, seed=1, track=1.5)
    lo = sps.sosfiltfilt(sps.butter(4, 0.05, fs=50.0, output="sos"), np.c_[zl, zr], axis=0)
    hi = sps.sosfiltfilt(sps.butter(4, 3.0, "high", fs=50.0, output="sos"), np.c_[zl, zr],
                         axis=0)
    assert np.corrcoef(lo.T)[0, 1] > 0.95 and abs(np.corrcoef(hi.T)[0, 1]) < 0.2
    m = M.rough_road(72.0, "C", 4.0, seed=2, wheelbase=2.5)
    lag = 2.5 / 20.0
    road = m.table[:, IN_ROAD : IN_ROAD + 4]
    i = m.time > lag + 0.01
    delayed = np.interp(m.time[i] - lag, m.time, road[:, 0])
    d = road[i, 2] - delayed  # each corner starts at zero height: equal up to a constant
    assert np.ptp(d) < 2e-4 and np.std(road[:, 0]) > 10 * np.ptp(d)
    with pytest.raises(M.ManeuverError, match=r"rough_road\(\): unknown road class 'Z'"):
        M.rough_road(road_class="Z")


def test_run_accepts_a_road(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "--maneuver", "straight", "--speed-kph", "80", "--duration", "2",
                 "--road", "iso8608-C", "--out", str(out)]) == 0
    summary = json.loads(next(out.glob("*.json")).read_text())
    assert summary["maneuver"] == "straight+iso8608-C"
    assert main(["run", "--maneuver", "straight", "--road", "iso8608-Q",
                 "--out", str(tmp_path / "q")]) == 2
    assert "unknown --road 'iso8608-Q'" in capsys.readouterr().err


def test_ride_on_class_c_road_is_in_the_iso_2631_range(neutral):
    """Passive neutral car, class-C road, 80 km/h: the vertical weighted RMS at the seat lies in
    the 0.3-2 m/s^2 band ISO 2631-1 Annex C calls 'fairly' to 'very uncomfortable' (a class-C
    road is a poor one), and the vertical axis dominates."""
    r = fullcar.simulate(neutral, M.rough_road(80.0, "C", 6.0, seed=0))
    c = C.seat_comfort(r, t_start=1.0)
    assert 0.3 < c["aw_z"] < 2.0
    assert c["aw_z"] > 3 * max(c["aw_x"], c["aw_y"])
    assert c["a_v"] == pytest.approx(math.sqrt(c["aw_x"] ** 2 + c["aw_y"] ** 2
                                               + c["aw_z"] ** 2))
    sel = r.time >= 1.0  # each figure is the metric of the seat signal from t_start on
    for axis, kind in C.AXIS_WEIGHTING.items():
        a = r[f"seat_a{axis}"][sel]
        assert c[f"aw_{axis}"] == C.rms(r.time[sel], a, kind)
        assert c[f"mtvv_{axis}"] == C.mtvv(r.time[sel], a, kind) >= c[f"aw_{axis}"]


@pytest.mark.parametrize("burst_at", [0.0, 7.3])
def test_mtvv_is_the_largest_running_rms_over_tau(burst_at):
    """MTVV against an independent running RMS of the weighted signal (a convolution with a
    tau-long box), for a burst at the record's start (the first window counts) and inside it."""
    t = np.arange(0, 12, 0.005)
    x = 0.2 * np.sin(2 * np.pi * 3 * t) + np.where(
        (t >= burst_at) & (t < burst_at + 0.4), 2.0 * np.sin(2 * np.pi * 8 * t), 0.0)
    for tau in (1.0, 0.25):
        aw, fs = C.weighted(t, x, "Wk")
        n = int(round(tau * fs))
        ref = math.sqrt(np.convolve(aw**2, np.ones(n), mode="valid").max() / n)
        assert C.mtvv(t, x, "Wk", tau=tau) == pytest.approx(ref, rel=1e-9)
    # tau the whole record: one window, the RMS itself
    assert C.mtvv(t, x, "Wk", tau=12.0) == pytest.approx(C.rms(t, x, "Wk"), rel=1e-12)


def test_comfort_inputs_are_refused_by_name_at_their_bounds():
    t = np.arange(0, 1.0, 0.005)
    x = np.sin(2 * np.pi * 5 * t)
    assert C.rms(t[:8], x[:8], "Wk") >= 0.0  # 8 samples: the fewest allowed
    with pytest.raises(fullcar.InputError) as e:
        C.rms(t[:7], x[:7], "Wk")
    assert str(e.value) == "comfort: time must be a finite 1-D array of at least 8 samples, s"
    with pytest.raises(fullcar.InputError, match="at least 8 samples"):
        C.rms(np.r_[t[:9], np.nan], np.r_[x[:9], 0.0], "Wk")
    jitter = t.copy()
    jitter[50] += 0.4e-6 * 0.005  # within the 1e-6 relative tolerance on the sample period
    assert C.rms(jitter, x, "Wk") == pytest.approx(C.rms(t, x, "Wk"), rel=1e-6)
    jitter[50] += 2e-6 * 0.005
    with pytest.raises(fullcar.InputError) as e:
        C.rms(jitter, x, "Wk")
    assert str(e.value) == "comfort: time must be uniformly sampled and increasing"
    with pytest.raises(fullcar.InputError, match="uniformly sampled and increasing"):
        C.rms(t[::-1], x, "Wk")
    with pytest.raises(fullcar.InputError) as e:
        C.rms(t, x[:-1], "Wk")
    assert str(e.value) == "comfort: accel must be finite and shaped like time"
    with pytest.raises(fullcar.InputError, match="accel must be finite"):
        C.rms(t, np.where(t > 0.5, np.inf, x), "Wk")
    with pytest.raises(fullcar.InputError) as e:
        C.rms(t, x, "Wz")
    assert str(e.value).startswith("unknown weighting 'Wz'; valid: ")
    with pytest.raises(fullcar.InputError) as e:
        C.mtvv(t, x, "Wk", tau=0.0)
    assert str(e.value) == "mtvv(): tau = 0.0 s is out of range; allowed (0, 100] s"
    with pytest.raises(fullcar.InputError, match=r"tau = 100.5 s is out of range"):
        C.mtvv(t, x, "Wk", tau=100.5)
    with pytest.raises(fullcar.InputError) as e:
        C.mtvv(t, x, "Wk", tau=2.0)
    assert str(e.value) == "mtvv(): the record (1 s) is shorter than tau = 2 s"
    assert C.mtvv(np.arange(0, 100.0, 0.01), np.sin(np.arange(0, 100.0, 0.01)), "Wk",
                  tau=100.0) > 0.0  # tau = 100 s: the longest allowed, a record of 100 s


def test_a_record_sampled_faster_than_the_filter_rate_is_weighted_as_it_is():
    """At 4 kHz (above the 2 kHz filter rate: no upsampling) the weighted 5 Hz sine has the
    analog gain of W_k, and a mean (gravity) is removed, not weighted."""
    t = np.arange(0, 20, 1 / 4000)
    x = np.sin(2 * np.pi * 5 * t)
    aw, fs = C.weighted(t, 9.81 + x, "Wk")
    assert fs == pytest.approx(4000.0)
    gain = float(np.abs(C.weighting_gain("Wk", [5.0]))[0])
    assert np.sqrt(np.mean(aw[int(5 * fs):] ** 2)) == pytest.approx(gain / math.sqrt(2), rel=0.01)
    assert C.rms(t, 9.81 + x, "Wk") == pytest.approx(C.rms(t, x, "Wk"), rel=1e-9)

