"""fullcar: 14-DOF nonlinear full-vehicle dynamics with integrated electronic stability control
and attitude motion control.

Public API (everything else is internal)::

    import fullcar
    car = fullcar.vehicle("neutral")
    man = fullcar.maneuvers.step_steer(speed_kph=60, steer_deg=0.5)
    res = fullcar.simulate(car, man, model="14dof", tire="pacejka")
    res["yaw_rate"]
"""

__version__ = "0.1.0"

from . import maneuvers  # noqa: E402
from .params import ParameterError, Vehicle, load_vehicle, vehicle  # noqa: E402
from .sim.results import BatchResult, Event, SimResult  # noqa: E402
from .sim.runner import MODELS, Limits, max_stable_step, simulate  # noqa: E402
from .tires import TIRE_MODELS, LinearTire, Pacejka89  # noqa: E402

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
    "load_vehicle",
    "maneuvers",
    "max_stable_step",
    "simulate",
    "vehicle",
]
