"""
FMVSS 126 on the sedan: passive and with the production ESC
===========================================================

The full regulation (slowly increasing steer to find A, then the sine-with-dwell series both
ways at 1.5 A ... up to 270 deg, the regulation's filters, the yaw-rate ratios 1.00 s and
1.75 s after the completion of steer, and the lateral displacement) on the ``sedan`` preset
with combined-slip tires. The passive car keeps yawing after the dwell; the production ESC
brings both ratios to zero and keeps the displacement above 1.83 m (docs/procedures.md).
"""

import matplotlib.pyplot as plt

import fullcar
from fullcar.procedures import fmvss126

car = fullcar.vehicle("sedan")
verdicts = {"passive": fmvss126(car), "production esc": fmvss126(car, control="esc")}

fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
for ax, key, limit in ((axes[0], "ratio_cos_1_00", 0.35), (axes[1], "ratio_cos_1_75", 0.20)):
    for (label, v), color in zip(verdicts.items(), ("C0", "C2"), strict=True):
        for direction, marker, ls in (("ccw", "o", "-"), ("cw", "x", ":")):
            rows = [r for r in v["swd"] if r["direction"] == direction and "event" not in r]
            ax.plot([r["amplitude_deg"] for r in rows], [r[key] for r in rows], color=color,
                    marker=marker, ls=ls, ms=4, label=f"{label}, {direction}")
    ax.axhline(limit, color="r", ls="--", lw=1, label=f"limit {limit}")
    ax.set_xlabel("steering-wheel amplitude (deg)")
    ax.set_title(key.replace("ratio_cos_", "yaw-rate ratio at COS + ").replace("_", ".") + " s")
axes[0].set_ylabel("yaw rate / peak yaw rate")
axes[0].legend(fontsize=7)
fig.tight_layout()
for label, v in verdicts.items():
    print(f"{label}: {'pass' if v['pass'] else 'fail'}; A = {v['A_deg']} deg; worst ratios "
          f"{v['worst_ratio_cos_1_00']:.3f} / {v['worst_ratio_cos_1_75']:.3f}")
plt.show()
