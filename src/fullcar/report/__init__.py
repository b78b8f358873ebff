"""``fullcar reproduce``: every experiment of thesis section 4 into one folder with an HTML page,
figures, CSVs and metrics.json."""

from __future__ import annotations

import json
import time
import traceback
from pathlib import Path

from ..errors import InputError
from ..fileio import write_text
from .experiments import EXPERIMENTS
from .experiments import Outcome
from .html import write_index


def _merge(dst: dict, src: dict) -> None:
    for k, v in src.items():
        if isinstance(v, dict) and isinstance(dst.get(k), dict):
            _merge(dst[k], v)
        else:
            dst[k] = v


def reproduce(out, *, only=None, quick: bool = False, grid=(41, 41), log=print) -> dict:
    """Run the experiments (all, or the names in ``only``) into ``out``; write ``index.html``
    and ``metrics.json`` last (an earlier report's are removed first, so an interrupted run
    leaves no page that looks complete). An experiment that fails is reported in the page and
    the returned summary (``failed``), and the others still run."""
    names = list(EXPERIMENTS) if not only else list(only)
    unknown = [n for n in names if n not in EXPERIMENTS]
    if unknown:
        raise InputError(f"unknown experiment(s) {unknown}; valid: {', '.join(EXPERIMENTS)}")
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    for stale in ("index.html", "metrics.json"):  # written last: absent until the run completes
        (outdir / stale).unlink(missing_ok=True)
    outcomes: list[Outcome] = []
    metrics: dict = {}
    t_all = time.perf_counter()
    for i, name in enumerate(names, 1):
        t0 = time.perf_counter()
        log(f"[{i}/{len(names)}] {name} ...")
        try:
            if name == "stability":
                def prog(label, done, total):
                    log(f"      stability map {label}: {done}/{total} runs")

                o = EXPERIMENTS[name](outdir, quick, grid=grid, progress=prog)
            else:
                o = EXPERIMENTS[name](outdir, quick)
        except Exception as e:  # report it and go on with the others
            o = Outcome(name, name, "", verdict="failed", error=f"{type(e).__name__}: {e}")
            o.reason = traceback.format_exc(limit=3)
        o.metrics.setdefault("_wall_s", {})
        _merge(metrics, {k: v for k, v in o.metrics.items() if k != "_wall_s"})
        outcomes.append(o)
        log(f"      {o.verdict} ({time.perf_counter() - t0:.1f} s)")
    write_text(outdir / "metrics.json", json.dumps(metrics, indent=2, sort_keys=True))
    wall = time.perf_counter() - t_all
    write_index(outdir / "index.html", outcomes, wall_s=wall, quick=quick)
    failed = [o.name for o in outcomes if o.verdict == "failed"]
    return {"outcomes": outcomes, "metrics": metrics, "failed": failed, "wall_s": wall}


__all__ = ["EXPERIMENTS", "reproduce"]
