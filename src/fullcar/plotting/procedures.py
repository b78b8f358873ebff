"""Figures of the test procedures' pages (``fullcar test NAME``): what an engineer reads a verdict
from at a glance: each criterion against the steering amplitude with its limit, and the traces of
the run that decides."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

_DIRECTIONS = {"ccw": ("o", "tab:blue", "counter-clockwise (left) first", 7),
               "cw": ("s", "tab:red", "clockwise (right) first", 4)}


def _save(fig, path) -> None:
    from . import save_figure

    fig.tight_layout()
    save_figure(fig, path, 100)


def criterion_figure(rows: list[dict], key: str, limit: float, path, *, ylabel: str,
                     title: str, sign: dict | None = None, below: bool = True,
                     applies: str | None = None):
    """One criterion of a sine-with-dwell series against the steering-wheel amplitude (deg): a
    marker per run and direction (``rows`` from ``fmvss126``'s ``swd``; ``key`` the value,
    multiplied by ``sign[direction]`` when given), the limit as a line (passing side
    ``below`` it or above), runs stopped by an event as crosses on the axis, runs the criterion
    does not apply to (``applies`` key False) hollow. Written to ``path``."""
    fig = Figure(figsize=(7, 4))
    ax = fig.subplots()
    for direction, (marker, color, label, ms) in _DIRECTIONS.items():
        sel = [x for x in rows if x["direction"] == direction]
        ok = [x for x in sel if "event" not in x]
        amp = np.array([x["amplitude_deg"] for x in ok])
        val = np.array([x[key] * (sign[direction] if sign else 1.0) for x in ok])
        if applies is not None:
            on = np.array([bool(x[applies]) for x in ok], dtype=bool)
        else:
            on = np.ones(amp.size, dtype=bool)
        ax.plot(amp[on], val[on], marker, color=color, ms=ms, label=label)
        if (~on).any():
            ax.plot(amp[~on], val[~on], marker, mfc="none", color=color, ms=ms,
                    label=f"{direction}: criterion does not apply")
        stopped = [x["amplitude_deg"] for x in sel if "event" in x]
        if stopped:
            ax.plot(stopped, np.zeros(len(stopped)), "x", color=color, ms=8,
                    label=f"{direction}: stopped by an event")
    ax.axhline(limit, color="k", lw=1.2, ls="--",
               label=f"limit {limit:g} ({'at most' if below else 'at least'})")
    ax.set_xlabel("steering-wheel amplitude [deg]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    _save(fig, path)
    return path


def swd_run_figure(time, swa_deg, yaw_rate_deg_s, ay, marks: dict, path, *, title: str):
    """Steering-wheel angle (deg), yaw rate (deg/s) and lateral acceleration (m/s^2) of one sine
    with dwell against time (s), shape (n,) each, with the instants of ``marks`` (label: time,
    s: BOS, COS, the ratio instants, BOS + 1.07 s) as vertical lines. Written to ``path``."""
    fig = Figure(figsize=(8, 6.5))
    axes = fig.subplots(3, 1, sharex=True)
    for ax, y, label in zip(axes, (swa_deg, yaw_rate_deg_s, ay),
                            ("steering-wheel angle [deg]", "yaw rate [deg/s]", "a_y [m/s^2]"),
                            strict=True):
        ax.plot(time, y, lw=1.0, color="tab:blue")
        for j, (name, t) in enumerate(marks.items()):
            ax.axvline(t, color=f"C{j + 1}", lw=0.9, ls=":", label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7, ncol=min(len(marks), 5))
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    _save(fig, path)
    return path
