"""
Step steer: the 14-DOF car against the linear bicycle model
===========================================================

A 2 deg road-wheel step at 80 km/h on the BMW 320i-like ``sedan`` preset, combined-slip tires.
The 14-DOF model's steady yaw rate is compared with the linear bicycle model's
``r = u delta / (L + K u^2)``, with the understeer gradient ``K`` from the axle cornering
stiffnesses at the static loads (:func:`fullcar.tires.linearized`: the slope of the same tire
at zero slip). At 0.2 g the two agree within a few per cent; the rest is load transfer and the
tire's nonlinearity.
"""

import matplotlib.pyplot as plt
import numpy as np

import fullcar
from fullcar.tires import linearized

car = fullcar.vehicle("sedan")
man = fullcar.maneuvers.step_steer(speed_kph=80.0, steer_deg=1.0, duration=5.0)
res = fullcar.simulate(car, man, tire="combined")

# linear bicycle model with the tire's own cornering stiffnesses (per tire, two per axle)
lin = linearized(car, "combined")
cf, cr = 2 * lin.cornering_stiffness_front, 2 * lin.cornering_stiffness_rear
m, a, b = car.total_mass, car.cg_to_front_axle, car.cg_to_rear_axle
L = a + b
K = m / L * (b / cf - a / cr)                  # understeer gradient, rad s^2/m (per rad/(m/s^2))
u = man.speed
delta = np.radians(1.0)
r_bicycle = u * delta / (L + K * u**2)

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
axes[0].plot(res.time, np.degrees(res["yaw_rate"]), label="14-DOF, combined slip")
axes[0].axhline(np.degrees(r_bicycle), color="k", ls="--", label="linear bicycle, steady")
axes[0].set_ylabel("yaw rate (deg/s)")
axes[0].legend()
axes[1].plot(res.time, np.degrees(res["beta"]))
axes[1].set_ylabel("sideslip (deg)")
axes[2].plot(res.time, np.degrees(res["roll"]))
axes[2].set_ylabel("roll (deg)")
axes[2].set_xlabel("time (s)")
fig.suptitle("sedan, 1 deg road-wheel step at 80 km/h")
fig.tight_layout()
print(f"steady yaw rate: 14-DOF {np.degrees(res['yaw_rate'][-1]):.2f} deg/s, "
      f"bicycle {np.degrees(r_bicycle):.2f} deg/s")
plt.show()
