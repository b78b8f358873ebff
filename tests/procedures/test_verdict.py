"""Every procedure returns a typed Verdict (procedures/common.py): a read-only mapping of the
standard's quantities, ``passed``, the runs kept apart from the JSON, a headline the command
line prints as it is."""

from __future__ import annotations

import inspect
import json
import math

import numpy as np
import pytest

from fullcar import procedures as P
from fullcar.procedures import RunRecord
from fullcar.procedures import Verdict


def test_every_procedure_returns_a_verdict():
    for fn in (P.fmvss126, P.iso3888, P.iso4138, P.iso7401, P.fishhook):
        assert inspect.signature(fn).return_annotation in (Verdict, "Verdict"), fn.__name__


def test_verdict_reads_as_a_mapping_and_writes_json_without_its_runs():
    rec = RunRecord("sis_ccw_1", object(), np.zeros(3), {"pass": True})
    v = Verdict("demo", {"procedure": "demo", "pass": False, "worst": math.nan,
                         "rows": [{"x": math.inf}], "pair": (1.0, math.nan)}, [rec],
                headline="worst = nan")
    assert not v.passed and v["worst"] != v["worst"] and list(v)[:2] == ["procedure", "pass"]
    assert len(v) == 5 and v.runs == [rec] and v.note == ""
    with pytest.raises(TypeError):
        v["pass"] = True  # read-only
    back = json.loads(v.to_json())
    assert back == {"procedure": "demo", "pass": False, "worst": None, "rows": [{"x": None}],
                    "pair": [1.0, None]}
    assert "runs" not in back and math.isnan(v["worst"])  # the data keep their NaN


def test_the_command_line_prints_the_headline(tmp_path, capsys):
    from fullcar.cli import main

    code = main(["test", "iso4138", "--vehicle", "neutral", "--out", str(tmp_path / "o")])
    line = capsys.readouterr().out.strip().splitlines()[-1]
    v = json.loads((tmp_path / "o" / "verdict.json").read_text())
    assert code == 0 and line.startswith("iso4138: pass (understeer gradient ")
    assert f"{v['understeer_gradient_deg_per_g']:.3f} deg/g)" in line
