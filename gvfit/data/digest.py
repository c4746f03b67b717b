"""SHA-256 digests: the one place gvfit hashes files, bytes, arrays and settings."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np


def sha256_hasher() -> Any:
    """A new SHA-256 hash object (``update``, ``hexdigest``) for data fed in pieces."""
    return hashlib.sha256()


def sha256_bytes(data: bytes) -> str:
    """Hex SHA-256 of ``data``.

    Parameters
    ----------
    data : bytes
        The bytes to hash.

    Returns
    -------
    str
        64 lower-case hex digits.
    """
    return hashlib.sha256(data).hexdigest()


def sha256_file(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to hash (read whole).

    Returns
    -------
    str
        64 lower-case hex digits.

    Raises
    ------
    OSError
        If the file cannot be read.
    """
    return sha256_bytes(Path(path).read_bytes())


def sha256_arrays(*arrays: Any) -> str:
    """Hex SHA-256 of arrays as little-endian float64, in the order given.

    The same numbers give the same hash on every machine.

    Parameters
    ----------
    *arrays : array_like
        Arrays (or scalars) converted to contiguous little-endian float64 before hashing.

    Returns
    -------
    str
        64 lower-case hex digits.
    """
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype="<f8").tobytes())
    return h.hexdigest()


def sha256_json(obj: Any) -> str:
    """Hex SHA-256 of the canonical JSON of ``obj`` (sorted keys; for cache keys).

    Parameters
    ----------
    obj : object
        A JSON-serialisable object; values JSON cannot hold are written with ``str``.

    Returns
    -------
    str
        64 lower-case hex digits.
    """
    return sha256_bytes(json.dumps(obj, sort_keys=True, default=str).encode())
