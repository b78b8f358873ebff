"""Compiled controller step, called by the runner once per sample (held in between).

Controllers read the measured signal row (named ``G_*`` columns of :mod:`fullcar.sim.signals`), so
one implementation runs unchanged on every plant that provides those signals. They write their
commands into ``cout`` (layout ``O_*``) and keep memory in ``cs``.
"""

from __future__ import annotations

from numba import njit

# controller codes
CTRL_NONE = 0

# controller output layout
O_TORQUE = 0  # 4, wheel torque command, N m
O_FACT = 4  # 4, active suspension force command, N
O_YAW_RATE_REF = 8
O_SURFACE = 9
O_ROLL_REF = 10
O_PITCH_REF = 11
N_COUT = 12

N_CSTATE = 64  # controller memory per run
N_CPARAM = 64  # controller parameters per run (layout per controller)


@njit(cache=True)
def control_step(ctrl, t, dt, row, p, cp, cs, cout):
    """Update the held controller outputs ``cout`` from the measured signal ``row`` at time t."""
    if ctrl == CTRL_NONE:
        return
