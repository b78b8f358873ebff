"""Runner: integrator accuracy, batches, results export and bad input."""

import inspect
import math

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M


def _rk45(car, man, tire, dt, r, rtol=1e-10):
    """The same run by scipy's RK45 at rtol 1e-10 on the same right-hand side."""
    from fullcar.models.dispatch import MODEL_14
    from fullcar.params.packed import pack_vehicle
    from fullcar.sim.integrators import solve_ivp_run
    from fullcar.tires import resolve_tire

    _, code, tm = resolve_tire(tire)
    return solve_ivp_run(MODEL_14, code, r.states[0], pack_vehicle(car), tm.coefficients,
                         np.zeros((1, 1)), man, dt, r.time.size, "RK45", rtol=rtol, atol=1e-12)


@pytest.mark.parametrize("tire", ["pacejka", "combined"])
@pytest.mark.parametrize("case", ["straight", "sine"])
def test_rk4_order_against_rk45(neutral, tire, case):
    """The compiled step's error against RK45 (rtol 1e-10) shrinks with the 4th power of the
    step: observed order >= 3.5 over 5 / 2.5 / 1.25 ms, from a yawing, sliding start and along a
    1 Hz steer sine, pure and combined slip."""
    if case == "straight":
        man, ini = M.straight(speed_kph=80, duration=1.0), {"yaw_rate": 0.3,
                                                            "lateral_velocity": 1.0}
    else:
        man, ini = M.sine_steer(speed_kph=80, amplitude_deg=2, frequency_hz=1.0, t_start=0.0,
                                duration=1.0), None
    errs = []
    dts = np.array([0.005, 0.0025, 0.00125])
    for dt in dts:
        r = fullcar.simulate(neutral, man, tire=tire, dt=float(dt), substeps=1, initial=ini)
        _, xs = _rk45(neutral, man, tire, float(dt), r)
        errs.append(np.abs(r.states[-1] - xs[-1]).max())
    slope = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert slope >= 3.5, (errs, slope)


@pytest.mark.parametrize("tire", ["pacejka", "combined"])
def test_rk4_matches_rk45(neutral, tire):
    """A 4 deg step at 80 km/h with one compiled step per 5 ms sample is within 1e-4 of the
    peak yaw rate of RK45 at rtol 1e-10 all along; method='RK45' runs the same comparison
    through simulate."""
    from fullcar.layouts.signals import INDEX

    m = M.step_steer(speed_kph=80, steer_deg=4, t_start=0.2, duration=2.0, rise_time=0.2)
    a = fullcar.simulate(neutral, m, tire=tire, dt=0.005)
    out, _ = _rk45(neutral, m, tire, 0.005, a)
    ref = out[:, INDEX["yaw_rate"]]
    assert np.abs(a["yaw_rate"] - ref).max() < 1e-4 * np.abs(ref).max()
    b = fullcar.simulate(neutral, m.with_duration(0.5), tire=tire, method="RK45")
    assert b.meta["method"] == "RK45"
    np.testing.assert_allclose(b["yaw_rate"], a["yaw_rate"][: b.time.size], atol=1e-4 * 0.3)


def test_batch_equals_single_runs(neutral):
    m = M.step_steer(speed_kph=60, steer_deg=1, duration=1.0)
    inis = [{"yaw_rate": w} for w in (0.0, 0.2, -0.3)]
    batch = fullcar.simulate(neutral, m, initial=inis)
    assert isinstance(batch, fullcar.BatchResult) and len(batch) == 3
    for ini, rb in zip(inis, batch, strict=True):
        rs = fullcar.simulate(neutral, m, initial=ini)
        assert np.array_equal(rs.states, rb.states)
        assert np.array_equal(rs["fy_fl"], rb["fy_fl"])


