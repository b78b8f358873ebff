"""Vehicle parameters: presets, derived quantities, TOML round trip and bad input."""

import dataclasses
import math

import numpy as np
import pytest

import fullcar
from fullcar.params import GRAVITY
from fullcar.params import PRESETS
from fullcar.params import THESIS_PRESETS
from fullcar.params import ParameterError
from fullcar.params import Vehicle
from fullcar.params import load_vehicle


def test_presets_match_table_4_1():
    o, u, n = (fullcar.vehicle(p) for p in ("oversteer", "understeer", "neutral"))
    for v in (o, u, n):
        assert v.sprung_mass == 1440 and v.unsprung_mass_front == 80 == v.unsprung_mass_rear
        assert (v.roll_inertia, v.pitch_inertia, v.yaw_inertia) == (900, 2000, 2000)
        assert v.tire_stiffness_front == 200e3 and v.tire_radius == 0.285
        assert (v.cg_height, v.cg_to_roll_axis, v.cg_to_pitch_axis) == (0.75, 0.6, 0.7)
        assert v.cornering_stiffness_front == 26e3 and v.longitudinal_stiffness_rear == 100e3
        assert v.half_track_left == v.half_track_right == 0.75
    assert (o.cg_to_front_axle, o.cg_to_rear_axle) == (1.016, 1.524)
    assert (o.spring_front, o.spring_rear, o.damper_front, o.damper_rear) == (35e3, 30e3, 2500,
                                                                              2000)
    assert (u.cg_to_front_axle, u.cg_to_rear_axle) == (1.524, 1.016)
    assert (u.spring_front, u.spring_rear) == (30e3, 35e3)
    # neutral: 32.5 kN/m, the mean of 35 and 30 (the printed 3.25 kN/m is a typo)
    assert (n.spring_front, n.spring_rear, n.damper_front) == (32.5e3, 32.5e3, 2250)
    assert (n.cg_to_front_axle, n.cg_to_rear_axle) == (1.25, 1.25)


@pytest.mark.parametrize("name", PRESETS)
def test_static_loads_balance_the_weight(name):
    """The four static loads carry the weight and its moments about the sprung c.g.: the sprung
    mass at the origin, each unsprung mass at its corner (every preset, per-axle tracks too)."""
    v = fullcar.vehicle(name)
    fz = v.static_wheel_loads
    w = v.unsprung_masses * GRAVITY
    assert fz.sum() == pytest.approx(v.total_mass * GRAVITY, rel=1e-12)
    assert fz @ v.corner_x == pytest.approx(w @ v.corner_x, abs=1e-9 * fz.sum())
    assert fz @ v.corner_y == pytest.approx(w @ v.corner_y, abs=1e-9 * fz.sum())
    # each axle splits its share by the lever rule across its own track
    for left, right in ((0, 1), (2, 3)):
        t = v.corner_y[left] - v.corner_y[right]
        assert (fz[left] - w[left]) / (fz[left] + fz[right] - w[left] - w[right]) == \
            pytest.approx(-v.corner_y[right] / t)


@pytest.mark.parametrize("name", THESIS_PRESETS)
def test_static_loads_sum_to_weight(name):
    v = fullcar.vehicle(name)
    assert v.static_wheel_loads.sum() == pytest.approx(v.total_mass * GRAVITY, rel=1e-12)
    a, b, c, d = v.half_track_right, v.half_track_left, v.cg_to_front_axle, v.cg_to_rear_axle
    w = v.sprung_mass * GRAVITY / ((a + b) * (c + d))
    # eq. (31): right front = b d / ((a+b)(c+d)) m g + m_u g
    assert v.static_wheel_loads[1] == pytest.approx(b * d * w + 80 * GRAVITY)
    assert v.static_wheel_loads[2] == pytest.approx(a * c * w + 80 * GRAVITY)  # eq. (33)


def test_static_deflections_label_fix(oversteer):
    v = oversteer
    # suspension: sprung share / k (eq. 85 label fixed); tire: (share + m_u g)/k_t (eq. 86)
    share_front = v.sprung_mass * GRAVITY * v.cg_to_rear_axle / (2 * v.wheelbase)
    assert v.static_suspension_deflection[0] == pytest.approx(share_front / 35e3)
    assert v.static_tire_deflection[0] == pytest.approx((share_front + 80 * GRAVITY) / 200e3)


def test_derived_geometry(neutral):
    assert neutral.wheelbase == 2.5 and neutral.track == 1.5
    assert neutral.total_mass == 1760
    assert list(neutral.corner_y) == [0.75, -0.75, 0.75, -0.75]


