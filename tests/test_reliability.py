"""Issue 14: every example of a crash, silent garbage or hang found by trying fullcar as a new
user now gives a named error, a stopping event or a correct run. One test per class of input."""

from __future__ import annotations

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.errors import FileError
from fullcar.errors import FullcarError
from fullcar.errors import InputError
from fullcar.errors import InputTypeError


@pytest.fixture(scope="module")
def car():
    return fullcar.vehicle("neutral")


# ------------------------------------------------------------------ vehicle files and fields
def test_binary_and_latin1_vehicle_files_name_the_file(tmp_path):
    for name, data in (("bin.toml", bytes(range(256))),
                       ("latin.toml", 'name = "Citro\xebn"\n'.encode("latin-1"))):
        p = tmp_path / name
        p.write_bytes(data)
        with pytest.raises(FileError, match=rf"vehicle file .*{name}: not UTF-8"):
            fullcar.load_vehicle(p)


def test_toml_integer_beyond_float_range_is_out_of_range(tmp_path):
    text = (fullcar.vehicle("neutral").to_toml(tmp_path / "v.toml").read_text()
            .replace("sprung_mass = 1440.0", "sprung_mass = " + "9" * 400))
    p = tmp_path / "huge.toml"
    p.write_text(text)
    with pytest.raises(fullcar.ParameterError, match=r"'sprung_mass' = inf is not finite"):
        fullcar.load_vehicle(p)


def test_spring_in_kn_per_m_is_refused_by_its_natural_frequency():
    """A 32.5 N/m spring (kN/m slip) would sit 109 m deflected: refused, naming the field."""
    with pytest.raises(fullcar.ParameterError,
                       match=r"body natural frequency 0.0478 Hz at the front axle .* spring_front "
                             r"= 32.5 N/m .* sprung_mass 1440 kg"):
        fullcar.vehicle("neutral", spring_front=32.5, spring_rear=32.5)


@pytest.mark.parametrize(("fields", "named"), [
    # tonnes typed for kg: the body frequency, which names the mass as well as the spring
    ({"sprung_mass": 1.44}, ["sprung_mass 1.44 kg", "spring_front = ", "cg_to_front_axle = ",
                             "cg_to_rear_axle = ", "track"]),
    ({"unsprung_mass_rear": 0.04}, ["spring_rear = ", "tire_stiffness_rear = ",
                                    "unsprung_mass_rear = 0.04 kg"]),
    ({"tire_stiffness_front": 2000.0}, ["tire_radius = ", "tire_stiffness_front = 2000 N/m",
                                        "unsprung_mass_front = ", "sprung_mass "]),
])
def test_a_plausibility_error_names_every_field_of_the_quantity(fields, named):
    """Issue 29: a refused vehicle's message names each field that enters the implausible
    quantity (body and wheel-hop frequencies, static tire deflection), with value and unit."""
    with pytest.raises(fullcar.ParameterError) as e:
        fullcar.vehicle("sedan", **fields)
    for text in named:
        assert text in str(e.value), (text, str(e.value))


def test_absurd_tire_stiffness_refused_and_stiff_vehicle_refused_before_running(car):
    """1e18 N/m used to need 2e-8 s sub-steps and hang: the field's range refuses it, and a
    vehicle whose sample would need more sub-steps than Limits.max_substeps is refused before
    anything runs."""
    with pytest.raises(fullcar.ParameterError, match=r"tire_stiffness_front' = 1e\+18"):
        fullcar.vehicle("neutral", tire_stiffness_front=1e18)
    stiff = fullcar.vehicle("neutral", tire_stiffness_front=5e7, tire_stiffness_rear=5e7,
                            unsprung_mass_front=40.0, unsprung_mass_rear=40.0)
    with pytest.raises(InputError, match=r"needs \d+ RK4 steps per 0.005 s sample; allowed up "
                                         r"to 1 \(Limits.max_substeps\)"):
        fullcar.simulate(stiff, M.straight(60, 0.2), limits=fullcar.Limits(max_substeps=1))


def test_vehicle_name_and_overrides_are_checked():
    with pytest.raises(InputError, match="vehicle name must not be empty"):
        fullcar.vehicle("")
    with pytest.raises(InputTypeError, match="vehicle name must be a string"):
        fullcar.vehicle(5)
    with pytest.raises(fullcar.ParameterError, match=r"unknown field\(s\) \['sprung_mas'\]"):
        fullcar.vehicle("neutral", sprung_mas=1.0)
    with pytest.raises(fullcar.ParameterError, match="'friction' must be a number"):
        fullcar.vehicle("neutral", friction="1")


