"""Step-by-step simulation (``fullcar.Stepper``; the FMU runs on it, docs/fmu.md): the same
compiled loop as :func:`fullcar.simulate` (:func:`~.loop.advance`), resumed from sample to
sample with inputs held over each step (a zero-order hold), with the same initial conditions
and controllers (built-in and users', :mod:`fullcar.control.protocol`). With the same
piecewise-constant inputs given to ``simulate`` as a table with steps (a time repeated) it
reproduces ``simulate`` bit for bit."""

from __future__ import annotations

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..layouts import run as LR
from ..layouts.plant import IN_MU
from ..layouts.plant import IN_ROAD
from ..layouts.plant import IN_STEER
from ..layouts.plant import IN_TORQUE
from ..layouts.plant import N_CORNERS
from ..layouts.plant import N_INPUT
from ..layouts.signals import INDEX
from ..layouts.signals import N_SIG
from ..maneuvers import straight
from ..models.dispatch import MODELS
from ..params import Vehicle
from .checks import DT
from .checks import NX
from .checks import Limits
from .inputs import Table
from .loop import RunData
from .loop import advance
from .loop import new_memory
from .loop import peek_row
from .plan import plan
from .plan import request
from .record import init_record

FOREVER = 2**62
"""Sample count of an open-ended run (a co-simulation ends when its host stops)."""


