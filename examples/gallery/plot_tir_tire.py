"""
A Magic Formula tire from a .tir property file
==============================================

Reads a Magic Formula 6.1 property file (here the shipped ``bnp1987_mf61.tir``, fitted to the
1987 Pacejka tire fullcar ships; any MF 5.2 / 6.1 file from a tire supplier or a fitting tool
reads the same way), draws its pure-slip curves at three loads and its combined-slip force
envelope, and runs the thesis's S-turn on it against the built-in combined-slip Pacejka '89.
"""

import matplotlib.pyplot as plt
import numpy as np

import fullcar
from fullcar.tires import MagicFormula
from fullcar.tires import shipped_tires

tire = MagicFormula.from_tir(shipped_tires()["bnp1987_mf61"])
alpha = np.radians(np.linspace(-15, 15, 121))
kappa = np.linspace(-0.5, 0.5, 121)

fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
for fz in (2000.0, 4000.0, 6000.0):
    _, fy = tire.forces(fz, 0.0, alpha)
    fx, _ = tire.forces(fz, kappa, 0.0)
    axes[0].plot(np.degrees(alpha), fy, label=f"Fz = {fz:.0f} N")
    axes[1].plot(kappa, fx, label=f"Fz = {fz:.0f} N")
for a_deg in (1, 2, 4, 8):
    fx, fy = tire.forces(4000.0, kappa, np.radians(a_deg))
    axes[2].plot(fy, fx, label=f"alpha = {a_deg} deg")
axes[0].set(xlabel="slip angle (deg)", ylabel="Fy (N)", title="pure lateral slip")
axes[1].set(xlabel="slip ratio", ylabel="Fx (N)", title="pure longitudinal slip")
axes[2].set(xlabel="Fy (N)", ylabel="Fx (N)", title="combined slip at 4 kN")
for ax in axes:
    ax.legend(fontsize=7)
fig.tight_layout()

man = fullcar.maneuvers.get("s-turn")
car = fullcar.vehicle(man.vehicle)
mf = fullcar.simulate(car, man, tire=tire, control="esc")
p89 = fullcar.simulate(car, man, tire="combined", control="esc")
for label, res in (("MF 6.1 .tir", mf), ("Pacejka '89", p89)):
    print(f"{label:12s} max yaw rate {np.degrees(np.abs(res['yaw_rate']).max()):.2f} deg/s, "
          f"final speed {res['u'][-1] * 3.6:.1f} km/h")
plt.show()
