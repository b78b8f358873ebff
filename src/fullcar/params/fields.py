"""Parameter fields that carry their own documentation, unit and bounds.

Each numeric parameter of a fullcar dataclass is declared with :func:`param`. The metadata lives on
the dataclass field itself (``dataclasses.fields(cls)[i].metadata``), so validation, TOML I/O,
the CLI listing and the docs all read one source.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from ..errors import InputError
from ..errors import InputTypeError
from ..errors import is_number


class ParameterError(InputError):
    """A parameter value is missing, of the wrong type, not finite or out of its allowed range.

    The message names the source (file or object), the field, the value and the allowed range.
    """


class ParameterTypeError(ParameterError, InputTypeError):
    """A parameter of the wrong type (a string or a table where a number belongs)."""


def param(
    default: float | None = None,
    *,
    unit: str,
    doc: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    lo_open: bool = False,
    hi_open: bool = False,
    symbol: str = "",
    optional: bool = False,
) -> Any:
    """Declare a float parameter with unit, description, bounds and thesis symbol.

    ``lo_open``/``hi_open`` make the bound strict (``lo < x`` instead of ``lo <= x``).
    A field with ``default=None`` is required, unless ``optional``: then None means "derived
    from other fields" (the field's doc says how) and is neither validated nor written to files.
    """
    meta = {
        "unit": unit,
        "doc": doc,
        "lo": lo,
        "hi": hi,
        "lo_open": lo_open,
        "hi_open": hi_open,
        "symbol": symbol,
        "optional": optional,
    }
    if optional:
        return dataclasses.field(default=None, metadata=meta)
    if default is None:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=float(default), metadata=meta)


def range_text(meta: dict) -> str:
    """Human-readable allowed range, e.g. ``(0, inf)`` or ``[0, 1]``."""
    lb = "(" if meta["lo_open"] or math.isinf(meta["lo"]) else "["
    rb = ")" if meta["hi_open"] or math.isinf(meta["hi"]) else "]"
    return f"{lb}{meta['lo']:g}, {meta['hi']:g}{rb}"


def check_value(source: str, name: str, value: Any, meta: dict) -> float:
    """Return ``value`` as float or raise :class:`ParameterError` naming source, field and range."""
    if not is_number(value):
        raise ParameterTypeError(
            f"{source}: field '{name}' must be a number ({meta['unit']}), "
            f"got {type(value).__name__} {value!r}; allowed {range_text(meta)} {meta['unit']}"
        )
    try:
        v = float(value)
    except OverflowError:  # an integer beyond the float range (a TOML literal of 400 digits)
        v = math.inf if value > 0 else -math.inf
    if not math.isfinite(v):
        raise ParameterError(
            f"{source}: field '{name}' = {v!r} is not finite; allowed range {range_text(meta)} "
            f"{meta['unit']}"
        )
    lo, hi = meta["lo"], meta["hi"]
    bad_lo = v <= lo if meta["lo_open"] else v < lo
    bad_hi = v >= hi if meta["hi_open"] else v > hi
    if bad_lo or bad_hi:
        raise ParameterError(
            f"{source}: field '{name}' = {v:g} {meta['unit']} is out of range; allowed "
            f"{range_text(meta)} {meta['unit']} ({meta['doc']})"
        )
    return v


def validate_dataclass(obj: Any, source: str | None = None) -> None:
    """Check every :func:`param` field of a frozen dataclass instance; coerce ints to float."""
    src = source or type(obj).__name__
    for f in dataclasses.fields(obj):
        if "unit" not in f.metadata:
            continue
        if f.metadata.get("optional") and getattr(obj, f.name) is None:
            continue
        v = check_value(src, f.name, getattr(obj, f.name), f.metadata)
        object.__setattr__(obj, f.name, v)


def describe(cls: Any) -> list[dict]:
    """Rows ``{name, symbol, unit, doc, range, default, required}`` for every parameter field of
    ``cls`` (``default`` None: required, or, when ``required`` is False, derived from other
    fields as ``doc`` says)."""
    rows = []
    for f in dataclasses.fields(cls):
        if "unit" not in f.metadata:
            continue
        m = f.metadata
        default = None if f.default is dataclasses.MISSING else f.default
        rows.append(
            {
                "name": f.name,
                "symbol": m["symbol"],
                "unit": m["unit"],
                "doc": m["doc"],
                "range": range_text(m),
                "default": default,
                "required": f.default is dataclasses.MISSING,
            }
        )
    return rows
