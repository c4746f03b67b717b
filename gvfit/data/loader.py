"""``gvfit.load``: a data file (plus its metadata) -> :class:`Measurement` records."""

from __future__ import annotations

import os
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Any

from gvfit.data.build import build_measurements, resolve_curve_path
from gvfit.data.cells import Decimal
from gvfit.data.curve import StressStrainCurve
from gvfit.data.curve_file import load_curve
from gvfit.data.json_table import read_json_document
from gvfit.data.measurement import Measurement, MeasurementSet
from gvfit.data.metadata import (
    MetadataEntry,
    Source,
    entries_from_comments,
    entries_from_mapping,
    keyword_entries,
)
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.read import read_bytes, read_raw

PathLike = str | os.PathLike[str]


def sidecar_path(path: Path) -> Path | None:
    """``<name>.json`` next to a data file (None for a .json data file: it holds its own).

    Parameters
    ----------
    path : pathlib.Path
        The data file.

    Returns
    -------
    pathlib.Path or None
        The path of its metadata sidecar (which need not exist); None for a ``.json`` file.
    """
    if path.suffix.lower() == ".json":
        return None
    return path.with_suffix(".json")


def _sidecar_entries(path: Path, log: ProblemLog) -> tuple[dict[str, MetadataEntry], str | None]:
    side = sidecar_path(path)
    if side is None or not side.is_file():
        return {}, None
    display = str(side)
    side_log = ProblemLog(display)
    data = read_bytes(side, side_log)
    doc = None if data is None else read_json_document(display, data, side_log)
    log.extend(side_log.problems)
    if doc is None:
        return {}, display
    obj, key_lines, _ = doc
    if "columns" in obj or "rows" in obj:
        return {}, None  # a JSON table of the same name, not metadata about this file
    return entries_from_mapping(obj, Source(f"sidecar {display}", display), log, key_lines=key_lines), display


def read_measurements(
    path: PathLike, options: ReadOptions, metadata: Mapping[str, Any]
) -> tuple[list[Measurement], bool, ProblemLog]:
    """Read a file into measurements without raising; the caller decides what to do.

    Returns the measurements, whether the table has a formulation column, and the log.

    Parameters
    ----------
    path : str or os.PathLike
        The data file.
    options : ReadOptions
        How to read it.
    metadata : mapping of str to object
        Metadata given as keyword arguments (values with units as strings or quantities); they
        override the file's own metadata.

    Returns
    -------
    measurements : list of Measurement
        Every measurement read (possibly incomplete when the log has problems).
    has_formulation : bool
        Whether the table has a formulation column.
    log : ProblemLog
        Every problem found; the caller raises or reports them.
    """
    p = Path(path)
    log = ProblemLog(str(path))
    raw, digest = read_raw(p, options, log)
    if raw is None or digest is None:
        return [], False, log
    side, side_name = _sidecar_entries(p, log)
    sources = [side]
    if raw.metadata is not None:
        sources.append(
            entries_from_mapping(raw.metadata, Source("the file's 'metadata'", str(path), raw.metadata_line), log)
        )
    sources.append(entries_from_comments(raw.comments, str(path), log))
    sources.append(keyword_entries(metadata, log))
    curves: dict[Path, StressStrainCurve | None] = {}

    def curve_of(entry: MetadataEntry) -> StressStrainCurve | None:
        cp = resolve_curve_path(entry, p)
        if cp not in curves:
            curve, problems = load_curve(cp, str(cp), options)
            log.extend(problems)
            curves[cp] = curve
        return curves[cp]

    ms = build_measurements(raw, digest, options, sources, curve_of, log, side_name)
    has_f = bool(ms) and (ms[0].provenance.column("formulation") is not None or len(ms) > 1)
    return ms, has_f, log


def load(
    path: PathLike,
    *,
    sheet: str | None = None,
    decimal: Decimal = ".",
    delimiter: str | None = None,
    units: Mapping[str, str] | None = None,
    columns: Mapping[str, str] | None = None,
    accept_range: Collection[str] = (),
    **metadata: Any,
) -> Measurement | MeasurementSet:
    """Load fixed-grip crack-propagation data: crack velocity V and fracture energy G.

    Parameters
    ----------
    path : str, path-like or pandas.DataFrame
        A ``.csv``, ``.tsv``, whitespace-separated ``.txt``/``.dat``, ``.xlsx`` or ``.json``
        table (see ``data_schemas/table.schema.json``). A sidecar ``<name>.json`` next to
        it, if present, holds metadata. Or a pandas DataFrame with unit-bearing column
        names (``"V [mm/s]"``, see :mod:`gvfit.data.frame`).
    sheet : str, optional
        Sheet of an .xlsx workbook; required when it has more than one.
    decimal : {".", ","}
        Decimal separator of numbers written as text.
    delimiter : str, optional
        Field delimiter of a text table (default: from the format / header line).
    units : mapping, optional
        Units of columns whose header states none, by header or role: ``{"V": "mm/s"}``.
    columns : mapping, optional
        Roles of columns with unrecognised names, by header: ``{"v_crack [mm/s]": "V"}``.
    accept_range : collection of str
        Quantities whose values may lie outside their plausible range for elastomer
        tearing (``"G"``, ``"V"``, ``"sample_height"``, ``"strain"``; the table is in
        :mod:`gvfit.data.plausible`). Without it such values are an error, since they
        mostly come from a mislabelled unit; an accepted range is recorded in
        ``Provenance.accepted_ranges``.
    **metadata
        Measurement metadata (keys of ``measurement_metadata.schema.json``), e.g.
        ``sample_height="10 mm"``, ``temperature="23 degC"``, ``formulation="SBR-1"``.
        Quantities need a unit (a string or a pint Quantity). A value that disagrees with
        the sidecar or a header line is an error.

    Returns
    -------
    Measurement or MeasurementSet
        A :class:`MeasurementSet` (one measurement per formulation, in order of first
        appearance) exactly when the table has a formulation column or a temperature column with several
        temperatures (one measurement per formulation and temperature); else a Measurement.

    Raises
    ------
    DataError
        Listing every problem found in the file(s), each with file, line, column and rule.
    """
    from gvfit.data.frame import is_frame, load_frame

    if is_frame(path):  # a pandas DataFrame with unit-bearing column names (gvfit.data.frame)
        if sheet is not None or delimiter is not None:
            raise TypeError("sheet= and delimiter= apply to files, not to a DataFrame")
        return load_frame(path, decimal=decimal, units=units, columns=columns, **metadata)
    options = ReadOptions(
        sheet=sheet,
        decimal=decimal,
        delimiter=delimiter,
        units=units or {},
        columns=columns or {},
        accept_range=frozenset([accept_range] if isinstance(accept_range, str) else accept_range),
    )
    ms, has_f, log = read_measurements(path, options, metadata)
    log.raise_if_any()
    if has_f:
        return MeasurementSet(tuple(ms), str(path))
    return ms[0]


def load_set(path: PathLike, **kwargs: Any) -> MeasurementSet:
    """Like :func:`load`, but always a :class:`MeasurementSet` (of one for a plain table).

    Parameters
    ----------
    path : str, path-like or pandas.DataFrame
        As for :func:`load`.
    **kwargs
        The read options and metadata of :func:`load`.

    Returns
    -------
    MeasurementSet
        Every formulation of a long-format table, or the one measurement of a plain table.

    Raises
    ------
    DataError
        As :func:`load`: every problem of the file, each naming file, line, column and rule.
    """
    got = load(path, **kwargs)
    return got if isinstance(got, MeasurementSet) else MeasurementSet((got,), str(path))
