"""Standard test procedures with verdicts (../shared/procedures.md): so far FMVSS 126 / UN R140
(slowly increasing steer and sine with dwell), ISO 4138 (constant-speed method) and ISO 7401
(step and random input) and the NHTSA fishhook. Each
procedure returns a verdict dict (``pass`` and the standard's quantities);
:mod:`fullcar.report.procedure` writes its files."""

from .fishhook import fishhook
from .fmvss126 import fmvss126
from .iso4138 import iso4138
from .iso7401 import iso7401
from .swd import amplitude_series
from .swd import process_swd
from .swd import swd_profile

PROCEDURES = {"fmvss126": fmvss126, "iso4138": iso4138, "iso7401": iso7401,
              "fishhook": fishhook}
"""Procedures by the name ``fullcar test NAME`` takes."""

__all__ = ["PROCEDURES", "amplitude_series", "fishhook", "fmvss126", "iso4138", "iso7401",
           "process_swd", "swd_profile"]
