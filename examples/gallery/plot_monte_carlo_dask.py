"""
A Monte-Carlo study on Dask
===========================

How the sideslip of the 'oversteer' car in the thesis's S-turn spreads over the uncertainty of
its mass, c.g. height and the road's friction, with the production ESC: samples drawn with
:func:`fullcar.analysis.monte_carlo` (reproducible from the seed), run by
:func:`fullcar.sweep` on a local Dask cluster (two workers in this process; a
``distributed.Client`` of a real cluster is used the same way). The table is the same bit for
bit on a cluster and in a plain loop (docs/sweeps.md). Needs ``pip install 'fullcar[dask]'``.
"""

import os

import matplotlib.pyplot as plt
import numpy as np
from distributed import Client
from distributed import LocalCluster

import fullcar
from fullcar.analysis import monte_carlo

QUICK = os.environ.get("FULLCAR_QUICK") == "1"  # the test suite's short version

car = fullcar.vehicle("oversteer")
samples = monte_carlo({"sprung_mass": ("normal", 1440.0, 60.0),
                       "cg_height": ("normal", 0.75, 0.03),
                       "friction": ("uniform", 0.6, 1.0)}, 24 if QUICK else 400, seed=1)
with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                  dashboard_address=None) as cluster, Client(cluster) as client:
    table = fullcar.sweep(car, "s-turn", samples=samples, control="esc", client=client,
                          metrics=["max_abs_beta", "max_abs_yaw_rate"], chunk_size=64,
                          simulate_kw={"tire": "combined"})

beta = np.degrees(table["max_abs_beta"].to_numpy())
fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
axes[0].hist(beta, bins=20)
axes[0].set_xlabel("max |sideslip| (deg)")
axes[0].set_ylabel("runs")
sc = axes[1].scatter(table["friction"], beta, c=table["cg_height"], s=10)
axes[1].set_xlabel("friction coefficient")
axes[1].set_ylabel("max |sideslip| (deg)")
fig.colorbar(sc, ax=axes[1], label="c.g. height (m)")
fig.suptitle(f"'oversteer' car, S-turn with the production ESC: {len(table)} samples")
fig.tight_layout()
print(f"{len(table)} runs, max |sideslip| median {np.median(beta):.2f} deg, "
      f"95th percentile {np.percentile(beta, 95):.2f} deg")
plt.show()