# ------------------------------------------------------------------ maneuver factories
@pytest.mark.parametrize(("call", "match"), [
    (lambda: M.ramp_steer(rate_deg_s=0), r"ramp_steer\(\): rate_deg_s = 0 deg/s is out of range"),
    (lambda: M.lane_change(period=0), r"lane_change\(\): period = 0 s is out of range"),
    (lambda: M.step_steer(steer_deg="1"), r"steer_deg must be a number in deg, got str '1'"),
    (lambda: M.step_steer(steer_deg=None), r"steer_deg must be a number in deg, got NoneType"),
    (lambda: M.step_steer(t_start=10, duration=5),
     r"t_start = 10 s is not before the end, duration = 5 s"),
    (lambda: M.sine_steer(frequency_hz=100), r"frequency_hz = 100 Hz is out of range; allowed "
                                             r"\(0, 20\] Hz"),
    (lambda: M.sine_steer(duration=1e9), r"duration = 1000000000.0 s is out of range; allowed "
                                         r"\(0, 3600\] s"),
    (lambda: M.step_steer(speed_kph=float("nan")), r"speed_kph = nan km/h is out of range"),
    (lambda: M.road_bump(M.straight(), corners=["xx"]), r"unknown corner 'xx'"),
    (lambda: M.split_friction("straight"), r"maneuver must be a fullcar Maneuver, got str"),
    (lambda: M.step_steer(60, 1, 0.5, 8, 0.1, 3), r"step_steer\(\): too many positional"),
    (lambda: M.from_table(["a", "b"]), r"time_s must be an array of numbers"),
])
def test_maneuver_factories_refuse_by_name(call, match):
    with pytest.raises(M.ManeuverError, match=match):
        call()


def test_maneuver_numpy_numbers_are_numbers():
    m = M.step_steer(speed_kph=np.int64(50), steer_deg=np.float32(1.0))
    assert m.speed_kph == pytest.approx(50.0)


# ------------------------------------------------------------------ simulate keywords
def test_initial_speed_beyond_the_factories_range_is_refused(car):
    with pytest.raises(InputError, match=r"speed = 300 m/s is out of range; allowed \[0, 100\]"):
        fullcar.simulate(car, M.straight(60, 0.5), initial={"speed": 300})
    with pytest.raises(InputTypeError, match="initial must be a dict"):
        fullcar.simulate(car, M.straight(60, 0.5), initial=[3.0])
    with pytest.raises(InputTypeError, match=r"slip_speed must be a number in m/s, got str"):
        fullcar.simulate(car, M.straight(60, 0.5), slip_speed="2")


def test_torque_beyond_the_vehicle_limits_is_refused(car):
    """+1e6 N m used to spin a wheel at 712 m/s: the maneuver's torque is checked against the
    vehicle's max_drive_torque / max_brake_torque, naming the corner and time."""
    t = np.array([0.0, 0.1, 1.0])
    m = M.from_table(t, torque_nm=np.array([[0, 0, 0, 0], [0, 0, 1e6, 0], [0, 0, 1e6, 0]]))
    with pytest.raises(InputError, match=r"torque_rl = 1e\+06 N m at t = 0.1 s is beyond "
                                         r"vehicle 'neutral''s limits; allowed \[-3000, 1500\]"):
        fullcar.simulate(car, m)


def test_memory_budget_is_checked_before_allocating(car):
    m = M.straight(60, 3600.0)
    with pytest.raises(InputError, match=r"need .* GiB; allowed .* GiB \(Limits.max_memory\)"):
        fullcar.simulate([car] * 64, m, limits=fullcar.Limits(max_memory=2**30))
    with pytest.raises(InputError, match=r"Limits: max_substeps must be an integer"):
        fullcar.Limits(max_substeps=2.5)


def test_bad_model_names_are_unhashable_safe(car):
    with pytest.raises(InputError, match=r"unknown model \['14dof'\]"):
        fullcar.simulate(car, M.straight(60, 0.5), model=["14dof"])


