"""What ``gvfit validate`` reports for a file that loads: a :class:`Summary`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gvfit.data.curve import StressStrainCurve
from gvfit.data.curve_file import load_curve
from gvfit.data.json_table import read_json_document
from gvfit.data.kind import is_curve_table, is_sidecar, sidecar_owner
from gvfit.data.loader import read_measurements
from gvfit.data.measurement import Measurement, MeasurementSet
from gvfit.data.metadata import Source, entries_from_mapping
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.read import read_bytes
from gvfit.data.trend import trend_warning


@dataclass(frozen=True)
class Summary:
    """A file that passed validation, described.

    Attributes
    ----------
    file : str
    kind : {"measurement", "measurement set", "stress-strain curve", "sidecar"}
    n_rows : int
        Data rows used (excluded rows not counted).
    formulations : tuple of str
    lines : tuple of str
        The human-readable report, first line ``file: OK ...``.
    rows_per_formulation : tuple of int
        Data rows of each formulation of a measurement set, in the order of
        ``formulations``; empty for other kinds.
    warnings : tuple of str
        What a fit of these data will not follow (G tending to fall with V, see
        :mod:`gvfit.data.trend`); ``gvfit validate`` prints them as ``WARNING:`` lines.
    """

    file: str
    kind: str
    n_rows: int
    formulations: tuple[str, ...]
    lines: tuple[str, ...]
    rows_per_formulation: tuple[int, ...] = ()
    warnings: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "\n".join(self.lines)


def _range(a: np.ndarray) -> str:
    return f"{a.min():.4g} .. {a.max():.4g}"


def _short(text: str, n: int = 110) -> str:
    return text if len(text) <= n else text[: n - 3] + "..."


def _measurement_lines(m: Measurement, indent: str, skip_meta: frozenset[str] = frozenset()) -> list[str]:
    p = m.provenance
    out = []
    for role, si in (("V", "m/s"), ("G", "J/m^2")):
        arr = getattr(m, role)
        col = p.column(role)
        if col is not None and col.factor:
            shown = "" if col.factor == 1.0 else f"{_range(arr / col.factor)} {col.unit or '(no unit)'} = "
            out.append(f"{indent}{role}: {shown}{_range(arr)} {si}  (column {col.header!r})")
        else:
            out.append(f"{indent}{role}: {_range(arr)} {si}  ({p.G_source})")
    out.append(f"{indent}G from: {p.G_formula}")
    errs = [r for r in ("V_err", "G_err") if getattr(m, r) is not None]
    if errs:
        out.append(f"{indent}uncertainties: {', '.join(errs)}")
    for text in p.accepted_ranges:
        out.append(f"{indent}ACCEPTED: {text}")
    if p.excluded:
        word = "line" if len(p.excluded) == 1 else "lines"
        out.append(f"{indent}excluded rows: {word} {', '.join(str(e.line) for e in p.excluded)}")
    for e in m.metadata.values():
        if e.key not in skip_meta:
            out.append(_short(f"{indent}metadata: {e}") + f"  [{e.source.label}]")
    return out


def summarize(obj: Measurement | MeasurementSet | StressStrainCurve) -> Summary:
    """Describe a loaded measurement, measurement set or stress-strain curve.

    Parameters
    ----------
    obj : Measurement, MeasurementSet or StressStrainCurve
        What :func:`gvfit.data.load` (or the curve loader) returned.

    Returns
    -------
    Summary
        Kind, rows used and formulations, with the human-readable lines (columns and their
        units, ranges in SI units, metadata).
    """
    if isinstance(obj, StressStrainCurve):
        lines = [
            f"{obj.file}: OK, stress-strain curve, {len(obj.strain)} points",
            f"  strain: {_range(obj.strain)}",
            f"  stress: {_range(obj.stress)} Pa",
            f"  w at the last strain: {float(obj.energy_density(obj.strain[-1:])[0]):.4g} J/m^3",
        ]
        return Summary(obj.file, "stress-strain curve", len(obj.strain), (), tuple(lines))
    ms = list(obj) if isinstance(obj, MeasurementSet) else [obj]
    first = ms[0]
    p = first.provenance
    kind = "measurement set" if isinstance(obj, MeasurementSet) else "measurement"
    n = sum(m.n for m in ms)
    n_ex = sum(len(m.provenance.excluded) for m in ms)
    head = f"{p.file}: OK, {kind} ({p.format}{', sheet ' + repr(p.sheet) if p.sheet else ''})"
    head += f", {n} rows" + (f", {n_ex} excluded" if n_ex else "")
    lines = [head]
    units = "; ".join(
        f"{c.header!r} -> {c.role or c.metadata_key}" + (f" [{c.unit} -> {c.si_unit}]" if c.unit else "")
        for c in p.columns
        if c.role or c.metadata_key
    )
    lines.append(f"  columns: {units}")
    if p.ignored_columns:
        lines.append(f"  unused columns (kept as text): {', '.join(map(repr, p.ignored_columns))}")
    if p.sidecar:
        lines.append(f"  sidecar: {p.sidecar}")
    names = tuple(m.name for m in ms)
    if isinstance(obj, MeasurementSet):
        lines.append(f"  formulations ({len(ms)}): {', '.join(map(repr, names))}")
        common = frozenset(
            k for k, e in first.metadata.items() if all(k in m.metadata and m.metadata[k] == e for m in ms)
        )
        for k in sorted(common, key=list(first.metadata).index):
            e = first.metadata[k]
            lines.append(_short(f"  metadata: {e}") + f"  [{e.source.label}]")
        for m in ms:
            lines.append(f"  [{m.name}] {m.n} rows")
            lines.extend(_measurement_lines(m, "    ", common))
    else:
        lines.extend(_measurement_lines(first, "  "))
    warnings = []
    for m in ms:
        text = trend_warning(m.V, m.G)
        if text is not None:
            warnings.append(f"formulation {m.name!r}: {text}" if isinstance(obj, MeasurementSet) else text)
    if isinstance(obj, MeasurementSet):
        return Summary(p.file, kind, n, names, tuple(lines), tuple(m.n for m in ms), tuple(warnings))
    return Summary(p.file, kind, n, tuple(filter(None, [first.formulation])), tuple(lines), warnings=tuple(warnings))


def validate(
    path: str | Path, *, options: ReadOptions | None = None, metadata: Mapping[str, Any] | None = None
) -> Summary:
    """Check one file and describe it; raise :class:`DataError` with every problem.

    Besides G-V tables it accepts a stress-strain curve (a table with ``strain`` and
    ``stress`` columns) and a metadata sidecar (a ``.json`` without ``columns``/``rows``
    next to a data file of the same name), so ``gvfit validate examples/data/*`` works.

    Parameters
    ----------
    path : str or Path
        The file to check.
    options : ReadOptions, optional
        How to read it (default ``ReadOptions()``).
    metadata : mapping, optional
        Metadata given besides the file (as keyword arguments of :func:`gvfit.data.load`).

    Returns
    -------
    Summary
        The file's description, first line ``file: OK ...``.

    Raises
    ------
    DataError
        With every problem found, each naming file, line, column and rule.
    """
    options = options or ReadOptions()
    p = Path(path)
    log = ProblemLog(str(path))
    if is_sidecar(p):
        data = read_bytes(p, log)
        doc = None if data is None else read_json_document(str(path), data, log)
        if doc is not None:  # always: is_sidecar read it
            got = entries_from_mapping(doc[0], Source(f"sidecar {path}", str(path)), log, key_lines=doc[1])
            log.raise_if_any()
            lines = [f"{path}: OK, metadata sidecar of {sidecar_owner(p)}"]
            lines += [_short(f"  metadata: {e}") for e in got.values()]
            return Summary(str(path), "sidecar", 0, (), tuple(lines))
    if is_curve_table(p, options):
        curve, problems = load_curve(p, str(path), options)
        log.extend(problems)
        log.raise_if_any()
        if curve is not None:  # always, once no problem was raised
            return summarize(curve)
    ms, has_f, log = read_measurements(p, options, metadata or {})
    log.raise_if_any()
    return summarize(MeasurementSet(tuple(ms), str(path)) if has_f else ms[0])
