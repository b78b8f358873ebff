"""fullcar's own controllers on the controller protocol (:mod:`.protocol`): each declares what it
reads and writes, its sample period, the compiled kernel that runs it and where its packed
parameters sit, so that :func:`fullcar.control.resolve_control` composes any of them through
these declarations alone (it knows no controller class)."""

from __future__ import annotations

from dataclasses import dataclass

from ..layouts.core import CORNERS

TORQUES = tuple(f"torque_{c}" for c in CORNERS)
FORCES = tuple(f"fact_{c}" for c in CORNERS)
DRIVES = tuple(f"drive_{c}" for c in CORNERS)


@dataclass(frozen=True)
class PackContext:
    """What a controller's parameters may depend on, for one run: the vehicle, the sample
    period dt (s), the plant model, the maneuver, the static compressions (x_s, x_t) (4,) m
    each (14-DOF) or None, the deterministic preview table of this pass (or None), its
    feed-forward (from :meth:`BuiltinController.batch_feedforward`, or None), the
    simulation's tire (name, code, model) and ``memo``, a dictionary shared by the runs of one
    composition (:meth:`once`)."""

    vehicle: object
    dt: float
    model: str
    maneuver: object = None
    static: tuple | None = None
    table: object = None
    feedforward: object = None
    tire: tuple | None = None
    memo: dict | None = None

    def once(self, key, make):
        """``make()``, computed once per composition for a hashable ``key`` that names everything
        the value depends on that can differ between the runs of one composition (dt, model,
        maneuver and tire cannot; the vehicle, the statics, the table can); without a memo,
        computed each time. The value is shared between runs: callers must not change it."""
        if self.memo is None:
            return make()
        if key not in self.memo:
            self.memo[key] = make()
        return self.memo[key]


class BuiltinController:
    """The protocol's declarations of a built-in controller (class attributes):

    - ``reads`` / ``writes``: fullcar signal names read, inputs written (``drive_<corner>``:
      the driver's speed-control torques, added beside the wheel torques);
    - ``dt`` = None: sampled every sample of the simulation;
    - ``kernel``: its bit of the compiled loop's controller code (:mod:`.step`);
    - ``slot``: where its parameters sit in the run's controller vector (``SLOTS`` of
      :mod:`.resolve`: "esc" the fixed head, "amc" after it, "driver" the tail);
    - ``kind`` (in messages), ``plants`` (the models it runs on) and ``needs`` (said when the
      model is another);
    - ``multipass``: True when the run must be repeated (the AMC's deterministic preview).

    and :meth:`pack` (its parameters for one run)."""

    reads: tuple = ()
    writes: tuple = ()
    dt = None
    kernel = 0
    slot = ""
    kind = ""
    plants: tuple = ("14dof", "7dof-h", "7dof-v")
    needs = ""
    multipass = False

    def pack(self, ctx: PackContext):  # pragma: no cover - interface
        """Parameters for the run of ``ctx``: an array (N,) for the "esc" and "amc" slots; for
        the "driver" slot (path table (n, N_PATH), block (N_CD,))."""
        raise NotImplementedError

    def batch_feedforward(self, tables, dt: float):
        """Per-run feed-forward computed for all runs of this object at once (one compiled
        call), given their preview tables; None: the controller has none."""
        return None
