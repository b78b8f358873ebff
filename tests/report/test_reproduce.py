"""`fullcar reproduce`: the integrated controller, a reduced full run, metrics keys, the page."""

import json

import numpy as np
import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.cli import main

REQUIRED = [
    "tires.small.fy_fl_peak_N.linear", "tires.small.fy_fl_peak_N.pacejka",
    "tires.large.fy_fl_peak_N.linear", "tires.large.fy_fl_peak_N.pacejka",
    *[f"esc_s_turn.speed_final_kph.{k}" for k in ("passive", "esc", "esc-cv", "esc-tv")],
    *[f"esc_s_turn.yaw_rate_rms_error_deg_s.{k}" for k in ("passive", "esc", "esc-cv",
                                                           "esc-tv")],
    *[f"esc_s_turn.braked_slip_peak.{k}" for k in ("esc", "esc-cv", "esc-tv")],
    *[f"amc_curve.fz_front_lr_diff_N_at_3s.{k}" for k in ("passive", "amc")],
    *[f"amc_curve.fy_front_lr_diff_N_at_3s.{k}" for k in ("passive", "amc")],
    *[f"integrated.beta_rms_deg.{k}" for k in ("passive", "esc", "amc", "esc+amc")],
    *[f"integrated.fy_rear_lr_diff_peak_N.{k}" for k in ("passive", "esc", "amc", "esc+amc")],
    *[f"integrated.tire_defl_front_lr_diff_mean_m.{k}" for k in ("passive", "esc", "amc",
                                                                 "esc+amc")],
    *[f"integrated.braked_slip_peak.{k}" for k in ("esc", "esc+amc")],
    "integrated.slip_target",
    *[f"stability_map.stable_fraction.{k}" for k in ("passive", "esc", "amc", "esc+amc")],
    *[f"presets.understeer_gradient_deg_per_g.{k}" for k in ("oversteer", "understeer",
                                                             "neutral")],
]


def test_integrated_controller_reduces_sideslip(oversteer):
    """Eq. (90)'s ordering holds in the thesis's configuration (pure-slip tires, its ESC and
    AMC); with fullcar's defaults on the combined-slip tire ESC+AMC still lowers the sideslip
    below the passive car's."""
    m = M.get("integrated")

    def beta(control, tire):
        r = fullcar.simulate(oversteer, m, control=control, tire=tire)
        return float(np.sqrt(np.mean(r["beta"] ** 2)))

    thesis = [beta(c, "pacejka") for c in ("none", "esc-thesis", "esc-thesis+amc-thesis")]
    assert thesis[2] < thesis[1] < thesis[0]
    assert beta("esc+amc", "combined") < beta("none", "combined")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    rc = main(["reproduce", "--out", str(out), "--quick", "--force"])
    assert rc == 0
    return out


def _get(d, dotted):
    for part in dotted.split("."):
        d = d[part]
    return d


def test_metrics_json_has_every_key(report):
    data = json.loads((report / "metrics.json").read_text())
    for key in REQUIRED:
        v = _get(data, key)
        assert isinstance(v, float) and np.isfinite(v), key


def test_every_experiment_states_its_configuration_and_robustness(report):
    """metrics.json and the page name the tire, the ESC law and reference, the slip control and
    the AMC estimate of each experiment; each controller claim has a robustness table over pure
    / combined tire x thesis / plant C_alpha x slip control off / on, whose main row decides
    the verdict."""
    data = json.loads((report / "metrics.json").read_text())
    html = (report / "index.html").read_text()
    cfg = data["config"]
    assert "combined slip" in cfg["esc"]["tire"] and "combined slip" in cfg["integrated"]["tire"]
    assert "constant-speed law" in cfg["esc"]["esc-cv"]
    assert "plant tire C_alpha" in cfg["integrated"]["esc"]
    assert "slip control" in cfg["stability"]["esc"] and "checked" in cfg["stability"]["amc"]
    assert "pure slip" in cfg["tires"]["tires compared"]
    verdicts = {}
    for part in html.split("<section id='")[1:]:
        name = part.split("'")[0]
        verdicts[name] = part.split("class='verdict ")[1].split(">")[1].split("<")[0]
    for name in ("esc", "integrated", "stability"):
        (rob,) = data["robustness"][name]
        rows = rob["rows"]
        labels = list(rows)
        for tire in ("pure slip", "combined slip"):
            for ref in ("thesis C_alpha", "plant C_alpha"):
                for slip in ("slip control off", "slip control on"):
                    assert any(tire in k and ref in k and slip in k for k in labels), (name,
                                                                                      tire)
        (main,) = [v for k, v in rows.items() if "(main)" in k]
        assert (verdicts[name] == "reproduced") == main["holds"], name
        assert main["holds"] == (main["failing_parts"] == [])
    assert "claim holds" in html and "(main)" in html