def test_result_interface(tmp_path, neutral):
    r = fullcar.simulate(neutral, M.step_steer(duration=1.0))
    assert r["yaw_rate"].shape == r.time.shape
    assert r.units["yaw_rate"] == "rad/s" and r.units["fz_fl"] == "N"
    for n in ("time x y u v w roll pitch yaw roll_rate pitch_rate yaw_rate speed beta ax ay "
              "steer").split():
        assert n in r.signals
    for q in "omega fz fx fy alpha kappa susp_defl tire_defl torque f_act".split():
        for c in ("fl", "fr", "rl", "rr"):
            assert f"{q}_{c}" in r.signals
    assert r.corners("fz").shape == (r.time.size, 4)
    for k in ("vehicle", "maneuver", "model", "tire", "control", "version"):
        assert k in r.meta
    df = r.to_pandas()
    assert list(df.columns)[:2] == ["x", "y"] and df.index.name == "time"
    p = r.to_csv(tmp_path / "r.csv")
    data = np.genfromtxt(p, delimiter=",", names=True)
    assert data.shape[0] == r.time.size
    with pytest.raises(FileExistsError):
        r.to_csv(p)
    from scipy.io import loadmat

    mat = loadmat(r.to_mat(tmp_path / "r.mat"))
    assert "signals" in mat
    fig = r.plot(["yaw_rate", "roll"])
    assert len(fig.axes) == 2
    with pytest.raises(KeyError, match="available"):
        r["nope"]


def test_7dof_vertical_plant(neutral):
    m = M.road_bump(M.straight(speed_kph=0, duration=2.0), corners=("fl", "fr"), height=0.03,
                    t_start=0.2, length_s=0.1)
    r = fullcar.simulate(neutral, m, model="7dof-v")
    assert r.ok
    assert r["tire_defl_fl"].max() > 0.005
    assert abs(r["susp_defl_fl"][-1]) < 1e-3  # settles
    assert "yaw_rate" not in r
    rest = fullcar.simulate(neutral, M.straight(0, 1.0), model="7dof-v")
    assert np.abs(rest.states).max() == 0.0


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"model": "9dof"}, r"unknown model '9dof'; valid: 14dof, 7dof-h, 7dof-v"),
        ({"tire": "brush"},
         r"unknown tire 'brush'; valid: linear, linear-fixed, pacejka, combined"),
        ({"control": "abs"}, r"unknown control 'abs'; valid:"),
        ({"method": "euler"}, r"unknown method 'euler'"),
        ({"dt": 0.0}, r"dt = 0.0 s is out of range"),
        ({"dt": -1e-3}, r"dt = -0.001 s is out of range"),
        ({"dt": 0.05, "substeps": 1}, r"too large for stability.*allowed \(0, "),
        ({"substeps": 0}, r"substeps = 0 must be an integer >= 1"),
        ({"initial": {"spin": 1}}, r"unknown initial keys"),
        ({"initial": {"speed": -3.0}}, r"initial=...\): speed = -3.0 m/s is out of range"),
    ],
)
def test_bad_arguments(neutral, kwargs, match):
    with pytest.raises(ValueError, match=match):
        fullcar.simulate(neutral, M.step_steer(t_start=0.1, duration=0.5), **kwargs)


def test_bad_maneuvers():
    with pytest.raises(M.ManeuverError, match="must be increasing"):
        M.from_table([0, 1, 0.5, 2], [0, 1, 1, 0])
    for t in ([0, 0, 1, 2], [0, 1, 2, 2], [0, 1, 1, 1, 2]):  # a step at an end, or twice
        with pytest.raises(M.ManeuverError, match="a time may repeat once"):
            M.from_table(t, np.zeros(len(t)))
    assert M.from_table([0, 1, 1, 2], [0, 0, 1, 1]).time.size == 4  # a step
    with pytest.raises(M.ManeuverError, match="NaN"):
        M.from_table([0, 1, 2], [0, np.nan, 0])
    with pytest.raises(M.ManeuverError, match="speed_kph = -10"):
        M.step_steer(speed_kph=-10)
    with pytest.raises(M.ManeuverError, match="duration"):
        M.step_steer(duration=0)
    with pytest.raises(M.ManeuverError, match=r"duration = 0.0 s is out of range"):
        M.step_steer().with_duration(0.0)
    with pytest.raises(M.ManeuverError, match="45"):
        M.step_steer(steer_deg=60)
    with pytest.raises(ValueError, match="unknown maneuver 'slalom'; valid: tire-small"):
        M.get("slalom")


