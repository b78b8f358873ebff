"""Magic Formula 6.1 / 5.2 and the .tir reader (docs/tires.md): the compiled kernels against an
independent NumPy evaluation of the published equations (Pacejka, Tire and Vehicle Dynamics,
3rd ed., 4.3.2, written here apart from the kernel), physical checks, the reader's robustness
and refusals, the tire in the vehicle models."""

from __future__ import annotations

import json
import warnings
from importlib import resources

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.cli import main
from fullcar.errors import InputError
from fullcar.tires import MagicFormula
from fullcar.tires import shipped_tires
from fullcar.tires.tir import read_tir

SHIPPED = shipped_tires()["bnp1987_mf61"]

# every term non-zero: shifts, camber, pressure, combined and moment coefficients
EXTRA = {
    "SCALING_COEFFICIENTS": dict(LFZO=1.05, LCX=1.02, LMUX=0.95, LEX=1.1, LKX=1.07, LHX=1.3,
                                 LVX=1.2, LCY=0.97, LMUY=0.93, LEY=1.05, LKY=1.08, LKYC=1.1,
                                 LKZC=1.15, LHY=1.25, LVY=1.3, LTR=1.06, LRES=1.2, LXAL=0.9,
                                 LYKA=1.1, LVYKA=1.2, LS=0.9, LMX=1.1, LVMX=1.2, LMY=1.3),
    "LONGITUDINAL_COEFFICIENTS": dict(PDX3=4.0, PEX4=0.05, PHX1=0.002, PHX2=0.001, PVX1=0.01,
                                      PVX2=0.005, PPX1=-0.3, PPX2=0.4, PPX3=-0.1, PPX4=0.3,
                                      RBX3=1.5, RHX1=0.003, REX1=0.2, REX2=0.1),
    "LATERAL_COEFFICIENTS": dict(PDY3=3.0, PEY3=0.1, PEY4=-2.0, PEY5=-5.0, PKY3=0.5, PKY5=0.8,
                                 PKY6=-1.0, PKY7=-0.3, PHY1=0.002, PHY2=-0.001, PVY1=0.02,
                                 PVY2=-0.01, PVY3=-0.4, PVY4=0.2, PPY1=-0.4, PPY2=0.9, PPY3=-0.1,
                                 PPY4=0.2, PPY5=0.5, RBY3=0.002, RBY4=2.0, REY1=0.1, REY2=0.05,
                                 RHY1=0.003, RHY2=0.002, RVY1=0.05, RVY2=0.02, RVY3=-0.1,
                                 RVY4=20.0, RVY5=1.9, RVY6=10.0),
    "ALIGNING_COEFFICIENTS": dict(QBZ1=10.0, QBZ2=-1.5, QBZ3=0.5, QBZ4=0.2, QBZ5=-0.3, QBZ9=15.0,
                                  QBZ10=0.1, QCZ1=1.2, QDZ1=0.09, QDZ2=-0.006, QDZ3=0.3,
                                  QDZ4=-3.0, QDZ6=0.002, QDZ7=0.0005, QDZ8=-0.1, QDZ9=0.005,
                                  QDZ10=0.1, QDZ11=-0.05, QEZ1=-1.5, QEZ2=0.5, QEZ3=0.1,
                                  QEZ4=0.4, QEZ5=-1.0, QHZ1=0.003, QHZ2=-0.002, QHZ3=0.1,
                                  QHZ4=-0.05, PPZ1=-0.4, PPZ2=0.3, SSZ1=0.03, SSZ2=-0.01,
                                  SSZ3=0.5, SSZ4=-0.3),
    "OVERTURNING_COEFFICIENTS": dict(QSX1=0.001, QSX2=0.6, QSX3=0.03, QSX4=0.1, QSX5=1.2,
                                     QSX6=2.0, QSX7=0.9, QSX8=-0.5, QSX9=0.1, QSX10=0.05,
                                     QSX11=2.5, PPMX1=0.3),
    "ROLLING_COEFFICIENTS": dict(QSY1=0.01, QSY2=0.001, QSY3=0.0015, QSY4=0.0001, QSY5=0.1,
                                 QSY6=0.05, QSY7=0.85, QSY8=-0.4),
}


