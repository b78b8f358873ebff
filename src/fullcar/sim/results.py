"""Simulation results: named signals with units, events, metadata and export."""

from __future__ import annotations

import json
from dataclasses import dataclass
from dataclasses import field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..errors import UnknownNameError
from ..fileio import atomic_path
from ..fileio import output_path
from ..layouts import run as LR
from ..layouts import signals as S
from ..layouts.core import CORNERS


@dataclass(frozen=True)
class Event:
    """Something that stopped a run: ``kind`` (nan, roll_limit, pitch_limit, wheel_liftoff,
    negative_load, wheel_overspeed, suspension_travel; :class:`fullcar.Limits` sets the
    limits), ``time`` (s) and ``values`` (what was exceeded, SI: ``angle`` in rad for the roll
    and pitch limits, ``state`` or ``corner`` by name)."""

    time: float
    kind: str
    values: dict = field(default_factory=dict)

    @classmethod
    def from_record(cls, rec: np.ndarray, state_names) -> list[Event]:
        """The event that stopped a run (``[]`` if none) from its record vector (``E_*``)
        and the plant's state names."""
        kind = int(rec[LR.E_KIND])
        if kind == LR.EV_NONE:
            return []
        value = rec[LR.E_VALUE]
        if kind == LR.EV_NAN:
            vals = {"state": state_names[int(value)]}
        elif kind in (LR.EV_ROLL, LR.EV_PITCH):
            vals = {"angle": float(value)}
        else:
            vals = {"corner": CORNERS[int(value)]}
        return [cls(float(rec[LR.E_TIME]), LR.EVENT_KINDS[kind], vals)]

    def __str__(self) -> str:
        vals = ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                         for k, v in self.values.items())
        return f"t = {self.time:.3f} s: {self.kind} ({vals})"


