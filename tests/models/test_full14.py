"""14-DOF model: standstill, symmetry, directions, bicycle theory, energy, cross-model checks."""

import dataclasses
import math

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.models.equilibrium import static_equilibrium
from fullcar.models.full14 import energy14_series
from fullcar.params.packed import pack_vehicle


def test_rest_holds_still(neutral):
    r = fullcar.simulate(neutral, M.straight(speed_kph=0.0, duration=10.0))
    assert r.ok
    drift = np.hypot(r["x"], r["y"]).max()
    assert drift < 1e-6
    assert np.abs(r["w"]).max() < 1e-9 and np.abs(r["roll"]).max() < 1e-9


def test_asymmetric_vehicle_rest_equilibrium():
    car = fullcar.vehicle("oversteer", half_track_left=0.70, half_track_right=0.80)
    p = pack_vehicle(car)
    xs, xt = static_equilibrium(p, 1, fullcar.Pacejka89().coefficients)
    assert np.all(xs > 0) and np.all(xt > 0)
    r = fullcar.simulate(car, M.straight(speed_kph=0.0, duration=5.0))
    assert np.hypot(r["x"], r["y"]).max() < 1e-6
    assert np.abs(r["susp_defl_fl"] - xs[0]).max() < 1e-9


@pytest.mark.parametrize("name", ["oversteer", "neutral"])
def test_static_equilibrium_matches_formulas(name):
    car = fullcar.vehicle(name)
    xs, xt = static_equilibrium(pack_vehicle(car), 1, fullcar.Pacejka89().coefficients)
    assert np.allclose(xs, car.static_suspension_deflection, rtol=1e-9)
    assert np.allclose(xt, car.static_tire_deflection, rtol=1e-9)


def test_straight_coasting_no_lateral_motion(oversteer):
    r = fullcar.simulate(oversteer, M.straight(speed_kph=80.0, duration=5.0))
    for n in ("v", "y", "yaw_rate", "roll", "yaw"):
        assert np.abs(r[n]).max() < 1e-12, n


def test_mirror_symmetry(neutral):
    m = M.sine_steer(speed_kph=70, amplitude_deg=3, frequency_hz=0.5, duration=4.0)
    a = fullcar.simulate(neutral, m)
    b = fullcar.simulate(neutral, m.mirrored())
    for n in ("v", "yaw_rate", "roll", "y", "beta", "ay", "steer", "yaw"):
        assert np.abs(a[n] + b[n]).max() < 1e-9, n
    for n in ("u", "pitch", "w", "speed"):
        assert np.abs(a[n] - b[n]).max() < 1e-9, n
    for q in ("fz", "fy", "alpha", "omega"):
        sign = -1 if q in ("fy", "alpha") else 1
        assert np.abs(a[f"{q}_fl"] - sign * b[f"{q}_fr"]).max() < 1e-9 * max(
            1, np.abs(a[f"{q}_fl"]).max())
        assert np.abs(a[f"{q}_rr"] - sign * b[f"{q}_rl"]).max() < 1e-9 * max(
            1, np.abs(a[f"{q}_rr"]).max())


def test_left_turn_rolls_right_side_down(neutral):
    r = fullcar.simulate(neutral, M.step_steer(speed_kph=60, steer_deg=2, duration=3.0))
    assert r["yaw_rate"][-1] > 0 and r["ay"][-1] > 0
    assert r["roll"][-1] > 0  # positive roll = right side down
    assert r["fz_fr"][-1] > r["fz_fl"][-1] and r["fz_rr"][-1] > r["fz_rl"][-1]
    assert r["susp_defl_fr"][-1] > r["susp_defl_fl"][-1]


def test_braking_pitches_nose_down(neutral):
    t = np.array([0.0, 0.5, 0.6, 3.0])
    torque = np.zeros((4, 4))
    torque[2:, :] = -600.0
    m = M.from_table(t, np.zeros(4), torque_nm=torque, speed_kph=80, name="brake")
    r = fullcar.simulate(neutral, m)
    assert r["ax"][-1] < -3.0
    assert r["pitch"][-1] > math.radians(0.5)  # nose down
    assert r["fz_fl"][-1] > r["fz_rl"][-1]


def test_energy_never_increases_without_inputs(neutral):
    m = M.straight(speed_kph=60, duration=6.0)
    r = fullcar.simulate(neutral, m, initial={"yaw_rate": 0.4, "lateral_velocity": 1.5})
    e = energy14_series(r.states, pack_vehicle(neutral))
    assert np.diff(e).max() <= 1e-9 * abs(e[0])
    assert e[-1] < e[0] - 100.0  # the tires dissipated the yaw/side motion


def test_agrees_with_7dof_horizontal_at_small_steer(neutral):
    m = M.step_steer(speed_kph=60, steer_deg=0.5, duration=5.0)
    a = fullcar.simulate(neutral, m, model="14dof")
    b = fullcar.simulate(neutral, m, model="7dof-h")
    for n in ("yaw_rate", "ay", "u"):
        assert a[n][-1] == pytest.approx(b[n][-1], rel=0.03), n
    assert a["beta"][-1] == pytest.approx(b["beta"][-1], rel=0.05)


