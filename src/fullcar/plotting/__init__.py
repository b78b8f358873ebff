"""Figures. The only fullcar module that imports matplotlib.

Figures written to files are plain :class:`matplotlib.figure.Figure` objects, which render
without any backend or display, so fullcar never changes the process's matplotlib backend;
:func:`plot_signals` (``SimResult.plot``) uses pyplot and the user's backend.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..errors import OutputExistsError
from ..fileio import atomic_path

_DEG_SIGNALS = ("roll", "pitch", "yaw", "beta", "steer", "alpha", "roll_ref", "pitch_ref",
                "yaw_ref")
_DEGS_SIGNALS = ("yaw_rate", "roll_rate", "pitch_rate", "yaw_rate_ref")


def _display(name: str, values: np.ndarray, unit: str):
    """Angles are shown in degrees (edge units), everything else in SI."""
    base = name.rsplit("_", 1)[0] if name.endswith(("_fl", "_fr", "_rl", "_rr")) else name
    if base in _DEGS_SIGNALS:
        return np.degrees(values), "deg/s"
    if base in _DEG_SIGNALS:
        return np.degrees(values), "deg"
    if base in ("u", "v", "speed") and name != "v":
        return values * 3.6 if base == "speed" else values, "km/h" if base == "speed" else unit
    return values, unit


def _column(fig, n: int):
    """n axes stacked over a shared time axis."""
    return list(fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0])


def _names(names) -> list[str]:
    if names is None:
        return ["speed", "yaw_rate", "beta", "ay", "roll", "steer"]
    if isinstance(names, str):
        return [names]
    return list(names)


def plot_signals(res, names=None, *, ax=None, label=None):
    """Plot signals of a :class:`fullcar.SimResult` over time with pyplot (the user's
    backend); one axis per name unless ``ax`` is given. Returns the figure."""
    import matplotlib.pyplot as plt

    names = _names(names)
    if ax is not None:
        _draw_signals(res, names, [ax] * len(names), label)
        return ax.figure
    fig = plt.figure(figsize=(8, 1.9 * len(names)))
    _draw_signals(res, names, _column(fig, len(names)), label)
    fig.tight_layout()
    return fig


def save_figure(fig, path, dpi: int) -> None:
    """Write ``fig`` to ``path`` atomically (format from the suffix, PNG by default)."""
    p = Path(path)
    fmt = p.suffix.lstrip(".").lower() or "png"
    with atomic_path(p) as tmp:
        fig.savefig(tmp, dpi=dpi, format=fmt)


def save_signals(res, names, path, *, title: str = "") -> Path:
    """The figure of :func:`plot_signals`, written to ``path`` without pyplot."""
    names = _names(names)
    fig = Figure(figsize=(8, 1.9 * len(names)))
    _draw_signals(res, names, _column(fig, len(names)), None)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, 100)
    return Path(path)


def _draw_signals(res, names, axes, label):
    units = res.units
    for a, n in zip(axes, names, strict=True):
        y, unit = _display(n, res[n], units[n])
        a.plot(res.time, y, label=label or n)
        a.set_ylabel(f"{n} [{unit}]")
        a.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")


def compare(results: dict, names, *, title: str = "", refs: dict | None = None, path=None):
    """One axis per signal name, one line per labelled result; ``refs`` maps a signal name to a
    reference signal name drawn dashed (e.g. yaw_rate -> yaw_rate_ref). Saves to ``path``."""
    fig = Figure(figsize=(8, 2.4 * len(names)))
    axs = _column(fig, len(names))
    for a, n in zip(axs, names, strict=True):
        for lab, r in results.items():
            if n not in r:
                continue
            y, unit = _display(n, r[n], r.units[n])
            (line,) = a.plot(r.time, y, label=lab)
            if refs and n in refs and refs[n] in r:
                yr, _ = _display(refs[n], r[refs[n]], r.units[refs[n]])
                a.plot(r.time, yr, "--", color=line.get_color(), label=f"{lab} ref")
        a.set_ylabel(f"{n} [{unit}]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")
    axs[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path, 110)
    return fig


def tire_figures(out_dir, *, vehicle=None, loads=(2000.0, 8000.0), overwrite: bool = False):
    """Thesis Figs. 9 and 10 (linear vs Pacejka, Fx over slip ratio and Fy over slip angle at
    Fz = 2,000 and 8,000 N) and a combined-slip force envelope. Returns the written paths."""
    from ..params import vehicle as get_vehicle
    from ..tires import LinearTire
    from ..tires import Pacejka89
    from ..tires import linearized

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    car = linearized(vehicle or get_vehicle("neutral"))
    fzs = float(car.static_wheel_loads.mean())
    lin = LinearTire(car.cornering_stiffness_front, car.longitudinal_stiffness_front, fzs)
    pac = Pacejka89(mu=car.friction)
    paths = []
    kappa = np.linspace(-0.3, 0.3, 601)
    alpha = np.radians(np.linspace(-15, 15, 601))

    def save(fig, name):
        p = out / name
        if p.exists() and not overwrite:
            raise OutputExistsError(f"{p} exists; pass overwrite=True (--force) to replace it")
        save_figure(fig, p, 110)
        paths.append(p)

    curves = (
        ("fig09_tire_fx.png", kappa, kappa, pac.fx_pure, lin.fx_pure,
         "longitudinal slip ratio kappa [-]", "longitudinal force Fx [N]",
         "Fig. 9: longitudinal force, linear vs Pacejka '89"),
        ("fig10_tire_fy.png", np.degrees(alpha), alpha, pac.fy_pure, lin.fy_pure,
         "slip angle alpha [deg]", "lateral force Fy [N]",
         "Fig. 10: lateral force, linear vs Pacejka '89"),
    )
    for name, x_plot, slip, f_pac, f_lin, xlabel, ylabel, title in curves:
        fig = Figure(figsize=(7, 4.5))
        ax = fig.subplots()
        for fz in loads:
            (l1,) = ax.plot(x_plot, f_pac(fz, slip), label=f"Pacejka, Fz = {fz:,.0f} N")
            ax.plot(x_plot, f_lin(fz, slip), "--", color=l1.get_color(),
                    label=f"linear, Fz = {fz:,.0f} N")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_ylim(-12000, 12000)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, name)

    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
    fz = fzs
    for a_deg in (1, 2, 4, 8, 12):
        fx, fy = pac.forces(fz, kappa, math.radians(a_deg))
        ax.plot(fy, fx, label=f"alpha = {a_deg} deg, kappa -0.3..0.3")
    th = np.linspace(0, 2 * np.pi, 361)
    ax.plot(pac.peak_y(fz) * np.cos(th), pac.peak_x(fz) * np.sin(th), "k--",
            label="friction ellipse (Dy, Dx)")
    ax.set_xlabel("lateral force Fy [N]")
    ax.set_ylabel("longitudinal force Fx [N]")
    ax.set_title(f"Combined slip (eqs. 43-46), Fz = {fz:,.0f} N")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, "tire_combined_envelope.png")
    return paths


def tire_file_figures(out_dir, tire, *, loads=None, overwrite: bool = False):
    """A :class:`fullcar.tires.MagicFormula`'s pure-slip curves (Fx over slip ratio, Fy and Mz
    over slip angle) at several loads (default 0.5, 1, 1.5 and 2 FNOMIN) and its combined-slip
    envelope at FNOMIN (Fy against Fx for constant slip angles over the slip ratio, the pure
    curves' peaks as the ellipse). Returns the written paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    loads = loads or tuple(tire.fnomin * f for f in (0.5, 1.0, 1.5, 2.0))
    kappa = np.linspace(-0.4, 0.4, 401)
    alpha = np.radians(np.linspace(-15, 15, 301))
    stem = tire.info.get("file", tire.name)
    stem = Path(stem).stem
    paths = []

    def save(fig, name):
        p = out / name
        if p.exists() and not overwrite:
            raise OutputExistsError(f"{p} exists; pass overwrite=True (--force) to replace it")
        fig.tight_layout()
        save_figure(fig, p, 110)
        paths.append(p)

    for name, x, fn, xlabel, ylabel in (
            ("fx", kappa, lambda fz: tire.fx_pure(fz, kappa), "slip ratio kappa [-]",
             "Fx0 [N]"),
            ("fy", np.degrees(alpha), lambda fz: tire.fy_pure(fz, alpha), "slip angle [deg]",
             "Fy0 [N]"),
            ("mz", np.degrees(alpha), lambda fz: tire.mz(fz, 0.0, alpha, combined=False),
             "slip angle [deg]", "Mz [N m]")):
        fig = Figure(figsize=(7, 4.5))
        ax = fig.subplots()
        for fz in loads:
            ax.plot(x, fn(fz), label=f"Fz = {fz:,.0f} N")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{stem} ({tire.name}), pure slip, zero camber")
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, f"{stem}_{name}.png")
    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
    fz = tire.fnomin
    for a_deg in (1, 2, 4, 8, 12):
        fx, fy = tire.forces(fz, kappa, math.radians(a_deg))
        ax.plot(fy, fx, label=f"alpha = {a_deg} deg, kappa -0.4..0.4")
    th = np.linspace(0, 2 * np.pi, 361)
    ax.plot(tire.peak_y(fz) * np.cos(th), tire.peak_x(fz) * np.sin(th), "k--",
            label="pure-slip peaks (ellipse)")
    ax.set_xlabel("lateral force Fy [N]")
    ax.set_ylabel("longitudinal force Fx [N]")
    ax.set_title(f"{stem}: combined slip at Fz = {fz:,.0f} N")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, f"{stem}_combined.png")
    return paths


