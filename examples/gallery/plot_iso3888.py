"""
ISO 3888-2 obstacle avoidance with a driver in the loop
=======================================================

The ISO 3888-2 double lane change on the ``sedan`` preset with the production ESC: an optimal
preview driver (0.6 s, a steer ramp over the window, a saturating tire model, the neutral
point steered, a steering robot's limits) follows a path planned for the car's body through
the corridor for its speed, holds the speed to the entry and coasts through; a run passes when no
corner of the body's plan view crosses a gated section's lines, no validity event stops it,
it does not spin and it reaches the end at speed. The procedure searches the highest entry
speed passed and gives it as a fraction of a point-mass bound (sqrt(mu g R) on the path of
largest least radius); the figure shows the lanes, the planned path, the highest pass and the
lowest failure above it with its reason. The speed belongs to the car and the driver together
(docs/procedures.md).
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import fullcar
from fullcar.procedures import course
from fullcar.procedures import iso3888

QUICK = os.environ.get("FULLCAR_QUICK") == "1"  # the test suite's short version

car = fullcar.vehicle("sedan")
iso3888_course = course(2, car.width)
speeds = (50.0, 70.0) if QUICK else (20.0, 130.0)
v = iso3888(car, part=2, control="esc", speeds_kph=speeds, resolution_kph=5.0 if QUICK else 0.5)

best = v["highest_speed_kph"]  # None when even the lowest speed fails
best_text = "none" if best is None else f"{best:.1f} km/h"
runs = {round(r.row["speed_kph"], 3): r for r in v.runs}
fails = sorted(s for s, r in runs.items() if not r.row["pass"] and best is not None and s > best)

fig, ax = plt.subplots(figsize=(10, 3.6))
for lane in v["lanes"]:
    for y in (lane["y_right_m"], lane["y_left_m"]):
        ax.plot([lane["x0_m"], lane["x1_m"]], [y, y], "k-", lw=2)
path = np.array(v["driver_path_m"])  # the path planned for the highest pass's speed bin
ax.plot(path[:, 0], path[:, 1], color="0.6", lw=1, label="planned path")
for speed, style in ((best, "g-"), (fails[0] if fails else None, "r--")):
    if speed is None:
        continue
    res = runs[round(speed, 3)].result
    x0 = v["approach_m"]
    row = runs[round(speed, 3)].row
    verdict = "pass" if row["pass"] else f"fail: {row['reason'].replace('_', ' ')}"
    ax.plot(res["x"] - x0, res["y"], style, label=f"{speed:.1f} km/h ({verdict})")
ax.set_xlim(-5, v["lanes"][-1]["x1_m"] + 5)
ax.set_xlabel("x from the course entry (m)")
ax.set_ylabel("y (m)")
ax.set_title(f"ISO 3888-2, sedan with the production ESC: highest pass {best_text}")
ax.legend()
fig.tight_layout()
print(f"highest entry speed passed: {best_text} over {len(v['runs'])} runs; {v.headline}")
plt.show()
