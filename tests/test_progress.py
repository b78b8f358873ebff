"""Progress bars (fullcar.progress): shown only on a terminal or when asked, counting the runs
every simulation inside an activity finishes."""

from __future__ import annotations

import pytest

import fullcar
from fullcar import maneuvers as M
from fullcar.progress import activity
from fullcar.progress import progress_bar


def test_activity_counts_simulated_runs(capsys):
    pytest.importorskip("tqdm", reason="tqdm not installed")
    man = M.straight(duration=0.2)
    with activity("demo", enabled=True) as bar:
        fullcar.simulate([fullcar.vehicle("neutral")] * 3, man)
        fullcar.simulate(fullcar.vehicle("neutral"), man)
        assert bar.n == 4
    assert "demo: 4 runs" in capsys.readouterr().err
    fullcar.simulate(fullcar.vehicle("neutral"), man)  # no activity open: nothing breaks


def test_bars_are_off_when_not_a_terminal_or_quiet(capsys):
    for enabled in (None, False):  # pytest's stderr is not a terminal
        bar = progress_bar(10, "x", enabled=enabled)
        bar.update(3)
        bar.close()
    assert capsys.readouterr().err == ""
