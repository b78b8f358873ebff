"""Reader of MF-Tyre property files (.tir): MF 5.2 (FITTYP 6, 21), MF 6.1 (61) and MF 6.2 (62,
read as 6.1 with a warning) into the coefficient vector of :data:`~fullcar.layouts.tire.MF_COEFFS`
(docs/tires.md).

What real files contain and the reader accepts: ``$`` and ``!`` comments (outside quotes),
quoted strings, tabs, CR LF line endings, lower-case keys and section names, Fortran exponents
(``1.0D+00``), ``MASS`` both as a unit in [UNITS] and an inertia in [INERTIA], MF 5.2 [SHAPE]
tables, and sections fullcar does not use (read and ignored). Refused, naming the file, the line
and the key: a bad number, an unknown FITTYP, an unknown key in a coefficient section, a
duplicated key, non-SI units, a missing required section or key.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..errors import FileError
from ..errors import InputError
from ..errors import MissingFileError
from ..layouts.tire import MF_COEFFS
from ..layouts.tire import MF_SECTIONS

FITTYPS = {6: 52, 21: 52, 61: 61, 62: 61}
"""FITTYP -> the equations fullcar evaluates (52: MF 5.2, 61: MF 6.1)."""
COEFFICIENT_SECTIONS = ("SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS",
                        "OVERTURNING_COEFFICIENTS", "LATERAL_COEFFICIENTS",
                        "ROLLING_COEFFICIENTS", "ALIGNING_COEFFICIENTS")
"""Sections whose every key fullcar knows: an unknown key there is a typo or an unsupported
term, refused (MF 6.2: warned and ignored)."""
UNUSED_KEYS = {
    "SCALING_COEFFICIENTS": ("LMP", "LSGKP", "LSGAL", "LGYR", "LCZ"),
    "LONGITUDINAL_COEFFICIENTS": ("PTX1", "PTX2", "PTX3"),
    "LATERAL_COEFFICIENTS": ("PTY1", "PTY2"),
    "ALIGNING_COEFFICIENTS": ("QTZ1", "MBELT"),
}
"""Keys of MF 5.2 / 6.1 / 6.2 coefficient sections that fullcar's steady-state evaluation does not
use: the relaxation lengths and their scalings (PTX, PTY, LSGKP, LSGAL), the gyroscopic term
(QTZ1, MBELT, LGYR), the parking-moment and vertical-stiffness scalings (LMP, LCZ). Read, listed
in the file's one warning, ignored."""
METADATA_SECTIONS = ("MDI_HEADER", "UNITS", "SHAPE")
"""Sections that describe the file (or the tire's cross-section), not its behaviour: ignored
without a word. Any other section fullcar does not read ([INERTIA], [STRUCTURAL],
[CONTACT_PATCH], [TURNSLIP_COEFFICIENTS], a tool's own, ...) is named in the warning."""
SIDES = ("LEFT", "RIGHT", "SYMMETRIC")
"""TYRESIDE values: the side of the vehicle the tire was measured for; on the other side the
vehicle models use the mirrored tire (docs/tires.md). Missing: LEFT (MF-Tyre's default)."""
REQUIRED_SECTIONS = ("MODEL", "DIMENSION", "VERTICAL", "LONGITUDINAL_COEFFICIENTS",
                     "LATERAL_COEFFICIENTS")
REQUIRED_KEYS = ("FITTYP", "UNLOADED_RADIUS", "FNOMIN", "PCX1", "PDX1", "PKX1", "PCY1", "PDY1",
                 "PKY1", "PKY2")
SI_UNITS = {"LENGTH": {"meter", "metre", "m"}, "FORCE": {"newton", "n"},
            "ANGLE": {"radian", "radians", "rad"}, "MASS": {"kg", "kilogram"},
            "TIME": {"second", "sec", "s"}, "PRESSURE": {"pascal", "pa"}}
LONGVL_DEFAULT = 16.7
"""m/s: the reference speed when [MODEL] has no LONGVL (MF-Tyre's default)."""


