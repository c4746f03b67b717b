"""What a file named on a command line is: a G-V table, a stress-strain curve or a sidecar.

``gvfit validate examples/data/*`` checks all three; ``gvfit batch``/``compare`` fit only
tables and name the others as skipped (a curve or a sidecar is part of another file's data).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from gvfit.data.columns import identify_columns
from gvfit.data.json_table import read_json_document
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.read import SUFFIXES, read_bytes, read_raw

FileKind = Literal["table", "stress-strain curve", "sidecar"]


def sidecar_owner(path: Path) -> Path | None:
    """The data file a ``.json`` would be the metadata sidecar of (same stem), or None.

    Parameters
    ----------
    path : pathlib.Path
        A file path.

    Returns
    -------
    pathlib.Path or None
        The existing data file with the same stem and another known suffix, None if ``path`` is
        not ``.json`` or there is none.
    """
    if path.suffix.lower() != ".json":
        return None
    for suffix in SUFFIXES:
        other = path.with_suffix(suffix)
        if suffix != ".json" and other.is_file():
            return other
    return None


def is_sidecar(path: Path) -> bool:
    """A ``.json`` without ``columns``/``rows`` next to a data file of the same stem.

    Parameters
    ----------
    path : pathlib.Path
        A file path.

    Returns
    -------
    bool
        Whether ``path`` is a JSON object without ``columns`` and ``rows`` beside a data file.
    """
    if sidecar_owner(path) is None:
        return False
    log = ProblemLog(str(path))
    data = read_bytes(path, log)
    doc = None if data is None else read_json_document(str(path), data, log)
    return doc is not None and "columns" not in doc[0] and "rows" not in doc[0]


def is_curve_table(path: Path, options: ReadOptions) -> bool:
    """A readable table whose columns include ``strain`` and ``stress``.

    Parameters
    ----------
    path : pathlib.Path
        A file path.
    options : ReadOptions
        Read options; the decimal separator (and sheet, delimiter) apply.

    Returns
    -------
    bool
        Whether the file reads as a table with ``strain`` and ``stress`` columns.
    """
    raw, _ = read_raw(path, options, ProblemLog(str(path)))
    if raw is None:
        return False
    cols = identify_columns(raw, "curve_row", ReadOptions(decimal=options.decimal), ProblemLog(str(path)))
    return {"strain", "stress"} <= {c.role for c in cols or []}


def file_kind(path: str | Path, options: ReadOptions | None = None) -> FileKind:
    """Which of the three a file looks like.

    "table" also for an unreadable file (whose problems the loader then reports).

    Parameters
    ----------
    path : str or pathlib.Path
        A file path.
    options : ReadOptions or None, optional
        Read options; None: the defaults.

    Returns
    -------
    {"table", "sidecar", "stress-strain curve"}
        What the file looks like.
    """
    p = Path(path)
    if is_sidecar(p):
        return "sidecar"
    if is_curve_table(p, options or ReadOptions()):
        return "stress-strain curve"
    return "table"
