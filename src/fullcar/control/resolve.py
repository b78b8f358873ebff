"""From what a user names (a controller name, an object or a list) to the controller code and the
packed per-run parameters the compiled loop reads."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..errors import InputTypeError
from ..layouts.control import CD_PATH_AT
from ..layouts.control import N_CE
from ..layouts.control import N_PATH
from .amc import AMC
from .amc_constrained import ConstrainedAMC
from .builtin import BuiltinController
from .builtin import PackContext
from .esc import ESC
from .esc import VARIANT_OF
from .step import CTRL_NONE

CONTROLLERS = {
    "none": "no controller (passive vehicle)",
    "esc": "production-style ESC: the thesis's sliding-mode demand with a stabilising "
           "sideslip term, activation thresholds, four-wheel brake allocation counting the "
           "lateral force a braked tire gives up, ABS-style slip control, brake actuator",
    "esc-smc": "the thesis's sliding-mode ESC as fullcar's main configuration runs it: "
               "variable-speed law, rear differential braking (eqs. 47-64), reference from the "
               "plant's tire, friction bound, slip limiter",
    "esc-cv": "the same with the constant-speed law (eqs. 65-67)",
    "esc-tv": "the same with torque vectoring: brake one rear wheel, drive the other",
    "amc": "attitude motion control within the suspension's travel: the thesis's LQ law with "
           "0.3 s deterministic preview (eqs. 68-80), eq. (80)'s targets governed to the travel "
           "and force limits, a 5 Hz actuator with rate and power limits",
    "amc-lq": "the thesis's LQ attitude control as the reproduction runs it: checked roll "
              "moment estimate, targets unshaped (up to 20 deg), ideal actuator",
    "esc+amc": "ESC and AMC integrated in the same loop (section 3.3); also esc-tv+amc, ...",
    "esc-thesis": "the thesis's ESC law: linear C_alpha reference, no bound, no slip control "
                  "(also esc-cv-thesis, esc-tv-thesis)",
    "amc-thesis": "the thesis's AMC: centripetal roll moment h_r m u r, attitude unshaped",
}
"""Controller names accepted by :func:`fullcar.simulate` with a one-line description."""

_THESIS_ESC = {"esc": "variable", "esc-cv": "constant", "esc-tv": "tv"}
"""The thesis's literal laws: esc-thesis (variable speed), esc-cv-thesis, esc-tv-thesis."""
SLOTS = ("esc", "amc", "driver")
"""Where a built-in controller's parameters sit in a run's controller vector, in this order:
"esc" the fixed head (``CE_*``, N_CE wide, zeros without an ESC: the AMC's block starts at
``CA_BASE``), "amc" after it (its block and variable tails), "driver" at the end (its path
table, then its block, whose ``CD_PATH_AT`` says where the path starts; docs/drivers.md)."""


def controllers_for(control, vehicle):
    """List of controller objects for a name, an object or a list of them."""
    items = control if isinstance(control, (list, tuple)) else [control]
    out = []
    for c in items:
        if isinstance(c, str):
            for part in c.split("+"):
                base = part.removesuffix("-thesis")
                thesis = base != part
                if thesis and base in _THESIS_ESC:
                    out.append(ESC.thesis(vehicle, _THESIS_ESC[base]))
                elif not thesis and base in VARIANT_OF:
                    out.append(ESC(vehicle, VARIANT_OF[base]))
                elif base == "amc":
                    out.append(AMC.thesis(vehicle) if thesis else ConstrainedAMC(vehicle))
                elif base == "amc-lq" and not thesis:
                    out.append(AMC(vehicle))
                else:
                    raise InputError(f"unknown control '{c}'; valid: {', '.join(CONTROLLERS)}")
        else:
            out.append(c)
    return out


