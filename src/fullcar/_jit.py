"""numba's ``njit`` and ``prange`` as fullcar's kernels use them, imported through this module so
that the compiled cache is set up once, when the first module with kernels is imported (not by
``import fullcar``, which touches neither numba nor the environment): the cache folder per hash
of the sources (:func:`fullcar._cache.configure`), the locator that finds a kernel's entry by
its place in the package, not by the package's absolute path, so identical sources in another
folder or virtual environment reuse it (:func:`fullcar._cache.install_locator`), and the
recovery from a broken cache file (:func:`fullcar._cache.install_recovery`), before any kernel
is decorated or loaded."""

from __future__ import annotations

from . import _cache
from ._version import __version__

_cache.configure(__version__)
_cache.install_locator()
_cache.install_recovery()

from numba import njit  # noqa: E402
from numba import prange  # noqa: E402

__all__ = ["njit", "prange"]