# ------------------------------------------------------------------ runtime validity
def test_bump_on_the_linear_vertical_plant_stops_with_negative_load(car):
    """A 0.3 m bump on 7dof-v gave Fz = -37,940 N and no event: the linear tire would pull."""
    m = M.road_bump(M.straight(60, 3.0), height=0.3)
    r = fullcar.simulate(car, m, model="7dof-v")
    assert [e.kind for e in r.events] == ["negative_load"]
    assert r.events[0].values["corner"] in ("fl", "fr")
    assert r["fz_fl"][-1] < 0 and np.all(r["fz_fl"][:-1] >= 0) and np.all(r["fz_fr"][:-1] >= 0)
    assert 1.0 <= r.events[0].time <= 1.1  # during the bump
    small = fullcar.simulate(car, M.road_bump(M.straight(60, 3.0), height=0.01), model="7dof-v")
    assert small.ok


def test_wheel_overspeed_and_suspension_travel_stop_the_run(car):
    """Full drive torque on ice spins the wheel up past r_o |omega| = wheel_speed; a tight
    travel limit stops a step steer where the suspension passes it."""
    t = np.array([0.0, 0.1, 3.0])
    tq = np.zeros((3, 4))
    tq[1:, 2] = 1500.0
    ice = M.split_friction(M.from_table(t, torque_nm=tq, speed_kph=10), 0.05, 0.05)
    r = fullcar.simulate(car, ice, limits=fullcar.Limits(wheel_speed=30.0))
    assert [e.kind for e in r.events] == ["wheel_overspeed"]
    assert r.events[0].values["corner"] == "rl"
    assert abs(r["omega_rl"][-1]) * car.tire_radius > 30.0
    assert abs(r["omega_rl"][-2]) * car.tire_radius <= 30.0
    lim = fullcar.Limits(suspension_travel=0.02)
    s = fullcar.simulate(car, M.step_steer(80, 3.0, duration=3.0), limits=lim)
    assert [e.kind for e in s.events] == ["suspension_travel"]
    d = s.corners("susp_defl") - s.corners("susp_defl")[0]
    assert np.abs(d[-1]).max() > 0.02 and np.abs(d[:-1]).max() <= 0.02


# ------------------------------------------------------------------ results and analysis
def test_metrics_only_results_summarise_and_refuse_exports(car, tmp_path):
    r = fullcar.simulate(car, M.step_steer(duration=1.0), log="metrics")
    s = r.summary()
    assert s["t_end_s"] == pytest.approx(1.0)
    assert s["yaw_rate_peak_abs"] == pytest.approx(r.metrics["max_abs_yaw_rate"])
    full = fullcar.simulate(car, M.step_steer(duration=1.0))
    assert s["yaw_rate_peak_abs"] == pytest.approx(full.summary()["yaw_rate_peak_abs"])
    assert s["speed_final"] == pytest.approx(full.summary()["speed_final"], rel=1e-9)
    for call in (lambda: r.to_csv(tmp_path / "x.csv"), lambda: r.plot("yaw_rate")):
        with pytest.raises(InputError, match=r"kept no time history \(log='metrics'\)"):
            call()
    assert not (tmp_path / "x.csv").exists()


def test_plot_takes_one_name(car):
    fig = fullcar.simulate(car, M.step_steer(duration=1.0)).plot("yaw_rate")
    assert len(fig.axes) == 1
    with pytest.raises(KeyError, match="no signal 'yawrate'"):
        fullcar.simulate(car, M.step_steer(duration=1.0)).plot("yawrate")


def test_stability_map_grid_is_checked(car):
    for grid, match in (((0, 5), r"grid\[0\] \(yaw rates\) = 0 is out of range"),
                        ((5,), "grid must be two integers"),
                        ((2.5, 3), "must be an integer")):
        with pytest.raises(InputError, match=match):
            fullcar.analysis.stability_map(car, grid=grid)


def test_every_refusal_is_a_fullcar_error():
    assert issubclass(fullcar.ParameterError, FullcarError)
    assert issubclass(M.ManeuverError, InputError) and issubclass(InputError, ValueError)
    assert issubclass(FileError, OSError) and issubclass(FileError, FullcarError)


def test_docs_table_of_factory_bounds_matches_the_code():
    """docs/reliability.md lists each factory's bounds exactly as declared (one source)."""
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "reliability.md").read_text()
    for name in ("straight", "step_steer", "ramp_steer", "sine_steer", "lane_change", "s_turn",
                 "steady_curve", "road_bump", "split_friction", "from_table"):
        fn = getattr(M, name)
        row = f"| `{name}` | " + ", ".join(f"{k} {b.text()}" for k, b in fn.bounds.items())
        assert row in doc, row
