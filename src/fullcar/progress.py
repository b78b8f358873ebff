"""Progress bars for long jobs (sweeps, stability maps, ``reproduce``): tqdm on standard
error when it is installed and standard error is a terminal (or when asked), nothing
otherwise; ``--quiet`` turns them off."""

from __future__ import annotations

import sys
from contextlib import contextmanager


class _Silent:
    """A bar that shows nothing."""

    def update(self, n: int = 1) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(total: int | None, desc: str, *, enabled: bool | None = None,
                 unit: str = "run"):
    """A bar over ``total`` steps (None: a counter): shown when ``enabled`` is True, or None
    and standard error is a terminal; ``update(n)`` and ``close()``."""
    if enabled is False or (enabled is None and not sys.stderr.isatty()):
        return _Silent()
    try:
        from tqdm import tqdm
    except ImportError:  # tqdm is optional (the dask extra)
        return _Silent()
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True)


_ACTIVE: list = []


@contextmanager
def activity(desc: str, *, enabled: bool | None = None, unit: str = " runs"):
    """A counter bar for a job of unknown length (a test procedure): every simulation finished
    inside the block advances it by its runs (:func:`tick`, called by ``fullcar.simulate``)."""
    bar = progress_bar(None, desc, enabled=enabled, unit=unit)
    _ACTIVE.append(bar)
    try:
        yield bar
    finally:
        _ACTIVE.pop()
        bar.close()


def tick(n: int = 1) -> None:
    """Advance the innermost :func:`activity` bar by n (nothing when none is open)."""
    if _ACTIVE:
        _ACTIVE[-1].update(n)
