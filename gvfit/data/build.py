"""Assembling :class:`Measurement` records from a raw table, its metadata and G's derivation.

G comes from, in this order of preference: a G column (measured); a w column, G = w L; an
applied-strain column and the specimen's stress-strain curve,
G = L * integral_0^strain sigma d(strain). L is the metadata ``sample_height``. The formula
and the values used are written into ``Provenance.G_formula``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from gvfit._version import __version__
from gvfit.data.columns import Column, identify_columns
from gvfit.data.curve import StressStrainCurve
from gvfit.data.measurement import GSource, Measurement, Provenance
from gvfit.data.metadata import MetadataEntry, Source, merge
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.ranges import check_column, check_height
from gvfit.data.raw import RawTable
from gvfit.data.redundant import check_redundant
from gvfit.data.rows import ExcludedRow, ParsedRow, convert_rows, find_duplicates
from gvfit.data.schemas import quick_check, rule_text, validator
from gvfit.data.trend import trend_problems
from gvfit.errors import keyword

CurveGetter = Callable[[MetadataEntry], StressStrainCurve | None]


def _g_from_columns(cols: list[Column]) -> GSource:
    roles = {c.role for c in cols}
    if "G" in roles:
        return "measured"
    if "w" in roles:
        return "w*L"
    return "stress-strain curve"


def _height(
    meta: Mapping[str, MetadataEntry], col: Column, log: ProblemLog, line: int, group: str
) -> MetadataEntry | None:
    entry = meta.get("sample_height")
    given_but_bad = any(p.rule.startswith("metadata sample_height ") for p in log.problems)
    if entry is None and not given_but_bad:  # a bad value is reported once, where it is
        kw = keyword("sample_height", "10 mm")
        log.add(
            line,
            col.header,
            f"G must be computed from {col.role} but the sample height "
            f"L is not given{group}: add a line '# sample_height: 10 mm', a "
            f'"sample_height" in the sidecar <name>.json, or pass {kw}',
            keywords=(kw,),
        )
    return entry


def _derive(
    rows: list[ParsedRow],
    cols: list[Column],
    meta: Mapping[str, MetadataEntry],
    curve_of: CurveGetter,
    log: ProblemLog,
    group: str,
) -> tuple[np.ndarray, np.ndarray | None, str] | None:
    """G (J/m^2), w (J/m^3) if known, and the formula; None (with problems) if impossible."""
    source = _g_from_columns(cols)
    by_role = {c.role: c for c in cols if c.role}
    if source == "measured":
        c = by_role["G"]
        G = np.array([r.values["G"] for r in rows])
        w = np.array([r.values["w"] for r in rows]) if "w" in by_role else None
        how = f"measured: column {c.header!r}" + (
            f", {c.unit} -> J/m^2 (x {c.factor:.6g})" if c.factor != 1.0 else " (J/m^2)"
        )
        return G, w, how
    col = by_role["w"] if source == "w*L" else by_role["strain"]
    L_entry = _height(meta, col, log, rows[0].line if rows else 0, group)
    if L_entry is None:
        return None
    L = float(L_entry.value)  # type: ignore[arg-type]
    L_text = f"L = {L:.6g} m (sample_height {L_entry.text!r}, {L_entry.source.label})"
    if source == "w*L":
        w = np.array([r.values["w"] for r in rows])
        return w * L, w, f"G = w * L: w from column {col.header!r}, {L_text}"
    c_entry = meta.get("stress_strain_curve")
    if c_entry is None:
        kw = keyword("stress_strain_curve", "<file>")
        log.add(
            rows[0].line if rows else None,
            col.header,
            f"G must be computed from the applied strain{group}, but no stress-strain curve"
            ' is given: add "stress_strain_curve": "<file>" to the sidecar, a line '
            f"'# stress_strain_curve: <file>', or pass {kw}",
            keywords=(kw,),
        )
        return None
    curve = curve_of(c_entry)
    if curve is None:
        return None
    strain = np.array([r.values["strain"] for r in rows])
    bad = False
    for r, e in zip(rows, strain, strict=True):
        if e > curve.max_strain:
            bad = True
            log.add(
                r.line,
                col.header,
                f"strain {e:.6g} is beyond the stress-strain curve's "
                f"last strain {curve.max_strain:.6g} ({curve.file}); gvfit does not "
                "extrapolate: extend the curve",
            )
    if bad:
        return None
    w = curve.energy_density(strain)
    how = (
        f"G = L * w, w = integral_0^strain sigma d(strain) from the {curve.describe()}; "
        f"strain from column {col.header!r}; {L_text}"
    )
    return w * L, w, how


def _check_G(G: np.ndarray, rows: list[ParsedRow], col: Column, log: ProblemLog) -> None:
    check = validator("table", "/$defs/row/properties/G")
    quick = quick_check(check.schema)
    for g, r in zip(np.asarray(G, dtype=float).tolist(), rows, strict=True):
        for err in () if quick is not None and quick(g) else check.iter_errors(g):
            log.add(r.line, col.header, f"derived G = {g:.6g} J/m^2 {rule_text(err)}")


def _array(rows: list[ParsedRow], role: str, cols: list[Column]) -> np.ndarray | None:
    if not any(c.role == role for c in cols):
        return None
    return np.array([r.values[role] for r in rows], dtype=float)


def build_measurements(
    raw: RawTable,
    digest: str,
    options: ReadOptions,
    file_metadata: Sequence[Mapping[str, MetadataEntry]],
    curve_of: CurveGetter,
    log: ProblemLog,
    sidecar: str | None = None,
) -> list[Measurement]:
    """Every measurement of a raw table; problems go to ``log``.

    One measurement per formulation and, with a temperature column, per temperature.

    Parameters
    ----------
    raw : RawTable
        The table as read (header, cells, line numbers).
    digest : str
        Hex SHA-256 of the file's bytes, recorded in each measurement's provenance.
    options : ReadOptions
        How the table is read (units, column roles, decimal separator, accepted ranges).
    file_metadata : sequence of mapping of str to MetadataEntry
        Metadata from the file-level sources (sidecar, the file's own metadata, comments,
        keyword arguments), merged in this order with the per-row metadata columns.
    curve_of : callable
        Returns the stress-strain curve a ``curve`` metadata entry names (None if unusable);
        used when G is derived from strain.
    log : ProblemLog
        Receives every problem found; a group with a problem gives no measurement.
    sidecar : str or None, optional
        Display name of the metadata sidecar file, recorded in the provenance; None without one.

    Returns
    -------
    list of Measurement
        One per formulation (and temperature) whose rows passed every check; empty when the
        columns cannot be identified.
    """
    meta = merge(file_metadata, log)
    before = len(log.problems)
    cols = identify_columns(raw, "row", options, log)
    if cols is None or len(log.problems) > before:
        return []  # rows cannot be read without knowing the columns
    rows, excluded = convert_rows(raw, cols, "row", options, log)
    if not raw.rows and not log:  # (rows the reader rejected are already reported)
        log.add(raw.header_line, None, "has a header but no data rows")
    elif not rows and excluded:
        log.add(None, None, f"every row ({len(excluded)}) is marked in the exclude column")
    fcol = next((c for c in cols if c.role == "formulation"), None)
    # a temperature column splits the table too: one measurement per (formulation, temperature)
    tcol = next((c for c in cols if c.metadata_key == "temperature"), None)
    reported: set[tuple[str, int | None]] = set()  # metadata values reported out of range
    groups: dict[tuple[str | None, object], list[ParsedRow]] = {}
    for r in rows:
        t = r.metadata.get("temperature") if tcol is not None else None
        groups.setdefault((r.formulation, None if t is None else t.value), []).append(r)
    out = []
    for (name, temp), group_rows in groups.items():
        parts = [f"formulation {name!r}"] if fcol else []
        t_text = group_rows[0].texts[tcol.header].strip() if tcol is not None and temp is not None else None
        if t_text is not None:
            parts.append(f"temperature {t_text!r}")
        label = f" ({', '.join(parts)})" if parts else ""
        column_meta: list[Mapping[str, MetadataEntry]] = [r.metadata for r in group_rows]
        if fcol is not None and name is not None:
            src = Source(f"column {fcol.header!r}", raw.file, group_rows[0].line)
            column_meta.insert(0, {"formulation": MetadataEntry("formulation", name, None, name, src)})
        gmeta = merge([meta, *column_meta], log)
        n_before = len(log.problems)
        find_duplicates(group_rows, log, "values" + label)
        if len(log.problems) > n_before or not all(r.complete for r in group_rows):
            continue
        derived = _derive(group_rows, cols, gmeta, curve_of, log, label)
        if derived is None:
            continue
        G, w, how = derived
        gcol = next(c for role in ("G", "w", "strain") for c in cols if c.role == role)
        n_before = len(log.problems)
        _check_G(G, group_rows, gcol, log)
        if len(log.problems) > n_before:
            continue
        accepted = _check_values(group_rows, cols, gmeta, G, gcol, curve_of, options, log, label, reported)
        if len(log.problems) > n_before:
            continue
        g_excluded = tuple(
            e
            for e in excluded
            if (fcol is None or e.cells.get(fcol.header, "").strip() == name)
            and (t_text is None or tcol is None or e.cells.get(tcol.header, "").strip() == t_text)
        )
        out.append(
            _measurement(
                raw,
                digest,
                cols,
                group_rows,
                gmeta,
                G,
                w,
                how,
                g_excluded,
                sidecar,
                curve_of,
                tuple(accepted),
                options.accept_range,
                options,
            )
        )
    return out


def _check_values(
    rows: list[ParsedRow],
    cols: list[Column],
    meta: Mapping[str, MetadataEntry],
    G: np.ndarray,
    gcol: Column,
    curve_of: CurveGetter,
    options: ReadOptions,
    log: ProblemLog,
    group: str,
    reported: set[tuple[str, int | None]],
) -> list[str]:
    """Check plausible ranges, redundant columns and G's trend with V.

    Problems go to ``log``; returns the accepted ranges that were needed.
    """
    accept = options.accept_range
    accepted: list[str] = []
    lines = [r.line for r in rows]
    by_role = {c.role: c for c in cols if c.role}
    V = np.array([r.values["V"] for r in rows])
    check_height(meta, accept, log, accepted, reported)
    check_column("V", V, lines, by_role["V"], accept, log, accepted, group=group)
    derived_from = (
        None
        if gcol.role == "G"
        else (
            "w and the sample height"
            if gcol.role == "w"
            else "the strain, the stress-strain curve and the sample height"
        )
    )
    check_column("G", G, lines, gcol, accept, log, accepted, derived_from, group)
    if "strain" in by_role:
        strain = np.array([r.values["strain"] for r in rows])
        check_column("strain", strain, lines, by_role["strain"], accept, log, accepted, group=group)
    L_entry = meta.get("sample_height")
    L = None if L_entry is None else float(L_entry.value)  # type: ignore[arg-type]
    L_text = "" if L_entry is None else f"L = {L_entry.text} from {L_entry.source.label}"
    c_entry = meta.get("stress_strain_curve")
    check_redundant(rows, cols, G, gcol, L, L_text, lambda: None if c_entry is None else curve_of(c_entry), log, group)
    trend_problems(V, G, lines, by_role["V"], gcol, log, group)
    return accepted


def _measurement(
    raw: RawTable,
    digest: str,
    cols: list[Column],
    rows: list[ParsedRow],
    meta: Mapping[str, MetadataEntry],
    G: np.ndarray,
    w: np.ndarray | None,
    how: str,
    excluded: tuple[ExcludedRow, ...],
    sidecar: str | None,
    curve_of: CurveGetter,
    accepted: tuple[str, ...] = (),
    accept_range: frozenset[str] = frozenset(),
    options: ReadOptions | None = None,
) -> Measurement:
    ignored = [c for c in cols if c.role is None and c.metadata_key is None]
    source = _g_from_columns(cols)
    curve = None
    if source == "stress-strain curve":
        c = curve_of(meta["stress_strain_curve"])
        curve = c.describe() if c else None
    prov = Provenance(
        file=raw.file,
        sha256=digest,
        format=raw.format,
        lines=np.array([r.line for r in rows], dtype=np.int64),
        columns=tuple(cols),
        G_source=source,
        G_formula=how,
        excluded=excluded,
        comments=raw.comments,
        ignored_columns=tuple(c.header for c in ignored),
        sheet=raw.sheet,
        encoding=raw.encoding,
        delimiter=raw.delimiter,
        sidecar=sidecar,
        curve=curve,
        gvfit_version=__version__,
        accepted_ranges=accepted,
        accept_range=accept_range,
        decimal=None if options is None else options.decimal,
        units_given=None if options is None else dict(options.units),
        columns_given=None if options is None else dict(options.columns),
    )
    return Measurement(
        V=np.array([r.values["V"] for r in rows], dtype=float),
        G=np.asarray(G, dtype=float),
        metadata=meta,
        provenance=prov,
        V_err=_array(rows, "V_err", cols),
        G_err=_array(rows, "G_err", cols),
        strain=_array(rows, "strain", cols),
        w=w,
        extra={c.header: tuple(r.texts[c.header] for r in rows) for c in ignored},
    )


def resolve_curve_path(entry: MetadataEntry, data_file: Path) -> Path:
    """A curve path from metadata: relative to the file that named it, else to the cwd.

    Parameters
    ----------
    entry : MetadataEntry
        The ``curve`` metadata entry; its value is the path and its source the file that
        named it.
    data_file : pathlib.Path
        The data file being read. Not used: a relative path is resolved against
        ``entry.source.file``, which is the data file itself when the path came from it.

    Returns
    -------
    pathlib.Path
        The curve file's path (relative to the current directory when the entry names no file).
    """
    p = Path(str(entry.value))
    if p.is_absolute() or not entry.source.file:
        return p
    return Path(entry.source.file).parent / p
