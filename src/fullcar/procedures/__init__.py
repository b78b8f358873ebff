"""Standard test procedures with verdicts (docs/procedures.md): FMVSS 126 / UN R140
(slowly increasing steer and sine with dwell), ISO 3888-1 / -2 (lane changes with a driver in
the loop), ISO 4138 (constant speed and constant radius), ISO 7401 (step and random input) and
the NHTSA fishhook. Each procedure returns a :class:`Verdict` (``passed``, the standard's
quantities as a read-only mapping, the simulated runs, a one-line headline; ``to_json()``);
:mod:`fullcar.report.procedure` writes its files."""

from functools import partial

from .common import RunRecord
from .common import Verdict
from .fishhook import fishhook
from .fmvss126 import fmvss126
from .iso3888 import course
from .iso3888 import iso3888
from .iso4138 import iso4138
from .iso7401 import iso7401
from .swd import amplitude_series
from .swd import process_swd
from .swd import swd_profile

PROCEDURES = {"fmvss126": fmvss126,
              "iso3888-1": partial(iso3888, part=1), "iso3888-2": partial(iso3888, part=2),
              "iso4138": iso4138,
              "iso7401-step": partial(iso7401, parts=("step",)),
              "iso7401-frequency": partial(iso7401, parts=("frequency",)),
              "iso7401": iso7401, "fishhook": fishhook}
"""Procedures by the name ``fullcar test NAME`` takes (``iso7401`` runs both halves)."""

__all__ = ["PROCEDURES", "RunRecord", "Verdict", "amplitude_series", "course", "fishhook",
           "fmvss126", "iso3888", "iso4138", "iso7401", "process_swd", "swd_profile"]
