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


def _keys(prefix: str, n: int, skip=()) -> list[str]:
    return [f"{prefix}{j}" for j in range(1, n + 1) if j not in skip]


MF_SECTIONS = {
    "MODEL": ["FITTYP"],
    "DIMENSION": ["UNLOADED_RADIUS"],
    "OPERATING_CONDITIONS": ["INFLPRES", "NOMPRES"],
    "VERTICAL": ["FNOMIN"],
    "MODEL_SPEED": ["LONGVL"],
    "SCALING_COEFFICIENTS": [
        "LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LGAX", "LCY", "LMUY", "LEY", "LKY",
        "LKYC", "LKZC", "LHY", "LVY", "LGAY", "LTR", "LRES", "LGAZ", "LXAL", "LYKA", "LVYKA",
        "LS", "LMX", "LVMX", "LMY", "LMUV"],
    "LONGITUDINAL_COEFFICIENTS": [
        "PCX1", *_keys("PDX", 3), *_keys("PEX", 4), *_keys("PKX", 3), *_keys("PHX", 2),
        *_keys("PVX", 2), *_keys("PPX", 4), *_keys("RBX", 3), "RCX1", *_keys("REX", 2), "RHX1"],
    "OVERTURNING_COEFFICIENTS": [*_keys("QSX", 14), "PPMX1"],
    "LATERAL_COEFFICIENTS": [
        "PCY1", *_keys("PDY", 3), *_keys("PEY", 5), *_keys("PKY", 7), *_keys("PHY", 3),
        *_keys("PVY", 4), *_keys("PPY", 5), *_keys("RBY", 4), "RCY1", *_keys("REY", 2),
        *_keys("RHY", 2), *_keys("RVY", 6)],
    "ROLLING_COEFFICIENTS": _keys("QSY", 8),
    "ALIGNING_COEFFICIENTS": [
        *_keys("QBZ", 10, skip=(6, 7, 8)), "QCZ1", *_keys("QDZ", 11, skip=(5,)),
        *_keys("QEZ", 5), *_keys("QHZ", 4), *_keys("PPZ", 2), *_keys("SSZ", 4)],
}
"""The MF-Tyre property-file keys fullcar reads, by section (MF 6.1 and the MF 5.2 keys that
differ: LGAX, LGAY, LGAZ, PHY3); ``LONGVL`` lives in [MODEL] in real files (placed here so each
key belongs to one section of this table; the reader accepts it in [MODEL])."""

MF_COEFFS = Layout("Magic Formula 6.1 / 5.2 coefficient vector (the .tir file's keys, SI)",
                   "MF_", "MF", [
                       scalar("version", "-", "61 (MF 6.1 equations) or 52 (MF 5.2)"),
                       *[scalar(k.lower(), "-", f"[{sec}] {k}") for sec, keys in
                         MF_SECTIONS.items() for k in keys if k != "FITTYP"],
                       scalar("mirror", "-", "TYRESIDE: 1 the file is for the left side (the "
                              "right corners use it mirrored), -1 for the right, 0 symmetric"),
                   ])
MF_COEFFS.export(globals())
