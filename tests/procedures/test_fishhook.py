"""The NHTSA fishhook: its steering profile and the roll-rate trigger."""

from __future__ import annotations

import json

import numpy as np
import pytest

import fullcar
from fullcar.cli import main


def test_fishhook_profile_and_roll_rate_trigger(tmp_path):
    """The profile ramps at 720 deg/s to s 6.5 A, counter-steers at the trigger, holds 3 s and
    returns; in each run the counter-steer starts at the first sample after the first ramp at
    which |body roll rate| <= 1.5 deg/s (the closed-loop dwell, found on a probe run, holds on
    the final run too); tip-up is both inside wheels 50.8 mm up at once."""
    from fullcar.procedures import fishhook
    from fullcar.procedures.fishhook import INSIDE
    from fullcar.procedures.fishhook import fishhook_profile

    t = np.arange(0, 8.0, 0.001)
    sw = fishhook_profile(t, 144.0, "cw", 2.0)
    assert np.abs(np.diff(sw)).max() / 1e-3 == pytest.approx(720.0, rel=1e-6)
    assert sw[np.searchsorted(t, 1.5)] == pytest.approx(-144.0)
    assert sw[np.searchsorted(t, 2.0 + 0.4 + 2.9)] == pytest.approx(144.0)
    assert sw[-1] == 0.0
    out = tmp_path / "f"
    code = main(["test", "fishhook", "--vehicle", "neutral", "--out", str(out)])
    v = json.loads((out / "verdict.json").read_text())
    assert code == (0 if v["pass"] else 1)
    for row in v["runs"]:
        csv = np.loadtxt(out / f"fishhook_{row['direction']}_{row['speed_kph']:.0f}.csv",
                         delimiter=",", skiprows=1)
        assert not row["dwell_timed_out"] and 0.1 < row["dwell_s"] < 1.0
        assert row["tip_up"] == (row["inside_lift_max_m"] >= 0.0508 or "roll_limit" in
                                 row["event"])
        assert row["pass"] is not row["tip_up"]
        assert row["reason"] == ("tip_up" if row["tip_up"] else None)
        assert np.abs(csv[:, 1]).max() == pytest.approx(6.5 * v["A_deg"], rel=1e-9)
    car = fullcar.vehicle("neutral")
    r = fishhook(car).runs[0]
    t_hold = 1.0 + r.row["amplitude_deg"] / 720.0
    t_c = t_hold + r.row["dwell_s"]
    p = np.abs(np.degrees(r.result["roll_rate_body"]))
    between = (r.result.time >= t_hold) & (r.result.time < t_c - 1e-9)
    assert p[between].min() > 1.5 and p[np.searchsorted(r.result.time, t_c)] <= 1.5
    assert INSIDE["ccw"] == ("fr", "rr")

