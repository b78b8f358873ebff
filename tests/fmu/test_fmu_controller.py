"""A controller FMU in the loop (fullcar.fmu.FMUController): the PID yaw controller of
examples/pid_yaw.py exported by pythonfmu as an FMI 2.0 co-simulation FMU, stepped by FMPy at
its communication step, equals the same controller as a Python object; its variables are
checked by name before the run."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.errors import InputError

pytest.importorskip("fmpy", reason="fmpy not installed (pip install 'fullcar[fmu]')")
pytest.importorskip("pythonfmu", reason="pythonfmu not installed (pip install 'fullcar[fmu]')")
from pythonfmu import FmuBuilder  # noqa: E402

from fullcar.fmu import FMUController  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
sys.path.insert(0, str(EXAMPLES))
from pid_yaw import PIDYaw  # noqa: E402

SCRIPT = '''"""PID yaw-rate controller FMU (tests): examples/pid_yaw.py behind FMI 2.0 CS."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Real

from pid_yaw import PIDYaw


class PidYawFmu(Fmi2Slave):
    author = "fullcar tests"
    description = "PID yaw-rate controller"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.r = 0.0
        self.steer = 0.0
        self.kp = 6000.0
        self.brake_fl = 0.0
        self.brake_fr = 0.0
        self.ctrl = None
        for n in ("u", "r", "steer"):
            self.register_variable(Real(n, causality=Fmi2Causality.input))
        self.register_variable(Real("kp", causality=Fmi2Causality.parameter,
                                    variability="tunable"))
        for n in ("brake_fl", "brake_fr"):
            self.register_variable(Real(n, causality=Fmi2Causality.output))

    def exit_initialization_mode(self):
        self.ctrl = PIDYaw(kp=self.kp, dt=0.01)

    def do_step(self, current_time, step_size):
        out = self.ctrl.step(current_time, {"u": self.u, "yaw_rate": self.r,
                                            "steer": self.steer})
        self.brake_fl = out["torque_fl"]
        self.brake_fr = out["torque_fr"]
        return True
'''


@pytest.fixture(scope="module")
def pid_fmu(tmp_path_factory):
    d = tmp_path_factory.mktemp("ctrlfmu")
    script = d / "pidyawfmu.py"
    script.write_text(SCRIPT)
    try:
        built = FmuBuilder.build_FMU(script, dest=d, project_files=[EXAMPLES / "pid_yaw.py"])
    finally:
        sys.modules.pop(script.stem, None)  # the FMU loads its own copy (as export_fmu does)
    return Path(built)


def _ctrl(path, **kw):
    return FMUController(path, inputs={"u": "u", "r": "yaw_rate", "steer": "steer"},
                         outputs={"brake_fl": "torque_fl", "brake_fr": "torque_fr"},
                         dt=0.01, **kw)


def test_controller_fmu_equals_the_python_controller(pid_fmu):
    """Same car, maneuver and law: the run with the FMU equals the run with the Python object
    within 1e-9, in a batch of two runs (a fresh FMU instance per run); the FMU's parameter
    reaches it (kp = 0: the passive car)."""
    car = fullcar.vehicle("neutral")
    man = M.sine_steer(speed_kph=80.0, amplitude_deg=6.0, frequency_hz=0.5, duration=5.0)
    ref = fullcar.simulate(car, man, tire="combined", control=PIDYaw(dt=0.01))
    assert np.abs(ref["torque_cmd_fr"]).max() > 100.0
    fmu = _ctrl(pid_fmu)
    got = fullcar.simulate([car, car], man, tire="combined", control=fmu)
    for r in got:
        assert np.max(np.abs(r.states - ref.states)) <= 1e-9
    assert got[0].meta["control"] == "PidYawFmu"
    passive = fullcar.simulate(car, man, tire="combined")
    off = fullcar.simulate(car, man, tire="combined", control=_ctrl(pid_fmu,
                                                                    parameters={"kp": 0.0}))
    assert np.max(np.abs(off.states - passive.states)) <= 1e-9


def test_fmu_variables_are_checked_by_name(pid_fmu):
    with pytest.raises(InputError, match="'yaw' is not a Real input.*valid: u, r, steer"):
        FMUController(pid_fmu, inputs={"yaw": "yaw_rate"}, outputs={}, dt=0.01)
    with pytest.raises(InputError, match="'torque' is not a Real output"):
        FMUController(pid_fmu, inputs={}, outputs={"torque": "torque_fl"}, dt=0.01)
    with pytest.raises(InputError, match="'brake' , not a fullcar input|not a fullcar input"):
        FMUController(pid_fmu, inputs={}, outputs={"brake_fl": "brake"}, dt=0.01)


def test_vehicle_fmu_carries_a_user_controller(tmp_path):
    """`fullcar fmu --control examples/pid_yaw.py:PIDYaw`: the file travels in the FMU; FMPy's
    run with a constant steer equals fullcar.simulate with PIDYaw (1e-9 of each signal's
    peak), and controller_on = false gives the passive car."""
    import fmpy

    from fullcar.cli import main

    out = tmp_path / "car.fmu"
    assert main(["fmu", "--vehicle", "neutral", "--control",
                 f"{EXAMPLES / 'pid_yaw.py'}:PIDYaw", "--out", str(out)]) == 0
    swa = np.radians(6.0 * 16.0)
    sig = np.array([(0.0, swa), (3.0, swa)], dtype=[("time", float),
                                                     ("steering_wheel_angle", float)])
    car = fullcar.vehicle("neutral")
    man = M.from_table([0.0, 3.0], [6.0, 6.0], speed_kph=72.0)
    names = ["yaw_rate", "v", "fx_fr", "fx_fl"]
    for on in (True, False):
        res = fmpy.simulate_fmu(str(out), stop_time=3.0, output_interval=0.005, input=sig,
                                output=names, start_values={"controller_on": on})
        ref = fullcar.simulate(car, man, control=PIDYaw() if on else None)
        assert res.shape == ref.time.shape
        for n in names:
            scale = max(np.abs(ref[n]).max(), 1e-12)
            assert np.abs(res[n] - ref[n]).max() <= 1e-9 * scale, (on, n)
        if on:
            assert np.abs(ref["torque_cmd_fr"]).max() + np.abs(ref["torque_cmd_fl"]).max() > 50
    with pytest.raises(InputError, match="FILE.py:NAME"):
        fullcar.export_fmu("neutral", tmp_path / "x.fmu", control=PIDYaw())
