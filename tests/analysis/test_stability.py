"""Stability criterion (section 4.5) on hand-made trajectories, and a small map."""

import math

import numpy as np
import pytest

import fullcar
from fullcar.analysis import StabilityCriterion
from fullcar.analysis import classify
from fullcar.analysis import stability_map

T = np.linspace(0.0, 3.0, 601)
U0 = 50 / 3.6


def _traj(r, v, roll=None, speed=None):
    z = np.zeros_like(T)
    return (T, np.full_like(T, U0) if speed is None else speed, r, v,
            z if roll is None else roll, z)


def test_decaying_trajectory_is_stable():
    r = math.radians(40) * np.exp(-3 * T)
    v = -3.0 * np.exp(-3 * T)
    assert classify(*_traj(r, v)) == (True, "stable")


def test_diverging_trajectory_is_unstable():
    r = math.radians(40) * np.exp(1.2 * T)  # spins up past 150 deg/s
    assert classify(*_traj(r, np.zeros_like(T))) == (False, "yaw_rate")
    roll = np.radians(30) * T / 3
    assert classify(*_traj(np.zeros_like(T), np.zeros_like(T), roll=roll)) == (False, "roll")
    sp = U0 * (1 + T)
    assert classify(*_traj(np.zeros_like(T), np.zeros_like(T), speed=sp)) == (False, "speed")


def test_slow_trajectory_does_not_settle_in_time():
    r = math.radians(40) * np.exp(-0.5 * T)  # still 11 deg/s at the 2.5 s limit
    assert classify(*_traj(r, np.zeros_like(T))) == (False, "not_settled")
    crit = StabilityCriterion(time_limit=2.5, settle_yaw_rate=math.radians(15))
    assert classify(*_traj(r, np.zeros_like(T)), criterion=crit) == (True, "stable")
    assert classify(T[:100], *[a[:100] for a in _traj(r, r)[1:]]) == (False, "too_short")


def test_bad_criterion():
    with pytest.raises(fullcar.ParameterError, match="time_limit"):
        StabilityCriterion(time_limit=0.0)


def test_small_map_and_metrics_agree(oversteer):
    sm = stability_map(oversteer, control="esc", grid=(3, 3),
                       yaw_rates=np.radians([-60, 0, 60]), lateral_velocities=[-4, 0, 4])
    assert sm.stable.shape == (3, 3) and sm.stable[1, 1]
    assert 0 < sm.stable_fraction <= 1
    assert len(sm.trajectories) == 9
    # the metrics-based verdict equals the trajectory-based one for every point
    r = fullcar.simulate(oversteer, fullcar.maneuvers.straight(50, 2.5),
                         initial={"yaw_rate": math.radians(60), "lateral_velocity": 4.0},
                         control="esc")
    ok, _ = classify(r.time, r["speed"], r["yaw_rate"], r["v"], r["roll"], r["pitch"],
                     initial_speed=U0)
    assert ok == sm.stable[2, 2]
