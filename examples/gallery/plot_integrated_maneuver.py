"""
The thesis's integrated maneuver, with and without the controllers
==================================================================

The thesis's section 4.4 maneuver (``fullcar.maneuvers.get("integrated")``: 80 km/h, a steer
that drives the 'oversteer' car to the limit) run passive, with the thesis's sliding-mode ESC
(``esc-smc``), with the thesis's ESC and the LQ attitude controller with preview together
(``esc-smc+amc``), and with fullcar's production ESC (``esc``). Combined-slip tires (the
thesis's section 2.3.3 asks for them where braking and cornering combine); docs/reproduce.md
discusses why the thesis's sideslip reduction holds only with its linear reference.
"""

import matplotlib.pyplot as plt
import numpy as np

import fullcar

man = fullcar.maneuvers.get("integrated")
car = fullcar.vehicle(man.vehicle)
configs = {"passive": None, "esc-smc": "esc-smc", "esc-smc+amc": "esc-smc+amc",
           "production esc": "esc"}
runs = {label: fullcar.simulate(car, man, tire="combined", control=c)
        for label, c in configs.items()}

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7.5))
for label, res in runs.items():
    axes[0].plot(res.time, np.degrees(res["beta"]), label=label)
    axes[1].plot(res.time, np.degrees(res["yaw_rate"]), label=label)
    axes[2].plot(res.time, np.degrees(res["roll"]), label=label)
axes[0].set_ylabel("sideslip (deg)")
axes[1].set_ylabel("yaw rate (deg/s)")
axes[2].set_ylabel("roll (deg)")
axes[2].set_xlabel("time (s)")
axes[0].legend(fontsize=8)
fig.suptitle(f"'{man.vehicle}' car, thesis maneuver 4.4, combined-slip tires")
fig.tight_layout()
for label, res in runs.items():
    rms = np.degrees(np.sqrt(np.mean(res["beta"] ** 2)))
    print(f"{label:15s} RMS sideslip {rms:5.2f} deg, max roll "
          f"{np.degrees(np.abs(res['roll']).max()):5.2f} deg")
plt.show()
