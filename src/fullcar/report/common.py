"""What every experiment of the report shares: its outcome record, CSV and figure output, and
the per-run facts a robustness row quotes (events, wheel slip of the braked wheels)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field
from pathlib import Path

import numpy as np

from .. import maneuvers as M
from ..control.esc import reference_yaw_rate
from ..params import vehicle
from ..sim.runner import simulate
from ..tires import resolve_tire
from .configs import MAIN
from .configs import Robustness
from .configs import configs_for
from .configs import dims_of
from .configs import parts_sentence
from .configs import verdict

DEG = 180.0 / math.pi

SPIN_YAW_RATE = math.radians(30.0)
"""A run 'spins' when its |yaw rate| passes 30 deg/s (the maneuvers of section 4 stay below 15)."""


@dataclass
class Outcome:
    """What one experiment produced: verdict and reason, files, metrics, the numbers beside the
    thesis's (``table``: rows (quantity, thesis, fullcar)), the configuration it ran (``config``)
    and its robustness tables (``robustness``: :class:`~fullcar.report.configs.Robustness`)."""

    name: str
    title: str
    claim: str
    verdict: str = "not run"
    reason: str = ""
    figures: list = field(default_factory=list)
    csvs: list = field(default_factory=list)
    metrics: dict = field(default_factory=dict)
    table: list = field(default_factory=list)
    config: dict = field(default_factory=dict)
    robustness: list = field(default_factory=list)
    error: str = ""

    def finish(self) -> None:
        """Copy the configuration and the robustness tables into the metrics."""
        if self.config:
            self.metrics.setdefault("config", {})[self.name] = self.config
        if self.robustness:
            self.metrics.setdefault("robustness", {})[self.name] = [r.metrics()
                                                                    for r in self.robustness]


def save_runs(out: Path, prefix: str, runs: dict, csvs: list) -> None:
    for label, r in runs.items():
        p = out / f"{prefix}_{label.replace('+', '_')}.csv"
        r.to_csv(p, overwrite=True)
        csvs.append(p.name)


def figures(out: Path, o: Outcome, prefix: str, runs: dict, plots, title: str,
            refs: dict | None = None) -> None:
    """One comparison figure per (thesis figure number, signals) entry, named after both (a
    figure beyond the thesis has the number "")."""
    from ..plotting import compare

    for fig, sig in plots:
        name = f"fig{fig}_{prefix}_{'_'.join(sig)}.png" if fig else f"{prefix}_{'_'.join(sig)}.png"
        label = f"Fig. {fig}: " if fig else ""
        compare(runs, sig, title=f"{label}{title}", refs=refs, path=out / name)
        o.figures.append(name)


def braked_slip(r) -> float:
    """Largest |slip ratio| of a wheel while the controller commands it a torque (0 if none)."""
    cmd = np.abs(r.corners("torque_cmd")) > 1.0
    return float(np.abs(r.corners("kappa"))[cmd].max()) if cmd.any() else 0.0


def run_trouble(r) -> str:
    """'' for a clean run; else what went wrong: the first event, or a spin."""
    if r.events:
        ev = r.events[0]
        return f"{ev.kind} at {ev.time:.2f} s"
    if np.abs(r["yaw_rate"]).max() > SPIN_YAW_RATE:
        return f"spins (|r| {np.abs(r['yaw_rate']).max() * DEG:.0f} deg/s)"
    return ""


def trouble_text(trouble: dict) -> str:
    """'; name what, ...' for the runs of {name: run_trouble(...)} that had trouble, else ''."""
    bad = [f"{k} {v}" for k, v in trouble.items() if v]
    return f"; {', '.join(bad)}" if bad else ""


class RunCache:
    """Runs of one maneuver, each computed once per distinct configuration it depends on
    (passive: the tire; AMC alone: tire and estimate; an ESC: tire, reference, slip)."""

    def __init__(self, car, maneuver):
        self.car, self.m, self.cache = car, maneuver, {}

    def get(self, cfg, name: str):
        key = (name, cfg.key(dims_of(name)))
        if key not in self.cache:
            ctrl = cfg.controllers(self.car, name)
            self.cache[key] = simulate(self.car, self.m, tire=cfg.tire, control=ctrl)
        return self.cache[key]

    def reference(self, cfg, r) -> np.ndarray:
        """Eq. (48)'s desired yaw rate along ``r`` with ``cfg``'s reference, rad/s."""
        return reference_yaw_rate(self.car, r, cfg.esc(self.car), resolve_tire(cfg.tire))


def main_runs(out: Path, o: Outcome, setup: tuple, quick: bool, names, prefix: str):
    """An experiment's runs in the main configuration, their CSVs written: ``setup`` is
    (preset, maneuver name, duration in quick mode, s). Returns (vehicle, maneuver, RunCache,
    {name: result})."""
    preset, maneuver, quick_duration = setup
    car = vehicle(preset)
    m = M.get(maneuver)
    if quick:
        m = m.with_duration(quick_duration)
    runs = RunCache(car, m)
    main = {k: runs.get(MAIN, k) for k in names}
    save_runs(out, prefix, main, o.csvs)
    return car, m, runs, main


def judge(o: Outcome, dims, measure, claim, text, note: str = "") -> str:
    """Measure a claim in every configuration of its robustness table (``measure(cfg)`` -> the
    metrics, ``claim(metrics)`` -> its parts, ``text(metrics)`` -> the numbers in words), set
    the outcome's robustness table and its verdict from the main configuration, and return the
    verdict's sentences: which parts hold there, then the measured ablations. ``note`` is added
    to the claim above the table."""
    rob = Robustness(o.claim + note, tuple(dims))
    for cfg in configs_for(rob.dims):
        mm = measure(cfg)
        rob.add(cfg, claim(mm), text(mm))
    o.robustness = [rob]
    parts = claim(measure(MAIN))
    o.verdict = verdict(parts)
    return f"{parts_sentence(parts)} {rob.ablations()}"
