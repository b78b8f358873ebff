"""
The car as an FMI 2.0 FMU, run in FMPy
======================================

:func:`fullcar.export_fmu` packs the ``sedan`` preset with its production ESC into an FMI 2.0
co-simulation FMU (inputs: steering-wheel angle, wheel torques, friction and road height per
corner; parameters: every vehicle field and ``controller_on``; outputs: the named signals with
units). FMPy, an independent FMI host, runs a steering-wheel step with the ESC switched on and
off, and the same inputs are run by :func:`fullcar.simulate`: the FMU steps the same compiled
loop, so the two agree to rounding (docs/fmu.md; the test suite checks 1e-9). Needs
``pip install 'fullcar[fmu]'``.
"""

import tempfile
from pathlib import Path

import fmpy
import matplotlib.pyplot as plt
import numpy as np

import fullcar

car = fullcar.vehicle("sedan")
folder = Path(tempfile.mkdtemp())
fmu = fullcar.export_fmu("sedan", folder / "sedan.fmu", control="esc")

# every input of the FMU at its start value (friction 1, no torque, flat road), then a
# steering-wheel step at 1 s (a time given twice is a step in FMPy's input table)
inputs = [v for v in fmpy.read_model_description(str(fmu)).modelVariables
          if v.causality == "input"]
sig = np.zeros(4, dtype=[("time", float)] + [(v.name, float) for v in inputs])
for v in inputs:
    sig[v.name] = float(v.start)
swa = np.radians(120.0)
sig["time"] = [0.0, 1.0, 1.0, 4.0]
sig["steering_wheel_angle"] = [0.0, 0.0, swa, swa]
outputs = ["yaw_rate", "beta", "ay"]
fmu_runs = {on: fmpy.simulate_fmu(str(fmu), stop_time=4.0, output_interval=0.005, input=sig,
                                  output=outputs, start_values={"controller_on": on})
            for on in (False, True)}
man = fullcar.maneuvers.from_table(sig["time"], np.degrees(sig["steering_wheel_angle"])
                                   / car.steering_ratio, speed_kph=72.0)
ref = {on: fullcar.simulate(car, man, control="esc" if on else None) for on in (False, True)}

fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for on, style in ((False, "C0"), (True, "C1")):
    label = "ESC on" if on else "ESC off"
    r = fmu_runs[on]
    axes[0].plot(r["time"], np.degrees(r["yaw_rate"]), style, lw=3, alpha=0.5,
                 label=f"FMPy, {label}")
    axes[0].plot(ref[on].time, np.degrees(ref[on]["yaw_rate"]), "k:", lw=1)
    axes[1].plot(r["time"], np.degrees(r["beta"]), style, lw=3, alpha=0.5, label=label)
    axes[1].plot(ref[on].time, np.degrees(ref[on]["beta"]), "k:", lw=1)
axes[0].plot([], [], "k:", label="fullcar.simulate")
axes[0].set_ylabel("yaw rate (deg/s)")
axes[1].set_ylabel("sideslip (deg)")
axes[1].set_xlabel("time (s)")
axes[0].legend(fontsize=8)
fig.suptitle("sedan FMU in FMPy, 120 deg steering-wheel step at 72 km/h")
fig.tight_layout()
for on in (False, True):
    late = slice(int(1.1 / 0.005), None)       # after the step (FMPy logs its left limit)
    d = np.abs(fmu_runs[on]["yaw_rate"][late] - ref[on]["yaw_rate"][late]).max()
    print(f"controller_on={on}: largest yaw-rate difference FMPy - simulate {d:.1e} rad/s")
plt.show()