def test_brake_to_standstill_and_start_from_rest(neutral):
    t = np.array([0.0, 0.5, 0.6, 12.0])
    tq = np.zeros((4, 4))
    tq[2:] = -700.0
    r = fullcar.simulate(neutral, M.from_table(t, np.zeros(4), torque_nm=tq, speed_kph=50))
    assert r.ok and np.all(np.isfinite(r.states))
    assert r["u"][-1] < 0.3 and r["u"].min() > -0.05
    tq2 = np.zeros((4, 4))
    tq2[2:, 2:] = 300.0  # rear drive
    r2 = fullcar.simulate(neutral, M.from_table(t, np.zeros(4), torque_nm=tq2, speed_kph=0))
    assert r2.ok and np.all(np.isfinite(r2.states))
    assert r2["u"][-1] > 5.0


def test_wheel_liftoff_gives_zero_load_and_event(neutral):
    m = M.road_bump(M.straight(speed_kph=40, duration=2.0), corners=("fl",), height=0.25,
                    t_start=0.5, length_s=0.05)
    r = fullcar.simulate(neutral, m, limits=fullcar.Limits(liftoff_time=0.01))
    assert r.events and r.events[0].kind == "wheel_liftoff"
    assert r.events[0].values["corner"] == "fl"
    assert r["fz_fl"].min() == 0.0
    r2 = fullcar.simulate(neutral, m)  # default 0.5 s: the wheel comes back
    assert r2.ok and r2["fz_fl"].min() == 0.0


def test_roll_limit_event(neutral):
    r = fullcar.simulate(neutral, M.step_steer(speed_kph=60, steer_deg=2, duration=4.0),
                         limits=fullcar.Limits(roll=math.radians(1.0)))
    assert len(r.events) == 1 and r.events[0].kind == "roll_limit"
    assert r.events[0].values["angle"] > math.radians(1.0)
    assert r.time[-1] == pytest.approx(r.events[0].time)
    assert r.time[-1] < 4.0


def test_split_friction_yaws_toward_high_mu(neutral):
    t = np.array([0.0, 0.5, 0.6, 2.0])
    tq = np.zeros((4, 4))
    tq[2:] = -500.0
    m = M.split_friction(M.from_table(t, np.zeros(4), torque_nm=tq, speed_kph=60), mu_left=1.0,
                         mu_right=0.2)
    r = fullcar.simulate(neutral, m)
    assert r["yaw"][-1] > 0  # pulled toward the high-friction left side


def test_heavier_damping_param_sweep(neutral):
    cars = [dataclasses.replace(neutral, damper_front=b, damper_rear=b) for b in (1000, 4000)]
    m = M.step_steer(speed_kph=60, steer_deg=2, duration=2.0)
    rs = fullcar.simulate(cars, m)
    assert len(rs) == 2
    assert np.abs(np.diff(rs[1]["roll"])).max() <= np.abs(np.diff(rs[0]["roll"])).max()


def test_pitch_limit_event(neutral):
    t = np.array([0.0, 0.5, 0.6, 3.0])
    tq = np.zeros((4, 4))
    tq[2:, :] = -600.0
    m = M.from_table(t, np.zeros(4), torque_nm=tq, speed_kph=80)
    r = fullcar.simulate(neutral, m, limits=fullcar.Limits(pitch=math.radians(0.5)))
    assert [e.kind for e in r.events] == ["pitch_limit"]
    assert r.events[0].values["angle"] > math.radians(0.5)


def test_nan_state_stops_with_event(neutral):
    """A non-finite state stops the run at once with an event naming the state."""
    from fullcar.layouts import run as LR
    from fullcar.layouts.plant import N_STATE_14
    from fullcar.layouts.plant import U
    from fullcar.layouts.signals import N_SIG
    from fullcar.models.dispatch import MODEL_14
    from fullcar.sim.loop import Tables
    from fullcar.sim.loop import pad_maneuvers
    from fullcar.sim.loop import run_batch
    from fullcar.tires import TIRE_PACEJKA

    m = M.straight(speed_kph=50, duration=1.0)
    x0 = fullcar.simulate(neutral, m.with_duration(0.01)).states[0].copy()
    x0[U] = np.nan
    nout = 11
    out = np.empty((1, nout, N_SIG))
    xout = np.empty((1, nout, N_STATE_14))
    rec = np.empty((1, LR.N_RECORD))
    cfg = LR.RUN_CONFIG.pack(dict(model=MODEL_14, tire=TIRE_PACEJKA, ctrl=0, nsub=0, nout=nout,
                                  dec=1)).astype(np.int64)
    settings = LR.RUN_SETTINGS.pack(dict(dt=0.005, roll=1.0, pitch=1.0, liftoff_time=0.5,
                                         wheel_speed=100.0, travel=0.5, neg_load=1.0,
                                         lat_coef=0.0, rate0=80.0, stab=2.5))
    run_batch(cfg, settings, x0[None], pack_vehicle(neutral)[None],
              fullcar.Pacejka89().coefficients, np.zeros((1, 1)),
              Tables(*pad_maneuvers([m]), np.zeros(1, np.int64)), np.zeros((1, 1)), out, xout,
              rec)
    assert rec[0, LR.E_KIND] == LR.EV_NAN and rec[0, LR.E_TIME] == 0.0
    assert int(rec[0, LR.E_VALUE]) == U and rec[0, LR.E_NVALID] == 1