def plot_stability_map(smap, path, *, title: str = ""):
    """Phase portrait of a :class:`fullcar.analysis.StabilityMap`: decimated trajectories in the
    (lateral velocity, yaw rate) plane and the initial points, o stable and x unstable."""
    fig = Figure(figsize=(6.5, 5.5))
    ax = fig.subplots()
    R, V = np.meshgrid(smap.yaw_rates, smap.lateral_velocities, indexing="ij")
    flat_ok = smap.stable.ravel()
    for (v, r), ok in zip(smap.trajectories, flat_ok, strict=True):
        ax.plot(v, np.degrees(r), color="tab:blue" if ok else "tab:red", lw=0.4, alpha=0.35)
    ax.scatter(V.ravel()[flat_ok], np.degrees(R.ravel()[flat_ok]), marker="o", s=14,
               facecolors="none", edgecolors="tab:blue", label="stable")
    ax.scatter(V.ravel()[~flat_ok], np.degrees(R.ravel()[~flat_ok]), marker="x", s=14,
               color="tab:red", label="unstable")
    ax.set_xlim(smap.lateral_velocities.min() * 1.1, smap.lateral_velocities.max() * 1.1)
    yr = np.degrees(smap.yaw_rates)
    ax.set_ylim(yr.min() * 1.1, yr.max() * 1.1)
    ax.set_xlabel("lateral velocity v [m/s]")
    ax.set_ylabel("yaw rate [deg/s]")
    ax.set_title(title or f"stability map, {smap.control}: {100 * smap.stable_fraction:.0f} % "
                 "stable")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, 110)
    return path


