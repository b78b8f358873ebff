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


@pytest.mark.parametrize("name,duration", [("neutral", 8.0), ("oversteer", 8.0),
                                           ("understeer", 20.0)])
def test_linear_range_matches_bicycle(name, duration):
    """0.5 deg step at 60 km/h with linear tires vs. the linear bicycle model with the composite
    c.g. of sprung and unsprung masses (steady state at the final speed). The thesis's
    'understeer' set is in fact oversteering (critical speed about 77 km/h): its yaw mode is
    slow at 60 km/h while the cornering drag keeps slowing the car, so it is compared later."""
    car = fullcar.vehicle(name)
    r = fullcar.simulate(car, M.step_steer(speed_kph=60, steer_deg=0.5, duration=duration),
                         tire="linear")
    u = r["u"][-1]
    delta = math.radians(0.5)
    L = car.wheelbase
    xg = car.composite_cg_x
    lf, lr = car.cg_to_front_axle - xg, car.cg_to_rear_axle + xg
    cr = 2 * car.cornering_stiffness_rear
    yaw = u * delta / (L + car.understeer_gradient * u * u)
    beta = yaw * (lr / u - car.total_mass * lf * u / (L * cr))
    ay = yaw * u
    assert r["yaw_rate"][-1] == pytest.approx(yaw, rel=0.02)
    assert r["ay"][-1] == pytest.approx(ay, rel=0.02)
    # sideslip at the composite c.g.: beta_ref + x_g r / u, the reference point sits at x = 0
    beta_cg = math.atan2(r["v"][-1] + xg * r["yaw_rate"][-1], u)
    # near its critical speed the 'understeer' set amplifies the small load-transfer effects
    assert beta_cg == pytest.approx(beta, rel=0.02 if name != "understeer" else 0.03)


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
                                         lat_coef=0.0, rate0=80.0, stab=2.5))
    run_batch(cfg, settings, x0[None], pack_vehicle(neutral)[None],
              fullcar.Pacejka89().coefficients, np.zeros((1, 1)), m.time, m.table,
              np.zeros((1, 1)), out, xout, rec)
    assert rec[0, LR.E_KIND] == LR.EV_NAN and rec[0, LR.E_TIME] == 0.0
    assert int(rec[0, LR.E_VALUE]) == U and rec[0, LR.E_NVALID] == 1


def test_bad_initial_values_and_tire_coefficients(neutral):
    m = M.straight(speed_kph=50, duration=1.0)
    with pytest.raises(ValueError, match="initial lateral_velocity = nan"):
        fullcar.simulate(neutral, m, initial={"lateral_velocity": float("nan")})
    c = fullcar.Pacejka89().coefficients.copy()
    c[0] = 0.0
    with pytest.raises(ValueError, match="longitudinal C = 0.0 is out of range"):
        fullcar.Pacejka89(c)