def test_report_files(report):
    html = (report / "index.html").read_text()
    for name in ("presets", "tires", "esc", "amc", "integrated", "stability"):
        assert f"id='{name}'" in html
    imgs = list(report.glob("fig*.png"))
    assert len(imgs) >= 36  # Figs. 9-46 (Figs. 1-8 are schematics)
    assert len(list(report.glob("*.csv"))) >= 10
    assert "Verdict" in html and "failed" not in html.split("<h2>Summary")[1].split("</table>")[0]


def test_unknown_experiment_and_existing_out(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "x"), "--only", "everything"]) == 2
    assert "valid: presets" in capsys.readouterr().err
    out = tmp_path / "full"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    assert main(["reproduce", "--out", str(out), "--only", "presets"]) == 2
    assert (out / "mine.txt").read_text() == "keep"


def test_failed_experiment_is_reported(tmp_path, monkeypatch):
    from fullcar.report import experiments

    def boom(out, quick):
        raise RuntimeError("deliberate")

    monkeypatch.setitem(experiments.EXPERIMENTS, "tires", boom)
    import fullcar.report as rep

    monkeypatch.setitem(rep.EXPERIMENTS, "tires", boom)
    rc = main(["reproduce", "--out", str(tmp_path / "r"), "--only", "presets", "tires"])
    assert rc == 1
    html = (tmp_path / "r" / "index.html").read_text()
    assert "deliberate" in html and "presets" in html


CHECK = """
    const bad = imgs.filter(i => !(i.naturalWidth > 0)).map(i => i.src);
    const table = d.getElementById('metrics');
    // a hole: a row of a figure grid with one figure and the space beside it empty
    let holes = 0;
    for (const g of d.querySelectorAll('.figs')) {
      const box = g.getBoundingClientRect();
      const rows = {};
      for (const i of g.querySelectorAll('img')) {
        const r = i.getBoundingClientRect();
        (rows[Math.round(r.top)] = rows[Math.round(r.top)] || []).push(r);
      }
      for (const row of Object.values(rows)) {
        if (row.length === 1 && row[0].right - box.left < 0.6 * box.width) holes++;
      }
    }
    return {n: imgs.length, bad: bad, metrics_rows: table ? table.rows.length : 0, holes: holes};
"""
"""What the report's browser check measures (Browser.check in tests/report/conftest.py)."""


def test_report_in_headless_chromium(report, browser):
    result = browser.check(report, CHECK)
    assert result["n"] >= 40 and result["bad"] == []
    assert result["metrics_rows"] > 10
    assert result["holes"] == 0  # a lone last figure spans its row


def test_comfort_and_ride_experiments_in_the_report(report):
    """The lateral-comfort claim is judged at the seat with numbers beside the thesis's
    statement; the ride experiment's table (ISO 2631-1 figures, actuator effort) and figures are
    in the page."""
    data = json.loads((report / "metrics.json").read_text())
    html = (report / "index.html").read_text()
    seat = data["comfort"]["seat_ay_steady_mps2"]
    assert set(seat) == {"steady-curve passive", "steady-curve amc", "integrated passive",
                         "integrated amc", "integrated esc+amc"}
    section = html.split("<section id='comfort'")[1].split("</section>")[0]
    assert "lower with the AMC" in section and "seat at x" in section
    for k, v in seat.items():
        assert f"{v:.2f}" in section, k
    ride = html.split("<section id='ride'")[1].split("</section>")[0]
    for q in ("weighted RMS seat z, W_k", "vibration total value", "actuator force RMS",
              "mean actuator power"):
        assert q in ride
    assert "ride_seat_az.png" in ride and (report / "ride_seat_az.png").is_file()
    r = data["ride"]
    assert r["passive"]["f_act_rms_N"] == 0.0 and r["amc"]["f_act_rms_N"] > 0.0
    assert 0.1 < r["passive"]["aw_z"] < 3.0
