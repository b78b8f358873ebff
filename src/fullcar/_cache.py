"""The on-disk cache of fullcar's compiled kernels: where it lives, and recovery from a broken one.

Numba keys a cached kernel on its own file only, not on the functions it calls from other files;
a folder per hash of fullcar's sources makes any change recompile everything exactly once, and a
new folder prunes the folders of older sources not used for :data:`STALE_DAYS` days.

A cache file that cannot be loaded (truncated by a full disk or a killed copy, corrupted, written
by an incompatible build) would otherwise fail every later run with a raw ``UnpicklingError``.
:func:`install_recovery` wraps numba's cache loader for fullcar's folder only: a file that fails
to load is removed, the kernel recompiles and saves a fresh entry, and one warning says so.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import sys
import time
import warnings
from pathlib import Path

STALE_DAYS = 30
"""Cache folders of other fullcar sources unused for this many days are removed."""

_STATE = {"root": None, "warned": False}


def configure(version: str) -> Path:
    """Point numba's cache at ``FULLCAR_CACHE_DIR`` (default ``~/.cache/fullcar``) /
    ``numba-<hash of the sources>`` unless NUMBA_CACHE_DIR is set; returns the folder."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        path = Path(os.environ["NUMBA_CACHE_DIR"])
    else:
        root = Path(__file__).parent
        h = hashlib.sha1(version.encode())
        for f in sorted(root.rglob("*.py")):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
        base = Path(os.environ.get("FULLCAR_CACHE_DIR", Path.home() / ".cache" / "fullcar"))
        path = base / f"numba-{h.hexdigest()[:16]}"
        if not path.exists():
            _prune(base, keep=path)
        os.environ["NUMBA_CACHE_DIR"] = str(path)
    # numba reads NUMBA_CACHE_DIR when it is imported; one imported already is told directly
    # (importing it here would cost every `import fullcar` 0.3-0.5 s)
    ncfg = sys.modules.get("numba.core.config")
    if ncfg is not None:
        ncfg.CACHE_DIR = str(path)
    _STATE["root"] = str(path.resolve())
    return path


COLD_START_S = 70
"""About how long the one-time compilation of the simulation kernels takes on the 2-core
development machine, s (docs/performance.md, cold start)."""


def is_cold() -> bool:
    """True when the compiled simulation loop of these sources is not in the cache yet (its
    first run compiles it, about :data:`COLD_START_S` s)."""
    if _STATE["root"] is None:  # no kernel imported yet: the folder it will use
        from ._version import __version__

        configure(__version__)
    return not any(Path(_STATE["root"]).rglob("loop.run_single-*.nbi"))


_NOTICE: dict = {"hook": None}


def set_compile_notice(hook) -> None:
    """Have ``hook()`` called once, just before the first simulation of this process starts, if
    the compiled loop is not cached yet (the command line's one-line notice); None: no notice."""
    _NOTICE["hook"] = hook


def compile_notice() -> None:
    """Called by the simulation entry points after their inputs are checked: the notice of
    :func:`set_compile_notice`, at most once per process, only on a cold cache."""
    hook = _NOTICE["hook"]
    if hook is not None:
        _NOTICE["hook"] = None
        if is_cold():
            hook()


def _prune(base: Path, keep: Path) -> None:
    """Remove ``base/numba-*`` folders other than ``keep`` not modified for STALE_DAYS."""
    if not base.is_dir():
        return
    old = time.time() - STALE_DAYS * 86400.0
    for d in base.glob("numba-*"):
        with contextlib.suppress(OSError):
            if d != keep and d.is_dir() and d.stat().st_mtime < old:
                shutil.rmtree(d, ignore_errors=True)


def _ours(cache) -> bool:
    root = _STATE["root"]
    try:
        return root is not None and os.path.realpath(cache.cache_path).startswith(root)
    except Exception:  # pragma: no cover - an unexpected cache object: leave it to numba
        return False


def _discard(cache) -> list[str]:
    """Remove the index and data files of one kernel's cache entry; returns their names."""
    cf = getattr(cache, "_cache_file", None)
    index = getattr(cf, "_index_path", None)
    removed = []
    if index is None:  # pragma: no cover - unknown numba internals: clear the whole folder
        shutil.rmtree(cache.cache_path, ignore_errors=True)
        return [str(cache.cache_path)]
    stem = os.path.basename(index)[: -len(".nbi")]
    folder = os.path.dirname(index)
    for name in os.listdir(folder):
        if name == os.path.basename(index) or (name.startswith(stem + ".") and
                                               name.endswith(".nbc")):
            with contextlib.suppress(OSError):
                os.unlink(os.path.join(folder, name))
                removed.append(name)
    return removed


def _inside(path: str, root: Path) -> bool:
    try:
        Path(path).resolve().relative_to(root)
        return True
    except (ValueError, OSError):
        return False


def install_locator() -> bool:
    """Put a locator for fullcar's own kernels first in numba's list: a kernel's cache entry
    lives in ``<cache dir>/fullcar/<its package folder>`` instead of a folder named by the hash
    of the source file's absolute path, so that a fresh clone or a new virtual environment of
    the same sources (the cache folder is per hash of those sources, :func:`configure`; numba
    checks each file's content hash) loads what an earlier one compiled. Files outside the
    package and a numba without the hook keep numba's own locators; returns whether it is
    installed."""
    try:
        from numba.core import caching
        from numba.core import config
    except Exception:  # pragma: no cover
        return False
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl", None)
    base = getattr(caching, "UserProvidedCacheLocator", None)
    classes = getattr(impl, "_locator_classes", None)
    if base is None or not isinstance(classes, list):  # pragma: no cover - other numba
        return False
    if any(getattr(c, "_fullcar", False) for c in classes):
        return True
    package = Path(__file__).parent.resolve()

    class FullcarLocator(base):
        """numba's user-provided-directory locator with a path relative to the package."""

        _fullcar = True

        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            rel = Path(py_file).resolve().parent.relative_to(package)
            self._cache_path = os.path.join(config.CACHE_DIR, "fullcar", *rel.parts)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not config.CACHE_DIR or not _inside(py_file, package):
                return None
            return super().from_function(py_func, py_file)

    classes.insert(0, FullcarLocator)
    return True


def install_recovery() -> bool:
    """Wrap ``numba.core.caching.Cache.load_overload`` so that a fullcar cache entry that fails
    to load is removed and recompiled with one warning (other packages' caches untouched).
    Returns False when this numba has no such hook (then nothing is changed)."""
    try:
        from numba.core import caching
    except Exception:  # pragma: no cover
        return False
    cls = getattr(caching, "Cache", None)
    orig = getattr(cls, "load_overload", None)
    if orig is None or getattr(orig, "_fullcar_recovery", False):
        return orig is not None

    def load_overload(self, sig, target_context):
        try:
            return orig(self, sig, target_context)
        except Exception as e:
            if not _ours(self):
                raise
            removed = _discard(self)
            if not _STATE["warned"]:
                _STATE["warned"] = True
                warnings.warn(
                    f"fullcar: compiled cache entry {', '.join(removed) or '?'} in "
                    f"{self.cache_path} could not be loaded ({type(e).__name__}: {e}); removed "
                    "it, recompiling (this happens once)", RuntimeWarning, stacklevel=2)
            return None

    load_overload._fullcar_recovery = True
    cls.load_overload = load_overload
    return True