def _write(path, text_edit=None, extra=EXTRA, pres=250000.0):
    """A copy of the shipped file with the EXTRA coefficients and an inflation pressure."""
    lines = SHIPPED.read_text().splitlines()
    out, section = [], ""
    for ln in lines:
        s = ln.strip()
        if s.startswith("["):
            section = s[1:-1]
        key = s.split("=")[0].strip() if "=" in s else ""
        if key == "INFLPRES":
            ln = f"INFLPRES = {pres}"
        elif key in extra.get(section, {}):
            ln = f"{key} = {extra[section][key]!r}"
        out.append(ln)
    text = "\n".join(out) + "\n"
    if text_edit:
        text = text_edit(text)
    path.write_text(text)
    return path


def _ref(c, fz, kappa, a_s, gam):
    """Independent NumPy evaluation of MF 6.1 (turn slip off): dict of Fx0, Fy0, Fx, Fy, Mz0,
    Mz, Mx, My at the file's LONGVL. ``c`` the keys -> values, a_s = tan(alpha) ISO-W."""
    g = {k.upper(): v for k, v in c.items()}

    def q(k):
        return g[k]
    fz0p = q("LFZO") * q("FNOMIN")
    dfz = (fz - fz0p) / fz0p
    dpi = (q("INFLPRES") - q("NOMPRES")) / q("NOMPRES")
    gs = np.sin(gam)
    sgn = lambda x: np.where(x >= 0, 1.0, -1.0)  # noqa: E731
    lmux, lmuy = q("LMUX"), q("LMUY")
    lp = lambda lm: 10 * lm / (1 + 9 * lm)  # noqa: E731

    def mf(b, c_, d, e, x):
        return d * np.sin(c_ * np.arctan(b * x - e * (b * x - np.arctan(b * x))))

    # longitudinal, 4.E9-4.E18
    kx = kappa + (q("PHX1") + q("PHX2") * dfz) * q("LHX")
    cx = q("PCX1") * q("LCX")
    dx = ((q("PDX1") + q("PDX2") * dfz) * (1 + q("PPX3") * dpi + q("PPX4") * dpi**2)
          * (1 - q("PDX3") * gs**2) * lmux) * fz
    ex = np.minimum((q("PEX1") + q("PEX2") * dfz + q("PEX3") * dfz**2)
                    * (1 - q("PEX4") * sgn(kx)) * q("LEX"), 1.0)
    kxk = (fz * (q("PKX1") + q("PKX2") * dfz) * np.exp(q("PKX3") * dfz)
           * (1 + q("PPX1") * dpi + q("PPX2") * dpi**2) * q("LKX"))
    bx = kxk / (cx * dx + 1e-9)
    fx0 = mf(bx, cx, dx, ex, kx) + fz * (q("PVX1") + q("PVX2") * dfz) * q("LVX") * lp(lmux)

    # lateral, 4.E19-4.E30
    def fy0_of(gm):
        gsm = np.sin(gm)
        svyg = fz * (q("PVY3") + q("PVY4") * dfz) * gsm * q("LKYC") * lp(lmuy)
        svy = fz * (q("PVY1") + q("PVY2") * dfz) * q("LVY") * lp(lmuy) + svyg
        kyg0 = fz * (q("PKY6") + q("PKY7") * dfz) * (1 + q("PPY5") * dpi) * q("LKYC")
        kya = (q("PKY1") * fz0p * (1 + q("PPY1") * dpi) * (1 - q("PKY3") * np.abs(gsm))
               * np.sin(q("PKY4") * np.arctan(fz / ((q("PKY2") + q("PKY5") * gsm**2)
                                                  * (1 + q("PPY2") * dpi) * fz0p))) * q("LKY"))
        kyap = kya + 1e-9 * sgn(kya)
        shy = (q("PHY1") + q("PHY2") * dfz) * q("LHY") + (kyg0 * gsm - svyg) / kyap
        ay = a_s + shy
        cy = q("PCY1") * q("LCY")
        muy = ((q("PDY1") + q("PDY2") * dfz) * (1 + q("PPY3") * dpi + q("PPY4") * dpi**2)
               * (1 - q("PDY3") * gsm**2) * lmuy)
        ey = np.minimum((q("PEY1") + q("PEY2") * dfz) * (1 + q("PEY5") * gsm**2
                        - (q("PEY3") + q("PEY4") * gsm) * sgn(ay)) * q("LEY"), 1.0)
        by = kya / (cy * muy * fz + 1e-9)
        return mf(by, cy, muy * fz, ey, ay) + svy, kyap, by, cy, muy, shy, svy

    fy0, kyap, by, cy, muy, shy, svy = fy0_of(gam)

    # combined, 4.E50-4.E67
    def w(b, c_, e, x, sh):
        f = lambda z: np.cos(c_ * np.arctan(b * z - e * (b * z - np.arctan(b * z))))  # noqa
        return f(x + sh) / f(sh)
    bxa = (q("RBX1") + q("RBX3") * gs**2) * np.cos(np.arctan(q("RBX2") * kappa)) * q("LXAL")
    gxa = w(bxa, q("RCX1"), np.minimum(q("REX1") + q("REX2") * dfz, 1.0), a_s, q("RHX1"))
    byk = ((q("RBY1") + q("RBY4") * gs**2) * np.cos(np.arctan(q("RBY2") * (a_s - q("RBY3"))))
           * q("LYKA"))
    gyk = w(byk, q("RCY1"), np.minimum(q("REY1") + q("REY2") * dfz, 1.0), kappa,
            q("RHY1") + q("RHY2") * dfz)
    dvyk = (muy * fz * (q("RVY1") + q("RVY2") * dfz + q("RVY3") * gs)
            * np.cos(np.arctan(q("RVY4") * a_s)))
    svyk = dvyk * np.sin(q("RVY5") * np.arctan(q("RVY6") * kappa)) * q("LVYKA")
    fx, fy = gxa * fx0, gyk * fy0 + svyk

    # aligning moment, 4.E31-4.E49 and 4.E71-4.E78
    r0 = q("UNLOADED_RADIUS")
    cosa = np.cos(np.arctan(a_s))
    at = a_s + q("QHZ1") + q("QHZ2") * dfz + (q("QHZ3") + q("QHZ4") * dfz) * gs
    ar = a_s + shy + svy / kyap
    bt = ((q("QBZ1") + q("QBZ2") * dfz + q("QBZ3") * dfz**2)
          * (1 + q("QBZ4") * gs + q("QBZ5") * np.abs(gs)) * q("LKY") / lmuy)
    ct = q("QCZ1")
    dt = (fz * r0 / fz0p * (q("QDZ1") + q("QDZ2") * dfz) * (1 - q("PPZ1") * dpi) * q("LTR")
          * (1 + q("QDZ3") * np.abs(gs) + q("QDZ4") * gs**2))
    et = np.minimum((q("QEZ1") + q("QEZ2") * dfz + q("QEZ3") * dfz**2)
                    * (1 + (q("QEZ4") + q("QEZ5") * gs) * 2 / np.pi
                       * np.arctan(bt * ct * at)), 1.0)
    br = q("QBZ9") * q("LKY") / lmuy + q("QBZ10") * by * cy
    dr = (fz * r0 * ((q("QDZ6") + q("QDZ7") * dfz) * q("LRES")
                     + ((q("QDZ8") + q("QDZ9") * dfz) * (1 + q("PPZ2") * dpi)
                        + (q("QDZ10") + q("QDZ11") * dfz) * np.abs(gs)) * gs * q("LKZC"))
          * lmuy * cosa)

    def trail(x):
        return dt * np.cos(ct * np.arctan(bt * x - et * (bt * x - np.arctan(bt * x)))) * cosa
    mz0 = -trail(at) * fy0 + dr * np.cos(np.arctan(br * ar))
    k2 = (kxk / kyap * kappa) ** 2
    at_eq = np.sqrt(at**2 + k2) * sgn(at)
    ar_eq = np.sqrt(ar**2 + k2) * sgn(ar)
    s = r0 * (q("SSZ1") + q("SSZ2") * fy / fz0p + (q("SSZ3") + q("SSZ4") * dfz) * gs) * q("LS")
    mz = -trail(at_eq) * gyk * fy0_of(0.0 * gam)[0] + dr * np.cos(np.arctan(br * ar_eq)) + s * fx

    # overturning and rolling resistance, 4.E69-4.E70
    fz0 = q("FNOMIN")
    mx = r0 * fz * q("LMX") * (
        q("QSX1") * q("LVMX") - q("QSX2") * gs * (1 + q("PPMX1") * dpi) + q("QSX3") * fy / fz0
        + q("QSX4") * np.cos(q("QSX5") * np.arctan((q("QSX6") * fz / fz0) ** 2))
        * np.sin(q("QSX7") * gs + q("QSX8") * np.arctan(q("QSX9") * fy / fz0))
        + q("QSX10") * np.arctan(q("QSX11") * fz / fz0) * gs)
    v = 1.0  # vx / V0 at vx = LONGVL
    my = (-r0 * fz0 * q("LMY") * (q("QSY1") + q("QSY2") * fx / fz0 + q("QSY3") * v
                                  + q("QSY4") * v**4 + (q("QSY5") + q("QSY6") * fz / fz0)
                                  * gs**2)
          * (fz / fz0) ** q("QSY7") * (q("INFLPRES") / q("NOMPRES")) ** q("QSY8"))
    return dict(fx0=fx0, fy0=fy0, fx=fx, fy=fy, mz0=mz0, mz=mz, mx=mx, my=my)


