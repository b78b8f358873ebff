"""Command line: tire figures, run, list, and output-folder safety."""

import json
import os
import subprocess
import sys

import pytest

from fullcar.cli import main


def _is_png(p, min_bytes=10_000):
    data = p.read_bytes()
    return data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > min_bytes


def test_plot_tires_writes_images(tmp_path):
    out = tmp_path / "tires"
    assert main(["plot", "tires", "--out", str(out)]) == 0
    files = sorted(out.glob("*.png"))
    assert {f.name for f in files} == {"fig09_tire_fx.png", "fig10_tire_fy.png",
                                       "tire_combined_envelope.png"}
    for f in files:
        assert _is_png(f)
    import matplotlib.image as mpimg

    img = mpimg.imread(files[0])
    assert img.shape[0] > 300 and img.std() > 0.05  # not a blank canvas


def test_existing_output_needs_force(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert main(["plot", "tires", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    assert (out / "keep.txt").read_text() == "mine"


def test_run_writes_csv_png_json(tmp_path):
    out = tmp_path / "run"
    rc = main(["run", "--maneuver", "step", "--speed-kph", "60", "--steer-deg", "0.5",
               "--duration", "2", "--out", str(out)])
    assert rc == 0
    stem = "step-steer_14dof_pacejka_none"
    assert (out / f"{stem}.csv").stat().st_size > 10_000
    assert _is_png(out / f"{stem}.png")
    summary = json.loads((out / f"{stem}.json").read_text())
    assert summary["model"] == "14dof" and summary["t_end_s"] == pytest.approx(2.0)


def test_run_unknown_names(tmp_path, capsys):
    assert main(["run", "--maneuver", "zigzag", "--out", str(tmp_path / "a")]) == 2
    assert "valid:" in capsys.readouterr().err
    assert main(["run", "--maneuver", "step", "--vehicle", "bus", "--out",
                 str(tmp_path / "b")]) == 2
    assert "oversteer" in capsys.readouterr().err


def test_run_event_exit_code(tmp_path, capsys):
    # 30 deg road-wheel steer at 120 km/h rolls the car past the 25 deg limit or lifts wheels
    rc = main(["run", "--maneuver", "step", "--speed-kph", "120", "--steer-deg", "30",
               "--tire", "linear", "--out", str(tmp_path / "c")])
    assert rc == 3
    assert "run stopped" in capsys.readouterr().err


def test_help_and_list_do_not_compile():
    code = ("from fullcar.cli import main; main(['list']); "
            "import fullcar.sim.loop as k, fullcar.tires.models as t; "
            "print('CLEAN' if not (k.run_batch.signatures or k.run_single.signatures "
            "or t._fx_loop.signatures) else 'COMPILED')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "14dof" in out.stdout and "CLEAN" in out.stdout
    h = subprocess.run([sys.executable, "-m", "fullcar.cli", "--help"], capture_output=True,
                       text=True, check=True)
    assert "reproduce" in h.stdout or "run" in h.stdout


HEAVY = ("scipy.signal", "scipy.stats", "scipy.optimize", "scipy.integrate", "scipy.linalg",
         "matplotlib", "pandas", "dask", "fmpy", "pythonfmu")


def test_import_and_help_do_not_import_heavy_libraries():
    """`import fullcar`, `fullcar --help` and `fullcar list` leave SciPy's signal, stats,
    optimize, integrate and linalg, matplotlib, pandas, dask and the FMU libraries unimported
    (each is imported where it is used; docs/performance.md, start-up); `import fullcar` and
    `--help` leave numba unimported too, and numba, once imported, uses fullcar's cache
    folder."""
    probe = f"import sys; print([m for m in {HEAVY!r} if m in sys.modules])"
    for pre in ("import fullcar",
                "import contextlib, io\nfrom fullcar.cli import main\n"
                "with contextlib.redirect_stdout(io.StringIO()), "
                "contextlib.suppress(SystemExit): main(['--help'])",
                "import contextlib, io\nfrom fullcar.cli import main\n"
                "with contextlib.redirect_stdout(io.StringIO()): main(['list'])"):
        out = subprocess.run([sys.executable, "-c", f"{pre}\n{probe}"], capture_output=True,
                             text=True, check=True)
        assert out.stdout.strip().splitlines()[-1] == "[]", (pre, out.stdout)
    # and the package root defers numba itself (and the layers with kernels) to first use
    for pre in ("import fullcar", "import contextlib, io\nfrom fullcar.cli import main\n"
                "with contextlib.redirect_stdout(io.StringIO()), "
                "contextlib.suppress(SystemExit): main(['--help'])"):
        code = f"{pre}\nimport sys; print('numba' in sys.modules)"
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True)
        assert out.stdout.strip().splitlines()[-1] == "False", (pre, out.stdout)
    code = ("import fullcar, sys; r = fullcar.simulate(fullcar.vehicle('neutral'), "
            "fullcar.maneuvers.step_steer(duration=1.0)); import numba.core.config as c; "
            "print(r.ok, c.CACHE_DIR == str(fullcar._cache.configure(fullcar.__version__)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["True", "True"], out.stdout  # the cache folder reached numba


def test_import_fullcar_has_no_side_effect_on_numba_or_the_environment():
    """``import fullcar`` sets no environment variable and leaves numba unimported; the
    compiled cache is set up by the first module with kernels (fullcar._jit, imported with the
    first public name that needs it), which points numba at fullcar's folder."""
    code = ("import os, sys; before = dict(os.environ); import fullcar; "
            "print(dict(os.environ) == before, 'numba' in sys.modules); "
            "import fullcar.sim.loop; import numba.core.config as c; "
            "print(c.CACHE_DIR == os.environ.get('NUMBA_CACHE_DIR') != None, "
            "'fullcar' in c.CACHE_DIR)")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.split() == ["True", "False", "True", "True"], out.stdout


def test_public_names_are_the_same_whatever_was_imported_first():
    """The lazily loaded public names are the documented objects whichever layer a user
    imports first: ``fullcar.sweep`` is the sweep function (it was the module
    ``fullcar.analysis.sweep`` after ``import fullcar.analysis``, whose layers ask the package
    root for ``maneuvers`` while half imported)."""
    check = ("import fullcar, inspect; "
             "print(inspect.isfunction(fullcar.sweep), inspect.isfunction(fullcar.simulate), "
             "inspect.ismodule(fullcar.maneuvers), inspect.isclass(fullcar.Vehicle))")
    for first in ("import fullcar.analysis", "from fullcar.analysis import monte_carlo",
                  "import fullcar.control", "import fullcar.maneuvers", "import fullcar"):
        out = subprocess.run([sys.executable, "-c", f"{first}\n{check}"], capture_output=True,
                             text=True, check=True)
        assert out.stdout.split() == ["True"] * 4, (first, out.stdout)


def test_stability_map_tire_option_reaches_the_map(tmp_path):
    """`fullcar stability-map --tire combined` maps with the combined-slip tire: its stable
    fraction is the API's with tire="combined" (not the pure-slip default's, which differs on
    this grid) and the summary names the tire."""
    import fullcar
    from fullcar.analysis import stability_map

    car = fullcar.vehicle("oversteer")
    out = tmp_path / "sm"
    assert main(["stability-map", "--grid", "7x7", "--tire", "combined", "--quiet",
                 "--out", str(out)]) == 0
    got = json.loads((out / "stability_none.json").read_text())
    want = {t: stability_map(car, grid=(7, 7), tire=t).stable_fraction
            for t in ("combined", "pacejka")}
    assert want["combined"] != want["pacejka"]
    assert got["tire"] == "combined" and got["stable_fraction"] == want["combined"]


def test_cold_cache_is_announced_once_and_warmup_fills_it(tmp_path, monkeypatch, capsys):
    """is_cold looks for the compiled loop in the cache folder; a command that simulates says
    once on stderr that it compiles when the cache is cold, and nothing when it is warm;
    `fullcar warmup` leaves the cache warm."""
    from fullcar import _cache

    root = _cache._STATE["root"]
    monkeypatch.setitem(_cache._STATE, "root", str(tmp_path))
    assert _cache.is_cold()
    (tmp_path / "sim").mkdir()
    (tmp_path / "sim" / "loop.run_single-111.py311.nbi").write_bytes(b"")
    assert not _cache.is_cold()
    monkeypatch.setitem(_cache._STATE, "root", root)
    argv = ["run", "--maneuver", "step", "--duration", "0.5", "--out"]
    for cold in (True, False):
        monkeypatch.setattr(_cache, "is_cold", lambda cold=cold: cold)
        assert main([*argv, str(tmp_path / f"o{cold}")]) == 0
        err = [ln for ln in capsys.readouterr().err.splitlines() if "compiling" in ln]
        assert len(err) == (1 if cold else 0), err
        # a refused input says its one line, not the notice (nothing compiles)
        assert main(["run", "--maneuver", "step", "--vehicle", "", "--out",
                     str(tmp_path / "r")]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1
    monkeypatch.undo()
    assert main(["warmup", "--quiet"]) == 0
    assert not _cache.is_cold()
