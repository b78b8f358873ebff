"""The FMI 2.0 co-simulation export (docs/fmu.md), validated with FMPy: the model description
has no problem, FMPy's simulation with a step steer and with braking gives fullcar.simulate's
signals, reset and second runs repeat, two instances keep apart."""

from __future__ import annotations

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.cli import main
from fullcar.errors import InputError

fmpy = pytest.importorskip("fmpy", reason="fmpy not installed (pip install 'fullcar[fmu]')")
pytest.importorskip("pythonfmu", reason="pythonfmu not installed (pip install 'fullcar[fmu]')")
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

SIGNALS = ["yaw_rate", "ay", "u", "v", "roll", "x", "y", "fz_fl", "fx_fl", "fy_rr", "kappa_fl",
           "alpha_fr", "omega_rl"]
SWA = np.radians(32.0)  # 2 deg at the road wheels (steering ratio 16)


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    """The 'oversteer' car with its ESC inside (controller_on switches it): (path, model
    description, extracted folder)."""
    d = tmp_path_factory.mktemp("fmu")
    out = d / "car.fmu"
    assert main(["fmu", "--vehicle", "oversteer", "--control", "esc", "--out", str(out)]) == 0
    md = fmpy.read_model_description(str(out))
    return out, md, fmpy.extract(str(out), unzipdir=str(d / "x"))


def _instance(fmu, name):
    _, md, unzipped = fmu
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s


def _inputs(t_steer, t_brake, stop):
    """A steering-wheel step and a front-left brake step, as FMPy input rows (a time given
    twice is a step) and as the equivalent fullcar maneuver."""
    rows = [(0.0, 0.0, 0.0), (t_steer, 0.0, 0.0), (t_steer, SWA, 0.0), (t_brake, SWA, 0.0),
            (t_brake, SWA, -300.0), (stop, SWA, -300.0)]
    sig = np.array(rows, dtype=[("time", float), ("steering_wheel_angle", float),
                                ("torque_fl", float)])
    tq = np.zeros((len(rows), 4))
    tq[:, 0] = sig["torque_fl"]
    man = M.from_table(sig["time"], np.degrees(sig["steering_wheel_angle"]) / 16.0,
                       torque_nm=tq, speed_kph=72.0)
    return sig, man


def _run(fmu, sig, **start):
    """fmpy.simulate_fmu as a user calls it (a fresh instance each time)."""
    return fmpy.simulate_fmu(str(fmu[0]), stop_time=float(sig["time"][-1]),
                             output_interval=0.005, input=sig, output=SIGNALS,
                             start_values=start)


def test_model_description_validates(fmu):
    assert validate_fmu(str(fmu[0])) == []
    md = fmu[1]
    v = {x.name: x for x in md.modelVariables}
    assert v["torque_fl"].causality == "input" and v["torque_fl"].unit == "N.m"
    assert v["yaw_rate"].causality == "output" and v["yaw_rate"].unit == "rad/s"
    assert v["cg_height"].causality == "parameter" and float(v["cg_height"].start) == 0.75
    assert {u.name for u in md.unitDefinitions} >= {"m", "rad/s", "N.m", "kg"}


@pytest.mark.parametrize("control", [None, "esc"])
def test_fmpy_simulation_equals_simulate(fmu, control):
    """Step steer at 1 s and braking at 1.5 s, 5 ms communication steps: every signal within
    1e-9 of fullcar.simulate (relative to its peak) at every point. At the steer step FMPy
    records the outputs before it applies the new input (the left limit), so the reference
    there is simulate with the step one sample later (same state, previous input)."""
    car = fullcar.vehicle("oversteer")
    sig, man = _inputs(1.0, 1.5, 2.5)
    res = _run(fmu, sig, controller_on=control is not None)
    ref = fullcar.simulate(car, man, control=control)
    _, late = _inputs(1.005, 1.5, 2.5)
    left = fullcar.simulate(car, late, control=control)
    i = int(np.argmin(np.abs(ref.time - 1.0)))
    assert res.shape == ref.time.shape
    for n in SIGNALS:
        want = ref[n].copy()
        want[i] = left[n][i]
        scale = max(np.abs(want).max(), 1e-12)
        assert np.abs(res[n] - want).max() <= 1e-9 * scale, n
    if control:  # the controller acted: a passive run differs
        assert np.abs(ref["torque_rl"]).max() > 1.0