def _keys(path):
    from fullcar.layouts.tire import MF_COEFFS
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # what a file ignores is tested where it is named
        c, _ = read_tir(path)
    return {f.name: c[i] for i, f in enumerate(MF_COEFFS.fields)}


def test_kernels_equal_the_independent_evaluation(tmp_path):
    """MF 6.1 with every term non-zero: forces and moments within 1e-6 relative of the NumPy
    evaluation over loads 1-9 kN, slip ratios -0.5..0.5, slip angles -15..15 deg, camber
    -0.1..0.1 rad (fullcar's slip angle is minus the file's)."""
    path = _write(tmp_path / "full.tir")
    tire = MagicFormula.from_tir(path)
    fz, kappa, alpha, gam = (a.ravel() for a in np.meshgrid(
        [1000.0, 3000.0, 4000.0, 6500.0, 9000.0], np.linspace(-0.5, 0.5, 11),
        np.radians(np.linspace(-15, 15, 13)), [-0.1, 0.0, 0.04, 0.1], indexing="ij"))
    ref = _ref(_keys(path), fz, kappa, np.tan(-alpha), gam)
    got = {"fx0": tire.fx_pure(fz, kappa, gam), "fy0": tire.fy_pure(fz, alpha, gam)}
    got["fx"], got["fy"] = tire.forces(fz, kappa, alpha, gam)
    got["mz0"] = tire.mz(fz, kappa, alpha, gam, combined=False)
    got["mz"] = tire.mz(fz, kappa, alpha, gam)
    got["mx"] = tire.mx(fz, kappa, alpha, gam)
    got["my"] = tire.my(fz, kappa, alpha, gam)
    # the pure-slip references at the pure-slip inputs
    ref["fx0"] = _ref(_keys(path), fz, kappa, 0.0 * kappa, gam)["fx0"]
    ref["fy0"] = _ref(_keys(path), fz, 0.0 * kappa, np.tan(-alpha), gam)["fy0"]
    ref["mz0"] = _ref(_keys(path), fz, 0.0 * kappa, np.tan(-alpha), gam)["mz0"]
    for k in ref:
        scale = np.abs(ref[k]).max()
        assert scale > 0, k  # every quantity is exercised
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-6, atol=1e-9 * scale, err_msg=k)


