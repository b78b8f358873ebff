"""Standard test procedures with verdicts (../shared/procedures.md): so far FMVSS 126 / UN R140
(slowly increasing steer and sine with dwell). Each procedure returns a verdict dict (``pass``
and the regulation's quantities); :mod:`fullcar.report.procedure` writes its files."""

from .fmvss126 import fmvss126
from .swd import amplitude_series
from .swd import process_swd
from .swd import swd_profile

PROCEDURES = {"fmvss126": fmvss126}
"""Procedures by the name ``fullcar test NAME`` takes."""

__all__ = ["PROCEDURES", "amplitude_series", "fmvss126", "process_swd", "swd_profile"]