def bar_metrics(values: dict, path, *, title: str, ylabel: str):
    """A labelled bar chart of one metric per configuration."""
    fig = Figure(figsize=(6, 3.6))
    ax = fig.subplots()
    names = list(values)
    ax.bar(names, [values[n] for n in names], color="tab:blue")
    for i, n in enumerate(names):
        ax.text(i, values[n], f"{values[n]:.3g}", ha="center", va="bottom", fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, 110)
    return path


def procedure_figure(series: dict, path, xlabel: str, ylabel: str, title: str):
    """One line per ``label: (x, y)`` of ``series`` (a test procedure's runs), written to
    ``path``."""
    fig = Figure(figsize=(7, 4))
    ax = fig.subplots()
    for label, (x, y) in series.items():
        ax.plot(x, y, lw=0.8, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if len(series) <= 8:
        ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, 100)
    return path


def course_figure(lanes: list[dict], runs: dict, path, title: str):
    """Plan view of a cone course: each gated section's lines (``lanes`` rows: x0_m, x1_m,
    y_right_m, y_left_m) and the c.g. track of each ``label: (x, y)`` of ``runs``, written to
    ``path``."""
    fig = Figure(figsize=(9, 3.5))
    ax = fig.subplots()
    for ln in lanes:
        for y in (ln["y_right_m"], ln["y_left_m"]):
            ax.plot([ln["x0_m"], ln["x1_m"]], [y, y], color="tab:orange", lw=2)
            ax.plot([ln["x0_m"], ln["x1_m"]], [y, y], "^", color="tab:orange", ms=5)
    for label, (x, y) in runs.items():
        ax.plot(x, y, lw=0.9, label=label)
    ax.set_xlabel("x along the course [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, 100)
    return path


def sweep_histograms(frame, metrics, out_dir, *, params=()):
    """One histogram per metric of a sweep's table (a Monte-Carlo study's distributions),
    written to ``out_dir/hist_<metric>.png``; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for m in metrics:
        values = np.asarray(frame[m], dtype=float)
        values = values[np.isfinite(values)]
        fig = Figure(figsize=(6, 4))
        ax = fig.subplots()
        ax.hist(values, bins=min(40, max(5, values.size // 10)), color="tab:blue", alpha=0.8)
        if values.size:
            q = np.percentile(values, [5, 50, 95])
            for v, ls in zip(q, (":", "-", ":"), strict=True):
                ax.axvline(v, color="k", ls=ls, lw=0.8)
            ax.set_title(f"{m}: median {q[1]:.4g}, 5-95 % {q[0]:.4g} .. {q[2]:.4g} "
                         f"({values.size} runs)", fontsize=9)
        ax.set_xlabel(m)
        ax.set_ylabel("runs")
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        p = out / f"hist_{m}.png"
        save_figure(fig, p, 100)
        paths.append(p)
    return paths
