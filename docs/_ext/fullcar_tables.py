"""Sphinx directives that generate fullcar's reference tables from the package's own metadata,
so that the site cannot disagree with the code:

- ``fullcar-vehicle-fields``: every numeric field of :class:`fullcar.Vehicle` (name, thesis
  symbol, unit, allowed range, default, description), from the field metadata
  (``Vehicle.parameters()``);
- ``fullcar-fields CLASS``: the same table for any dataclass declared with
  :func:`fullcar.params.param` (``fullcar.control.ESCGains``, ``fullcar.control.AMCWeights``,
  ...);
- ``fullcar-signals``: every logged signal (name, unit, description) in the order of the
  kernels' signal row (``fullcar.layouts.signals.SIGNALS``), with the models that provide it;
- ``fullcar-commands``: what a user controller may write (``fullcar.control.WRITABLE``).
"""

from __future__ import annotations

from docutils import nodes
from docutils.parsers.rst import Directive


def _table(headers: list[str], rows: list[list[str]], widths: list[int]) -> nodes.table:
    """A docutils table node with a header row; cells are literal text (no markup parsing, so a
    description with ``*`` or backquotes renders as written)."""
    table = nodes.table()
    group = nodes.tgroup(cols=len(headers))
    table += group
    for w in widths:
        group += nodes.colspec(colwidth=w)

    def row(cells, code_first):
        r = nodes.row()
        for i, c in enumerate(cells):
            entry = nodes.entry()
            para = nodes.paragraph()
            para += nodes.literal(text=c) if (code_first and i == 0) else nodes.Text(c)
            entry += para
            r += entry
        return r

    head = nodes.thead()
    head += row(headers, False)
    group += head
    body = nodes.tbody()
    for cells in rows:
        body += row(cells, True)
    group += body
    return table


def _default(row: dict) -> str:
    if row["default"] is not None:
        return f"{row['default']:g}" if isinstance(row["default"], float) else str(row["default"])
    return "required" if row["required"] else "derived"


def _fields(cls) -> nodes.table:
    from fullcar.params import describe

    rows = [[r["name"], r["symbol"], r["unit"], r["range"], _default(r), r["doc"]]
            for r in describe(cls)]
    if not rows:
        raise ValueError(f"{cls.__qualname__} declares no parameter fields")
    return _table(["field", "symbol", "unit", "range", "default", "description"], rows,
                  [18, 8, 8, 10, 8, 48])


class VehicleFields(Directive):
    """The table of :class:`fullcar.Vehicle`'s parameter fields."""

    has_content = False

    def run(self):
        from fullcar import Vehicle

        return [_fields(Vehicle)]


class Fields(Directive):
    """The table of one parameter dataclass's fields: ``.. fullcar-fields:: module.Class``."""

    required_arguments = 1
    has_content = False

    def run(self):
        import importlib

        module, _, name = self.arguments[0].rpartition(".")
        return [_fields(getattr(importlib.import_module(module), name))]


class Signals(Directive):
    """The table of the logged signals and the models that provide each."""

    has_content = False

    def run(self):
        from fullcar.layouts.signals import MODEL_SIGNALS
        from fullcar.layouts.signals import SIGNALS

        def models(name):
            return ", ".join(m for m, names in MODEL_SIGNALS.items() if name in names)

        rows = [[n, unit, models(n), doc] for n, unit, doc in SIGNALS]
        return [_table(["signal", "unit", "models", "description"], rows, [16, 8, 16, 60])]


class Commands(Directive):
    """The table of the commands a controller may write."""

    has_content = False

    def run(self):
        from fullcar.control import WRITABLE

        rows = [[n, unit, doc] for n, (_, unit, doc) in WRITABLE.items()]
        return [_table(["command", "unit", "description"], rows, [16, 8, 76])]


def setup(app):
    app.add_directive("fullcar-vehicle-fields", VehicleFields)
    app.add_directive("fullcar-fields", Fields)
    app.add_directive("fullcar-signals", Signals)
    app.add_directive("fullcar-commands", Commands)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
