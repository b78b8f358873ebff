"""The documentation site (`make docs`): Sphinx builds it from docs/ and the docstrings with
warnings as errors, the API reference lists the public names with the controllers' parameters
and units (tables generated from the field metadata), and the gallery runs every example of
examples/gallery and shows its figure. The build runs on a copy of docs/ and examples/ in a
temporary folder (nothing written into the checkout), with FULLCAR_QUICK=1: the examples that
take longer than a few seconds run a smaller version (fewer speeds, fewer samples)."""

from __future__ import annotations

import dataclasses
import html
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GALLERY = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))

pytest.importorskip("sphinx", reason="the docs extra is not installed (pip install -e '.[docs]')")
pytest.importorskip("sphinx_gallery", reason="sphinx-gallery not installed")


class _Rows(HTMLParser):
    """Every table row of a page as a tuple of its cells' text."""

    def __init__(self):
        super().__init__()
        self.rows, self._row, self._cell = [], None, None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(" ".join("".join(self._cell).split()))
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append(tuple(self._row))
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def _rows(page: Path) -> set[tuple]:
    parser = _Rows()
    parser.feed(page.read_text())
    return set(parser.rows)


def _ids(page: Path) -> set[str]:
    return set(re.findall(r'id="([^"]+)"', page.read_text()))


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site built from a copy of docs/ and examples/: (html folder, sphinx's output)."""
    src = tmp_path_factory.mktemp("site")
    shutil.copytree(ROOT / "docs", src / "docs",
                    ignore=shutil.ignore_patterns("gallery", "sg_execution_times.rst", "_build"))
    shutil.copytree(ROOT / "examples", src / "examples",
                    ignore=shutil.ignore_patterns("__pycache__"))
    out = src / "html"
    env = dict(os.environ, FULLCAR_QUICK="1", MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                           "html", str(src / "docs"), str(out)], capture_output=True, text=True,
                          env=env, cwd=src)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return out, proc.stderr


def test_builds_with_no_warning(site):
    out, stderr = site
    assert "WARNING" not in stderr and "ERROR" not in stderr, stderr
    for page in ("index", "getting-started", "models", "tires", "control", "controllers",
                 "procedures", "sweeps", "fmu", "comfort", "performance", "reliability",
                 "errata", "api/index", "gallery/index"):
        assert (out / f"{page}.html").is_file(), page
    assert (out / "searchindex.js").stat().st_size > 10_000  # the site is searchable


def test_api_reference_lists_the_public_names(site):
    out, _ = site
    api = out / "api"
    assert {"fullcar.simulate", "fullcar.SimResult", "fullcar.BatchResult", "fullcar.Stepper",
            "fullcar.Limits"} <= _ids(api / "simulation.html")
    assert {"fullcar.sweep", "fullcar.analysis.monte_carlo",
            "fullcar.analysis.seat_comfort"} <= _ids(api / "analysis.html")
    assert {"fullcar.procedures.fmvss126", "fullcar.procedures.iso3888",
            "fullcar.procedures.iso4138", "fullcar.procedures.iso7401",
            "fullcar.procedures.fishhook"} <= _ids(api / "procedures.html")
    assert {"fullcar.vehicle", "fullcar.load_vehicle", "fullcar.Vehicle"} <= _ids(
        api / "vehicles.html")
    assert {"fullcar.tires.Pacejka89", "fullcar.tires.MagicFormula"} <= _ids(api / "tires.html")
    control = _ids(api / "control.html")
    assert {"fullcar.control.ESC", "fullcar.control.AMC", "fullcar.control.ConstrainedAMC",
            "fullcar.control.PreviewDriver", "fullcar.control.PointFollower",
            "fullcar.Controller", "fullcar.CompiledController"} <= control


def test_parameter_tables_carry_every_field_with_its_unit(site):
    """The controllers' and the vehicle's parameter tables are the field metadata: every field
    with its unit and range (a field added to a controller appears without editing a page)."""
    from fullcar import Vehicle
    from fullcar.control import AMCWeights
    from fullcar.control import ESCGains
    from fullcar.control import PreviewDriver
    from fullcar.params import describe

    out, _ = site
    for page, cls in (("control", ESCGains), ("control", AMCWeights),
                      ("control", PreviewDriver), ("vehicles", Vehicle)):
        rows = _rows(out / "api" / f"{page}.html")
        have = {(r[0], r[2], r[3]) for r in rows if len(r) == 6}
        want = {(r["name"], r["unit"], r["range"]) for r in describe(cls)}
        assert len(want) == len([f for f in dataclasses.fields(cls) if "unit" in f.metadata])
        assert want <= have, (cls.__name__, sorted(want - have)[:5])


def test_signal_table_is_the_kernels_signal_row(site):
    from fullcar.control import WRITABLE
    from fullcar.layouts.signals import SIGNALS

    out, _ = site
    rows = {r[:2] for r in _rows(out / "api" / "signals.html")}
    assert {(n, unit) for n, unit, _ in SIGNALS} <= rows
    commands = {r[:2] for r in _rows(out / "api" / "control.html")}
    assert {(n, unit) for n, (_, unit, _) in WRITABLE.items()} <= commands


@pytest.mark.parametrize("script", GALLERY, ids=[p.stem for p in GALLERY])
def test_every_example_ran_and_the_site_shows_its_figure(site, script):
    """Each example's page embeds the figure its run drew (sphinx-gallery stops the build on an
    example that raises), and the page shows what the script printed."""
    out, _ = site
    page = out / "gallery" / f"{script.stem}.html"
    text = page.read_text()
    images = re.findall(r'<img[^>]+src="\.\./(_images/sphx_glr_' + script.stem
                        + r'_\d+\.png)"', text)
    assert images, f"{script.name}: no figure on its page"
    for img in images:
        png = out / img
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert "sphx-glr-script-out" in text, f"{script.name}: printed nothing"
    assert html.escape(script.stem) in (out / "gallery" / "index.html").read_text()


def test_the_gallery_holds_the_issue_s_examples():
    """A step steer, the thesis's integrated maneuver, FMVSS 126, ISO 3888-2 with the driver, a
    Monte-Carlo sweep on Dask, a .tir tire, the FMU in FMPy and a user controller."""
    assert {p.stem for p in GALLERY} >= {
        "plot_step_steer", "plot_integrated_maneuver", "plot_fmvss126", "plot_iso3888",
        "plot_monte_carlo_dask", "plot_tir_tire", "plot_fmu", "plot_user_controller"}
