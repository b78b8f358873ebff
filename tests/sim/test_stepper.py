"""Step-by-step simulation (fullcar.sim.stepper, the FMU's engine): bit for bit the same as
fullcar.simulate given the same piecewise-constant inputs as a table with steps."""

from __future__ import annotations

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.errors import InputError
from fullcar.layouts.signals import INDEX
from fullcar.sim.stepper import Stepper


@pytest.mark.parametrize("control", [None, "esc"])
def test_stepper_equals_simulate_with_steps_in_the_table(control):
    """Steer 2 deg and brake 300 N m on all wheels at 1 s, 72 km/h: every state at every
    sample is identical; the signal rows too, except at the step itself where a stepped run
    reports the left limit (the input of the step just taken) and simulate the right one."""
    car = fullcar.vehicle("oversteer")
    tq = np.array([[0.0] * 4, [0.0] * 4, [-300.0] * 4, [-300.0] * 4])
    man = M.from_table([0, 1.0, 1.0, 3.0], [0, 0, 2.0, 2.0], torque_nm=tq, speed_kph=72)
    r = fullcar.simulate(car, man, tire="combined", control=control)
    st = Stepper(car, tire="combined", control=control, speed=20.0)
    rows, xs = [st.signals()], [st.state()]
    for k in range(600):
        if k == 200:
            st.set_inputs(steer=np.radians(2.0), torque=[-300.0] * 4)
        st.step(1)
        rows.append(st.signals())
        xs.append(st.state())
    assert np.array_equal(np.array(xs), r.states)
    ay = np.array(rows)[:, INDEX["ay"]]
    assert np.array_equal(np.delete(ay, 200), np.delete(r["ay"], 200))
    assert ay[200] == 0.0 and r["ay"][200] > 3.0  # left vs right limit at the step
    # several samples per step give the same as one at a time
    st2 = Stepper(car, tire="combined", control=control, speed=20.0)
    st2.step(200)
    st2.set_inputs(steer=np.radians(2.0), torque=[-300.0] * 4)
    st2.step(400)
    assert np.array_equal(st2.state(), r.states[-1])


@pytest.mark.parametrize("name", ["esc+amc", "amc-lq", "amc-thesis"])
def test_stepper_names_the_amc_as_simulate_does_with_the_rate_preview(name):
    """A stepped run cannot preview deterministically, so each AMC name gets its own controller
    (control="amc" the AMC within the travel, "amc-lq" the LQ law, "amc-thesis" the thesis's
    estimate) with the rate preview: states equal to simulate's with that controller."""
    from fullcar.control import AMC
    from fullcar.control import ConstrainedAMC

    car = fullcar.vehicle("sedan")
    ctrl = {"esc+amc": ["esc", ConstrainedAMC(car, preview="rate")],
            "amc-lq": [AMC(car, preview="rate")],
            "amc-thesis": [AMC.thesis(car, preview="rate")]}[name]
    man = M.from_table([0, 0.5, 0.5, 1.5], [0, 0, 4.0, 4.0], speed_kph=90)
    r = fullcar.simulate(car, man, tire="combined", control=ctrl)
    st = Stepper(car, tire="combined", control=name, speed=25.0)
    xs = [st.state()]
    for k in range(300):
        if k == 100:
            st.set_inputs(steer=np.radians(4.0))
        st.step(1)
        xs.append(st.state())
    assert np.array_equal(np.array(xs), r.states)
    assert np.abs(r["f_act_fl"]).max() > 100.0  # the AMC acts


def test_stepper_stops_with_an_event_and_refuses_bad_input():
    car = fullcar.vehicle("oversteer")
    st = Stepper(car, tire="combined", speed=30.0)
    st.set_inputs(steer=np.radians(25.0))
    with pytest.raises(InputError, match="stopped at t = "):
        st.step(2000)
    with pytest.raises(InputError, match="stopped"):
        st.step(1)
    with pytest.raises(InputError, match="finite"):
        Stepper(car).set_inputs(torque=[np.nan] * 4)
    with pytest.raises(InputError, match="dt"):
        Stepper(car, dt=0.5)


def test_public_stepper_takes_simulates_initial_and_users_controllers():
    """fullcar.Stepper from a yaw rate, a lateral velocity and a locked-ish front-left wheel,
    with a Python controller (a PID yaw controller from examples/), equals simulate with the
    same initial conditions and controller, state for state."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
    from pid_yaw import PIDYaw

    car = fullcar.vehicle("neutral")
    ini = {"speed": 22.0, "yaw_rate": 0.3, "lateral_velocity": -0.8, "kappa_fl": -0.05}
    man = M.from_table([0.0, 2.0], [1.0, 1.0], speed_kph=50.0)  # speed from initial
    r = fullcar.simulate(car, man, tire="combined", control=PIDYaw(), initial=ini)
    st = fullcar.Stepper(car, tire="combined", control=PIDYaw(), initial=ini)
    st.set_inputs(steer=np.radians(1.0))
    xs = [st.state()]
    for _ in range(4):
        st.step(100)
        xs.append(st.state())
    assert np.array_equal(np.array(xs), r.states[::100])
    assert st.meta["control"] == "PIDYaw" and np.abs(r["torque_cmd_fr"]).max() > 50.0
    with pytest.raises(InputError, match="initial"):
        fullcar.Stepper(car, initial={"yaw": 1.0})
