"""Controllers: sliding-mode ESC (section 3.1) and LQ attitude motion control (section 3.2).

Modules: ``esc`` / ``esc_kernels`` (the ESC and its compiled law), ``amc`` / ``amc_kernels``
(the AMC's design and its compiled step), ``preview`` / ``preview_kernels`` (the deterministic
preview), ``step`` (the per-sample dispatch), ``resolve`` (names and objects to packed
parameters).
"""

from .amc import AMC
from .amc import AMCWeights
from .esc import ESC
from .esc import ESCGains
from .preview import deterministic_preview
from .resolve import CONTROLLERS
from .resolve import resolve_control

__all__ = ["AMC", "CONTROLLERS", "ESC", "AMCWeights", "ESCGains", "deterministic_preview",
           "resolve_control"]
