"""Cold-start guard: the plants, tires and input interpolation compile once per process, whatever
constants the call sites pass. numba specialises a function on literal arguments, so without
the ``bool()`` / ``int()`` in :func:`fullcar.models.dispatch.rhs` and
:func:`fullcar.sim.inputs.stage_inputs` the 14-DOF right-hand side and everything below it was
compiled three times (~10 s of a 40 s cold start). Runs in a fresh process with an empty
compile cache, so that the signatures are those compiled, not loaded."""

from __future__ import annotations

import json
import os
import subprocess
import sys

CODE = """
import json
import numpy as np
from numba import njit
from fullcar.models import dispatch, full14, horizontal7, corner
from fullcar.tires import kernels
from fullcar.sim import inputs

@njit
def calls(go, tire, x, s, p, tc, lin, dx, aux, tt, tab, cout):
    # the flag combinations of the loop (sim/loop.py, sim/expstep.py); compiled, not run
    if not go:
        return
    for model in (0, 1):
        dispatch.rhs(model, x, s, p, tire, tc, lin, dx, aux, False, True)
        dispatch.rhs(model, x, s, p, tire, tc, lin, dx, aux, True, True)
        dispatch.rhs(model, x, s, p, tire, tc, lin, dx, aux)
    h = inputs.stage_inputs(0.0, tt, tab, 0, cout, s)
    inputs.stage_inputs_left(0.0, tt, tab, h, cout, s)

z = np.zeros
calls(False, 2, z(27), z(64), z(400), z(64), z((16, 16)), z(27), z(200), z(2), z((2, 16)), z(32))
funcs = {"rhs14": full14.rhs14, "rhs7h": horizontal7.rhs7h,
         "corner_tires": corner.corner_tires, "other_forces_slope": kernels.other_forces_slope,
         "stage_values": inputs.stage_values}
print(json.dumps({k: [str(s) for s in f.signatures] for k, f in funcs.items()}))
"""


def test_kernels_compile_once_per_process(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, env=env,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    sigs = json.loads(out.stdout.strip().splitlines()[-1])
    for name, s in sigs.items():
        assert len(s) == 1, f"{name} compiled {len(s)} times: {s}"
        assert "Literal" not in s[0], f"{name} specialised on a literal: {s[0]}"
