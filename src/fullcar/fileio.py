"""Files in and out: every output is written atomically (a temporary file in the same folder,
then :func:`os.replace`), so an interrupted run leaves either the old file, the complete new one
or nothing; every input file is read with its decoding and OS errors turned into a
:class:`~fullcar.errors.FileError` that names the file."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from .errors import FileError
from .errors import MissingFileError
from .errors import OutputExistsError


def output_path(path, overwrite: bool) -> Path:
    """``path`` as a Path whose folder exists; refuses an existing file unless ``overwrite``
    (:class:`OutputExistsError`) and a path that cannot be a file (:class:`FileError`)."""
    p = Path(path)
    if p.is_dir():
        raise FileError(f"{p} is a folder; give a file name")
    if p.exists() and not overwrite:
        raise OutputExistsError(f"{p} exists; pass overwrite=True to replace it")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise FileError(f"cannot create the folder of {p}: {e.strerror or e}") from None
    return p


@contextlib.contextmanager
def atomic_path(path):
    """Context manager yielding a temporary path beside ``path``; on a clean exit it replaces
    ``path``, on any exception (KeyboardInterrupt included) it is removed. Writers that take a
    file name (numpy, matplotlib, scipy) write to the yielded path."""
    p = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".part", dir=p.parent)
    except OSError as e:
        raise FileError(f"cannot write {p}: {e.strerror or e}") from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_text(path, text: str, *, overwrite: bool = True) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    p = output_path(path, overwrite)
    with atomic_path(p) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return p


def write_bytes(path, data: bytes, *, overwrite: bool = True) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    p = output_path(path, overwrite)
    with atomic_path(p) as tmp:
        tmp.write_bytes(data)
    return p


def read_text(path, what: str = "file") -> str:
    """The UTF-8 text of ``path``; a missing, unreadable or undecodable file raises a
    :class:`FileError` naming ``what`` and the file."""
    p = Path(path)
    if not p.is_file():
        raise MissingFileError(f"{what} not found: {p}")
    try:
        data = p.read_bytes()
    except OSError as e:
        raise FileError(f"{what} {p}: cannot be read: {e.strerror or e}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise FileError(f"{what} {p}: not UTF-8 text (byte {e.start}: {data[e.start:e.start + 1]!r}"
                        "); save it as UTF-8") from None
