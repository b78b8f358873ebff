"""Issue 14: the command line refuses bad paths in one line, SIGINT ends every subcommand with one
line and exit code 130 leaving no partial file, and a broken compiled-cache file is recovered
from automatically."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import fullcar
from fullcar import cli
from fullcar.cli import main

FULLCAR = str(Path(sys.executable).parent / "fullcar")


def _one_error_line(capsys, match: str) -> None:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fullcar: error: ") and match in err[0], err


def test_out_onto_a_file_or_an_impossible_path(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("mine")
    assert main(["plot", "tires", "--out", str(f)]) == 2
    _one_error_line(capsys, "is a file, not a folder")
    assert main(["plot", "tires", "--out", str(f / "sub")]) == 2
    _one_error_line(capsys, "cannot create the output folder")
    assert f.read_text() == "mine"


def test_empty_vehicle_name_is_refused(tmp_path, capsys):
    assert main(["run", "--maneuver", "step", "--vehicle", "", "--out", str(tmp_path)]) == 2
    _one_error_line(capsys, "--vehicle must name a preset")
    assert main(["stability-map", "--vehicle", "", "--out", str(tmp_path)]) == 2
    _one_error_line(capsys, "--vehicle must name a preset")


@pytest.mark.parametrize("command", ["list", "plot"])
def test_interrupt_in_quick_subcommands(monkeypatch, tmp_path, capsys, command):
    """`list` and `plot` finish in about a second: the interrupt is raised inside them."""
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, f"_cmd_{command}", interrupted)
    argv = ["list"] if command == "list" else ["plot", "tires", "--out", str(tmp_path / "o")]
    assert main(argv) == 130
    assert capsys.readouterr().err.strip().splitlines() == ["fullcar: interrupted"]


SWALLOWED = """
import gc, os, signal, sys, time
from fullcar import cli

class Swallows:  # an interrupt that lands in a __del__ is swallowed by Python
    def __del__(self):
        os.kill(os.getpid(), signal.SIGINT)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 0.2:  # the handler runs here, inside __del__
            pass

def command(args):
    Swallows()
    gc.collect()
    t0 = time.monotonic()
    while time.monotonic() - t0 < 5.0:  # a command that would run on
        pass
    print("ran to the end")
    return 0

