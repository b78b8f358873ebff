"""Issue 14, property-based: random vehicle files, maneuver-factory arguments and ``simulate``
keywords never raise anything but fullcar's named errors, and every accepted input gives finite
results or a stopping event. Derandomised (the same examples on every run, so CI is
reproducible); the example counts are in the ``settings`` below."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck  # noqa: E402
from hypothesis import event  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import fullcar  # noqa: E402
from fullcar import maneuvers as M  # noqa: E402
from fullcar.errors import FullcarError  # noqa: E402
from fullcar.layouts.run import EVENT_KINDS  # noqa: E402

FUZZ = settings(deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

NEUTRAL = fullcar.vehicle("neutral")

ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.text(max_size=5), st.none(), st.booleans(),
    st.lists(st.floats(-10, 10), max_size=3),
)
"""Anything a user might pass where a number belongs."""


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return '""'


def _refused(e: FullcarError, stage: str) -> None:
    event(f"{stage}: refused ({type(e).__name__})")


def _check_result(r) -> None:
    """Finite results, or a stopping event of a known kind with finite values before it."""
    runs = r if isinstance(r, list) else [r]
    event("simulated: " + (runs[0].events[0].kind if runs[0].events else "ok"))
    for run in runs:
        if run.events:
            assert run.events[0].kind in EVENT_KINDS[1:]
            body = run.states[:-1]
        else:
            body = run.states
        assert np.all(np.isfinite(body))
        if not run.events and run.metrics:
            assert all(math.isfinite(v) for v in run.metrics.values()), run.metrics


def _file(lines) -> bytes:
    return ('name = "fuzz"\n[vehicle]\n' + "\n".join(lines) + "\n").encode()


@st.composite
def vehicle_files(draw):
    """The neutral preset's TOML with random fields scaled, replaced by anything, dropped, or
    unknown ones added; sometimes cut short or with garbage bytes."""
    fields = NEUTRAL.to_dict()
    table = {k: v for k, v in fields.items() if k not in ("name", "description", "tire_file")}
    lines = []
    wild = draw(st.integers(0, 2)) == 0  # a third of the files anything goes, else plausible
    modes = ["keep"] * 6 + (["scale", "scale", "any", "drop"] if wild else ["scale"])
    for k, v in table.items():
        if v is None:
            continue
        mode = draw(st.sampled_from(modes))
        if mode == "drop":
            continue
        if mode == "scale":
            v = v * draw(st.floats(0.05, 20.0) if wild else st.floats(0.6, 1.6))
        elif mode == "any":
            v = draw(ANY_VALUE)
        lines.append(f"{k} = {_toml_value(v)}")
    if draw(st.booleans()) and draw(st.booleans()):
        lines.append(f"{draw(st.sampled_from(['mass', 'Springs', 'k']))} = 1.0")
    data = _file(lines)
    tail = draw(st.sampled_from(["none"] * 8 + ["cut", "bytes"])) if wild else "none"
    if tail == "cut":
        data = data[: draw(st.integers(0, len(data)))]
    elif tail == "bytes":
        data += draw(st.binary(min_size=1, max_size=8))
    return data


@settings(FUZZ, max_examples=800)
@given(data=vehicle_files())
def test_random_vehicle_files(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("v") / "car.toml"
    p.write_bytes(data)
    try:
        car = fullcar.load_vehicle(p)
    except FullcarError as e:
        return _refused(e, "file")
    try:
        r = fullcar.simulate(car, M.step_steer(80, 3.0, t_start=0.05, duration=0.3))
    except FullcarError as e:
        return _refused(e, "simulate")
    _check_result(r)


FACTORIES = {
    "straight": (M.straight, ("speed_kph", "duration")),
    "step_steer": (M.step_steer, ("speed_kph", "steer_deg", "t_start", "duration",
                                  "rise_time")),
    "ramp_steer": (M.ramp_steer, ("speed_kph", "rate_deg_s", "t_start", "duration",
                                  "max_deg")),
    "sine_steer": (M.sine_steer, ("speed_kph", "amplitude_deg", "frequency_hz", "t_start",
                                  "duration", "cycles")),
    "lane_change": (M.lane_change, ("speed_kph", "amplitude_deg", "period", "t_start",
                                    "duration")),
    "s_turn": (M.s_turn, ("speed_kph", "amplitude_deg", "period", "t_start", "duration")),
    "steady_curve": (M.steady_curve, ("speed_kph", "steer_deg", "t_start", "ramp_time",
                                      "duration")),
}
PLAUSIBLE = st.one_of(st.floats(-10, 120), st.integers(-2, 150), st.floats(0.001, 5.0))


@st.composite
def factory_calls(draw):
    name = draw(st.sampled_from(sorted(FACTORIES)))
    _, args = FACTORIES[name]
    kw = {}
    wild = draw(st.integers(0, 2)) == 0
    for a in args:
        if draw(st.booleans()):
            kw[a] = draw(ANY_VALUE if wild and draw(st.booleans()) else PLAUSIBLE)
    return name, kw


@settings(FUZZ, max_examples=1500)
@given(call=factory_calls())
def test_random_maneuver_arguments(call):
    name, kw = call
    try:
        m = FACTORIES[name][0](**kw)
    except FullcarError as e:
        return _refused(e, "factory")
    assert isinstance(m, M.Maneuver) and np.all(np.isfinite(m.table))
    assert 0 < m.duration <= M.core.MAX_DURATION
    r = fullcar.simulate(NEUTRAL, m.with_duration(min(m.duration, 0.4)), log="metrics")
    _check_result(r)


KEYWORDS = {
    "model": st.sampled_from(["14dof", "7dof-h", "7dof-v", "9dof", "", None]),
    "tire": st.sampled_from(["pacejka", "combined", "linear", "linear-fixed", "brush", 3]),
    "control": st.sampled_from([None, "none", "esc", "esc-cv", "esc-tv", "amc", "esc+amc",
                                "esc-thesis", "abs", 1.5]),
    "dt": st.one_of(st.sampled_from([0.005, 0.01, 0.002, 0.05, 0.051, 0.0]), ANY_VALUE),
    "log": st.sampled_from(["full", "metrics", 1, 3, 0, -1, "all", 2.5, True]),
    "method": st.sampled_from(["rk4", "rk4", "rk4", "RK45", "euler"]),
    "substeps": st.sampled_from([None, None, 1, 2, 0, -1, 2.0, "1"]),
    "slip_speed": st.one_of(st.sampled_from([2.0, 0.5, 10.0]), ANY_VALUE),
    "initial": st.one_of(
        st.none(),
        st.dictionaries(st.sampled_from(["speed", "lateral_velocity", "yaw_rate", "omega_fl",
                                         "kappa_rr", "spin"]),
                        st.one_of(st.floats(-2, 40), ANY_VALUE), max_size=3),
        st.sampled_from([[], [{}], [{"speed": 10.0}, {"speed": 20.0}], "fast", 3])),
}


@st.composite
def simulate_keywords(draw):
    return {k: draw(s) for k, s in KEYWORDS.items() if draw(st.integers(0, 2)) == 0}


@settings(FUZZ, max_examples=800)
@given(kw=simulate_keywords())
def test_random_simulate_keywords(kw):
    m = M.step_steer(70, 2.0, t_start=0.05, duration=0.3)
    try:
        r = fullcar.simulate(NEUTRAL, m, **kw)
    except FullcarError as e:
        return _refused(e, "simulate")
    _check_result(r)


def test_unmutated_fuzz_file_is_the_preset(tmp_path):
    """The strategy's starting point is a valid file equal to the preset (else the fuzz would
    only ever exercise refusals)."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in NEUTRAL.to_dict().items()
             if k not in ("name", "description", "tire_file") and v is not None]
    p = tmp_path / "car.toml"
    p.write_bytes(_file(lines))
    car = fullcar.load_vehicle(p)
    skip = ("name", "description", "tire_file")
    assert {k: v for k, v in car.to_dict().items() if k not in skip} == {
        k: v for k, v in NEUTRAL.to_dict().items() if k not in skip}
    assert tomllib.loads(p.read_text())["name"] == "fuzz"