def test_physical_checks_on_the_shipped_file():
    """At FNOMIN and zero camber: peak |Fy| / Fz = PDY1 LMUY and peak |Fx| / Fz = PDX1 LMUX
    within 0.5 %; the slopes at zero slip are K_xkappa = Fz PKX1 and K_yalpha = PKY1 Fz0
    sin(PKY4 atan(1 / PKY2)) (4.E15, 4.E25 at dfz = 0); the combined forces stay inside the
    pure-slip curves."""
    tire = MagicFormula.from_tir("bnp1987_mf61")
    c = _keys(SHIPPED)
    fz = tire.fnomin
    assert tire.peak_y(fz) / fz == pytest.approx(c["pdy1"] * c["lmuy"], rel=0.005)
    assert tire.peak_x(fz) / fz == pytest.approx(c["pdx1"] * c["lmux"], rel=0.005)
    h = 1e-6
    kx = (tire.fx_pure(fz, h) - tire.fx_pure(fz, -h)) / (2 * h)
    ky = (tire.fy_pure(fz, h) - tire.fy_pure(fz, -h)) / (2 * h)
    assert kx == pytest.approx(fz * c["pkx1"], rel=1e-6)
    assert ky == pytest.approx(-c["pky1"] * fz * np.sin(c["pky4"] * np.arctan(1 / c["pky2"])),
                               rel=1e-6)
    assert tire.cornering_stiffness(fz) == pytest.approx(ky, rel=1e-6)
    for load in (2000.0, 4000.0, 8000.0):
        k, a = np.meshgrid(np.linspace(-0.6, 0.6, 61), np.radians(np.linspace(-20, 20, 41)))
        fx, fy = tire.forces(load, k, a)
        assert np.all(np.abs(fx) <= np.abs(tire.fx_pure(load, k)) + 1e-6)
        assert np.all(np.abs(fy) <= np.abs(tire.fy_pure(load, a)) + 1e-6)