cli._cmd_list = command
sys.exit(cli.main(["list"]))
"""


@pytest.mark.parametrize("repeat", [True, False])
def test_an_interrupt_swallowed_inside_a_finaliser_still_stops_the_command(repeat):
    """An interrupt landing in a ``__del__`` or weakref callback (Python prints "Exception
    ignored" and goes on) is raised again until main() catches it: one line, exit 130, and the
    command does not run to its end. Without the repetition (REPEAT_S = 1 hour) the same
    command runs on and exits 0 (seen once in the suite: `reproduce` finished after a
    swallowed interrupt)."""
    slow = "from fullcar import cli\ncli.REPEAT_S = 3600.0"
    code = SWALLOWED if repeat else SWALLOWED.replace("from fullcar import cli", slow)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60, preexec_fn=_default_sigint)
    if repeat:
        assert p.returncode == 130 and "ran to the end" not in p.stdout, (p.stdout, p.stderr)
        assert p.stderr.strip().splitlines() == ["fullcar: interrupted"], p.stderr
    else:
        assert p.returncode == 0 and "ran to the end" in p.stdout, (p.stdout, p.stderr)


def _default_sigint():
    """In the child before exec: SIGINT's default disposition, whatever the test run inherited
    (a background job of a non-interactive shell starts with SIGINT ignored, and an ignored
    signal stays ignored across exec)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _ignored_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _interrupt(argv, out: Path, *, wait_for: str | None = None, after: float = 3.0,
               disposition=_default_sigint):
    """Start ``fullcar argv`` (SIGINT in the child set by ``disposition``), wait for
    ``wait_for`` (a line on stdout, or ``".part"``: a temporary output file, i.e. in the middle
    of a write) or else ``after`` seconds (past the import), send SIGINT; returns (exit code,
    stderr lines)."""
    p = subprocess.Popen([FULLCAR, *argv, "--out", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, preexec_fn=disposition)
    try:
        if wait_for == ".part":
            t0 = time.monotonic()
            while not (out.exists() and any(f.suffix == ".part" for f in out.iterdir())):
                assert p.poll() is None and time.monotonic() - t0 < 120, "no write seen"
                time.sleep(0.01)
        elif wait_for is not None:
            for line in p.stdout:
                if wait_for in line:
                    break
            time.sleep(after)
        else:
            time.sleep(after)
        assert p.poll() is None, "finished before the interrupt"
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
    finally:
        p.kill()
    # on a cold compiled cache the run first says that it compiles (tests/test_cli.py)
    return p.returncode, [ln for ln in err.strip().splitlines()
                          if not ln.startswith("fullcar: compiling")]


def _no_partial_files(out: Path, complete=()):
    names = {f.name for f in out.iterdir()} if out.exists() else set()
    assert not [n for n in names if n.endswith(".part")], names
    for name in complete:
        assert name not in names, names


@pytest.mark.parametrize(("argv", "wait_for", "complete"), [
    (["run", "--maneuver", "sine", "--duration", "1200"], ".part",
     ["sine-steer_14dof_pacejka_none.csv", "sine-steer_14dof_pacejka_none.json"]),
    (["reproduce", "--quick"], "[1/", ["index.html", "metrics.json"]),
    (["stability-map", "--grid", "151x151"], None, ["stability_none.json"]),
])
def test_sigint_exits_130_with_one_line_and_no_partial_file(tmp_path, argv, wait_for,
                                                            complete):
    out = tmp_path / "out"
    code, err = _interrupt(argv, out, wait_for=wait_for)
    assert code == 130 and err == ["fullcar: interrupted"], (code, err)
    _no_partial_files(out, complete)


def test_an_ignored_sigint_stays_ignored(tmp_path):
    """Started with SIGINT ignored (a background job of a non-interactive shell, nohup), fullcar
    leaves it ignored, as Python does (docs/reliability.md): the interrupt does not stop it, a
    SIGTERM does."""
    p = subprocess.Popen([FULLCAR, "stability-map", "--grid", "151x151", "--out",
                          str(tmp_path / "out")], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True, preexec_fn=_ignored_sigint)
    try:
        time.sleep(3.0)
        assert p.poll() is None, "finished before the interrupt"
        p.send_signal(signal.SIGINT)
        time.sleep(1.5)
        assert p.poll() is None, "an ignored SIGINT stopped the run"
        p.terminate()
        assert p.wait(timeout=60) == -signal.SIGTERM
    finally:
        p.kill()


def test_interrupt_during_a_write_leaves_no_file(tmp_path):
    """The atomic writer removes its temporary file on KeyboardInterrupt and never creates the
    target, so nothing that looks complete is left."""
    from fullcar.fileio import atomic_path

    target = tmp_path / "signals.csv"
    with pytest.raises(KeyboardInterrupt), atomic_path(target) as tmp:
        tmp.write_text("time,yaw_rate\n0,0\n")
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []


def test_truncated_cache_file_is_recovered_with_one_warning(tmp_path):
    """Truncate the compiled loop's cache entry in a copy of the cache: the next run warns once,
    recompiles, gives the same answer, and the run after it is silent."""
    car = fullcar.vehicle("neutral")
    want = fullcar.simulate(car, fullcar.maneuvers.step_steer(duration=1.0))["yaw_rate"][-1]
    import numba.core.config as ncfg

    copy = tmp_path / "cache"
    shutil.copytree(ncfg.CACHE_DIR, copy)
    entries = sorted(copy.rglob("loop.run_single-*.nbc"))  # what a single run loads
    assert entries, "no cached loop kernel to break"
    for e in entries:
        e.write_bytes(e.read_bytes()[:1000])
    code = ("import fullcar; car = fullcar.vehicle('neutral'); "
            "r = fullcar.simulate(car, fullcar.maneuvers.step_steer(duration=1.0)); "
            "print(repr(float(r['yaw_rate'][-1])))")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(copy))
    for attempt in range(2):
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, timeout=300)
        assert p.returncode == 0, p.stderr
        assert float(p.stdout.strip()) == want
        warned = p.stderr.count("could not be loaded")
        assert warned == (1 if attempt == 0 else 0), p.stderr
