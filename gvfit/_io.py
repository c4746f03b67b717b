"""Atomic file writes: write a temporary file in the same directory, then ``os.replace``.

A reader (or a re-run after an interruption) sees either the old file or the complete new
one, never a half-written file; the temporary name starts with ``.`` and ends ``.tmp`` so
that it is recognisable and is removed on failure.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (parents created); return the path.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write; missing parent directories are created. An existing file is
        replaced only once the new content is completely on disk.
    data : bytes
        The file's whole content.

    Returns
    -------
    pathlib.Path
        ``path`` as a ``Path``.

    Raises
    ------
    OSError
        When the directory cannot be created or the file cannot be written; the temporary file
        is removed and an existing ``path`` is left untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """UTF-8 text version of :func:`atomic_write_bytes`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write (parents created).
    text : str
        The content, encoded as UTF-8.

    Returns
    -------
    pathlib.Path
        ``path`` as a ``Path``.

    Raises
    ------
    OSError
        When the file cannot be written (an existing file is left untouched).
    """
    return atomic_write_bytes(path, text.encode("utf-8"))
