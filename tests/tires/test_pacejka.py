"""Pacejka '89 (eqs. 35-46) and linear tire (eqs. 26-27) checks."""

import math

import numpy as np
import pytest

from fullcar.tires import LinearTire
from fullcar.tires import Pacejka89


@pytest.fixture(scope="module")
def tire():
    return Pacejka89()


# Hand computations with the 1987 coefficients (Fz in kN, slip in %, angle in deg):
#  Fx, Fz = 4 kN, kappa = 1 %:  C = 1.65, D = -21.3*16 + 1144*4 = 4235.2 N,
#   BCD = (49.6*16 + 226*4)/exp(0.276) = 1288.16, B = BCD/(C D) = 0.184337,
#   E = -0.006*16 + 0.056*4 + 0.486 = 0.614; Bx = 0.184337, atan(Bx) = 0.182300,
#   phi = 0.386*0.184337 + 0.614*0.182300 = 0.183086, C atan(phi) = 0.298790,
#   Fx = 4235.2 sin(0.298790) = 1246.6 N.
#  Fx, Fz = 6 kN, kappa = 10 %: D = 6097.2, BCD = (1785.6 + 1356)/exp(0.414) = 2076.60,
#   B = 0.206414, E = 0.606 -> Fx = 6090.6 N (just past the peak, sin(...) = 0.99891).
#  Fy, Fz = 4 kN, alpha = 2 deg: C = 1.30, D = -22.1*16 + 1011*4 = 3690.4 N,
#   BCD = 1078 sin(1.82 atan(0.832)) = 1027.33, B = 0.214139, E = -0.354*4 + 0.707 = -0.709
#   -> Fy = 1911.1 N.
#  Fy, Fz = 2 kN, alpha = 8 deg: D = 1933.6, BCD = 708.78, B = 0.281968, E = -0.001
#   -> Fy = 1928.7 N.
HAND = [
    ("fx", 4000.0, 0.01, 1246.6),
    ("fx", 6000.0, 0.10, 6090.6),
    ("fy", 4000.0, math.radians(2.0), 1911.1),
    ("fy", 2000.0, math.radians(8.0), 1928.7),
]


@pytest.mark.parametrize("kind,fz,slip,expected", HAND)
def test_hand_computed_values(tire, kind, fz, slip, expected):
    f = tire.fx_pure(fz, slip) if kind == "fx" else tire.fy_pure(fz, slip)
    assert f == pytest.approx(expected, abs=0.2)


@pytest.mark.parametrize("fz", [1000.0, 4000.0, 8000.0])
def test_slope_at_zero_is_bcd(tire, fz):
    h = 1e-7
    kx = (tire.fx_pure(fz, h) - tire.fx_pure(fz, -h)) / (2 * h)
    ky = (tire.fy_pure(fz, h) - tire.fy_pure(fz, -h)) / (2 * h)
    assert kx == pytest.approx(tire.slip_stiffness(fz), rel=1e-6)
    assert ky == pytest.approx(tire.cornering_stiffness(fz), rel=1e-6)
    f = fz / 1000
    assert tire.slip_stiffness(fz) == pytest.approx(
        100 * (49.6 * f * f + 226 * f) / math.exp(0.069 * f), rel=1e-12)


def test_odd_symmetry_at_zero_camber(tire):
    s = np.linspace(0, 0.5, 51)
    fz = np.full_like(s, 5000.0)
    assert np.allclose(tire.fx_pure(fz, -s), -tire.fx_pure(fz, s), atol=1e-9)
    assert np.allclose(tire.fy_pure(fz, -s), -tire.fy_pure(fz, s), atol=1e-9)
    fx1, fy1 = tire.forces(fz, s, s / 2)
    fx2, fy2 = tire.forces(fz, -s, -s / 2)
    assert np.allclose(fx1, -fx2) and np.allclose(fy1, -fy2)


def _peak_location(B, C, E):
    # solve C atan(B(1-E)x + E atan(Bx)) = pi/2 for x by bisection
    target = math.tan(math.pi / (2 * C))
    lo, hi = 0.0, 1000.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if B * (1 - E) * mid + E * math.atan(B * mid) < target:
            lo = mid
        else:
            hi = mid
    return lo


def test_peak_location_and_value(tire):
    fz = 4000.0
    f = 4.0
    D = -21.3 * f * f + 1144 * f
    BCD = (49.6 * f * f + 226 * f) / math.exp(0.069 * f)
    B = BCD / (1.65 * D)
    E = -0.006 * f * f + 0.056 * f + 0.486
    k_peak = _peak_location(B, 1.65, E) / 100
    k = np.linspace(0.0, 0.5, 200001)
    fx = tire.fx_pure(np.full_like(k, fz), k)
    assert k[np.argmax(fx)] == pytest.approx(k_peak, abs=1e-5)
    assert fx.max() == pytest.approx(D, rel=1e-9)
    assert tire.peak_x(fz) == pytest.approx(D)
    # lateral: E < 0, peak in degrees
    Dy = -22.1 * f * f + 1011 * f
    BCDy = 1078 * math.sin(1.82 * math.atan(0.208 * f))
    By = BCDy / (1.3 * Dy)
    Ey = -0.354 * f + 0.707
    a_peak = math.radians(_peak_location(By, 1.3, Ey))
    a = np.linspace(0.0, 0.5, 200001)
    fy = tire.fy_pure(np.full_like(a, fz), a)
    assert a[np.argmax(fy)] == pytest.approx(a_peak, abs=1e-5)