def test_mf52_variant(tmp_path):
    """FITTYP 21 evaluates MF 5.2's camber terms: gamma (not sin gamma) times LGAY, the shift
    PHY3 gamma, K_yalpha with sin(2 atan(Fz / (PKY2 Fz0'))); no pressure terms."""
    def as52(text):
        text = text.replace("FITTYP                   = 61", "FITTYP = 21")
        text = text.replace("PKY4 ", "PHY3 = 0.02\nLGAY_ = 1\nPKYX4 ")
        return text.replace("LGAY_ = 1\n", "").replace("PKYX4", "!PKY4")
    path = _write(tmp_path / "t52.tir", as52, extra={}, pres=300000.0)
    t52 = MagicFormula.from_tir(path)
    c = _keys(path)
    assert t52.name == "mf52"
    fz, alpha, gam = 5000.0, np.radians(4.0), 0.05
    fz0 = c["fnomin"]
    dfz = (fz - fz0) / fz0
    kya = c["pky1"] * fz0 * np.sin(2 * np.arctan(fz / (c["pky2"] * fz0)))
    ay = -np.tan(alpha) + c["phy3"] * gam
    dy = (c["pdy1"] + c["pdy2"] * dfz) * fz
    ey = (c["pey1"] + c["pey2"] * dfz)
    by = kya / (c["pcy1"] * dy)
    bay = by * ay
    ref = dy * np.sin(c["pcy1"] * np.arctan(bay - ey * (bay - np.arctan(bay))))
    assert t52.fy_pure(fz, alpha, gam) == pytest.approx(ref, rel=1e-9)


def test_reader_accepts_what_real_files_contain(tmp_path):
    """CR LF, tabs, lower-case keys and sections, $ and ! comments (and a $ inside quotes),
    Fortran D exponents, a Latin-1 degree sign, MASS in [UNITS] and [INERTIA], an MF 5.2
    [SHAPE] table, unused sections: the same coefficients as the clean file."""
    clean = read_tir(SHIPPED)[0]
    text = SHIPPED.read_text()
    text = text.replace("PCX1                     = +1.65", "pcx1\t= 1.65D+00  ! shape")
    text = text.replace("[LATERAL_COEFFICIENTS]", "[lateral_coefficients] $ side")
    text = text.replace("TYRESIDE                 = 'LEFT'", "TYRESIDE = 'LEFT $ side'")
    text += ("[INERTIA]\nMASS = 9.3\n[SHAPE]\n{radial width}\n 1.0 0.0\n 1.0 0.4\n"
             "[VERTICAL_FORCE_RANGE]\nFZMIN = 100\n")
    data = text.replace("\n", "\r\n").encode("latin-1") + "! 20 \xb0C\r\n".encode("latin-1")
    p = tmp_path / "messy.tir"
    p.write_bytes(data)
    with pytest.warns(UserWarning,
                      match=r"ignored sections: \[INERTIA\], \[VERTICAL_FORCE_RANGE\]"):
        c, info = read_tir(p)
    np.testing.assert_array_equal(c, clean)
    assert "SHAPE" in info["sections_unused"] and info["tyreside"] == "LEFT"


