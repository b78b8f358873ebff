"""Batch engine: equality with single runs, thread-count determinism, logging modes."""

import numba
import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M

INIS = [{"yaw_rate": w, "lateral_velocity": v} for w, v in ((0.0, 0.0), (0.3, -1.0),
                                                            (-0.5, 2.0))]


@pytest.mark.parametrize("control", [None, "esc", "esc-tv", "amc", "esc+amc"])
def test_batch_equals_single_bit_for_bit(oversteer, control):
    m = M.steady_curve(speed_kph=60, steer_deg=2.0, duration=2.0)
    batch = fullcar.simulate(oversteer, m, control=control, initial=INIS)
    for ini, rb in zip(INIS, batch, strict=True):
        rs = fullcar.simulate(oversteer, m, control=control, initial=ini)
        assert np.array_equal(rs.states, rb.states)
        for n in ("yaw_rate", "f_act_fl", "torque_cmd_rl", "roll_ref"):
            assert np.array_equal(rs[n], rb[n], equal_nan=True), n
        assert rs.metrics == rb.metrics


def test_deterministic_across_threads_and_repeats(oversteer):
    m = M.get("s-turn").with_duration(3.0)
    inis = [{"yaw_rate": w} for w in np.linspace(-0.4, 0.4, 7)]
    n0 = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = fullcar.simulate(oversteer, m, control="esc+amc", initial=inis)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        many = fullcar.simulate(oversteer, m, control="esc+amc", initial=inis)
        again = fullcar.simulate(oversteer, m, control="esc+amc", initial=inis)
    finally:
        numba.set_num_threads(n0)
    for a, b, c in zip(one, many, again, strict=True):
        assert np.array_equal(a.states, b.states) and np.array_equal(b.states, c.states)


def test_logging_modes(oversteer):
    m = M.get("s-turn").with_duration(3.0)
    full = fullcar.simulate(oversteer, m, control="esc")
    dec = fullcar.simulate(oversteer, m, control="esc", log=10)
    met = fullcar.simulate(oversteer, m, control="esc", log="metrics")
    assert dec.time.size == (full.time.size - 1) // 10 + 1
    for n in ("yaw_rate", "torque_cmd_rl", "fz_fl"):
        assert np.array_equal(dec[n], full[n][::10])
    assert met.time.size == 0 and met.states.shape[0] == 0
    assert full.metrics == dec.metrics == met.metrics
    # metrics are those of the full history
    assert met.metrics["max_abs_yaw_rate"] == pytest.approx(np.abs(full["yaw_rate"]).max())
    assert met.metrics["max_abs_roll"] == pytest.approx(np.abs(full["roll"]).max())
    assert met.metrics["beta_rms"] == pytest.approx(np.sqrt(np.mean(full["beta"] ** 2)))
    assert met.metrics["final_u"] == pytest.approx(full["u"][-1])
    assert met.metrics["min_speed"] == pytest.approx(full["speed"].min())
    with pytest.raises(ValueError, match="log"):
        fullcar.simulate(oversteer, m, log="some")


def test_metrics_only_memory_is_bounded(oversteer):
    """A metrics-only batch allocates one row per run, whatever the duration."""
    m = M.straight(speed_kph=50, duration=10.0)
    inis = [{"yaw_rate": w} for w in np.linspace(-0.2, 0.2, 600)]
    res = fullcar.simulate(oversteer, m, control="esc+amc", initial=inis, log="metrics")
    assert len(res) == 600 and all(r.states.size == 0 for r in res)
    assert [r.meta["run"] for r in res] == list(range(600))
    # per run: metrics + events (+ a 2001 x 8 preview table while it runs) -> far below 2 GB for
    # 10,000 runs: 10,000 x (13 + 4) x 8 B of results
    assert sum(len(r.metrics) for r in res) == 600 * 13


@pytest.mark.parametrize("control", [None, "esc+amc"])
def test_batch_over_maneuvers_equals_single_runs(oversteer, control):
    """A list of maneuvers (different table lengths, speeds, inputs; one duration) runs as one
    batch and gives each single run bit for bit, the AMC's deterministic preview included."""
    mans = [M.step_steer(speed_kph=80, steer_deg=1.0).with_duration(2.0),
            M.sine_steer(speed_kph=60, amplitude_deg=2.0).with_duration(2.0),
            M.straight(speed_kph=40, duration=2.0)]
    batch = fullcar.simulate(oversteer, mans, control=control, tire="combined")
    assert [r.meta["maneuver"] for r in batch][0] == ["step-steer", "sine-steer", "straight"]
    for m, rb in zip(mans, batch, strict=True):
        rs = fullcar.simulate(oversteer, m, control=control, tire="combined")
        assert np.array_equal(rs.states, rb.states)
        assert np.array_equal(rs["steer"], rb["steer"]) and rs.metrics == rb.metrics


def test_batch_over_maneuvers_refuses_what_it_cannot_run(oversteer):
    a = M.straight(speed_kph=40, duration=2.0)
    with pytest.raises(ValueError, match="share a duration"):
        fullcar.simulate(oversteer, [a, a.with_duration(3.0)])
    with pytest.raises(ValueError, match="same length"):
        fullcar.simulate([oversteer] * 2, [a] * 3)
    bump = M.road_bump(a, height=0.05)
    with pytest.raises(ValueError, match="one road"):
        fullcar.simulate(oversteer, [a, bump], control="amc")
    assert len(fullcar.simulate(oversteer, [a, bump])) == 2  # fine without the preview
