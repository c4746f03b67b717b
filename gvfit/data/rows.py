"""Turning raw rows into SI values, recording every cell that breaks a rule.

Constraints on values (``V > 0``, ``G > 0``, ...) are those of ``$defs/row`` (or
``$defs/curve_row``) of ``table.schema.json``, applied to each row converted to SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from gvfit.data.cells import CELL_KEYWORDS, Cell, cell_text, parse_column, parse_flag, parse_number
from gvfit.data.columns import Column
from gvfit.data.metadata import MetadataEntry, Source, entries_from_mapping
from gvfit.data.names import table_roles
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog, named_in
from gvfit.data.raw import RawTable
from gvfit.data.schemas import quick_check, rule_text, validator


@dataclass(frozen=True)
class ParsedRow:
    """One row after conversion: SI values by role, plus what else it carried.

    Attributes
    ----------
    line : int
        1-based line (spreadsheet row) of the row.
    values : dict[str, float]
        Numeric values converted to SI, by role (each in the role's SI unit).
    texts : dict[str, str]
        Every mapped cell as written, by column header.
    formulation : str | None
        Formulation named by the row (long-format tables); None otherwise.
    metadata : dict[str, MetadataEntry]
        Metadata values given in the row's own columns, by key.
    complete : bool
        Whether the row converted without a problem.
    """

    line: int
    values: dict[str, float]
    texts: dict[str, str]
    formulation: str | None = None
    metadata: dict[str, MetadataEntry] = field(default_factory=dict)
    complete: bool = True


@dataclass(frozen=True)
class ExcludedRow:
    """A row left out on purpose (true ``exclude`` cell), with its cells as written.

    Attributes
    ----------
    line : int
        1-based line (spreadsheet row) of the row.
    cells : dict[str, str]
        Its mapped cells as written, by column header.
    """

    line: int
    cells: dict[str, str]


def _flag_words() -> tuple[list[str], list[str]]:
    spec = table_roles()["exclude"].schema
    return list(spec["x-true"]), list(spec["x-false"])


def convert_rows(
    raw: RawTable, cols: list[Column], section: str, options: ReadOptions, log: ProblemLog
) -> tuple[list[ParsedRow], list[ExcludedRow]]:
    """Convert every row; problems go to ``log`` (all of them, for every row).

    Parameters
    ----------
    raw : RawTable
        The table as read.
    cols : list of Column
        The identified columns with their roles and unit factors.
    section : {"row", "curve_row"}
        The schema definition each row is checked against.
    options : ReadOptions
        Decimal separator used to read numbers written as text.
    log : ProblemLog
        Receives every problem of every row, located by line and column.

    Returns
    -------
    rows : list of ParsedRow
        The rows not excluded, values in SI units.
    excluded : list of ExcludedRow
        The rows marked in the exclude column, with their texts.
    """
    row_check = validator("table", f"/$defs/{section}")
    quick = quick_check(row_check.schema)  # jsonschema (and its messages) only for rows it does not pass
    by_role = {c.role: c for c in cols if c.role}
    exclude = next((c for c in cols if c.role == "exclude"), None)
    true_words, false_words = _flag_words()
    parsed: list[ParsedRow] = []
    excluded: list[ExcludedRow] = []
    numeric = [c for c in cols if c.role not in (None, "formulation") and c.metadata_key is None and c.factor]
    # columns of plain numbers are read at once; the others (or all) cell by cell below
    read = {c.index: parse_column([row.cells[c.index] for row in raw.rows], options.decimal) for c in numeric}
    for i, row in enumerate(raw.rows):
        texts = {c.header: cell_text(row.cells[c.index]) for c in cols}
        if exclude is not None:
            flag = parse_flag(row.cells[exclude.index], true_words, false_words)
            if isinstance(flag, str):
                log.add(row.line, exclude.header, flag)
                continue
            if flag:
                excluded.append(ExcludedRow(row.line, texts))
                continue
        before = len(log.problems)
        values: dict[str, float] = {}
        formulation = None
        meta: dict[str, MetadataEntry] = {}
        for c in cols:
            cell: Cell = row.cells[c.index]
            if c.role == "formulation":
                text = cell_text(cell).strip()
                if not text:
                    log.add(
                        row.line, c.header, "blank formulation: every row of a long-format table names its formulation"
                    )
                formulation = text or None
            elif c.metadata_key is not None:
                if cell is None or not cell_text(cell).strip():
                    continue
                text = cell_text(cell).strip()
                if c.unit:
                    text = f"{text} {c.unit}"
                src = Source(f"column {c.header!r}, line {row.line}", log.file, row.line)
                meta.update(entries_from_mapping({c.metadata_key: text}, src, log, from_text=True))
            elif c.factor is not None and c.role is not None:
                column = read.get(c.index)
                got = parse_number(cell, options.decimal) if column is None else column[i]
                if isinstance(got, str):
                    log.add(row.line, c.header, got, keywords=named_in(got, CELL_KEYWORDS))
                else:
                    values[c.role] = got * c.factor
        for err in () if quick is not None and quick(values) else row_check.iter_errors(values):
            role = str(err.path[0]) if err.path else None
            col = by_role.get(role) if role else None
            shown = f"{values[role]:.6g} {col.si_unit}" if col and role in values else ""
            cell = f" (cell {texts[col.header]!r} {col.unit or ''})".replace(" )", ")") if col else ""
            log.add(row.line, col.header if col else None, f"{role} = {shown}{cell} {rule_text(err)}")
        parsed.append(ParsedRow(row.line, values, texts, formulation, meta, len(log.problems) == before))
    return parsed, excluded


def find_duplicates(rows: list[ParsedRow], log: ProblemLog, what: str) -> None:
    """Report rows of one group whose values are all identical to an earlier row's.

    Parameters
    ----------
    rows : list of ParsedRow
        The rows of one group (formulation, temperature).
    log : ProblemLog
        Receives one problem per duplicate row.
    what : str
        How the message names the compared values, e.g. ``"values (formulation 'A')"``.
    """
    seen: dict[tuple[tuple[str, float], ...], int] = {}
    for r in rows:
        key = tuple(sorted(r.values.items()))
        if not key or not r.complete:
            continue
        if key in seen:
            log.add(
                r.line,
                None,
                f"duplicate row: same {what} as line {seen[key]}; remove one, or mark it in an 'exclude' column",
            )
        else:
            seen[key] = r.line
