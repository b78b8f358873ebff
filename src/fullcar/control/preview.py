"""The AMC's deterministic preview (thesis section 3.2.2): the passes of a maneuver that give the
AMC the disturbances it will meet. The simulation loop is handed in (``run``), so this layer does
not depend on the one that composes plant, controller and maneuver."""

from __future__ import annotations

import math

import numpy as np

from ..layouts.control import Z_MX
from ..layouts.control import Z_MY
from ..layouts.control import Z_PHI
from ..layouts.control import Z_THETA
from .amc import desired_attitude

_MOMENTS = slice(Z_MX, Z_MY + 1)


def deterministic_preview(amcs, run, rebuild, out, n_valid, *, road, dt, dec, first=None) -> int:
    """Iterate the deterministic preview of every run that has one (``amcs[b]`` its AMC or None).

    The first pass (already simulated: its signals in ``out`` (nb, nrec, N_SIG), logged every
    ``dec`` samples, ``n_valid`` (nb,) samples each) held the preview; each further pass previews
    the moments of the pass before: ``rebuild(tables)`` gives the controller parameters for the
    per-run preview tables (None where a run is done) and ``run(cp)`` simulates all runs again
    into ``out``. With ``iterations`` > 1 the passes are under-relaxed by 1/2 and stop when the
    previewed moments change by less than ``tolerance`` x their peak. ``road`` (n, 4): road
    velocities at the samples, m/s. Each run iterates on its own, so a batch gives the same result
    as single runs; the tables of all pending runs of one AMC come from one compiled call.
    ``first`` = (signals, valid samples, samples per logged row) of a preliminary pass simulated
    apart (at a coarser sample) instead of the one in ``out``. Returns the largest pass count
    (0 when no run previews deterministically)."""
    if not any(a is not None and a.preview == "deterministic" for a in amcs):
        return 0
    amc0 = next(a for a in amcs if a is not None)
    nb = len(amcs)
    prev_tables: list = [None] * nb
    done = [a is None for a in amcs]
    passes = np.ones(nb, dtype=int)
    current: list = [None] * nb  # the table each run was last simulated with
    for _ in range(amc0.preview_settings.iterations):
        new: list = [None] * nb
        groups: dict = {}
        for b in range(nb):
            if not done[b]:
                groups.setdefault(id(amcs[b]), (amcs[b], []))[1].append(b)
        for amc_g, idx in groups.values():
            src, nv, d = (out, n_valid, dec) if first is None else first
            Z = amc_g.preview_tables(src, nv, idx, dt=dt, dec=d, road_velocity=road)
            for q, b in enumerate(idx):
                new[b] = Z[q]
        for b in range(nb):
            if done[b]:
                continue
            t_new = new[b]
            t_old = prev_tables[b]
            if t_old is not None:
                peak = max(np.abs(t_new[:, _MOMENTS]).max(), 1.0)
                change = float(np.sqrt(np.mean((t_new[:, _MOMENTS] - t_old[:, _MOMENTS]) ** 2))
                               / peak)
                mixed = 0.5 * (t_new + t_old)  # under-relaxed fixed-point iteration
                a = amcs[b]
                mixed[:, Z_THETA], mixed[:, Z_PHI] = desired_attitude(
                    a.vehicle, mixed[:, Z_MX], mixed[:, Z_MY], math.degrees(a.roll_limit),
                    math.degrees(a.pitch_limit))
                t_new = mixed
                if change < amc0.preview_settings.tolerance:
                    done[b] = True
                    continue
            prev_tables[b] = t_new
            current[b] = t_new
            passes[b] += 1
        if all(done) or all(c is None for c in current):
            break
        run(rebuild(current))
        first = None
    return int(passes.max())
