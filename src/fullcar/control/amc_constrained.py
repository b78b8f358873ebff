"""The AMC a real car can carry (not in the thesis; docs/amc.md, "Within the travel"): the
thesis's LQ tracking law with preview, its eq. (80) targets governed to the suspension travel
and the actuator force, and an actuator with a lag, a force-rate and a power limit."""

from __future__ import annotations

import math

from ..errors import InputError
from .amc import AMC
from .amc_design import AMCWeights
from .amc_limits import Actuator

SLIDE_BETA_DEG = 4.0
SLIDE_YAW = 1.1
"""The forces fade out beyond |beta| = 4 deg or |u r| = 1.1 mu g (a yaw rate no tire can hold:
the car slides), to none at 1.5 times that (:func:`~.amc_limits.slide_gain`)."""
SLIDE_RETURN = 0.5
"""Once the slide is over, the force share comes back at 0.5 per second ..."""
SLIDE_RELEASE = 0.5
"""... and goes at most at 0.5 per second (2 s to none: a sudden release rolls the body out
of its lean, measured in docs/amc.md)."""
DEFAULT_ACTUATOR = Actuator()
"""The constrained AMC's default actuator (5 Hz, 40 kN/s, 3 kW per corner)."""
RIDE_WEIGHTS = AMCWeights(tire_defl=3e3)
"""The constrained AMC's default weights (docs/amc.md, "Within the travel")."""


class ConstrainedAMC(AMC):
    """:class:`AMC` within the travel: ``control="amc"``.

    Parameters
    ----------
    vehicle : Vehicle
        Its travel to the bump and rebound stops (``bump_travel_*``, ``rebound_travel_*``) and
        ``max_active_force`` bound the targets.
    travel_margin : float
        Share of the travel to the stops the governed steady state may use (0.8: a margin for
        the transients the steady-state governor does not see and for the design model's
        linear geometry; measured in docs/amc.md).
    weights : AMCWeights, optional
        Default :data:`RIDE_WEIGHTS`: the thesis AMC's weights with the tire-deflection weight
        lowered from 1e5 to 3e3 1/m^2, so that the AMC does not fight the road at wheel-hop
        frequencies (measured in docs/amc.md).
    actuator : Actuator or None
        The actuator model (default :class:`Actuator`\\ (): 5 Hz, 40 kN/s, 3 kW); None: ideal.
    **kwargs
        As :class:`AMC` (preview, moment estimate, ...).
    """

    governor = True

    def __init__(self, vehicle, *, travel_margin: float = 0.8, actuator=DEFAULT_ACTUATOR,
                 **kwargs):
        kwargs.setdefault("weights", RIDE_WEIGHTS)
        super().__init__(vehicle, **kwargs)
        if not (math.isfinite(travel_margin) and 0 < travel_margin <= 1):
            raise InputError(f"ConstrainedAMC: travel_margin = {travel_margin!r} is out of "
                             "range; allowed (0, 1]")
        if actuator is not None and not isinstance(actuator, Actuator):
            raise InputError(f"ConstrainedAMC: actuator = {actuator!r} must be an Actuator or "
                             "None (ideal)")
        self.travel_margin = float(travel_margin)
        self.slide_beta_deg = SLIDE_BETA_DEG
        self.slide_yaw = SLIDE_YAW
        self.slide_return = SLIDE_RETURN
        self.slide_release = SLIDE_RELEASE
        self.actuator = actuator

    reads = AMC.reads + ("beta", "u", "yaw_rate")

    def slide_thresholds(self) -> tuple[float, float, float, float]:
        """The slide fade: ``|beta|`` > ``slide_beta_deg`` or ``|u r|`` beyond ``slide_yaw``
        times the friction limit mu g (docs/amc.md); the forces come back at ``slide_return``
        per s."""
        return (math.radians(self.slide_beta_deg),
                self.slide_yaw * self.vehicle.friction * self.vehicle.gravity, self.slide_return,
                self.slide_release)

    def describe(self) -> str:
        act = self.actuator
        words = ("ideal actuator" if act is None else
                 f"actuator {act.bandwidth_hz:g} Hz, {act.force_rate / 1e3:g} kN/s, "
                 f"{act.power / 1e3:g} kW")
        return (super().describe()[:-1] + f"; targets governed to {self.travel_margin:g} of "
                f"the travel; {words})")