@pytest.mark.parametrize("edit, match", [
    (lambda t: t.replace("[LATERAL_COEFFICIENTS]", "[LATERAL]"),
     r"missing section \[LATERAL_COEFFICIENTS\]"),
    (lambda t: t.replace("PDY1                     = +0.92", "PDY1 = 0.9x2"),
     r"bad\.tir:\d+: \[LATERAL_COEFFICIENTS\] PDY1: '0\.9x2\S*' is not a number"),
    (lambda t: t.replace("FITTYP                   = 61", "FITTYP = 7"),
     r"bad\.tir:\d+: \[MODEL\] FITTYP = 7\.0 unknown"),
    (lambda t: t.replace("PKY1 ", "PKYY1 "), r"bad\.tir:\d+: \[LATERAL_COEFFICIENTS\] unknown "
     "key PKYY1"),
    (lambda t: t.replace("LENGTH                   = 'meter'", "LENGTH = 'mm'"),
     r"bad\.tir:\d+: \[UNITS\] LENGTH = 'mm'"),
    (lambda t: t.replace("PCY1 ", "PCY1 = 1.3\nPCY1 "), r"bad\.tir:\d+: "
     r"\[LATERAL_COEFFICIENTS\] PCY1 given twice"),
    (lambda t: t.replace("PKY2 ", "!PKY2 "), r"\[LATERAL_COEFFICIENTS\] PKY2 missing"),
])
def test_malformed_files_are_refused_by_file_line_and_key(tmp_path, edit, match):
    p = tmp_path / "bad.tir"
    p.write_text(edit(SHIPPED.read_text()))
    with pytest.raises(InputError, match=match):
        MagicFormula.from_tir(p)


def test_fittyp_62_is_read_as_61_with_a_warning(tmp_path):
    p = tmp_path / "t62.tir"
    text = SHIPPED.read_text().replace("FITTYP                   = 61", "FITTYP = 62")
    p.write_text(text.replace("[ALIGNING_COEFFICIENTS]", "[ALIGNING_COEFFICIENTS]\nQBZ6 = 0.1"))
    with pytest.warns(UserWarning, match=r"read as MF 6.1 \(FITTYP 62\); ignored keys .*: QBZ6"):
        t = MagicFormula.from_tir(p)
    assert t.name == "mf61"


def _tool_export(text: str) -> str:
    """The shipped file as a fitting tool exports it (OptimumT-style, written here): values
    padded after '=', an ADAMS header and model keys, TYRESIDE 'RIGHT', the parking-moment
    scaling LMP, relaxation lengths, and [INERTIA], [STRUCTURAL], [CONTACT_PATCH] and
    [TURNSLIP_COEFFICIENTS] sections."""
    text = text.replace("FITTYP                   = 61", "FITTYP                   =    61")
    text = text.replace("TYRESIDE                 = 'LEFT'", "TYRESIDE = 'RIGHT'\n"
                        "PROPERTY_FILE_FORMAT =   'MF61'\nUSE_MODE  =  14\nVXLOW =   1")
    text = text.replace("[SCALING_COEFFICIENTS]", "[SCALING_COEFFICIENTS]\nLMP      =     1.0")
    text = text.replace("[LATERAL_COEFFICIENTS]",
                        "[LATERAL_COEFFICIENTS]\nPTY1 =   2.1 $relaxation\nPTY2 =  2.4")
    return text + ("[INERTIA]\nMASS       =   9.3\nIXX = 0.4\nIYY = 0.7\n"
                   "[STRUCTURAL]\nLONGITUDINAL_STIFFNESS = 358066\nPCFX1 = 0.17\n"
                   "[CONTACT_PATCH]\nQ_RA1 = 0.55\nQ_RB1 = 1.0\n"
                   "[TURNSLIP_COEFFICIENTS]\nPDXP1 = 0.4\nPKYP1 = 1.0\n")


