"""The longer ``fullcar`` subcommands (``test``, ``sweep``, ``fmu``) and the helpers every
subcommand shares; :mod:`fullcar.cli` builds the parser."""

from __future__ import annotations

import sys
from pathlib import Path

from .errors import FullcarError
from .fileio import atomic_path


class CLIError(FullcarError):
    """A user error: printed without a traceback, exit code 2."""


def control_arg(spec):
    """``--control``: None for none, a user controller for ``FILE.py:NAME`` or
    ``module:NAME`` (:func:`fullcar.control.protocol.load_controller`), else the name."""
    if spec in (None, "none"):
        return None
    if ":" in spec:
        from .control.protocol import load_controller

        try:
            return load_controller(spec)
        except FullcarError as e:
            raise CLIError(str(e)) from None
    return spec


def prepare_out(out: str, force: bool) -> Path:
    if not out or not out.strip():
        raise CLIError("--out must name a folder")
    p = Path(out)
    if p.exists() and not p.is_dir():
        raise CLIError(f"--out '{p}' is a file, not a folder")
    if p.exists() and any(p.iterdir()) and not force:
        raise CLIError(f"output folder '{p}' is not empty; pass --force to overwrite its files")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise CLIError(f"cannot create the output folder '{p}': {e.strerror or e}") from None
    return p


def vehicle_arg(name: str | None, default: str):
    """The preset or file ``name`` (the ``default`` preset when the option is not given)."""
    from .params import vehicle

    if name is not None and not name.strip():
        raise CLIError("--vehicle must name a preset or a .toml file (got an empty string)")
    return vehicle(default if name is None else name)


def cmd_sweep(args) -> int:
    import numpy as np

    from .analysis.sweep import load_spec
    from .analysis.sweep import sweep

    kw = load_spec(args.spec)
    spec_params = set(kw["grid"]) if "grid" in kw else set(kw["samples"].columns)
    out = prepare_out(args.out, True)  # resumable: an existing folder is continued
    client, cluster = None, None
    if args.scheduler or args.workers:
        try:
            from distributed import Client
            from distributed import LocalCluster
        except ImportError:
            raise CLIError("--scheduler / --workers need dask.distributed: pip install "
                           "'fullcar[dask]'") from None
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
    try:
        frame = sweep(kw.pop("vehicle"), kw.pop("maneuver"), out=out / "chunks", client=client,
                      progress=False if args.quiet else None, **kw)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    fmt = kw.get("fmt", "parquet")
    path = out / f"results.{fmt}"
    with atomic_path(path) as tmp:
        if fmt == "parquet":
            frame.to_parquet(tmp, index=False)
        else:
            frame.to_csv(tmp, index=False, float_format="%.17g")
    from .plotting import sweep_histograms

    metric_cols = [c for c in frame.columns if c not in spec_params and c not in (
        "event", "event_time") and np.issubdtype(frame[c].dtype, np.number)]
    figs = sweep_histograms(frame, metric_cols, out)
    if not args.quiet:
        print(f"{len(frame)} runs ({frame.attrs['chunks_run']} chunks run now, the others "
              f"resumed); wrote {path} and {len(figs)} histograms")
    return 0


def cmd_fmu(args) -> int:
    from .fmu import export_fmu

    car = vehicle_arg(args.vehicle, "neutral")
    p = export_fmu(car, args.out, tire=args.tire, control=args.control,
                   speed_kph=args.speed_kph, overwrite=args.force)
    print(f"wrote {p} (FMI 2.0 co-simulation; the host needs Python with fullcar installed)")
    return 0


def cmd_test(args) -> int:
    """Exit code 0 pass, 1 fail (2: a refused input, from main)."""
    from .procedures import PROCEDURES

    if args.list or args.name is None:
        print("procedures: " + ", ".join(PROCEDURES) + "  (fullcar test NAME --out DIR)")
        return 0 if args.list else 2
    if args.name not in PROCEDURES:
        raise CLIError(f"unknown procedure '{args.name}'; valid: {', '.join(PROCEDURES)}")
    if args.out is None:
        raise CLIError("--out is required")
    from .report.procedure import write_procedure

    out = prepare_out(args.out, args.force)
    car = vehicle_arg(args.vehicle, "neutral")
    control = control_arg(args.control)
    if args.speed_kph is not None and args.name == "fmvss126":
        raise CLIError("--speed-kph: FMVSS 126 fixes its speed (80 km/h)")
    if args.speed_kph is not None and args.name.startswith("iso3888"):
        raise CLIError("--speed-kph: ISO 3888 finds the highest speed it passes")
    kw = {} if args.speed_kph is None else {"speed_kph": args.speed_kph}
    if args.method is not None:
        if args.name != "iso4138":
            raise CLIError("--method: only iso4138 has methods (constant-speed, "
                           "constant-radius)")
        kw["method"] = args.method
    if args.radius_m is not None:
        if args.name != "iso4138" or args.method != "constant-radius":
            raise CLIError("--radius-m: only iso4138 --method constant-radius has a radius")
        kw["radius"] = args.radius_m
    from .progress import activity

    with activity(args.name, enabled=False if args.quiet else None):  # counts simulated runs
        verdict = PROCEDURES[args.name](car, control=control, tire=args.tire, **kw)
    write_procedure(out, verdict, car.name)
    if not args.quiet:
        print(f"{args.name}: {'pass' if verdict.passed else 'fail'} ({verdict.headline}); "
              f"wrote {out / 'verdict.json'} and {out / 'index.html'}")
    if verdict.note:
        print(f"note: {verdict.note}", file=sys.stderr)
    return 0 if verdict.passed else 1


def warmup(*, quiet: bool = False) -> float:
    """Compile the simulation kernels ahead (``fullcar warmup``): one short run of each plant,
    of each tire family, with every controller and the deterministic preview, a stepped run
    (the FMU's engine) and a Python user controller; returns the seconds taken."""
    import time

    import numpy as np

    from . import maneuvers as M
    from .control.protocol import Controller
    from .params import vehicle
    from .sim.runner import simulate
    from .sim.stepper import Stepper

    class _Idle(Controller):
        reads = ("yaw_rate",)
        writes = ("torque_rl",)

        def step(self, t, signals):
            return {}

    t0 = time.perf_counter()
    car = vehicle("neutral")
    man = M.step_steer(speed_kph=60.0, steer_deg=1.0, t_start=0.1, duration=0.5)
    jobs = [({"tire": "combined", "control": "esc+amc"}, "14-DOF, ESC + AMC (preview)"),
            ({"tire": "pacejka", "control": "esc-smc"}, "pure-slip tire, the thesis's ESC"),
            ({"tire": "linear"}, "linear tire"),
            ({"tire": "mf:bnp1987_mf61"}, "Magic Formula tire"),
            ({"model": "7dof-h", "control": "esc"}, "7-DOF horizontal"),
            ({"model": "7dof-v", "control": "amc"}, "7-DOF vertical"),
            ({"tire": "combined", "control": _Idle()}, "a Python controller")]
    for kw, label in jobs:
        t = time.perf_counter()
        simulate(car, man, **kw)
        if not quiet:
            print(f"  {label}: {time.perf_counter() - t:.1f} s", flush=True)
    st = Stepper(car, tire="combined", control="esc")
    st.set_inputs(steer=np.radians(1.0))
    st.step(2)
    st.signals()
    took = time.perf_counter() - t0
    if not quiet:
        print(f"compiled in {took:.1f} s (cached for every later run of this installation)")
    return took
