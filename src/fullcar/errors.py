"""fullcar's errors and the one validation layer every public entry uses.

Every refusal is a :class:`FullcarError`; a bad input is an :class:`InputError` whose message
names where it came from (object, file, function), the field, the value and the allowed range.
The subclasses also derive from the built-in exception a caller would expect (``ValueError``,
``TypeError``, ``FileNotFoundError``, ``FileExistsError``), so existing ``except`` clauses keep
working. Bounds are data (:class:`Bound`), declared beside the function they guard with
:func:`validated`, so the docs, the checks and the error messages read one source.
"""

from __future__ import annotations

import functools
import inspect
import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np


class FullcarError(Exception):
    """Base of every error fullcar raises on purpose (a refused input or an unusable file)."""


class InputError(FullcarError, ValueError):
    """A value is missing, of the wrong kind, not finite, out of range or inconsistent with
    another; the message names the field, the value and the allowed range."""


class InputTypeError(InputError, TypeError):
    """An argument of the wrong type (a string where a number belongs, ...)."""


class UnknownNameError(InputError, KeyError):
    """A signal, field or entry looked up by a name that does not exist (also a KeyError)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class FileError(FullcarError, OSError):
    """A file that cannot be read, decoded or written; the message names the file."""


class MissingFileError(FileError, FileNotFoundError):
    """An input file that does not exist."""


class OutputExistsError(FileError, FileExistsError):
    """An output that exists and was not allowed to be overwritten."""


def _fmt(v: Any) -> str:
    if isinstance(v, numbers.Integral):
        return repr(int(v))
    return repr(float(v)) if isinstance(v, numbers.Real) else repr(v)


def is_number(value: Any) -> bool:
    """True for a real number (Python or NumPy, int or float), False for bool and the rest."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


@dataclass(frozen=True)
class Bound:
    """Allowed values of one numeric argument: ``lo`` .. ``hi`` in ``unit`` (closed unless
    ``lo_open`` / ``hi_open``), ``integer`` for counts, ``optional`` to allow None."""

    lo: float = -math.inf
    hi: float = math.inf
    unit: str = ""
    lo_open: bool = False
    hi_open: bool = False
    integer: bool = False
    optional: bool = False

    def text(self) -> str:
        """The range as text, e.g. ``(0, 3600] s``."""
        lb = "(" if self.lo_open or math.isinf(self.lo) else "["
        rb = ")" if self.hi_open or math.isinf(self.hi) else "]"
        return f"{lb}{self.lo:g}, {self.hi:g}{rb}{' ' + self.unit if self.unit else ''}"

    def check(self, name: str, value: Any, where: str = "",
              errors: tuple = (None, None)) -> Any:
        """``value`` as float (int for ``integer``) or None, or an :class:`InputError` naming
        ``where``, ``name``, the value and :meth:`text`; ``errors`` = (range error, type error)
        classes to raise instead of InputError / InputTypeError."""
        range_error = errors[0] or InputError
        type_error = errors[1] or InputTypeError
        pre = f"{where}: " if where else ""
        if value is None and self.optional:
            return None
        kind = "an integer" if self.integer else "a number"
        if not is_number(value) or (self.integer and math.isfinite(float(value))
                                    and not float(value).is_integer()):
            raise type_error(f"{pre}{name} must be {kind}"
                                 f"{' in ' + self.unit if self.unit else ''}, got "
                                 f"{type(value).__name__} {value!r}; allowed {self.text()}")
        try:
            v = float(value)
        except OverflowError:
            v = math.inf if value > 0 else -math.inf
        bad = not math.isfinite(v)
        bad = bad or (v <= self.lo if self.lo_open else v < self.lo)
        bad = bad or (v >= self.hi if self.hi_open else v > self.hi)
        if bad:
            raise range_error(f"{pre}{name} = {_fmt(value) if math.isfinite(v) else v} "
                             f"{self.unit + ' ' if self.unit else ''}is out of range; "
                             f"allowed {self.text()}")
        return int(v) if self.integer else v


def choice(name: str, value: Any, valid, where: str = "") -> Any:
    """``value`` if it is one of ``valid``, else an :class:`InputError` listing them."""
    pre = f"{where}: " if where else ""
    try:
        ok = value in valid
    except TypeError:
        ok = False
    if not ok:
        raise InputError(f"{pre}unknown {name} {value!r}; valid: {', '.join(map(str, valid))}")
    return value


def text_arg(name: str, value: Any, where: str = "", *, empty: bool = False) -> str:
    """``value`` if it is a string (non-empty unless ``empty``), else an :class:`InputError`."""
    pre = f"{where}: " if where else ""
    if not isinstance(value, str):
        raise InputTypeError(f"{pre}{name} must be a string, got {type(value).__name__} "
                             f"{value!r}")
    if not empty and not value.strip():
        raise InputError(f"{pre}{name} must not be empty")
    return value


def validated(errors: tuple = (None, None), **bounds: Bound):
    """Decorator: check the named arguments of a function against their :class:`Bound` before
    the body runs (errors name the function; ``errors`` as in :meth:`Bound.check`), and pass
    them on as float / int."""

    def wrap(fn):
        sig = inspect.signature(fn)
        unknown = set(bounds) - set(sig.parameters)
        if unknown:  # pragma: no cover - a programming error caught at import
            raise TypeError(f"{fn.__name__}: bounds for unknown arguments {sorted(unknown)}")

        @functools.wraps(fn)
        def inner(*args, **kwargs):
            try:
                ba = sig.bind(*args, **kwargs)
            except TypeError as e:
                raise (errors[1] or InputTypeError)(f"{fn.__name__}(): {e}") from None
            ba.apply_defaults()
            for name, b in bounds.items():
                ba.arguments[name] = b.check(name, ba.arguments[name], f"{fn.__name__}()",
                                             errors)
            return fn(*ba.args, **ba.kwargs)

        inner.bounds = dict(bounds)
        return inner

    return wrap
