"""Declarations of every packed vector the compiled kernels read or write (the lowest layer).

Each vector is one :class:`~fullcar.layouts.core.Layout` table; the index constants, public
names and units are generated from it. ``plant``: model states, maneuver table, stage inputs,
auxiliary outputs; ``signals``: the logged signal row; ``control``: controller outputs,
parameters, memory and preview vectors; ``run``: run configuration, settings and the per-run
record. The packed vehicle parameters are declared beside the vehicle, in
:mod:`fullcar.params.packed`.
"""