def test_a_tool_export_of_fittyp_61_loads_with_one_warning_and_the_same_forces(tmp_path):
    """Issue 29: a property file as tools export them (padding, tool keys, extra sections, LMP)
    loads with one warning naming what is ignored, and its forces match the independent NumPy
    evaluation to 1e-6 (the kernels' test above, on this file)."""
    path = _write(tmp_path / "export.tir", _tool_export)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tire = MagicFormula.from_tir(path)
    msgs = [str(w.message) for w in caught]
    assert len(msgs) == 1, msgs
    for word in ("LMP", "PTY1", "PTY2", "[INERTIA]", "[STRUCTURAL]", "[CONTACT_PATCH]",
                 "[TURNSLIP_COEFFICIENTS]"):
        assert word in msgs[0], (word, msgs[0])
    assert "[MDI_HEADER]" not in msgs[0]
    with pytest.warns(UserWarning, match="ignored sections"):
        c, info = read_tir(path)
    assert info["tyreside"] == "RIGHT"
    fz, kappa, alpha, gam = (a.ravel() for a in np.meshgrid(
        [1500.0, 4000.0, 8000.0], np.linspace(-0.4, 0.4, 9), np.radians(np.linspace(-12, 12, 9)),
        [0.0, 0.035], indexing="ij"))
    ref = _ref(_keys(path), fz, kappa, np.tan(-alpha), gam)
    got = dict(zip(("fx", "fy"), tire.forces(fz, kappa, alpha, gam), strict=True))
    for k in ("fx", "fy"):
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-6,
                                   atol=1e-9 * np.abs(ref[k]).max(), err_msg=k)
    # a clean file of the same coefficients reads silently
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MagicFormula.from_tir(_write(tmp_path / "clean.tir"))


@pytest.mark.parametrize("edit, match", [
    (lambda t: t.replace("[SCALING_COEFFICIENTS]", "[SCALING_COEFFICIENTS]\nLMP ="),
     r"\[SCALING_COEFFICIENTS\] expected KEY = value"),
    (lambda t: t.replace("[SCALING_COEFFICIENTS]", "[SCALING_COEFFICIENTS]\nLSGKP = 'one'"),
     r"\[SCALING_COEFFICIENTS\] LSGKP = 'one' must be a number"),
    (lambda t: t.replace("TYRESIDE = 'RIGHT'", "TYRESIDE = 'MIDDLE'"),
     r"bad\.tir:\d+: \[MODEL\] TYRESIDE = 'MIDDLE' unknown"),
])
def test_an_export_is_still_refused_where_it_is_malformed(tmp_path, edit, match):
    p = tmp_path / "bad.tir"
    p.write_text(edit(_tool_export(SHIPPED.read_text())))
    with pytest.raises(InputError, match=match):
        MagicFormula.from_tir(p)


