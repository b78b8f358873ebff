"""Maneuvers from data: arrays (:func:`from_table`) and CSV files (:func:`from_csv`), every bad
value refused with a :class:`~fullcar.maneuvers.core.ManeuverError` naming it."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from ..errors import Bound
from ..errors import text_arg
from ..errors import validated
from ..fileio import read_text
from ..layouts.core import CORNERS
from ..layouts.plant import IN_MU
from ..layouts.plant import IN_ROAD
from ..layouts.plant import IN_STEER
from ..layouts.plant import IN_TORQUE
from ..layouts.plant import N_CORNERS
from .core import ERR
from .core import MAX_DURATION
from .core import SPEED_KPH
from .core import Maneuver
from .core import ManeuverError
from .core import check_time
from .core import checked_speed
from .core import empty_table
from .core import float_array


@validated(ERR, speed_kph=SPEED_KPH, duration=Bound(0, MAX_DURATION, "s", lo_open=True,
                                               optional=True))
def from_table(time_s, steer_deg=None, *, torque_nm=None, road_m=None, mu=None,
               speed_kph: float = 60.0, duration: float | None = None,
               name: str = "table") -> Maneuver:
    """Maneuver from arrays: ``time_s`` (n,) increasing, s (a time given twice, inside, is a
    step); ``steer_deg`` (n,) road-wheel steer, deg; ``torque_nm`` (drive +, brake -),
    ``road_m`` (road height) and ``mu`` (friction multiplier) of shape (n, 4) in fl, fr, rl,
    rr order; initial ``speed_kph`` (km/h); ``duration`` (s, default the last time);
    ``name``."""
    text_arg("name", name, "from_table()")
    t = float_array("time_s", time_s)
    if t.ndim != 1 or t.size < 2:
        raise ManeuverError("time_s must be a 1-D array with at least 2 samples")
    check_time("time_s", t)
    tab = empty_table(t)

    def put(label, arr, col, width, scale=1.0):
        a = float_array(label, arr)
        shape = (t.size,) if width == 1 else (t.size, N_CORNERS)
        if a.shape != shape:
            raise ManeuverError(f"{label} must have shape {shape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ManeuverError(f"{label} contains NaN or infinite values")
        if width == 1:
            tab[:, col] = a * scale
        else:
            tab[:, col : col + N_CORNERS] = a * scale

    if steer_deg is not None:
        put("steer_deg", steer_deg, IN_STEER, 1, math.pi / 180)
    if torque_nm is not None:
        put("torque_nm", torque_nm, IN_TORQUE, N_CORNERS)
    if road_m is not None:
        put("road_m", road_m, IN_ROAD, N_CORNERS)
    if mu is not None:
        put("mu", mu, IN_MU, N_CORNERS)
    dur = float(t[-1]) if duration is None else duration
    return Maneuver(name, dur, checked_speed(speed_kph), t, tab,
                    description=f"table maneuver '{name}'")


CSV_COLUMNS = (["time_s", "steer_deg"] + [f"torque_{c}_nm" for c in CORNERS]
               + [f"road_{c}_m" for c in CORNERS] + [f"mu_{c}" for c in CORNERS])


def from_csv(path, *, speed_kph: float = 60.0, duration: float | None = None) -> Maneuver:
    """Maneuver from the CSV file at ``path`` with a header. Required column ``time_s``;
    optional ``steer_deg``, ``torque_<corner>_nm``, ``road_<corner>_m``, ``mu_<corner>``.
    Initial ``speed_kph`` (km/h); ``duration`` (s, default the last time)."""
    p = Path(path)
    with io.StringIO(read_text(p, "maneuver file"), newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ManeuverError(f"{p}: empty file") from None
        unknown = [h for h in header if h not in CSV_COLUMNS]
        if unknown:
            raise ManeuverError(f"{p}: unknown columns {unknown}; valid: {', '.join(CSV_COLUMNS)}")
        if "time_s" not in header:
            raise ManeuverError(f"{p}: missing column 'time_s'")
        rows = []
        for ln, r in enumerate(reader, start=2):
            if not r:
                continue
            try:
                rows.append([float(v) for v in r])
            except ValueError:
                raise ManeuverError(f"{p}: line {ln}: non-numeric value in {r}") from None
            if len(r) != len(header):
                raise ManeuverError(f"{p}: line {ln}: {len(r)} values for {len(header)} columns")
    data = np.array(rows, dtype=float)
    if data.ndim != 2 or data.shape[0] < 2:
        raise ManeuverError(f"{p}: needs at least 2 data rows")
    col = {h: data[:, i] for i, h in enumerate(header)}
    for h, a in col.items():
        if not np.all(np.isfinite(a)):
            raise ManeuverError(f"{p}: column '{h}' contains NaN or infinite values")

    def block(prefix, suffix, default):
        names = [f"{prefix}_{c}{suffix}" for c in CORNERS]
        if not any(n in col for n in names):
            return None
        return np.column_stack([col.get(n, np.full(data.shape[0], default)) for n in names])

    try:
        return from_table(col["time_s"], col.get("steer_deg"), torque_nm=block("torque", "_nm", 0),
                          road_m=block("road", "_m", 0), mu=block("mu", "", 1),
                          speed_kph=speed_kph, duration=duration, name=p.stem)
    except ManeuverError as e:
        raise ManeuverError(f"{p}: {e}") from None