def test_combined_reduces_to_pure(tire):
    fz = np.full(7, 4500.0)
    k = np.array([-0.3, -0.1, -0.01, 0.0, 0.01, 0.1, 0.3])
    fx, fy = tire.forces(fz, k, 0.0)
    assert np.allclose(fx, tire.fx_pure(fz, k), rtol=1e-12, atol=1e-9)
    assert np.all(fy == 0.0)
    a = np.radians([-10, -3, -0.5, 0, 0.5, 3, 10])
    fx, fy = tire.forces(fz, 0.0, a)
    # phi_y = tan(alpha), lateral formula fed atan(phi) = alpha
    assert np.allclose(fy, tire.fy_pure(fz, a), rtol=1e-12, atol=1e-9)
    assert np.all(fx == 0.0)


def test_combined_within_friction_ellipse(tire):
    rng = np.random.default_rng(0)
    fz = rng.uniform(200, 12000, 5000)
    k = rng.uniform(-1.5, 1.5, 5000)
    a = rng.uniform(-1.4, 1.4, 5000)
    fx, fy = tire.forces(fz, k, a)
    dx = np.array([tire.peak_x(f) for f in fz])
    dy = np.array([tire.peak_y(f) for f in fz])
    assert np.all((fx / dx) ** 2 + (fy / dy) ** 2 <= 1 + 1e-9)
    assert np.all(np.abs(tire.fx_pure(fz, k)) <= dx + 1e-9)
    assert np.all(np.abs(tire.fy_pure(fz, a)) <= dy + 1e-9)


def test_combined_zero_slip_uses_slip_stiffness_limit(tire):
    fz = 4000.0
    fx, fy = tire.forces(fz, 0.0, 0.0)
    assert (fx, fy) == (0.0, 0.0)
    fx, _ = tire.forces(fz, 1e-13, 0.0)
    assert fx == pytest.approx(tire.slip_stiffness(fz) * 1e-13, rel=1e-9)
    _, fy = tire.forces(fz, 0.0, 1e-13)
    assert fy == pytest.approx(tire.cornering_stiffness(fz) * 1e-13, rel=1e-9)


def test_no_nan_at_edges(tire):
    fz = np.array([0.0, -100.0, 1e-6, 4000.0, 4000.0, 30000.0])
    k = np.array([0.0, 0.5, 0.0, 50.0, -1.0, 3.0])
    a = np.array([0.0, 0.3, 1e-9, 1.5, -1.5, 1.0])
    for out in (tire.fx_pure(fz, k), tire.fy_pure(fz, a), *tire.forces(fz, k, a)):
        assert np.all(np.isfinite(out))
    assert tire.fx_pure(0.0, 0.2) == 0.0 and tire.fy_pure(-5.0, 0.2) == 0.0
    assert tire.forces(0.0, 0.2, 0.2) == (0.0, 0.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nonfinite_inputs_raise(tire, bad):
    with pytest.raises(ValueError, match="kappa"):
        tire.fx_pure(4000.0, bad)
    with pytest.raises(ValueError, match="fz"):
        tire.fy_pure(bad, 0.1)
    with pytest.raises(ValueError, match="alpha"):
        tire.forces(4000.0, 0.0, bad)


def test_friction_scaling(tire):
    t2 = Pacejka89(mu=0.5)
    assert t2.peak_x(4000) == pytest.approx(0.5 * tire.peak_x(4000))
    h = 1e-7
    assert (t2.fy_pure(4000, h) / h) == pytest.approx(tire.fy_pure(4000, h) / h, rel=1e-6)
    with pytest.raises(ValueError, match="mu"):
        Pacejka89(mu=-1)


def test_camber_shifts_lateral(tire):
    g = math.radians(2.0)
    assert tire.fy_pure(4000.0, 0.0, camber=g) != 0.0
    assert tire.fy_pure(4000.0, 0.0) == 0.0


def test_broadcasting(tire):
    fz = np.array([[2000.0], [8000.0]])
    k = np.linspace(-0.1, 0.1, 5)
    assert tire.fx_pure(fz, k).shape == (2, 5)
    fx, fy = tire.forces(fz, k, 0.05)
    assert fx.shape == fy.shape == (2, 5)
    assert isinstance(tire.fx_pure(4000.0, 0.1), float)


def test_linear_tire_load_scaling():
    t = LinearTire(cornering_stiffness=26000.0, longitudinal_stiffness=1e5, fz_static=4000.0)
    fx, fy = t.forces(4000.0, 0.01, 0.02)
    assert fx == pytest.approx(1000.0) and fy == pytest.approx(520.0)
    fx2, fy2 = t.forces(8000.0, 0.01, 0.02)
    assert fx2 == pytest.approx(2 * fx) and fy2 == pytest.approx(2 * fy)
    assert t.forces(0.0, 0.1, 0.1) == (0.0, 0.0)
    assert t.forces(-10.0, 0.1, 0.1) == (0.0, 0.0)
    with pytest.raises(ValueError, match="fz_static"):
        LinearTire(fz_static=0.0)


def test_coefficients_are_data(tmp_path):
    from fullcar.tires import load_pacejka_coefficients

    c = load_pacejka_coefficients()
    assert c[0] == 1.65 and c[9] == 1.30
    bad = tmp_path / "bad.toml"
    bad.write_text("[longitudinal]\nC = 1.0\n[lateral]\nC = 1.0\n")
    with pytest.raises(ValueError, match="missing key"):
        load_pacejka_coefficients(bad)
