"""Controllers: sliding-mode ESC (section 3.1) and LQ attitude motion control (section 3.2).

Modules: ``esc`` / ``esc_kernels`` (the ESC and its compiled law), ``amc`` / ``amc_kernels``
(the AMC's design and its compiled step), ``amc_constrained`` / ``amc_limits`` (the AMC within
the travel: travel governor, actuator), ``driver`` / ``driver_kernels`` (path-following
drivers and their speed control), ``preview`` / ``preview_kernels`` (the deterministic
preview), ``step`` (the per-sample dispatch), ``resolve`` (names and objects to packed
parameters), ``protocol`` (users' own controllers in the loop).
"""

from .amc import AMC
from .amc import AMCWeights
from .amc import DeterministicPreview
from .amc_constrained import RIDE_WEIGHTS
from .amc_constrained import ConstrainedAMC
from .amc_limits import Actuator
from .driver import Path
from .driver import PointFollower
from .driver import PreviewDriver
from .driver import SpeedControl
from .esc import ESC
from .esc import ESCGains
from .preview import deterministic_preview
from .protocol import WRITABLE
from .protocol import CompiledController
from .protocol import Controller
from .resolve import CONTROLLERS
from .resolve import resolve_control

__all__ = ["AMC", "CONTROLLERS", "ESC", "RIDE_WEIGHTS", "WRITABLE", "AMCWeights", "Actuator",
           "CompiledController", "ConstrainedAMC", "Controller", "DeterministicPreview",
           "ESCGains", "Path", "PointFollower", "PreviewDriver", "SpeedControl",
           "deterministic_preview", "resolve_control"]