def test_tyreside_mirrors_the_tire_on_the_other_side(tmp_path):
    """A file for the left side (TYRESIDE 'LEFT') with a conicity-like lateral shift: the right
    corners use the mirrored tire, Fy_right(alpha) = -Fy_left(-alpha), so a symmetric car at
    zero steer feels opposite shifts on its two sides and runs straight; the same file marked
    'SYMMETRIC' pushes all four wheels one way and the car drifts."""
    shift = {"LATERAL_COEFFICIENTS": {"PHY1": 0.004, "PVY1": 0.03}}
    car = fullcar.vehicle("neutral")
    man = M.straight(speed_kph=80, duration=2.0)
    runs = {}
    for side in ("LEFT", "SYMMETRIC"):
        path = _write(tmp_path / f"{side}.tir", lambda t, side=side: t.replace(
            "TYRESIDE                 = 'LEFT'", f"TYRESIDE = '{side}'"), extra=shift)
        runs[side] = fullcar.simulate(car, man, tire=str(path))
    left, sym = runs["LEFT"], runs["SYMMETRIC"]
    assert abs(left["fy_fl"][0]) > 50.0  # the shift gives a side force at zero slip
    np.testing.assert_allclose(left["fy_fr"][0], -left["fy_fl"][0], rtol=1e-9)
    assert sym["fy_fr"][0] * sym["fy_fl"][0] > 0.0  # unmirrored: both push the same way
    assert np.abs(left["v"]).max() < 1e-6 and np.abs(left["yaw_rate"]).max() < 1e-6
    assert np.abs(sym["v"]).max() > 0.01  # crabs sideways at 4 cm/s


CONTROLS = ["none", "esc", "esc-cv", "esc-tv", "amc", "esc+amc"]


def test_every_controller_and_maneuver_runs_on_the_shipped_tire():
    """The reproduction's maneuvers (the thesis's named ones) with every controller on the
    shipped .tir, all presets: no events; the same tire fitted to the Pacejka '89 one gives a
    yaw response within 1 % of it."""
    for preset in ("neutral", "understeer", "oversteer"):
        car = fullcar.vehicle(preset)
        for name in M.NAMES:
            man = M.get(name)
            for ctrl in CONTROLS:
                r = fullcar.simulate(car, man, tire="mf:bnp1987_mf61", control=ctrl,
                                     log="metrics")
                assert not r.events, (preset, name, ctrl, r.events)
    car = fullcar.vehicle("oversteer")
    a = fullcar.simulate(car, M.get("s-turn"), tire="mf:bnp1987_mf61")
    b = fullcar.simulate(car, M.get("s-turn"), tire="combined")
    assert a.metrics["max_abs_yaw_rate"] == pytest.approx(b.metrics["max_abs_yaw_rate"],
                                                          rel=0.01)
    assert a.meta["tire"] == "mf61"


def test_vehicle_file_names_its_tire(tmp_path):
    """``tire_file`` in a vehicle file (relative to it) is the simulation's default tire; a
    batch of vehicles with different tire files is refused; a missing file is named."""
    tdir = tmp_path / "tires"
    tdir.mkdir()
    (tdir / "mine.tir").write_text(SHIPPED.read_text())
    car = fullcar.vehicle("neutral")
    text = tmp_path / "car.toml"
    base = resources.files("fullcar.params").joinpath("presets/neutral.toml").read_text()
    text.write_text(base.replace('[vehicle]', 'tire_file = "tires/mine.tir"\n\n[vehicle]', 1))
    mine = fullcar.load_vehicle(text)
    assert mine.tire_file == str((tdir / "mine.tir").resolve())
    man = M.straight(speed_kph=50, duration=0.5)
    assert fullcar.simulate(mine, man).meta["tire"] == "mf61"
    assert fullcar.simulate(car, man).meta["tire"] == "pacejka"
    with pytest.raises(InputError, match="different tire_files"):
        fullcar.simulate([mine, car], man)
    text.write_text(base.replace('[vehicle]', 'tire_file = "nope.tir"\n\n[vehicle]', 1))
    with pytest.raises(InputError, match="tire_file = 'nope.tir': no such file"):
        fullcar.load_vehicle(text)


def test_cli_plots_and_lists_tire_files(tmp_path, capsys):
    assert main(["plot", "tires", "--tire", "mf:bnp1987_mf61", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["bnp1987_mf61_combined.png", "bnp1987_mf61_fx.png", "bnp1987_mf61_fy.png",
                     "bnp1987_mf61_mz.png"]
    assert main(["list"]) == 0
    assert "mf:bnp1987_mf61" in capsys.readouterr().out
    out = tmp_path / "run"
    assert main(["run", "--maneuver", "s-turn", "--tire", "mf:bnp1987_mf61", "--out",
                 str(out)]) == 0
    assert any("mf61" in p.name for p in out.iterdir())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert json.dumps(read_tir(SHIPPED)[1])
