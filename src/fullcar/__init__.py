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


def _configure_numba_cache() -> None:
    """Point numba's on-disk cache at a folder keyed by a hash of fullcar's sources.

    Numba keys a cached kernel on its own file only, not on the functions it calls from other
    files; a folder per source hash makes any change recompile everything exactly once. Users may
    set NUMBA_CACHE_DIR (or FULLCAR_CACHE_DIR for the parent folder) themselves.
    """
    import hashlib
    import os
    from pathlib import Path

    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    root = Path(__file__).parent
    h = hashlib.sha1(__version__.encode())
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    base = Path(os.environ.get("FULLCAR_CACHE_DIR", Path.home() / ".cache" / "fullcar"))
    path = base / f"numba-{h.hexdigest()[:16]}"
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    try:
        import numba.core.config as ncfg

        ncfg.CACHE_DIR = str(path)
    except Exception:  # pragma: no cover - numba missing is reported by the imports below
        pass


_configure_numba_cache()

from . import analysis  # noqa: E402
from . import control  # noqa: E402
from . import maneuvers  # noqa: E402
from .params import ParameterError  # noqa: E402
from .params import Vehicle  # noqa: E402
from .params import load_vehicle  # noqa: E402
from .params import vehicle  # noqa: E402
from .sim import results as _results  # noqa: E402
from .sim.results import BatchResult  # noqa: E402
from .sim.results import Event  # noqa: E402
from .sim.results import SimResult  # noqa: E402
from .sim.runner import MODELS  # noqa: E402
from .sim.runner import Limits  # noqa: E402
from .sim.runner import max_stable_step  # noqa: E402
from .sim.runner import simulate  # noqa: E402
from .tires import TIRE_MODELS  # noqa: E402
from .tires import LinearTire  # noqa: E402
from .tires import Pacejka89  # noqa: E402


def _plot_result(res, names=None, *, ax=None):
    """:meth:`SimResult.plot`: the plotting layer, imported when first asked for."""
    from .plotting import plot_signals

    return plot_signals(res, names, ax=ax)


_results.set_plotter(_plot_result)

__all__ = [
    "MODELS",
    "TIRE_MODELS",
    "BatchResult",
    "Event",
    "Limits",
    "LinearTire",
    "Pacejka89",
    "ParameterError",
    "SimResult",
    "Vehicle",
    "__version__",
    "analysis",
    "control",
    "load_vehicle",
    "maneuvers",
    "max_stable_step",
    "simulate",
    "vehicle",
]
