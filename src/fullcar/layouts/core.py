"""One declaration per packed vector: :class:`Field` rows in a :class:`Layout`.

Every float64 vector handed to a compiled kernel (a model's state, the maneuver table, the stage
inputs, the packed vehicle, controller parameters, outputs and memory, run settings, the per-run
record, the logged signals) is declared once as a table of fields: name, width, unit, doc. From
that table come

* the index constants the kernels use: ``PREFIX + NAME`` in upper case is the offset of a field
  (``x[XT + FL]``: the front-left tire compression) and ``N_<size_name>`` the vector's length,
  written into the declaring module's namespace by :meth:`Layout.export`, so numba sees plain
  module-level integers;
* the public element names (``label`` of the field; a per-corner field expands to
  ``label_fl .. label_rr``, any other block to ``label[0] ..``), their units and descriptions.

A kernel never indexes one of these vectors with a bare number (a test scans the sources).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CORNERS = ("fl", "fr", "rl", "rr")
"""Corner names in array order (thesis wheels 2, 1, 3, 4)."""


@dataclass(frozen=True)
class Field:
    """One entry of a layout: ``name`` (constant stem), ``width`` (elements), ``unit``, ``doc``,
    ``label`` (public name stem, default ``name``) and ``per_corner`` (a width-4 block in
    fl, fr, rl, rr order)."""

    name: str
    width: int
    unit: str
    doc: str
    label: str = ""
    per_corner: bool = False

    @property
    def public(self) -> str:
        return self.label or self.name

    def element_names(self) -> list[str]:
        if self.per_corner:
            return [f"{self.public}_{c}" for c in CORNERS]
        if self.width == 1:
            return [self.public]
        return [f"{self.public}[{j}]" for j in range(self.width)]


def scalar(name: str, unit: str, doc: str, label: str = "") -> Field:
    """A one-element field."""
    return Field(name, 1, unit, doc, label)


def corner(name: str, unit: str, doc: str, label: str = "") -> Field:
    """A four-element field, one per corner in fl, fr, rl, rr order."""
    return Field(name, len(CORNERS), unit, doc, label, per_corner=True)


def block(name: str, width: int, unit: str, doc: str, label: str = "") -> Field:
    """A field of ``width`` elements (a flattened matrix: its shape belongs in ``doc``)."""
    return Field(name, width, unit, doc, label)


class Layout:
    """An ordered table of fields packed into one float64 vector.

    ``prefix`` starts every index constant, ``size_name`` names the length constant
    (``N_<size_name>``), ``start`` offsets the first field (a layout that continues another in
    the same vector, e.g. the AMC's parameters after the ESC's).
    """

    def __init__(self, title: str, prefix: str, size_name: str, fields: list[Field], *,
                 start: int = 0):
        self.title = title
        self.prefix = prefix
        self.size_name = size_name
        self.fields = tuple(fields)
        self.start = start
        self.offsets: dict[str, int] = {}
        o = start
        for f in self.fields:
            if f.name in self.offsets:
                raise ValueError(f"layout '{title}': field '{f.name}' declared twice")
            self.offsets[f.name] = o
            o += f.width
        self.end = o

    @property
    def size(self) -> int:
        """Elements of this layout (``end - start``)."""
        return self.end - self.start

    def offset(self, name: str) -> int:
        return self.offsets[name]

    def slice(self, name: str) -> slice:
        """Slice of field ``name`` in the packed vector."""
        o = self.offsets[name]
        return slice(o, o + self.field(name).width)

    def field(self, name: str) -> Field:
        return next(f for f in self.fields if f.name == name)

    @property
    def names(self) -> tuple[str, ...]:
        """Public element names in vector order."""
        return tuple(n for f in self.fields for n in f.element_names())

    @property
    def units(self) -> dict[str, str]:
        """Unit of every public element."""
        return {n: f.unit for f in self.fields for n in f.element_names()}

    @property
    def docs(self) -> dict[str, str]:
        """Description of every public element (per-corner ones name their corner)."""
        out = {}
        for f in self.fields:
            for j, n in enumerate(f.element_names()):
                out[n] = f"{f.doc} ({CORNERS[j]})" if f.per_corner else f.doc
        return out

    def constants(self) -> dict[str, int]:
        """``{PREFIX + NAME: offset}`` for every field and ``{N_<size_name>: end}``."""
        out = {f"{self.prefix}{f.name.upper()}": o
               for f, o in zip(self.fields, self.offsets.values(), strict=True)}
        out[f"N_{self.size_name}"] = self.end
        return out

    def constant_docs(self) -> dict[str, str]:
        """What each of :meth:`constants` indexes, in words (for the generated ``.pyi`` stubs
        and the docs): the field's description, unit and width."""
        out = {}
        for f in self.fields:
            width = f" x {f.width}" if f.width > 1 else ""
            unit = f" [{f.unit}]" if f.unit else ""
            out[f"{self.prefix}{f.name.upper()}"] = f"{self.title}: {f.doc}{unit}{width}"
        out[f"N_{self.size_name}"] = f"{self.title}: end of the layout (its length from 0)"
        return out

    def export(self, namespace: dict) -> None:
        """Write :meth:`constants` into ``namespace`` (a module's ``globals()``), refusing to
        replace a name that is already there with another value."""
        for k, v in self.constants().items():
            if k in namespace and namespace[k] != v:
                raise ValueError(f"layout '{self.title}': constant {k} already defined")
            namespace[k] = v

    def pack(self, values: dict) -> np.ndarray:
        """The layout's elements as a float64 vector of length :attr:`size` (offsets relative
        to :attr:`start`) from ``values`` = {field name: scalar or array of the field's width};
        every field must be given, and only fields."""
        missing = [f.name for f in self.fields if f.name not in values]
        unknown = [k for k in values if k not in self.offsets]
        if missing or unknown:
            raise ValueError(f"layout '{self.title}': missing fields {missing}, unknown {unknown}")
        out = np.zeros(self.size)
        for f in self.fields:
            o = self.offsets[f.name] - self.start
            out[o : o + f.width] = values[f.name]
        return out

    def table(self) -> list[tuple[str, int, int, str, str]]:
        """Rows (name, offset, width, unit, doc) for documentation."""
        return [(f.public, self.offsets[f.name], f.width, f.unit, f.doc) for f in self.fields]

    def __repr__(self) -> str:
        return f"Layout({self.title!r}, {self.size} elements)"
