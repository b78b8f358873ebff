"""Fit the MF 6.1 coefficients of fullcar's shipped passenger-car property file to the Pacejka
'89 tire fullcar ships (Bakker, Nyborg & Pacejka, SAE 870421, 1987: fullcar/tires/data/
pacejka89.toml), and write fullcar/tires/data/bnp1987_mf61.tir.

Pure slip: Fx0 and Fy0 at zero camber over loads 2-8 kN, slip ratio to +-0.5 and slip angle to
+-15 deg (least squares, scipy). Combined slip: the MF weighting functions fitted to fullcar's
combined-slip model of the same tire (thesis eqs. 43-46) at 4 kN. Run: python tools/fit_tir.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

import fullcar
from fullcar.layouts import tire as T
from fullcar.tires import MagicFormula
from fullcar.tires.tir import LONGVL_DEFAULT

FNOMIN = 4000.0
R0 = 0.3135  # 205/60 R15: 15 in rim + 2 x 0.6 x 205 mm
OUT = Path(__file__).resolve().parents[1] / "src/fullcar/tires/data/bnp1987_mf61.tir"
PAC = fullcar.Pacejka89(combined=True)
LOADS = np.array([2000.0, 3000.0, 4000.0, 5000.0, 6000.0, 8000.0])
KAPPA = np.linspace(-0.5, 0.5, 101)
ALPHA = np.radians(np.linspace(-15, 15, 121))


def base() -> dict:
    v = {f.name: 0.0 for f in T.MF_COEFFS.fields}
    for sec, keys in T.MF_SECTIONS.items():
        for k in keys:
            if sec == "SCALING_COEFFICIENTS":
                v[k.lower()] = 1.0
    v.update(version=61.0, fnomin=FNOMIN, unloaded_radius=R0, longvl=LONGVL_DEFAULT,
             pky4=2.0, rcx1=1.0, rcy1=1.0)
    return v


def tire(v: dict) -> MagicFormula:
    return MagicFormula(T.MF_COEFFS.pack(v))


X_KEYS = ("pcx1", "pdx1", "pdx2", "pex1", "pex2", "pex3", "pkx1", "pkx2", "pkx3")
Y_KEYS = ("pcy1", "pdy1", "pdy2", "pey1", "pey2", "pky1", "pky2", "pky4")
C_KEYS = ("rbx1", "rbx2", "rcx1", "rby1", "rby2", "rcy1")


def fit(v, keys, resid, x0):
    def f(x):
        w = dict(v, **dict(zip(keys, x, strict=True)))
        return resid(tire(w))
    r = least_squares(f, x0, x_scale="jac", max_nfev=4000)
    v.update(dict(zip(keys, r.x, strict=True)))
    return math.sqrt(np.mean(r.fun**2))


def main() -> None:
    v = base()
    fz, k = np.meshgrid(LOADS, KAPPA, indexing="ij")
    ref_x = PAC.fx_pure(fz, k)
    ex = fit(v, X_KEYS, lambda t: (t.fx_pure(fz, k) - ref_x).ravel() / FNOMIN,
             [1.65, 1.1, -0.05, 0.3, 0.1, 0.0, 22.0, 0.0, 0.0])
    fz, a = np.meshgrid(LOADS, ALPHA, indexing="ij")
    ref_y = PAC.fy_pure(fz, a)
    ey = fit(v, Y_KEYS, lambda t: (t.fy_pure(fz, a) - ref_y).ravel() / FNOMIN,
             [1.3, 1.0, -0.05, -0.5, 0.0, -15.0, 1.5, 2.0])
    kk, aa = np.meshgrid(np.linspace(-0.3, 0.3, 31), np.radians(np.linspace(-12, 12, 25)))
    rx, ry = PAC.forces(4000.0, kk, aa)

    def comb(t):
        fx, fy = t.forces(4000.0, kk, aa)
        return np.concatenate([(fx - rx).ravel(), (fy - ry).ravel()]) / FNOMIN

    ec = fit(v, C_KEYS, comb, [12.0, 10.0, 1.0, 8.0, 8.0, 1.0])
    print(f"RMS misfit / FNOMIN: Fx0 {ex:.4f}, Fy0 {ey:.4f}, combined {ec:.4f}")
    write(v, ex, ey, ec)


def write(v: dict, ex: float, ey: float, ec: float) -> None:
    lines = [
        "[MDI_HEADER]",
        "FILE_TYPE                = 'tir'",
        "FILE_VERSION             = 3.0",
        "FILE_FORMAT              = 'ASCII'",
        "! fullcar's representative passenger-car tire, MF 6.1 (written for the project).",
        "! Source of the coefficient values: a least-squares fit (tools/fit_tir.py) to the",
        "! Pacejka '89 tire of Bakker, Nyborg & Pacejka, 'Tyre modelling for use in vehicle",
        "! dynamics studies', SAE 870421 (1987), as shipped in fullcar (pacejka89.toml):",
        "! pure slip at 2-8 kN and zero camber, combined slip fitted to fullcar's combined-slip",
        "! model of the same tire (thesis eqs. 43-46) at 4 kN.",
        f"! RMS misfit / FNOMIN: Fx0 {ex:.4f}, Fy0 {ey:.4f}, combined {ec:.4f}.",
        "! Not part of the fit, left at zero: camber, inflation-pressure and speed terms, the",
        "! aligning, overturning and rolling-resistance moments (Mz = Mx = My = 0): use a",
        "! measured property file for those.",
        "! Dimensions: a 205/60 R15 size (R0 = 0.3135 m).",
        "$-----------------------------------------------------------------------------units",
        "[UNITS]",
        "LENGTH                   = 'meter'",
        "FORCE                    = 'newton'",
        "ANGLE                    = 'radian'",
        "MASS                     = 'kg'",
        "TIME                     = 'second'",
        "$-----------------------------------------------------------------------------model",
        "[MODEL]",
        "FITTYP                   = 61           $Magic Formula 6.1",
        "TYRESIDE                 = 'LEFT'",
        f"LONGVL                   = {v['longvl']:.4g}         $Nominal speed",
        "$-------------------------------------------------------------------------dimension",
        "[DIMENSION]",
        f"UNLOADED_RADIUS          = {R0}       $Free tyre radius",
        "WIDTH                    = 0.205",
        "$-------------------------------------------------------------operating conditions",
        "[OPERATING_CONDITIONS]",
        "INFLPRES                 = 220000       $Tyre inflation pressure",
        "NOMPRES                  = 220000       $Nominal pressure used in the MF equations",
        "$--------------------------------------------------------------------------vertical",
        "[VERTICAL]",
        f"FNOMIN                   = {FNOMIN:g}         $Nominal wheel load",
        "VERTICAL_STIFFNESS       = 200000       $Tyre vertical stiffness (not used by fullcar)",
    ]
    for sec in ("SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "OVERTURNING_COEFFICIENTS",
                "LATERAL_COEFFICIENTS", "ROLLING_COEFFICIENTS", "ALIGNING_COEFFICIENTS"):
        lines.append("$" + "-" * (78 - len(sec)) + sec.lower().replace("_", " "))
        lines.append(f"[{sec}]")
        for k in T.MF_SECTIONS[sec]:
            if k in ("LGAX", "LGAY", "LGAZ", "PHY3"):
                continue  # MF 5.2 keys
            lines.append(f"{k:<24} = {v[k.lower()]:+.8g}")
    OUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
