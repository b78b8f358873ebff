"""Layout of the Pacejka '89 coefficient vector: the keys of the data file's ``[longitudinal]``
and ``[lateral]`` tables (``tires/data/pacejka89.toml``), in the form of thesis eqs. (35)-(42)
(Fz in kN, slip in percent, slip angle and camber in degrees)."""

from __future__ import annotations

from .core import Layout
from .core import scalar

COEFFS_X = Layout("Pacejka '89 longitudinal coefficients", "PX_", "COEFFS_X", [
    scalar("c", "-", "shape factor C", label="C"),
    *[scalar(f"a{j}", "-", f"coefficient a{j} (Fz in kN, slip in percent)") for j in range(1, 9)],
])
COEFFS_X.export(globals())
COEFFS_Y = Layout("Pacejka '89 lateral coefficients", "PY_", "COEFFS", [
    scalar("c", "-", "shape factor C", label="C"),
    *[scalar(f"a{j}", "-", f"coefficient a{j} (Fz in kN, slip angle and camber in degrees)")
      for j in range(1, 13)],
], start=COEFFS_X.end)
COEFFS_Y.export(globals())
