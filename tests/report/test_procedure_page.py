"""Issue 29: a procedure's page reads at a glance: the FMVSS 126 verdict and why, the three
criteria against the amplitude with their limits, the deciding run's traces with BOS, COS and
the criteria's instants, the runs stopped by events set apart; rendered in a headless browser."""

from __future__ import annotations

import numpy as np
import pytest

import fullcar
from fullcar.procedures import fmvss126
from fullcar.report.procedure import write_procedure

FIGURES = ["fmvss126_ratio_1_00.png", "fmvss126_ratio_1_75.png", "fmvss126_displacement.png",
           "fmvss126_worst_run.png"]

CHECK = """
    const shown = imgs.filter(i => i.naturalWidth > 0 && i.getBoundingClientRect().width > 200)
                      .map(i => i.getAttribute('src'));
    const why = d.getElementById('why');
    return {shown: shown, bad: imgs.filter(i => !(i.naturalWidth > 0)).length,
            why: why ? why.textContent : ''};
"""
"""What the page's browser check measures (Browser.check in tests/report/conftest.py)."""


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """Two failing pages: the passive sedan (the yaw rate does not die out: lateral stability)
    and the passive 'oversteer' set (most runs stopped by a wheel lift-off)."""
    out = {}
    for preset in ("sedan", "oversteer"):
        folder = tmp_path_factory.mktemp(preset)
        v = fmvss126(fullcar.vehicle(preset))
        assert not v["pass"]
        write_procedure(folder, v, preset)
        out[preset] = (folder, v)
    return out


@pytest.fixture(scope="module")
def page(pages):
    return pages["sedan"]


def test_fmvss126_page_has_the_four_figures_and_says_why(pages):
    for folder, v in pages.values():
        html = (folder / "index.html").read_text()
        for name in FIGURES:
            assert (folder / name).stat().st_size > 10_000, name
            assert f"src='{name}'" in html
        # the four come first, before the tables
        assert html.index(FIGURES[0]) < html.index("Sine with dwell, measured runs")
        stopped = [x for x in v["swd"] if "event" in x]
        assert (f"Runs stopped by events ({len(stopped)})" in html) == bool(stopped)
        for x in stopped:
            assert f"<td>{x['amplitude_deg']:g}</td><td>{x['event']}</td>" in html
    folder, v = pages["sedan"]
    failing = [x for x in v["swd"] if "event" not in x and not x["stability_1_pass"]]
    assert failing, "the passive sedan should fail lateral stability 1"
    lowest = min(x["amplitude_deg"] for x in failing if x["direction"] == "ccw")
    n = sum(x["direction"] == "ccw" for x in failing)
    total = sum(x["direction"] == "ccw" for x in v["swd"] if "event" not in x)
    assert (f"fails in {n} of {total} ccw runs (the lowest {lowest:g} deg)"
            in (folder / "index.html").read_text())
    assert pages["oversteer"][1]["runs_stopped_by_events"] > 0


def test_fmvss126_page_renders_in_a_browser(page, browser):
    out, _ = page
    result = browser.check(out, CHECK)
    assert result["bad"] == 0
    assert [s for s in result["shown"] if s.startswith("fmvss126_")] == FIGURES
    assert "yaw-rate ratio at COS + 1.00 s: worst" in result["why"]
    png = browser.screenshot(out, out / "_shot.png")
    from matplotlib.image import imread

    img = imread(png)
    assert img.shape[0] >= 2000 and img.shape[1] >= 1100
    dark = (img[..., :3].mean(axis=-1) < 0.5).mean()
    assert 0.005 < dark < 0.5  # text and figures drawn, not a blank page
    assert np.isfinite(img).all()
