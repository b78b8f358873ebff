"""The ``fullcar`` command line: a thin layer over the Python API.

Heavy modules (numba kernels, matplotlib) are imported inside the commands, so ``fullcar --help``
and ``fullcar list`` compile nothing.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import signal
import sys
import threading

from ._version import __version__
from .commands import CLIError
from .commands import cmd_fmu
from .commands import cmd_sweep
from .commands import cmd_test
from .commands import control_arg
from .commands import prepare_out
from .commands import vehicle_arg
from .errors import FullcarError
from .fileio import write_text


def _cmd_list(args) -> int:
    from .control import CONTROLLERS
    from .maneuvers import NAMES
    from .models.dispatch import MODEL_DOCS
    from .params import PRESETS
    from .sim.integrators import METHODS
    from .tires import TIRE_MODELS
    from .tires import shipped_tires

    print("vehicles:   " + ", ".join(PRESETS) + "  (or a .toml file)")
    print("maneuvers:  " + ", ".join(NAMES) + ", step, ramp, sine, lane-change, straight")
    from .report.experiments import EXPERIMENTS

    print("experiments: " + ", ".join(EXPERIMENTS) + "  (fullcar reproduce --only NAME)")
    print("models:")
    for k, v in MODEL_DOCS.items():
        print(f"  {k:8s} {v}")
    print("tires:      " + ", ".join(TIRE_MODELS) + ", or a .tir file; shipped .tir files: "
          + ", ".join(f"mf:{k}" for k in shipped_tires()))
    print("controllers:")
    for k, v in CONTROLLERS.items():
        print(f"  {k:8s} {v}")
    print("  FILE.py:NAME or module:NAME  your own controller (docs/controllers.md)")
    print("methods:    " + ", ".join(METHODS))
    return 0


def _cmd_plot(args) -> int:
    from .plotting import tire_figures

    out = prepare_out(args.out, args.force)
    if args.what == "tires" and args.tire:
        from .plotting import tire_file_figures
        from .tires import MagicFormula

        for p in tire_file_figures(out, MagicFormula.from_tir(args.tire), overwrite=args.force):
            print(f"wrote {p}")
    elif args.what == "tires":
        for p in tire_figures(out, overwrite=args.force):
            print(f"wrote {p}")
    return 0


_GENERIC = ("step", "ramp", "sine", "lane-change", "straight")


def _build_maneuver(args):
    from . import maneuvers as M

    name = args.maneuver
    kw = {}
    if args.speed_kph is not None:
        kw["speed_kph"] = args.speed_kph
    if name in M.NAMES:
        m = M.get(name)
        if args.speed_kph is not None:
            m = m.with_initial(speed_kph=args.speed_kph)
        if args.steer_deg is not None:
            raise CLIError(f"--steer-deg applies to the generic maneuvers ({', '.join(_GENERIC)})")
        return m
    if name.endswith(".csv"):
        return M.from_csv(name, **kw)
    if args.steer_deg is not None:
        key = "amplitude_deg" if name in ("sine", "lane-change") else (
            "max_deg" if name == "ramp" else "steer_deg")
        kw[key] = args.steer_deg
    builders = {"step": M.step_steer, "ramp": M.ramp_steer, "sine": M.sine_steer,
                "lane-change": M.lane_change, "straight": M.straight}
    if name not in builders:
        raise CLIError(f"unknown maneuver '{name}'; valid: {', '.join(M.NAMES + _GENERIC)} or a "
                       ".csv file")
    if name == "straight":
        kw.pop("steer_deg", None)
    return builders[name](**kw)


def _with_road(m, road: str, seed: int, vehicle_name):
    """``m`` driven over the road ``road`` ("iso8608-A" ... "iso8608-H"): its road heights are
    an ISO 8608 profile at the maneuver's initial speed, the rear wheels wheelbase / speed
    behind (the vehicle's geometry)."""
    import numpy as np

    from . import maneuvers as M
    from .layouts.plant import IN_ROAD
    from .layouts.plant import N_CORNERS

    classes = [f"iso8608-{c}" for c in "ABCDEFGH"]
    if road not in classes:
        raise CLIError(f"unknown --road '{road}'; valid: {', '.join(classes)}")
    car = vehicle_arg(vehicle_name, m.vehicle or "neutral")
    rr = M.rough_road(m.speed_kph, road[-1], m.duration, seed=seed, wheelbase=car.wheelbase,
                      track=car.track)
    tab = np.column_stack([np.interp(rr.time, m.time, m.table[:, j])
                           for j in range(m.table.shape[1])])
    tab[:, IN_ROAD : IN_ROAD + N_CORNERS] += rr.table[:, IN_ROAD : IN_ROAD + N_CORNERS]
    from dataclasses import replace

    return replace(m, time=rr.time, table=tab, duration=float(rr.time[-1]),
                   name=f"{m.name}+{road}", description=f"{m.description} on {rr.description}")


def _cmd_run(args) -> int:
    from .plotting import save_signals
    from .sim.runner import simulate

    m = _build_maneuver(args)
    if args.duration is not None:
        m = m.with_duration(args.duration)
    if args.road is not None:
        m = _with_road(m, args.road, args.road_seed, args.vehicle)
    car = vehicle_arg(args.vehicle, m.vehicle or "neutral")
    out = prepare_out(args.out, args.force)
    res = simulate(car, m, model=args.model, tire=args.tire, control=control_arg(args.control),
                   dt=args.dt)
    cname = res.meta["control"] if args.control and ":" in args.control else args.control
    stem = f"{m.name}_{args.model}_{res.meta['tire']}_{cname or 'none'}"
    res.to_csv(out / f"{stem}.csv", overwrite=args.force)
    names = [n for n in ("speed", "yaw_rate", "beta", "ay", "roll", "steer") if n in res]
    if "yaw_rate" not in res:
        names = ["roll", "pitch", "w", "fz_fl"]
    save_signals(res, names, out / f"{stem}.png", title=f"{m.description} - {args.model}, "
                 f"{res.meta['tire']}, control {cname or 'none'}")
    summary = {"vehicle": car.name, "maneuver": m.name, **res.meta, **res.summary()}
    write_text(out / f"{stem}.json", json.dumps(summary, indent=2, default=float))
    print(f"wrote {out / stem}.csv, .png, .json")
    for k, unit in (("speed_final", "m/s"), ("yaw_rate_peak_abs", "rad/s"),
                    ("beta_peak_abs", "rad"), ("roll_peak_abs", "rad")):
        if k in summary:
            print(f"  {k}: {summary[k]:.4g} {unit}")
    if res.events:
        for e in res.events:
            print(f"run stopped: {e}", file=sys.stderr)
        return 3
    return 0


def _grid(text: str):
    try:
        a, b = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise CLIError(f"--grid must look like 41x41, got '{text}'") from None
    if a < 2 or b < 2 or a * b > 250_000:
        raise CLIError(f"--grid {text}: each side >= 2 and at most 250,000 points")
    return a, b


def _cmd_reproduce(args) -> int:
    from .report import EXPERIMENTS
    from .report import reproduce

    if args.only:
        bad = [n for n in args.only if n not in EXPERIMENTS]
        if bad:
            raise CLIError(f"unknown experiment(s) {', '.join(bad)}; valid: "
                           f"{', '.join(EXPERIMENTS)}")
    from .progress import progress_bar

    out = prepare_out(args.out, args.force)
    names = list(args.only or EXPERIMENTS)
    shown = progress_bar(len(names), "reproduce", enabled=False if args.quiet else None,
                         unit="experiment")

    def log(m):
        if args.quiet:
            return
        if hasattr(shown, "write"):
            shown.write(m)
        else:
            print(m, flush=True)
        if m.rstrip().endswith(" s)"):  # an experiment's closing line
            shown.update(1)

    try:
        summary = reproduce(out, only=args.only, quick=args.quick, grid=_grid(args.grid),
                            log=log)
    finally:
        shown.close()
    print(f"wrote {out / 'index.html'} and {out / 'metrics.json'} in {summary['wall_s']:.1f} s")
    if summary["failed"]:
        print(f"failed experiments: {', '.join(summary['failed'])}", file=sys.stderr)
        return 1
    return 0


def _cmd_stability(args) -> int:
    from .analysis import StabilityCriterion
    from .analysis import stability_map
    from .plotting import plot_stability_map

    out = prepare_out(args.out, args.force)
    car = vehicle_arg(args.vehicle, "oversteer")
    crit = StabilityCriterion(time_limit=args.time_limit)
    control = None if args.control in (None, "none") else args.control

    from .progress import progress_bar

    grid = _grid(args.grid)
    shown = progress_bar(grid[0] * grid[1], "stability map", enabled=False if args.quiet
                         else None)
    seen = [0]

    def bar(done, total):
        shown.update(done - seen[0])
        seen[0] = done

    try:
        sm = stability_map(car, control=control, speed_kph=args.speed_kph, grid=grid,
                           criterion=crit, progress=bar, chunk=256, tire=args.tire)
    finally:
        shown.close()
    stem = f"stability_{(args.control or 'none').replace('+', '_')}"
    plot_stability_map(sm, out / f"{stem}.png")
    summary = {"vehicle": car.name, "control": args.control or "none",
               "tire": args.tire, "speed_kph": args.speed_kph, "grid": list(_grid(args.grid)),
               "stable_fraction": sm.stable_fraction, "time_limit_s": crit.time_limit}
    write_text(out / f"{stem}.json", json.dumps(summary, indent=2))
    print(f"stable fraction {sm.stable_fraction:.3f}; wrote {out / stem}.png, .json")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="fullcar", description="14-DOF vehicle dynamics with "
                                "integrated ESC and attitude motion control")
    p.add_argument("--version", action="version", version=f"fullcar {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("list", help="show vehicles, maneuvers, models, tires and controllers")
    s.set_defaults(func=_cmd_list)

    s = sub.add_parser("plot", help="draw model figures")
    s.add_argument("what", choices=["tires"])
    s.add_argument("--tire", help="a .tir property file or a shipped one's name (fullcar list): "
                   "its curves and combined envelope (default: thesis Figs. 9-10)")
    s.add_argument("--out", required=True, help="output folder")
    s.add_argument("--force", action="store_true", help="overwrite files in --out")
    s.set_defaults(func=_cmd_plot)

    s = sub.add_parser("run", help="simulate one maneuver; writes CSV, PNG and JSON summary")
    s.add_argument("--vehicle", help="preset name or .toml file (default: the maneuver's preset)")
    s.add_argument("--maneuver", required=True, help="named maneuver, generic kind or .csv file")
    s.add_argument("--speed-kph", type=float)
    s.add_argument("--steer-deg", type=float, help="road-wheel steer for generic maneuvers")
    s.add_argument("--model", default="14dof", choices=["14dof", "7dof-h", "7dof-v"])
    s.add_argument("--tire", default=None, metavar="TIRE", help="linear, linear-fixed, pacejka, "
                   "combined, a .tir file or mf:NAME (default: the vehicle's tire_file, else "
                   "pacejka)")
    s.add_argument("--control", default=None, help="controller name (fullcar list), or your "
                   "own: FILE.py:NAME or module:NAME (docs/control.md)")
    s.add_argument("--dt", type=float, default=0.005, help="sample period, s")
    s.add_argument("--duration", type=float, help="override duration, s")
    s.add_argument("--road", help="random road under the wheels: iso8608-A ... iso8608-H")
    s.add_argument("--road-seed", type=int, default=0, help="seed of the --road profile")
    s.add_argument("--out", required=True, help="output folder")
    s.add_argument("--force", action="store_true", help="overwrite files in --out")
    s.set_defaults(func=_cmd_run, compiles=True)

    s = sub.add_parser("reproduce", help="run every experiment of thesis section 4 into a report")
    s.add_argument("--out", required=True, help="output folder (index.html, metrics.json, ...)")
    s.add_argument("--only", nargs="+", metavar="NAME", help="run only these experiments")
    s.add_argument("--quick", action="store_true", help="shortened maneuvers and a small grid")
    s.add_argument("--grid", default="41x41", help="stability-map grid, yaw rates x lateral "
                   "velocities (default 41x41)")
    s.add_argument("--force", action="store_true", help="overwrite files in --out")
    s.add_argument("--quiet", action="store_true", help="no progress bar or progress lines")
    s.set_defaults(func=_cmd_reproduce, compiles=True)

    s = sub.add_parser("test", help="a standard test procedure with a verdict (exit 0 pass, "
                       "1 fail)")
    s.add_argument("name", nargs="?", help="procedure name (fullcar test --list)")
    s.add_argument("--list", action="store_true", help="list the procedures")
    s.add_argument("--vehicle", help="preset name or .toml file (default: neutral)")
    s.add_argument("--control", default=None, help="none, esc, esc-cv, esc-tv, ..., or your "
                   "own: FILE.py:NAME or module:NAME (docs/control.md)")
    s.add_argument("--tire", default="combined", metavar="TIRE", help="linear, linear-fixed, "
                   "pacejka, combined (default), a .tir file or mf:NAME")
    s.add_argument("--speed-kph", type=float, help="test speed where the procedure has one "
                   "to choose (iso4138: default 100, iso7401: 80)")
    s.add_argument("--method", choices=["constant-speed", "constant-radius"],
                   help="iso4138's method (default constant-speed; constant-radius: 100 m)")
    s.add_argument("--radius-m", type=float, help="iso4138 constant-radius circle, m (100 "
                   "preferred, 40 the alternative)")
    s.add_argument("--out", help="output folder (verdict.json, CSVs, figures, index.html)")
    s.add_argument("--force", action="store_true", help="overwrite files in --out")
    s.add_argument("--quiet", action="store_true", help="no progress bar or progress lines")
    s.set_defaults(func=cmd_test, compiles=True)

    s = sub.add_parser("sweep", help="a parameter sweep or Monte-Carlo study from a spec file")
    s.add_argument("spec", help="the sweep spec, TOML (docs/sweeps.md)")
    s.add_argument("--out", required=True, help="output folder (chunks, results); an existing "
                   "one is resumed")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--scheduler", help="a Dask scheduler address, tcp://host:8786")
    g.add_argument("--workers", type=int, help="start a local Dask cluster of N workers")
    s.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    s.set_defaults(func=cmd_sweep, compiles=True)

    s = sub.add_parser("fmu", help="export the vehicle as an FMI 2.0 co-simulation FMU")
    s.add_argument("--vehicle", help="preset name or .toml file (default: neutral)")
    s.add_argument("--tire", default=None, help="tire name, .tir file or mf:NAME (default: the "
                   "vehicle's)")
    s.add_argument("--control", default=None, help="controller inside the FMU (esc, esc-tv, "
                   "amc, ..., or your own as FILE.py:NAME; switched by its controller_on "
                   "parameter)")
    s.add_argument("--speed-kph", type=float, default=72.0, help="initial speed (a parameter)")
    s.add_argument("--out", required=True, help="the .fmu file to write")
    s.add_argument("--force", action="store_true", help="overwrite --out")
    s.set_defaults(func=cmd_fmu, compiles=True)

    s = sub.add_parser("stability-map", help="phase-portrait stability test (section 4.5)")
    s.add_argument("--vehicle", help="preset name or .toml file (default: oversteer)")
    s.add_argument("--control", default=None, help="none, esc, amc, esc+amc, ...")
    s.add_argument("--tire", default="pacejka", help="pacejka (default: pure slip, the "
                   "thesis's section 4.5), combined, linear, a .tir file or mf:NAME")
    s.add_argument("--speed-kph", type=float, default=50.0)
    s.add_argument("--grid", default="41x41")
    s.add_argument("--time-limit", type=float, default=2.5, help="s")
    s.add_argument("--out", required=True)
    s.add_argument("--force", action="store_true")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=_cmd_stability, compiles=True)

    s = sub.add_parser("warmup", help="compile the simulation kernels ahead (once per "
                       "installation; otherwise the first run does it)")
    s.add_argument("--quiet", action="store_true", help="no progress lines")
    s.set_defaults(func=_cmd_warmup, compiles=True)
    return p


