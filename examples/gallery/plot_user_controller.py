"""
Your own controller in the loop
===============================

A PID yaw-rate controller written in plain Python (``examples/pid_yaw.py``: any object with
``reads``, ``writes``, ``step(t, signals)`` works) brakes one front wheel to hold a
linear-bicycle reference yaw rate. Here it runs on the ``sedan`` preset in the FMVSS 126 sine
with dwell at 270 deg, beside the passive car and fullcar's production ESC. The same object
runs in batches, sweeps, every procedure (``fullcar test fmvss126 --control
examples/pid_yaw.py:PIDYaw``) and the FMU export.
"""

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import fullcar
from fullcar.procedures import swd_profile

# examples/ holds pid_yaw.py (sphinx-gallery runs a script in its own folder, without __file__)
HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
sys.path.insert(0, str(HERE.parent))
from pid_yaw import PIDYaw  # noqa: E402  (examples/pid_yaw.py)

car = fullcar.vehicle("sedan")
t = np.arange(0.0, 5.0, 0.005)
swa = swd_profile(t - 0.5, 270.0, "ccw")                       # steering-wheel angle, deg
man = fullcar.maneuvers.from_table(t, swa / car.steering_ratio, speed_kph=80.0)
pid = PIDYaw(wheelbase=car.wheelbase, half_track=car.track_front / 2,
             tire_radius=car.tire_radius, friction=car.friction)
runs = {"passive": None, "PID yaw (Python)": pid, "production esc": "esc"}
res = {k: fullcar.simulate(car, man, tire="combined", control=c) for k, c in runs.items()}

fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
for label, r in res.items():
    axes[0].plot(r.time, np.degrees(r["yaw_rate"]), label=label)
    axes[1].plot(r.time, -r["torque_fl"] - r["torque_fr"], label=label)
axes[0].set_ylabel("yaw rate (deg/s)")
axes[1].set_ylabel("front brake torque (N m)")
axes[1].set_xlabel("time (s)")
axes[0].legend()
fig.suptitle("sedan, sine with dwell 270 deg at 80 km/h")
fig.tight_layout()
for label, r in res.items():
    print(f"{label:17s} yaw rate at the end {np.degrees(r['yaw_rate'][-1]):6.2f} deg/s")
plt.show()