class Stepper:
    """A run advanced step by step: ``Stepper(vehicle, tire=, control=, model=, dt=, speed=,
    initial=)``, then ``set_inputs(...)`` and ``step(n)`` (n samples of ``dt``) as often as
    wanted; ``signals()`` is the signal row at the current time (named by
    :data:`fullcar.layouts.signals.INDEX`), ``signal(name)`` one of them. Inputs: road-wheel
    steer (rad), wheel torques (N m, fl fr rl rr), road height (m) and friction multipliers
    per corner. ``initial`` as in :func:`fullcar.simulate` (``speed``, ``lateral_velocity``,
    ``yaw_rate``, ``omega_<corner>`` or ``kappa_<corner>``; its speed overrides ``speed``, m/s);
    ``control`` any controller ``simulate`` accepts (an AMC previews by the rate of change:
    a stepped run has no maneuver to preview). An event (NaN, rollover, ...) stops the run:
    ``step`` then raises with its description."""

    def __init__(self, vehicle: Vehicle, *, tire=None, control=None, model: str = "14dof",
                 dt: float = 0.005, speed: float = 20.0, limits: Limits | None = None,
                 slip_speed: float = 2.0, initial: dict | None = None):
        if not isinstance(vehicle, Vehicle):
            raise InputError(f"Stepper: vehicle must be a fullcar Vehicle, got "
                             f"{type(vehicle).__name__}")
        if model not in MODELS:
            raise InputError(f"Stepper: model must be one of {', '.join(MODELS)}, got {model!r}")
        self.dt = DT.check("dt", dt, "Stepper")  # simulate's sample-period bound
        speed = Bound(0, 100, "m/s").check("speed", speed, "Stepper")
        # the plan simulate makes for one run of a straight maneuver at this speed (the same
        # packed vehicle, initial state, settings and controllers; the AMC measures from the
        # static compressions, eqs. 88-89), stepped instead of run through
        req = request(vehicle, straight(speed_kph=speed * 3.6, duration=1.0), initial,
                      model=model, tire=tire, control=control, dt=self.dt, log="full",
                      method="rk4", substeps=None, limits=limits, slip_speed=slip_speed)
        p = plan(req, stepped=True)
        self.vehicle, self.model = req.vehicles[0], model
        x0 = p.X0[0]
        self._settings = p.settings
        self._users = p.bound
        for u in self._users:
            if u.compiled:
                raise InputError("Stepper: a compiled controller runs in simulate's compiled "
                                 "loop; give the Stepper a Python controller")
            u.reset()
        self.meta = {k: p.meta[k] for k in ("vehicle", "tire", "control", "model")}
        ctrl, cp, code = p.ctrl_code, p.CP, req.tire_spec[1]
        self._cfg = LR.RUN_CONFIG.pack({"model": MODELS[model], "tire": code, "ctrl": ctrl,
                                        "nsub": 0, "nout": FOREVER, "dec": 0}).astype(np.int64)
        (params,) = cp
        self._data = RunData(p.P[0], req.tire_spec[2].coefficients, p.lin, params)
        self.x = x0.copy()
        self._mem = new_memory(self.x.size)
        self._rec = np.empty(LR.N_RECORD)
        init_record(self._rec, FOREVER)
        self.k = 0
        self._row = np.full(N_INPUT, 0.0)
        self._row[IN_MU : IN_MU + N_CORNERS] = 1.0
        self._road0 = np.zeros(N_CORNERS)  # road height at the start of the step
        self.event = ""

    @property
    def time(self) -> float:
        """Current time, s (samples taken times dt)."""
        return self.k * self.dt

    def set_inputs(self, *, steer=None, torque=None, road=None, mu=None) -> None:
        """Hold these inputs from now on: road-wheel steer (rad), torque (4,) N m, friction
        multipliers (4,); road height (4,) m reached at the end of the next step (the road is
        ramped to it over the step); None keeps the current value."""
        for value, col, width in ((steer, IN_STEER, 1), (torque, IN_TORQUE, N_CORNERS),
                                  (road, IN_ROAD, N_CORNERS), (mu, IN_MU, N_CORNERS)):
            if value is not None:
                v = np.broadcast_to(np.asarray(value, dtype=float), (width,))
                if not np.all(np.isfinite(v)):
                    raise InputError(f"Stepper: input {v!r} must be finite")
                self._row[col : col + width] = v

    def _table(self, n: int):
        """The step's two-row table: inputs held, the road ramped from its height at the start
        to the one set for the end."""
        t0 = self.time
        first = self._row.copy()
        first[IN_ROAD : IN_ROAD + N_CORNERS] = self._road0
        return Table(np.array([t0, t0 + max(n, 1) * self.dt]), np.vstack([first, self._row]))

    def step(self, n: int) -> None:
        """Advance n >= 1 samples with the held inputs."""
        if self.event:
            raise InputError(f"Stepper: the run stopped at {self.event}")
        out = np.empty((1, N_SIG))  # nothing logged (dec = 0): signals() gives the rows
        xout = np.empty((1, self.x.size))
        table = self._table(n)
        if self._users:
            ok = True
            for k in range(self.k, self.k + n):
                due = [u for u in self._users if k % u.period == 0]
                if due:
                    row = peek_row(self._cfg, k * self.dt, self.x, self._data, table,
                                   self._mem)
                    for u in due:
                        u.sample(k * self.dt, row, self._mem.cout)
                ok = advance(k, k + 1, self._cfg, self._settings, self.x, self._data, table,
                             self._mem, out, xout, self._rec)
                if not ok:
                    break
        else:
            ok = advance(self.k, self.k + n, self._cfg, self._settings, self.x, self._data,
                         table, self._mem, out, xout, self._rec)
        if not ok:
            self.k = int(self._rec[LR.E_NVALID]) - 1
            self.event = (f"t = {self._rec[LR.E_TIME]:.4g} s: "
                          f"{LR.EVENT_KINDS[int(self._rec[LR.E_KIND])]}")
            raise InputError(f"Stepper: the run stopped at {self.event}")
        self.k += n
        self._road0 = self._row[IN_ROAD : IN_ROAD + N_CORNERS].copy()

    def signals(self) -> np.ndarray:
        """The signal row (N_SIG,) at the current time with the held inputs (a copy)."""
        tt, _ = self._table(1)
        held = self._row.copy()
        held[IN_ROAD : IN_ROAD + N_CORNERS] = self._road0  # now, the road is where it was
        rows = np.vstack([held, held])
        return peek_row(self._cfg, self.time, self.x, self._data, Table(tt, rows), self._mem).copy()

    def signal(self, name: str) -> float:
        """One signal at the current time, by name (``yaw_rate``, ``fz_fl``, ...)."""
        return float(self.signals()[INDEX[name]])

    def state(self) -> np.ndarray:
        """The state vector (a copy), layout of the model (``NX``)."""
        return self.x.copy()

    def __repr__(self) -> str:
        return (f"Stepper({self.meta['vehicle']}, {self.model}, t = {self.time:g} s, "
                f"{NX[self.model]} states)")