def test_understeer_gradient_signs():
    # eq. (48) with equal C_alpha: K = m_T (d - c) / (2 L C_alpha)
    o = fullcar.vehicle("oversteer")
    n = fullcar.vehicle("neutral")
    u = fullcar.vehicle("understeer")
    assert n.understeer_gradient == pytest.approx(0.0, abs=1e-12)
    assert o.understeer_gradient > 0 > u.understeer_gradient  # thesis names are inverted
    # composite c.g. of sprung + unsprung masses (wheels at the axles): x_g = 160 (c - d) / m_T
    xg = 160 * (1.016 - 1.524) / 1760
    lf, lr = 1.016 - xg, 1.524 + xg
    assert o.understeer_gradient == pytest.approx(1760 / 2.54 * (lr - lf) / 52e3, rel=1e-12)
    # the sprung-only form of eq. (48) has the same sign and is ~20 % larger
    k_sprung = o.total_mass * (o.cg_to_rear_axle - o.cg_to_front_axle) / (2 * o.wheelbase * 26e3)
    assert 1.0 < k_sprung / o.understeer_gradient < 1.3
    assert o.understeer_gradient_deg_per_g == pytest.approx(
        math.degrees(o.understeer_gradient * GRAVITY))


@pytest.mark.parametrize("name", PRESETS)
def test_toml_round_trip_is_lossless(tmp_path, name):
    v = dataclasses.replace(fullcar.vehicle(name), spring_front=31234.56789012345,
                            friction=0.123456789)
    p = v.to_toml(tmp_path / "car.toml")
    w = load_vehicle(p)
    assert w == v
    with pytest.raises(FileExistsError):
        v.to_toml(p)
    v.to_toml(p, overwrite=True)


def test_replace_for_sweeps(neutral):
    v = dataclasses.replace(neutral, spring_front=40e3)
    assert v.spring_front == 40e3 and v.spring_rear == neutral.spring_rear
    with pytest.raises(ParameterError, match="spring_front"):
        dataclasses.replace(neutral, spring_front=-1.0)
    assert fullcar.vehicle("neutral", friction=0.5).friction == 0.5


def _write(tmp_path, text):
    p = tmp_path / "car.toml"
    p.write_text(text)
    return p


def _base_text():
    from fullcar.params.vehicles import _to_toml_text

    return _to_toml_text(fullcar.vehicle("neutral"))


@pytest.mark.parametrize(
    "edit,match",
    [
        (lambda t: t + "colour = 1.0\n", r"car.toml.*unknown key 'colour'"),
        (lambda t: "\n".join(ln for ln in t.splitlines() if not ln.startswith("sprung_mass")),
         r"car.toml.*missing required key 'sprung_mass'"),
        (lambda t: t.replace("sprung_mass = 1440.0", 'sprung_mass = "heavy"'),
         r"car.toml.*'sprung_mass' must be a number.*str"),
        (lambda t: t.replace("sprung_mass = 1440.0", "sprung_mass = nan"),
         r"car.toml.*'sprung_mass' = nan is not finite"),
        (lambda t: t.replace("sprung_mass = 1440.0", "sprung_mass = -5.0"),
         r"car.toml.*'sprung_mass' = -5 kg is out of range; allowed \(0, inf\)"),
        (lambda t: t.replace("tire_radius = 0.285", "tire_radius = 0.0"),
         r"car.toml.*'tire_radius' = 0 m is out of range"),
        (lambda t: t.replace("cg_to_front_axle = 1.25", "cg_to_front_axle = 0.0").replace(
            "cg_to_rear_axle = 1.25", "cg_to_rear_axle = 0.0"),
         r"car.toml.*'cg_to_front_axle' = 0 m is out of range"),
        (lambda t: t.replace("friction = 1.0", "friction = true"), r"'friction' must be a number"),
        (lambda t: t.replace('name = "neutral"', "name = 3"), r"'name' must be a string"),
        (lambda t: t + "[extra]\nx = 1\n", r"unknown key 'extra'"),
    ],
)
def test_bad_parameter_files(tmp_path, edit, match):
    p = _write(tmp_path, edit(_base_text()))
    with pytest.raises(ParameterError, match=match):
        load_vehicle(p)


def test_not_toml_and_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="not valid TOML"):
        load_vehicle(_write(tmp_path, "= = ="))
    with pytest.raises(FileNotFoundError):
        load_vehicle(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match="unknown vehicle 'sporty'.*oversteer"):
        fullcar.vehicle("sporty")


def test_every_field_documented():
    rows = Vehicle.parameters()
    assert len(rows) > 30
    for r in rows:
        assert r["unit"] and r["doc"] and r["range"]


