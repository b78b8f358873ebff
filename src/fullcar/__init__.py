"""fullcar: 14-DOF nonlinear full-vehicle dynamics with integrated electronic stability control
and attitude motion control.

Public API (everything else is internal)::

    import fullcar
    car = fullcar.vehicle("neutral")
    man = fullcar.maneuvers.step_steer(speed_kph=60, steer_deg=0.5)
    res = fullcar.simulate(car, man, model="14dof", tire="pacejka")
    res["yaw_rate"]

This module is the top of the layers (docs/architecture.md): it may import any of them, and
none of them imports it.
"""

from ._version import __version__
from .errors import FileError  # noqa: E402
from .errors import FullcarError  # noqa: E402
from .errors import InputError  # noqa: E402
from .sim import results as _results  # noqa: E402  (light: numpy and the layouts)


def _plot_result(res, names=None, *, ax=None, label=None):
    """:meth:`SimResult.plot`: the plotting layer, imported when first asked for."""
    from .plotting import plot_signals

    return plot_signals(res, names, ax=ax, label=label)


def _load() -> None:
    """Import the public API into this module (on the first use of any of its names, so that
    ``import fullcar`` and ``fullcar --help`` do not import numba and the layers with kernels;
    docs/performance.md, start-up)."""
    from . import analysis
    from . import control
    from . import maneuvers
    from .analysis.sweep import sweep
    from .control.protocol import CompiledController
    from .control.protocol import Controller
    from .params import ParameterError
    from .params import Vehicle
    from .params import load_vehicle
    from .params import vehicle
    from .sim.results import BatchResult
    from .sim.results import Event
    from .sim.results import SimResult
    from .sim.runner import MODELS
    from .sim.runner import Limits
    from .sim.runner import max_stable_step
    from .sim.runner import simulate
    from .sim.stepper import Stepper
    from .tires import TIRE_MODELS
    from .tires import LinearTire
    from .tires import MagicFormula
    from .tires import Pacejka89

    globals().update({
        "analysis": analysis, "control": control, "maneuvers": maneuvers, "sweep": sweep,
        "CompiledController": CompiledController, "Controller": Controller,
        "ParameterError": ParameterError, "Vehicle": Vehicle, "load_vehicle": load_vehicle,
        "vehicle": vehicle, "BatchResult": BatchResult, "Event": Event, "SimResult": SimResult,
        "MODELS": MODELS, "Limits": Limits, "max_stable_step": max_stable_step,
        "simulate": simulate, "Stepper": Stepper, "TIRE_MODELS": TIRE_MODELS,
        "LinearTire": LinearTire, "MagicFormula": MagicFormula, "Pacejka89": Pacejka89})


_results.set_plotter(_plot_result)
_LOADING = []


_SUBPACKAGES = frozenset({"analysis", "control", "maneuvers"})


def __getattr__(name: str):
    # a subpackage is imported alone: a layer's own "from .. import maneuvers" asks for it
    # here while that layer is half imported, and loading the whole API then would bind names
    # the half-imported layer does not have yet (fullcar.sweep became the module, not the
    # function, after "import fullcar.analysis")
    if name in _SUBPACKAGES and not _LOADING:
        _LOADING.append(name)
        try:  # (the nested look-up that "from . import" makes answers "absent", see below)
            if name == "analysis":
                from . import analysis as module
            elif name == "control":
                from . import control as module
            else:
                from . import maneuvers as module
        finally:
            _LOADING.clear()
        return module
    # while _load runs, "from . import analysis" asks for the attribute before importing the
    # submodule: answer "absent" then, so that the import goes on
    if name in _LAZY and not _LOADING:
        _LOADING.append(name)
        try:
            _load()
        finally:
            _LOADING.clear()
        return globals()[name]
    raise AttributeError(f"module 'fullcar' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))


def export_fmu(vehicle="neutral", out="fullcar.fmu", **kwargs):
    """Export ``vehicle`` as an FMI 2.0 co-simulation FMU (:func:`fullcar.fmu.export_fmu`;
    needs the ``fullcar[fmu]`` extra)."""
    from .fmu import export_fmu as _export

    return _export(vehicle, out, **kwargs)


__all__ = [
    "MODELS",
    "TIRE_MODELS",
    "BatchResult",
    "CompiledController",
    "Controller",
    "Event",
    "FileError",
    "FullcarError",
    "InputError",
    "Limits",
    "LinearTire",
    "MagicFormula",
    "Pacejka89",
    "ParameterError",
    "SimResult",
    "Stepper",
    "Vehicle",
    "__version__",
    "analysis",
    "control",
    "export_fmu",
    "load_vehicle",
    "maneuvers",
    "max_stable_step",
    "simulate",
    "sweep",
    "vehicle",
]

_LAZY = frozenset(__all__) - {"FileError", "FullcarError", "InputError", "__version__",
                              "export_fmu"}
"""Public names imported on first use (:func:`_load`)."""