def _strip(line: str) -> str:
    """The line without its comment (``$`` or ``!`` outside single or double quotes)."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = ""
        elif ch in "'\"":
            quote = ch
        elif ch in "$!":
            return line[:i].strip()
    return line.strip()


def _value(raw: str, where: str):
    """A quoted string or a number (Fortran D exponents accepted)."""
    if raw[:1] in "'\"":
        if len(raw) < 2 or raw[-1] != raw[0]:
            raise InputError(f"{where}: unterminated string {raw!r}")
        return raw[1:-1]
    try:
        return float(raw.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise InputError(f"{where}: {raw!r} is not a number") from None


def _text(path: Path) -> str:
    if not path.is_file():
        raise MissingFileError(f"tire property file not found: {path}")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise FileError(f"tire property file {path}: cannot be read: {e.strerror or e}") from None
    if b"\x00" in data:
        raise InputError(f"{path}: a binary file, not a tire property file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # comments in Latin-1 (a degree sign) are common


def parse_tir(path) -> dict:
    """``{section: {KEY: (value, line)}}`` of a property file, every section and key upper
    case; [SHAPE]-style tables are kept as row counts under ``"_rows"``."""
    path = Path(path)
    out: dict = {}
    section = ""
    for n, raw in enumerate(_text(path).splitlines(), 1):
        line = _strip(raw.replace("\t", " "))
        if not line:
            continue
        where = f"{path}:{n}"
        if line.startswith("["):
            if not line.endswith("]") or len(line) < 3:
                raise InputError(f"{where}: malformed section header {line!r}")
            section = line[1:-1].strip().upper()
            out.setdefault(section, {})
            continue
        if "=" not in line:
            if line.startswith("{") or section == "SHAPE" or line[:1] in "-+.0123456789":
                rows = out.setdefault(section, {})
                rows["_rows"] = (rows.get("_rows", (0, n))[0] + 1, n)
                continue
            raise InputError(f"{where}: expected KEY = value, got {line!r}")
        key, raw_value = (s.strip() for s in line.split("=", 1))
        key = key.upper()
        if not section:
            raise InputError(f"{where}: key {key} before the first [SECTION]")
        if not key or not raw_value:
            raise InputError(f"{where}: [{section}] expected KEY = value, got {line!r}")
        table = out.setdefault(section, {})
        if key in table:
            raise InputError(f"{where}: [{section}] {key} given twice (first on line "
                             f"{table[key][1]})")
        table[key] = (_value(raw_value, f"{where}: [{section}] {key}"), n)
    return out


def read_tir(path) -> tuple[np.ndarray, dict]:
    """(coefficient vector (N_MF,), info) of a property file: info holds the file, FITTYP, the
    equations used, TYRESIDE and the ignored sections. Missing coefficients are zero, missing
    scaling factors one (MF-Tyre's defaults)."""
    path = Path(path)
    data = parse_tir(path)
    nlines = max((ln for sec in data.values() for _, ln in sec.values()), default=0)
    for sec in REQUIRED_SECTIONS:
        if sec not in data:
            keys = [k for k in REQUIRED_KEYS if k in MF_SECTIONS.get(sec, ())]
            raise InputError(f"{path}: missing section [{sec}] (needed for "
                             f"{', '.join(keys) or 'the model'}; file ends on line {nlines})")
    for unit, ok in SI_UNITS.items():
        if unit in data.get("UNITS", {}):
            v, ln = data["UNITS"][unit]
            if not isinstance(v, str) or v.strip().lower() not in ok:
                raise InputError(f"{path}:{ln}: [UNITS] {unit} = {v!r}: fullcar reads SI "
                                 f"property files ({sorted(ok)[0]})")
    fit, ln = data["MODEL"].get("FITTYP", (None, 0))
    if fit is None:
        raise InputError(f"{path}: [MODEL] FITTYP missing (the Magic Formula version)")
    if not isinstance(fit, float) or int(fit) not in FITTYPS or fit != int(fit):
        raise InputError(f"{path}:{ln}: [MODEL] FITTYP = {fit!r} unknown; supported: 6, 21 "
                         "(MF 5.2), 61 (MF 6.1), 62 (MF 6.2 read as 6.1)")
    fittyp = int(fit)
    version = FITTYPS[fittyp]
    where_of = {k: sec for sec, keys in MF_SECTIONS.items() for k in keys}
    where_of["LONGVL"] = "MODEL"
    values: dict[str, float] = {}
    ignored: list[str] = []
    for sec in COEFFICIENT_SECTIONS:
        for key, (v, ln) in data.get(sec, {}).items():
            if key == "_rows":
                continue
            if not isinstance(v, float):
                raise InputError(f"{path}:{ln}: [{sec}] {key} = {v!r} must be a number")
            if where_of.get(key) != sec:
                if fittyp == 62 or key in UNUSED_KEYS.get(sec, ()):
                    ignored.append(key)
                    continue
                raise InputError(f"{path}:{ln}: [{sec}] unknown key {key} for FITTYP {fittyp}")
            values[key] = v
    for sec, key in (("DIMENSION", "UNLOADED_RADIUS"), ("VERTICAL", "FNOMIN"),
                     ("MODEL", "LONGVL"), ("OPERATING_CONDITIONS", "INFLPRES"),
                     ("OPERATING_CONDITIONS", "NOMPRES")):
        if key in data.get(sec, {}):
            v, ln = data[sec][key]
            if not isinstance(v, float):
                raise InputError(f"{path}:{ln}: [{sec}] {key} = {v!r} must be a number")
            values[key] = v
    for key in REQUIRED_KEYS[1:]:
        if key not in values:
            raise InputError(f"{path}: [{where_of[key]}] {key} missing (required)")
    for key, lo in (("UNLOADED_RADIUS", 0.0), ("FNOMIN", 0.0)):
        if not values[key] > lo:
            raise InputError(f"{path}:{data[where_of[key]][key][1]}: [{where_of[key]}] {key} = "
                             f"{values[key]:g} must be > 0")
    side, mirror = _side(path, data)
    unused = sorted(set(data) - set(MF_SECTIONS) - set(METADATA_SECTIONS))
    if ignored or unused or fittyp == 62:
        words = [f"read as MF {version / 10:.1f}" + (" (FITTYP 62)" if fittyp == 62 else "")]
        if ignored:
            words.append(f"ignored keys (not in fullcar's steady-state model): "
                         f"{', '.join(sorted(ignored))}")
        if unused:
            words.append("ignored sections: " + ", ".join(f"[{u}]" for u in unused))
        warnings.warn(f"{path}: " + "; ".join(words), stacklevel=3)
    vec = {"version": float(version)}
    for f in MF_COEFFS.fields[1:]:
        key = f.name.upper()
        if key not in where_of:  # not a file key (the mirror code)
            continue
        default = 1.0 if where_of[key] == "SCALING_COEFFICIENTS" else 0.0
        vec[f.name] = values.get(key, default)
    if "LONGVL" not in values:
        vec["longvl"] = LONGVL_DEFAULT
    if "INFLPRES" not in values:
        vec["inflpres"] = vec["nompres"]
    vec["mirror"] = mirror
    info = {"file": str(path), "fittyp": fittyp, "equations": f"MF {version / 10:.1f}",
            "tyreside": side, "ignored": sorted(ignored),
            "sections_unused": sorted(set(data) - set(MF_SECTIONS) - {"UNITS"})}
    return MF_COEFFS.pack(vec), info


def _side(path: Path, data: dict) -> tuple[str, float]:
    """TYRESIDE (its first word, upper case) and the mirror code of :data:`MF_COEFFS`: 1 the
    file is for the left side (the right corners mirror it), -1 for the right, 0 symmetric."""
    raw, ln = data["MODEL"].get("TYRESIDE", ("LEFT", 0))
    words = str(raw).upper().split()
    side = words[0] if words else ""
    if side not in SIDES:
        raise InputError(f"{path}:{ln}: [MODEL] TYRESIDE = {raw!r} unknown; allowed "
                         f"{', '.join(repr(x) for x in SIDES)}")
    return side, {"LEFT": 1.0, "RIGHT": -1.0, "SYMMETRIC": 0.0}[side]
