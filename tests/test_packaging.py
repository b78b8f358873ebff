"""The package as a user installs it: ``python -m build`` makes an sdist and a wheel whose
metadata pass ``twine check --strict``; the wheel holds every file of the package the
checkout tracks (the presets, the tire data, every module), declares its dependencies and
extras; installed into a new virtual environment it answers ``fullcar --version``,
``fullcar list`` and a short ``fullcar run`` from its own files, not from the checkout.

The new environment takes the wheel with ``--no-deps`` and borrows the test environment's
installed dependencies through a path file (offline and in seconds; pip does not read the
path files of a folder added that way, so the checkout's editable install stays invisible,
which the test checks)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import venv
import zipfile
from email.parser import Parser
from pathlib import Path

import pytest

import fullcar

ROOT = Path(__file__).resolve().parents[1]

pytest.importorskip("build", reason="the dev extra is not installed (pip install -e '.[dev]')")
pytest.importorskip("twine", reason="the dev extra is not installed")


def _tracked_package_files() -> set[str]:
    return {p[len("src/"):] for p in _tracked() if p.startswith("src/fullcar/")}


def _tracked() -> list[str]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0 or not out.stdout.strip():
        pytest.skip("not a git checkout")
    return out.stdout.split()


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """(wheel, sdist) built from a copy of the checkout's tracked files, as a fresh clone has
    them (no build folder or egg-info left by an earlier build, whose file list setuptools
    would reuse), so the wheel holds what the project's own configuration packs."""
    tree = tmp_path_factory.mktemp("clone")
    for name in _tracked():
        (tree / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, tree / name)
    out = tmp_path_factory.mktemp("dist")
    proc = subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out),
                           str(tree)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    (wheel,), (sdist,) = out.glob("*.whl"), out.glob("*.tar.gz")
    return wheel, sdist


@pytest.fixture(scope="module")
def installed(dist, tmp_path_factory):
    """A new virtual environment with the wheel installed: its bin folder."""
    env = tmp_path_factory.mktemp("env") / "venv"
    venv.EnvBuilder(with_pip=False).create(env)
    py = env / "bin" / "python"
    site = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()"
                           "['purelib'])"], capture_output=True, text=True, check=True)
    Path(site.stdout.strip(), "borrowed_dependencies.pth").write_text(
        sysconfig.get_paths()["purelib"] + "\n")
    proc = subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install",
                           "--no-deps", "--no-index", "-q", str(dist[0])],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return env / "bin"


def test_metadata_pass_twine_check(dist):
    proc = subprocess.run([sys.executable, "-m", "twine", "check", "--strict", *map(str, dist)],
                          capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.count("PASSED") == 2, proc.stdout + proc.stderr


def test_wheel_holds_every_tracked_package_file(dist):
    """Every tracked file under src/fullcar (modules, presets, .tir and coefficient files) is
    in the wheel, and nothing of the checkout beside them (tests, docs, caches)."""
    with zipfile.ZipFile(dist[0]) as z:
        names = set(z.namelist())
    package = {n for n in names if not n.split("/")[0].endswith(".dist-info")}
    tracked = _tracked_package_files()
    assert tracked <= package, sorted(tracked - package)
    assert not {n for n in package if "__pycache__" in n or n.endswith((".nbi", ".nbc"))}
    assert {"fullcar/params/presets/sedan.toml", "fullcar/tires/data/bnp1987_mf61.tir",
            "fullcar/tires/data/pacejka89.toml"} <= package
    with tarfile.open(dist[1]) as t:
        members = {m.split("/", 1)[1] for m in t.getnames() if "/" in m}
    assert {"LICENSE", "README.md", "pyproject.toml"} <= members
    assert {f"src/{p}" for p in tracked} <= members


def test_wheel_declares_dependencies_and_extras(dist):
    with zipfile.ZipFile(dist[0]) as z:
        meta_name = next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))
        meta = Parser().parsestr(z.read(meta_name).decode())
    assert meta["Name"] == "fullcar" and meta["Version"] == fullcar.__version__
    assert meta["Requires-Python"] == ">=3.11"
    assert set(meta.get_all("Provides-Extra")) >= {"pandas", "dask", "fmu", "all", "docs"}
    reqs = meta.get_all("Requires-Dist")
    base = {r.split(">")[0].split("[")[0].strip() for r in reqs if "extra ==" not in r}
    assert base == {"numpy", "scipy", "numba", "matplotlib"}
    for extra, needs in (("pandas", "pandas"), ("fmu", "pythonfmu"), ("fmu", "fmpy"),
                         ("dask", "dask"), ("dask", "pyarrow")):
        assert any(r.startswith(needs) and f'extra == "{extra}"' in r for r in reqs), extra


def test_installed_wheel_runs_from_its_own_files(installed, tmp_path):
    where = subprocess.run([str(installed / "python"), "-c",
                            "import fullcar; print(fullcar.__file__)"],
                           capture_output=True, text=True, check=True, cwd=tmp_path)
    assert Path(where.stdout.strip()).is_relative_to(installed.parent), where.stdout
    exe = str(installed / "fullcar")
    version = subprocess.run([exe, "--version"], capture_output=True, text=True, cwd=tmp_path)
    assert version.returncode == 0 and fullcar.__version__ in version.stdout + version.stderr
    listing = subprocess.run([exe, "list"], capture_output=True, text=True, cwd=tmp_path)
    assert listing.returncode == 0
    for name in ("sedan", "van", "bnp1987_mf61", "14dof", "combined", "esc+amc"):
        assert name in listing.stdout, name
    out = tmp_path / "run"
    run = subprocess.run([exe, "run", "--vehicle", "sedan", "--maneuver", "step",
                          "--speed-kph", "60", "--steer-deg", "1", "--duration", "1.5",
                          "--out", str(out)], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    summary = json.loads(next(out.glob("*.json")).read_text())
    assert summary, summary
    assert next(out.glob("*.csv")).stat().st_size > 1000