def test_parameter_rows_state_each_fields_default_requirement_and_range():
    """The rows the docs, the site's table and `fullcar list` read: a required field, one with
    a default, an optional (derived) one; closed, open and half-open ranges."""
    rows = {r["name"]: r for r in Vehicle.parameters()}
    assert rows["sprung_mass"] == {"name": "sprung_mass", "symbol": "m", "unit": "kg",
                                   "doc": "sprung mass", "range": "(0, inf)", "default": None,
                                   "required": True}
    assert (rows["friction"]["default"], rows["friction"]["required"],
            rows["friction"]["range"], rows["friction"]["symbol"]) == (1.0, False, "(0, 3]", "mu")
    assert (rows["cornering_stiffness_front"]["default"],
            rows["cornering_stiffness_front"]["required"]) == (None, False)
    assert rows["cg_to_roll_axis"]["range"] == "[0, 3]"
    assert rows["max_drive_torque"]["range"] == "[0, inf)"
    assert rows["roll_centre_height_front"]["range"] == "[-1, 3]"


def test_arrays_corner_order(oversteer):
    assert np.array_equal(oversteer.springs, [35e3, 35e3, 30e3, 30e3])


def test_realistic_presets_cite_their_source_and_convert_the_published_units():
    """The sedan and the van are CommonRoad's parameter sets 2 and 3 (DOT data in ft, lb,
    slug): spot values converted independently here (1 slug = 14.5939 kg, 1 ft = 0.3048 m,
    1 lb ft s^2 = 1.35582 kg m^2) and the files name their source."""
    from importlib import resources

    slug, ft, lbft = 4.4482216152605 / 0.3048, 0.3048, 4.4482216152605 * 0.3048
    for name, ms, a, iz, tf, ktsf in (("sedan", 66.17221, 3.793293, 1321.416, 4.55, 5100.155),
                                      ("van", 90.21635, 3.775563, 1824.078, 5.165, 25038.92)):
        v = fullcar.vehicle(name)
        assert v.sprung_mass == pytest.approx(ms * slug, rel=1e-5)
        assert v.cg_to_front_axle == pytest.approx(a * ft, rel=1e-5)
        assert v.yaw_inertia == pytest.approx(iz * lbft, rel=1e-5)
        assert v.track_front == pytest.approx(tf * ft, rel=1e-5)
        assert v.anti_roll_front == pytest.approx(ktsf * lbft, rel=1e-5)
        text = resources.files("fullcar.params").joinpath(f"presets/{name}.toml").read_text()
        assert "CommonRoad" in text and "Source:" in text


def test_per_axle_tracks_place_the_wheels_about_the_centre_line(neutral):
    car = dataclasses.replace(neutral, half_track_right=0.70, half_track_left=0.80,
                              track_front=1.6, track_rear=1.4)
    yc = 0.05  # (b - a) / 2: the c.g. sits 5 cm right of the centre line
    np.testing.assert_allclose(car.corner_y, [yc + 0.8, yc - 0.8, yc + 0.7, yc - 0.7])
    assert car.axle_tracks == (1.6, 1.4) and car.track == pytest.approx(1.5)
    with pytest.raises(ParameterError, match="track_rear"):
        dataclasses.replace(car, track_rear=1.2, half_track_left=2.0)


def test_vehicle_yaw_inertia_is_the_whole_car_about_its_own_cg(oversteer):
    """Given as the whole vehicle's yaw inertia about the composite c.g., the sprung J_z follows
    by the parallel-axis theorem; the car is then the same as one given J_z directly."""
    v = oversteer
    mus, x, y = v.unsprung_masses, v.corner_x, v.corner_y
    xg, yg = v.composite_cg_x, v.composite_cg_y
    whole = v.yaw_inertia + v.sprung_mass * (xg**2 + yg**2) \
        + float((mus * ((x - xg) ** 2 + (y - yg) ** 2)).sum())
    w = dataclasses.replace(v, yaw_inertia=None, vehicle_yaw_inertia=whole)
    assert w.sprung_yaw_inertia == pytest.approx(v.yaw_inertia, rel=1e-12)
    assert w.yaw_inertia_total == pytest.approx(v.yaw_inertia_total, rel=1e-12)
    with pytest.raises(ParameterError, match="exactly one"):
        dataclasses.replace(v, vehicle_yaw_inertia=whole)
    with pytest.raises(ParameterError, match="vehicle_yaw_inertia"):
        dataclasses.replace(v, yaw_inertia=None, vehicle_yaw_inertia=10.0)
