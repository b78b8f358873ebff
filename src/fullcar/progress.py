"""Progress bars for long jobs (sweeps, stability maps, ``reproduce``): tqdm on standard
error when it is installed and standard error is a terminal (or when asked), nothing
otherwise; ``--quiet`` turns them off."""

from __future__ import annotations

import sys


class _Silent:
    """A bar that shows nothing."""

    def update(self, n: int = 1) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(total: int, desc: str, *, enabled: bool | None = None, unit: str = "run"):
    """A bar over ``total`` steps: shown when ``enabled`` is True, or None and standard error
    is a terminal; ``update(n)`` and ``close()``."""
    if enabled is False or (enabled is None and not sys.stderr.isatty()):
        return _Silent()
    try:
        from tqdm import tqdm
    except ImportError:  # tqdm is optional (the dask extra)
        return _Silent()
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True)