def test_bad_initial_values_and_tire_coefficients(neutral):
    m = M.straight(speed_kph=50, duration=1.0)
    with pytest.raises(ValueError, match="lateral_velocity = nan m/s is out of range"):
        fullcar.simulate(neutral, m, initial={"lateral_velocity": float("nan")})
    c = fullcar.Pacejka89().coefficients.copy()
    c[0] = 0.0
    with pytest.raises(ValueError, match="longitudinal C = 0.0 is out of range"):
        fullcar.Pacejka89(c)


def test_imu_signals_read_gravity_on_a_tilted_body(neutral):
    """At rest on a road raised under the left wheels the body is rolled right side down; a
    body-fixed accelerometer at the c.g. then reads g sin(phi) cos(theta) laterally and
    g cos(phi) cos(theta) vertically (ISO 8855 axes, specific force), and the body-axis rates
    vanish."""
    t = np.array([0.0, 0.5, 1.5, 12.0])  # the regularised tires let the body settle slowly
    road = np.zeros((4, 4))
    road[2:, 0] = road[2:, 2] = 0.05
    m = M.from_table(t, np.zeros(4), road_m=road, speed_kph=0.0)
    r = fullcar.simulate(neutral, m)
    phi, th = r["roll"][-1], r["pitch"][-1]
    assert phi > 0.01
    g = neutral.gravity
    assert r["ay_imu"][-1] == pytest.approx(g * math.sin(phi) * math.cos(th), abs=1e-6)
    assert r["az_imu"][-1] == pytest.approx(g * math.cos(phi) * math.cos(th), abs=1e-6)
    assert r["ax_imu"][-1] == pytest.approx(-g * math.sin(th), abs=1e-6)
    assert abs(r["yaw_rate_body"][-1]) < 1e-9


def test_imu_in_a_turn_without_roll_reads_the_lateral_acceleration(neutral):
    """The 7-DOF horizontal model has no roll: its accelerometer reads a_y and its gyro r."""
    r = fullcar.simulate(neutral, M.step_steer(speed_kph=60, steer_deg=1.0, duration=3.0),
                         model="7dof-h")
    np.testing.assert_array_equal(r["ay_imu"], r["ay"])
    np.testing.assert_array_equal(r["yaw_rate_body"], r["yaw_rate"])
    np.testing.assert_allclose(r["az_imu"], neutral.gravity)
    # the 14-DOF body rolls out of the turn: its gyro reads r cos(phi) cos(theta) - q sin(phi)
    b = fullcar.simulate(neutral, M.step_steer(speed_kph=60, steer_deg=1.0, duration=3.0))
    want = b["yaw_rate"] * np.cos(b["pitch"]) * np.cos(b["roll"]) \
        - b["pitch_rate"] * np.sin(b["roll"])
    np.testing.assert_allclose(b["yaw_rate_body"], want, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("model", ["14dof", "7dof-h"])
def test_initial_wheel_spin_and_slip(neutral, model):
    """initial={'kappa_rl': -0.2} starts that wheel at slip ratio -0.2 (eq. 28) and
    'omega_fr' at the given spin; the others roll freely."""
    m = M.straight(speed_kph=60, duration=0.2)
    r = fullcar.simulate(neutral, m, model=model, initial={"kappa_rl": -0.2, "omega_fr": 50.0})
    assert r["kappa_rl"][0] == pytest.approx(-0.2, abs=1e-12)
    assert r["omega_fr"][0] == 50.0
    assert r["kappa_fl"][0] == pytest.approx(0.0, abs=1e-12)
    r2 = fullcar.simulate(neutral, m, model=model, initial={"kappa_rr": 0.3})
    assert r2["kappa_rr"][0] == pytest.approx(0.3, abs=1e-12)
    for bad, match in (({"kappa_fl": 1.0}, r"kappa_fl = 1.0 is out of range; allowed \[-1, 1\)"),
                       ({"omega_rl": float("nan")}, r"omega_rl = nan"),
                       ({"kappa_fl": 0.1, "omega_fl": 3.0}, r"not both")):
        with pytest.raises(ValueError, match=match):
            fullcar.simulate(neutral, m, model=model, initial=bad)


def test_gravity_is_a_parameter(neutral):
    """Static loads scale with gravity and a car at rest on the Moon stays at rest."""
    moon = dataclasses.replace(neutral, gravity=1.62)
    np.testing.assert_allclose(moon.static_wheel_loads,
                               neutral.static_wheel_loads * 1.62 / 9.81, rtol=1e-12)
    r = fullcar.simulate(moon, M.straight(speed_kph=0.0, duration=2.0))
    np.testing.assert_allclose(r.corners("fz")[-1], moon.static_wheel_loads, rtol=1e-9)
    assert r["az_imu"][-1] == pytest.approx(1.62)
