"""``gvfit.load(DataFrame)``: a pandas DataFrame with unit-bearing column names.

The frame is read with exactly the rules of a file: its column names are the header
(``"V [mm/s]"``, ``"G (kJ/m^2)"``, ``"tearing energy / J m^-2"``, ...; ``units=`` and
``columns=`` for names that state no unit or are not recognised), its rows are the data rows
(numbers, or text cells read with the file rules), and metadata come as keyword arguments
(``sample_height="10 mm"``) or from ``frame.attrs``. Problems name the frame, the row (its
index label and position) and the column. Provenance: ``file`` is ``"<DataFrame>"`` (or
``name=``) and the SHA-256 is that of the frame's canonical CSV text, so the same numbers give
the same hash.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from gvfit.data.cells import Decimal
from gvfit.data.digest import sha256_bytes
from gvfit.data.measurement import Measurement, MeasurementSet
from gvfit.data.metadata import MetadataEntry
from gvfit.data.options import ReadOptions
from gvfit.data.raw import RawRow, RawTable

FRAME_FILE = "<DataFrame>"
HEADER_LINE = 1
"""The header is 'line 1'; data row i (0-based position) is line i + 2, as in a CSV written
with ``frame.to_csv(index=False)``, so messages point at the same place in that file."""


def is_frame(obj: Any) -> bool:
    """True for a pandas DataFrame (without importing pandas when it is not loaded).

    Parameters
    ----------
    obj : object
        Any object.

    Returns
    -------
    bool
        Whether ``obj`` is a ``pandas.DataFrame``; False when pandas was never imported.
    """
    import sys

    pd = sys.modules.get("pandas")
    return pd is not None and isinstance(obj, pd.DataFrame)


def _cell(value: Any) -> Any:
    if value is None:
        return None
    if isinstance(value, float) and math.isnan(value):
        return None  # blank: the file rule ("every used cell needs a value") reports it
    if hasattr(value, "item") and not isinstance(value, str):
        value = value.item()  # numpy scalar -> Python
        if isinstance(value, float) and math.isnan(value):
            return None
    return value


def raw_table(frame: Any, name: str = FRAME_FILE) -> tuple[RawTable, str]:
    """The frame as a :class:`RawTable` and its hash (SHA-256 of ``frame.to_csv(index=False)``).

    Parameters
    ----------
    frame : pandas.DataFrame
        The table; its column names are the header (with units, e.g. ``"V [m/s]"``).
    name : str, optional
        How messages and the provenance name the frame.

    Returns
    -------
    raw : RawTable
        The frame's cells with line numbers counted as in a CSV file with one header line.
    digest : str
        Hex SHA-256 of ``frame.to_csv(index=False)``.
    """
    header = tuple(str(c) for c in frame.columns)
    rows = tuple(
        RawRow(i + HEADER_LINE + 1, tuple(_cell(v) for v in row))
        for i, row in enumerate(frame.itertuples(index=False, name=None))
    )
    digest = sha256_bytes(frame.to_csv(index=False).encode("utf-8"))
    raw = RawTable(
        file=name,
        format="csv",
        header=header,
        header_line=HEADER_LINE,
        column_refs=tuple(str(j + 1) for j in range(len(header))),
        rows=rows,
    )
    return raw, digest


def load_frame(
    frame: Any,
    *,
    name: str = FRAME_FILE,
    decimal: Decimal = ".",
    units: Mapping[str, str] | None = None,
    columns: Mapping[str, str] | None = None,
    **metadata: Any,
) -> Measurement | MeasurementSet:
    """Load G-V data from a pandas DataFrame (see the module notes).

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per point; column names with units, e.g. ``"V [mm/s]"`` and ``"G [kJ/m^2]"``.
    name : str
        How the data are named in messages and in the fit record.
    decimal, units, columns
        As for :func:`gvfit.load`.
    **metadata
        Measurement metadata, e.g. ``sample_height="10 mm"``; ``frame.attrs`` entries are
        read as metadata too (a disagreement between the two is an error).

    Returns
    -------
    Measurement or MeasurementSet
        A MeasurementSet when the frame has a formulation column.

    Raises
    ------
    DataError
        Listing every problem with row (line of the frame's CSV) and column.
    """
    from gvfit.data.build import build_measurements
    from gvfit.data.metadata import Source, entries_from_mapping, keyword_entries
    from gvfit.data.problems import ProblemLog

    options = ReadOptions(decimal=decimal, units=dict(units or {}), columns=dict(columns or {}))
    log = ProblemLog(name)
    raw, digest = raw_table(frame, name)
    sources: list[Mapping[str, MetadataEntry]] = []
    attrs = {k: v for k, v in dict(getattr(frame, "attrs", {}) or {}).items() if isinstance(k, str)}
    if attrs:
        sources.append(entries_from_mapping(attrs, Source("the DataFrame's attrs", name), log))
    sources.append(keyword_entries(metadata, log))

    def no_curve(entry: Any) -> None:
        log.add(
            None,
            None,
            "a stress-strain curve file cannot be named from a DataFrame; load the file with gvfit.load(path) instead",
        )
        return None

    ms = build_measurements(raw, digest, options, sources, no_curve, log, None)
    log.raise_if_any()
    # the record says a DataFrame was read (the rows are read as a CSV's) and with what options
    ms = [
        replace(
            m,
            provenance=replace(
                m.provenance,
                format="dataframe",
                decimal=decimal,
                units_given=dict(options.units),
                columns_given=dict(options.columns),
            ),
        )
        for m in ms
    ]
    has_f = bool(ms) and (ms[0].provenance.column("formulation") is not None or len(ms) > 1)
    if has_f:
        return MeasurementSet(tuple(ms), name)
    return ms[0]
