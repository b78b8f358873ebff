"""ISO 4138 steady-state circular driving: the understeer gradient against the linear value, the
command line."""

from __future__ import annotations

import json

import pytest

import fullcar
from fullcar.cli import main


@pytest.mark.parametrize("preset", ["neutral", "oversteer", "understeer"])
def test_iso4138_understeer_gradient_matches_the_linear_value(preset):
    """ISO 4138 constant speed (50 km/h: below the 77 km/h critical speed of the oversteering
    'understeer' set), fixed linear tires: the understeer gradient in the linear range (1-3
    m/s^2) is the bicycle model's K_us within 5 % (the neutral set's K_us = 0: within 5 % of
    the other presets' |K_us|), in both directions."""
    from fullcar.procedures import iso4138

    car = fullcar.vehicle(preset)
    v = iso4138(car, tire="linear-fixed", speed_kph=50.0)
    k = car.understeer_gradient_deg_per_g
    tol = 0.05 * (abs(k) if abs(k) > 0.5 else 3.113)
    for run in v["runs"]:
        assert run["understeer_gradient_deg_per_g"] == pytest.approx(k, abs=tol), run
        assert run["speed_error_kph"] < 0.5
        assert run["roll_gradient_deg_per_mps2"] > 0
    assert v["note"] == ""



def test_iso4138_from_the_command_line_warns_above_the_critical_speed(tmp_path, capsys):
    out = tmp_path / "i"
    assert main(["test", "iso4138", "--vehicle", "understeer", "--speed-kph", "100",
                 "--tire", "linear-fixed", "--out", str(out)]) == 0
    v = json.loads((out / "verdict.json").read_text())
    assert "above the linear critical speed 77 km/h" in v["note"]
    assert "critical speed" in capsys.readouterr().err
    assert (out / "iso4138_swa_ay.png").is_file() and (out / "iso4138_ccw.csv").is_file()
    assert main(["test", "fmvss126", "--speed-kph", "90", "--out", str(tmp_path / "f")]) == 2

