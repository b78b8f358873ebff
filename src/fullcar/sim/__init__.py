"""Simulation: the compiled loop composing plant, controller and maneuver (``loop``), its
integration step (``expstep``), inputs (``inputs``) and records (``record``); the Python entry
point ``simulate`` (``runner``), the cross-check integrators and the result objects."""