def _cold_notice() -> None:
    """One line on stderr when this run's first simulation will compile the kernels (said when
    it starts, after the inputs are checked, so a refused input still gets one line)."""
    from ._cache import COLD_START_S
    from ._cache import set_compile_notice

    set_compile_notice(lambda: print(
        f"fullcar: compiling the simulation kernels once for this installation (about "
        f"{COLD_START_S} s on 2 cores; `fullcar warmup` does it ahead)", file=sys.stderr))


def _cmd_warmup(args) -> int:
    from .commands import warmup

    warmup(quiet=args.quiet)
    return 0


REPEAT_S = 0.05
"""While an interrupt is not yet caught by :func:`main`, it is raised again every REPEAT_S s."""


def _on_sigint(signum, frame):
    signal.setitimer(signal.ITIMER_REAL, REPEAT_S, REPEAT_S)
    raise KeyboardInterrupt


def _on_repeat(signum, frame):
    raise KeyboardInterrupt


@contextlib.contextmanager
def repeated_interrupts():
    """SIGINT raises KeyboardInterrupt as usual, and again every :data:`REPEAT_S` s until the
    caller stops the timer (``signal.setitimer(signal.ITIMER_REAL, 0)``, as :func:`main` does
    when it catches it). Python swallows an exception raised inside a weakref callback or a
    ``__del__`` (it prints "Exception ignored in ..."), so an interrupt landing there would let
    the command run on to the end; inside this context such a swallowed KeyboardInterrupt is
    not printed either (other unraisable exceptions are). Left as they are when SIGINT is
    ignored (a background job) or outside the main thread."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield
        return
    hook = sys.unraisablehook

    def unraisable(u):
        if not (isinstance(u.exc_type, type) and issubclass(u.exc_type, KeyboardInterrupt)):
            hook(u)

    previous = (signal.signal(signal.SIGINT, _on_sigint),
                signal.signal(signal.SIGALRM, _on_repeat))
    sys.unraisablehook = unraisable
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGINT, previous[0])
        signal.signal(signal.SIGALRM, previous[1])
        sys.unraisablehook = hook


def main(argv=None) -> int:
    """Run the command line; exit codes: 0 done, 1 an experiment failed, 2 a refused input or
    file error (one line, no traceback), 3 a run stopped by an event, 130 interrupted (SIGINT,
    one line; outputs are written atomically, so nothing partial is left). A SIGINT ignored at
    start (a background job) stays ignored, as in Python (docs/reliability.md)."""
    with repeated_interrupts():
        return _main(argv)


def _main(argv) -> int:
    try:
        try:
            args = build_parser().parse_args(argv)
            if getattr(args, "compiles", False):
                _cold_notice()
            return args.func(args)
        except KeyboardInterrupt:
            signal.setitimer(signal.ITIMER_REAL, 0.0)  # (a repeat landing before this line
            raise                                      # is caught by the outer handler)
    except KeyboardInterrupt:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        print("fullcar: interrupted", file=sys.stderr)
        return 130
    except (FullcarError, ValueError, OSError) as e:
        print(f"fullcar: error: {e}", file=sys.stderr)
        return 2
    finally:
        if "fullcar._cache" in sys.modules:  # a notice not given stays with this command
            sys.modules["fullcar._cache"].set_compile_notice(None)


if __name__ == "__main__":
    sys.exit(main())