def resolve_control(control, vehicles, *, model: str, dt: float, maneuver=None, statics=None,
                    tables=None, tire=None):
    """Compose the built-in controllers of ``control`` (names or objects, see
    :class:`~.builtin.BuiltinController`) through their protocol declarations alone: the
    controller code (the OR of their ``kernel`` bits), the parameter array (nb, ncp) (each
    one's :meth:`pack` in its ``slot``), the metadata string and, per run, the controller that
    repeats the run (``multipass``, the AMC's deterministic preview) or None.
    ``statics[b]`` = (x_s, x_t) static compressions of run b; ``tables[b]`` its deterministic
    preview table (None for the first pass); ``tire`` the simulation's (name, code, model)."""
    nb = len(vehicles)
    if control is None or control == "none":
        return CTRL_NONE, np.zeros((nb, 1)), "none", [None] * nb
    by_vehicle: dict = {}
    for v in vehicles:
        # one set of controller objects (and so one design) per distinct vehicle
        if id(v) not in by_vehicle:
            by_vehicle[id(v)] = _checked(controllers_for(control, v), model)
    ff: list = [None] * nb
    if tables is not None:
        # batch feed-forwards (the deterministic preview's), one call per controller object
        groups: dict = {}
        for b, v in enumerate(vehicles):
            for c in by_vehicle[id(v)]:
                if c.multipass and tables[b] is not None:
                    groups.setdefault(id(c), (c, []))[1].append(b)
        for c, idx in groups.values():
            for b, f in zip(idx, c.batch_feedforward([tables[b] for b in idx], dt),
                            strict=True):
                ff[b] = f
    heads, tails, passes = [], [], []
    code = CTRL_NONE
    memo: dict = {}  # what a controller packs alike for many runs (PackContext.once)
    for b, v in enumerate(vehicles):
        ctrls = by_vehicle[id(v)]
        ctx = PackContext(vehicle=v, dt=dt, model=model, maneuver=maneuver,
                          static=None if statics is None else statics[b],
                          table=None if tables is None else tables[b], feedforward=ff[b],
                          tire=tire, memo=memo)
        packed = {c.slot: c.pack(ctx) for c in ctrls}
        code = CTRL_NONE
        for c in ctrls:
            code |= c.kernel
        heads.append(np.concatenate([packed.get("esc", np.zeros(N_CE)),
                                     packed.get("amc", np.zeros(0))]))
        tails.append(packed.get("driver"))
        passes.append(next((c for c in ctrls if c.multipass), None))
    names = [c.describe() if hasattr(c, "describe") else c.name for c in ctrls]
    n = max(r.size for r in heads)
    rows = heads
    if any(t is not None for t in tails):
        # the driver's path table (padded to the batch's longest), then its block
        width = max(t[0].shape[0] for t in tails)
        rows = []
        for head, (path, blk) in zip(heads, tails, strict=True):
            pad = np.zeros((width, N_PATH))
            pad[: path.shape[0]] = path
            blk = blk.copy()
            blk[CD_PATH_AT] = n
            rows.append(np.concatenate([head, np.zeros(n - head.size), pad.ravel(), blk]))
    n = max(r.size for r in rows)
    cp = np.zeros((nb, n))
    for b, r in enumerate(rows):
        cp[b, : r.size] = r
    return code, cp, "+".join(names), passes


def _checked(ctrls, model: str) -> list:
    """The controllers, refused unless each is a built-in one, one per kernel, on a plant it
    runs on."""
    code = CTRL_NONE
    for c in ctrls:
        if not isinstance(c, BuiltinController):
            raise InputTypeError(f"control must be a name or a fullcar controller, got "
                                 f"{type(c).__name__}")
        if code & c.kernel:
            raise InputError(f"only one {c.kind} may be given")
        if model not in c.plants:
            raise InputError(f"the {c.kind} needs {c.needs}")
        code |= c.kernel
    return ctrls


def written_by(control, vehicle) -> dict:
    """Input name -> the built-in controller of ``control`` that writes it (their ``writes``
    declarations), for the check that a user controller writes none of them."""
    if control is None or control == "none":
        return {}
    return {w: c.kind for c in controllers_for(control, vehicle) if hasattr(c, "writes")
            for w in c.writes}