def test_csv_maneuver(tmp_path, neutral):
    p = tmp_path / "m.csv"
    p.write_text("time_s,steer_deg,torque_rl_nm\n0,0,0\n0.5,1,0\n2,1,-100\n")
    m = M.from_csv(p, speed_kph=50)
    assert m.duration == 2.0 and m.table[1, 0] == pytest.approx(math.radians(1))
    r = fullcar.simulate(neutral, m)
    assert r["torque_cmd_rl"].shape == r.time.shape
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,steer\n0,0\n1,1\n")
    with pytest.raises(M.ManeuverError, match="unknown columns"):
        M.from_csv(bad)
    bad.write_text("time_s,steer_deg\n0,0\n0,1\n")
    with pytest.raises(M.ManeuverError, match="must be increasing"):
        M.from_csv(bad)


def test_named_thesis_maneuvers():
    for name in M.NAMES:
        m = M.get(name)
        assert m.vehicle in ("neutral", "oversteer") and m.duration > 0
    assert M.get("s-turn").speed_kph == pytest.approx(50)
    assert M.get("steady-curve").speed_kph == pytest.approx(80)


def _params_documented(fn):
    doc = inspect.getdoc(fn) or ""
    return [n for n in inspect.signature(fn).parameters if n not in doc]


@pytest.mark.parametrize("fn", [fullcar.simulate, M.step_steer, M.ramp_steer, M.sine_steer,
                                M.s_turn, M.steady_curve, M.from_table, M.from_csv,
                                M.road_bump, M.split_friction, M.lane_change])
def test_no_undocumented_arguments(fn):
    assert _params_documented(fn) == []


def test_batch_result_stacks_tabulates_and_plots_every_run():
    """Issue 30 item 4: a batch's signal stacked (runs, n) with NaN after a run stopped early,
    a long-format table indexed by (run, time), the per-run metrics table, one axis with a line
    per run; every unit from the signal table."""
    import matplotlib

    matplotlib.use("Agg")
    from fullcar.layouts.signals import UNITS

    car = fullcar.vehicle("oversteer")
    man = M.step_steer(speed_kph=80, steer_deg=8.0, duration=6.0)
    b = fullcar.simulate(car, man, initial=[{}, {"yaw_rate": 1.5}, {"lateral_velocity": -6.0}])
    sizes = [r.time.size for r in b]
    assert len(set(sizes)) > 1 and not all(b.ok())  # runs of different lengths
    s = b.stack("yaw_rate")
    assert s.shape == (3, max(sizes))
    for i, r in enumerate(b):
        np.testing.assert_array_equal(s[i, : sizes[i]], r["yaw_rate"])
        assert np.isnan(s[i, sizes[i]:]).all()
    df = b.to_pandas()
    assert len(df) == sum(sizes) and list(df.index.names) == ["run", "time"]
    np.testing.assert_array_equal(df.loc[1]["roll"].to_numpy(), b[1]["roll"])
    mt = b.to_pandas(metrics=True)
    assert list(mt["ok"]) == list(b.ok()) and mt["event"].iloc[0].startswith("t = ")
    assert mt["max_abs_roll"].iloc[1] == b[1].metrics["max_abs_roll"]
    fig = b.plot("yaw_rate")
    assert len(fig.axes) == 1 and len(fig.axes[0].lines) == 3
    for model in ("14dof", "7dof-h", "7dof-v"):
        r = fullcar.simulate(car, M.straight(60, 0.5), model=model)
        assert r.units == {n: UNITS[n] for n in r.signals}