def test_reset_repeats_and_two_instances_keep_apart(fmu):
    """Through FMPy's FMU2Slave: a run, a reset and the same run again are identical; two
    instances stepped in turn with different inputs each give their own single run; a step
    that is not a multiple of 5 ms is refused."""
    vr = {v.name: v.valueReference for v in fmu[1].modelVariables}

    def start(s):
        s.reset()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()

    def run(slaves, swas, n=200):
        out = [[] for _ in slaves]
        for k in range(n):
            for j, s in enumerate(slaves):
                s.setReal([vr["steering_wheel_angle"]], [swas[j] if k >= 20 else 0.0])
                s.doStep(currentCommunicationPoint=k * 0.005, communicationStepSize=0.005)
                out[j].append(s.getReal([vr["yaw_rate"], vr["y"]]))
        return [np.array(o) for o in out]

    a = _instance(fmu, "a")
    start(a)
    first = run([a], [SWA])[0]
    start(a)
    again = run([a], [SWA])[0]
    assert np.array_equal(first, again)
    b = _instance(fmu, "b")
    start(a)
    start(b)
    both = run([a, b], [SWA, -0.5 * SWA])
    assert np.array_equal(both[0], first)
    start(b)
    alone = run([b], [-0.5 * SWA])[0]
    assert np.array_equal(both[1], alone) and not np.array_equal(alone, first)
    with pytest.raises(Exception, match="DoStep failed"):
        a.doStep(currentCommunicationPoint=1.0, communicationStepSize=0.003)
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_a_c_host_runs_two_instances(fmu, tmp_path):
    """A minimal FMI host in C (host.c beside this file), one process, as a driving simulator would
    load it: run, reset and rerun identical; two instances stepped in turn each equal to their
    own single run."""
    import os
    import shutil
    import subprocess
    import sys
    import sysconfig
    from pathlib import Path

    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("no C compiler for the C host")
    import fmpy as fm

    host = tmp_path / "host"
    src = Path(__file__).parent / "host.c"
    subprocess.run([gcc, "-O1", f"-I{Path(fm.__file__).parent / 'c-code'}", str(src), "-o",
                    str(host), "-ldl"], check=True)
    _, md, unzipped = fmu
    vr = {v.name: v.valueReference for v in md.modelVariables}
    lib = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), FULLCAR_LIBPYTHON=str(lib),
               PYTHONHOME=sys.base_prefix)
    so = Path(unzipped) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    r = subprocess.run([str(host), str(so), Path(unzipped, "resources").as_uri(), md.guid,
                        str(vr["steering_wheel_angle"]), str(vr["yaw_rate"]), str(vr["y"]),
                        str(float(SWA)), "100"], capture_output=True, text=True, env=env,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    runs: dict = {}
    for line in r.stdout.splitlines():
        tag, k, yaw, y = line.split()
        runs.setdefault(tag, []).append((float(yaw), float(y)))
    one, two, a3, b3, four = (np.array(runs[k]) for k in ("1A", "2A", "3A", "3B", "4A"))
    assert np.array_equal(one, two) and np.array_equal(a3, one)
    assert np.array_equal(b3, four) and not np.array_equal(four, one)
    assert np.abs(one[:, 0]).max() > 0.05  # the car turned


def test_refusals(tmp_path):
    with pytest.raises(InputError, match="must end in .fmu"):
        fullcar.export_fmu("neutral", tmp_path / "car.zip")
    p = tmp_path / "car.fmu"
    p.write_text("mine")
    assert main(["fmu", "--out", str(p)]) == 2  # exists, not overwritten
    assert p.read_text() == "mine"