class SimResult:
    """Time histories of one run.

    ``res["yaw_rate"]`` returns a signal (SI units, see ``res.units``); ``res.time`` the sample
    times (s); ``res.signals`` the dict of all signals; ``res.states`` the raw state history
    (n, nx) with ``res.state_names``; ``res.events`` a list of :class:`Event`; ``res.meta`` the
    vehicle, maneuver, model, tire, control and version.
    """

    def __init__(self, signals: dict[str, np.ndarray], states: np.ndarray,
                 state_names: list[str], events: list[Event], meta: dict,
                 metrics: dict | None = None):
        self.signals = signals
        self.metrics = metrics or {}
        self.states = states
        self.state_names = list(state_names)
        self.events = events
        self.meta = meta

    @property
    def time(self) -> np.ndarray:
        """Sample times, s, shape (n,)."""
        return self.signals["time"]

    @property
    def units(self) -> dict[str, str]:
        """Unit of every signal, from the signal table ("" for a signal added to
        :attr:`signals` after the run, which the table does not know)."""
        return {n: S.UNITS.get(n, "") for n in self.signals}

    @property
    def ok(self) -> bool:
        """True when no event stopped the run."""
        return not self.events

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            raise UnknownNameError(f"no signal {name!r}; available: "
                                   f"{', '.join(self.signals)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.signals

    def __repr__(self) -> str:
        m = self.meta
        ev = f", events={[str(e) for e in self.events]}" if self.events else ""
        t_end = self.time[-1] if self.time.size else self.metrics.get("final_time", float("nan"))
        return (f"SimResult(model={m.get('model')}, tire={m.get('tire')}, control="
                f"{m.get('control')}, n={self.time.size}, t_end={t_end:.3f} s{ev})")

    def corners(self, name: str) -> np.ndarray:
        """A per-corner signal as an (n, 4) array in fl, fr, rl, rr order."""
        return np.column_stack([self[f"{name}_{c}"] for c in CORNERS])

    def to_pandas(self):
        """Signals as a pandas DataFrame indexed by time (requires pandas)."""
        import pandas as pd

        return pd.DataFrame(self.signals).set_index("time")

    def _need_history(self, what: str) -> None:
        if self.time.size == 0:
            raise InputError(f"{what}: this run kept no time history (log='metrics'); run with "
                             "log='full' or log=n, or read res.metrics")

    def to_csv(self, path, *, overwrite: bool = False) -> Path:
        """Write all signals as CSV with a ``name [unit]`` header, atomically (an interrupted
        write leaves no file)."""
        self._need_history("to_csv()")
        p = output_path(path, overwrite)
        names = list(self.signals)
        data = np.column_stack([self.signals[n] for n in names])
        header = ",".join(f"{n} [{S.UNITS[n]}]" for n in names)
        with atomic_path(p) as tmp:
            np.savetxt(tmp, data, delimiter=",", header=header, comments="", fmt="%.10g")
        return p

    def to_mat(self, path, *, overwrite: bool = False) -> Path:
        """Write all signals, units and metadata as a MATLAB .mat file, atomically."""
        from scipy.io import savemat

        self._need_history("to_mat()")
        p = output_path(path, overwrite)
        with atomic_path(p) as tmp, open(tmp, "wb") as fh:
            savemat(fh, {"signals": self.signals, "units": self.units,
                         "meta": json.dumps(self.meta, default=str)})
        return p

    def plot(self, names=None, *, ax=None):
        """Plot signals over time (a name or a list of names; see
        :func:`fullcar.plotting.plot_signals`)."""
        self._need_history("plot()")
        if _PLOTTER is None:  # pragma: no cover - set when the fullcar package is imported
            raise RuntimeError("no plotter installed; use fullcar.plotting.plot_signals")
        if isinstance(names, str):
            names = [names]
        if names is not None:
            for n in names:
                self[n]
        return _PLOTTER(self, names, ax=ax)

    def summary(self) -> dict:
        """Small JSON-able summary: final speed, peaks, events (from the per-run metrics when
        the run kept no time history, ``log='metrics'``)."""
        out = {"events": [str(e) for e in self.events]}
        if self.time.size == 0:
            m = self.metrics
            out["t_end_s"] = m.get("final_time", float("nan"))
            for n, key in (("speed", None), ("yaw_rate", "final_yaw_rate"), ("beta", None),
                           ("ay", None), ("roll", None), ("pitch", None)):
                if key in m:
                    out[f"{n}_final"] = m[key]
                if f"max_abs_{n}" in m:
                    out[f"{n}_peak_abs"] = m[f"max_abs_{n}"]
            if "final_u" in m:
                out["speed_final"] = float(np.hypot(m["final_u"], m["final_v"]))
            if "max_speed" in m:
                out["speed_peak_abs"] = m["max_speed"]
            return out
        out["t_end_s"] = float(self.time[-1])
        for n in ("speed", "yaw_rate", "beta", "ay", "roll", "pitch"):
            if n in self.signals:
                a = self.signals[n]
                out[f"{n}_final"] = float(a[-1])
                out[f"{n}_peak_abs"] = float(np.nanmax(np.abs(a)))
        return out


_PLOTTER = None
"""The function :meth:`SimResult.plot` calls. Plotting sits above this layer, so the package
root installs it (:func:`set_plotter`) instead of this module importing it."""


def set_plotter(fn) -> None:
    """Install ``fn(result, names, ax=None, label=None) -> figure`` as the plotter of
    :meth:`SimResult.plot` and :meth:`BatchResult.plot`."""
    global _PLOTTER
    _PLOTTER = fn


class BatchResult(list):
    """A list of :class:`SimResult`, one per run of a batch, in input order, with the batch's
    signals stacked (:meth:`stack`), a long-format table (:meth:`to_pandas`) and a plot of one
    signal over every run (:meth:`plot`)."""

    def ok(self) -> np.ndarray:
        """Boolean array: which runs finished without an event."""
        return np.array([r.ok for r in self])

    @property
    def time(self) -> np.ndarray:
        """Sample times of the batch (the longest run's), s, shape (n,)."""
        return max((r.time for r in self), key=len, default=np.empty(0))

    def stack(self, name: str) -> np.ndarray:
        """Signal ``name`` of every run, shape (runs, n) over :attr:`time` (unit in
        ``self[0].units``); NaN after a run's last sample (a run stopped by an event)."""
        for r in self:
            r._need_history("stack()")
        out = np.full((len(self), self.time.size), np.nan)
        for i, r in enumerate(self):
            y = r[name]
            out[i, : y.size] = y
        return out

    def to_pandas(self, *, metrics: bool = False):
        """Long format (requires pandas): one row per run and sample, indexed by (run, time),
        a column per signal; ``metrics=True``: one row per run with its metrics, ``ok`` and the
        stopping event (also for ``log='metrics'`` batches)."""
        import pandas as pd

        if metrics:
            return pd.DataFrame([{**r.metrics, "ok": r.ok,
                                  "event": str(r.events[0]) if r.events else ""} for r in self],
                                index=pd.RangeIndex(len(self), name="run"))
        for r in self:
            r._need_history("to_pandas()")
        return pd.concat([r.to_pandas() for r in self], keys=range(len(self)),
                         names=["run", "time"])

    def plot(self, name: str, *, ax=None):
        """Signal ``name`` of every run on one axis (labelled by run index); returns the
        figure."""
        if _PLOTTER is None:  # pragma: no cover - set when the fullcar package is imported
            raise RuntimeError("no plotter installed; use fullcar.plotting.plot_signals")
        fig = None
        for i, r in enumerate(self):
            r._need_history("plot()")
            r[name]
            fig = _PLOTTER(r, [name], ax=ax, label=f"run {i}")
            ax = fig.axes[0] if ax is None else ax
        return fig
