"""Reading a table from one sheet of an .xlsx workbook (openpyxl).

Line numbers are the spreadsheet's row numbers, columns are named by their letters. Rows
whose first cell is text starting with ``#`` are comments (their cells joined by spaces),
as in text files, so ``# sample_height: 10 mm`` works there too. Empty rows hold no numbers
and are only recorded. Cached values of formulas are read; a formula never calculated (a
workbook written by a program and not opened in Excel) reads as blank.
"""

from __future__ import annotations

import io
import warnings

from openpyxl.utils import get_column_letter

from gvfit.data.cells import Cell, cell_text
from gvfit.data.problems import ProblemLog
from gvfit.data.raw import RawRow, RawTable
from gvfit.errors import keyword


def read_xlsx_table(file: str, data: bytes, sheet: str | None, log: ProblemLog) -> RawTable | None:
    """Read sheet ``sheet`` (or the only sheet) of an .xlsx file; problems go to ``log``.

    Parameters
    ----------
    file : str
        How messages and the table name the file.
    data : bytes
        The workbook's bytes.
    sheet : str or None
        The sheet to read; None: the workbook must have exactly one.
    log : ProblemLog
        Receives every problem (unreadable workbook, ambiguous or missing sheet, bad rows).

    Returns
    -------
    RawTable or None
        The sheet's table (cells as openpyxl typed them), None if it cannot be read.
    """
    import openpyxl

    try:
        with warnings.catch_warnings():
            # openpyxl warns about styles/extensions it drops; they carry no data
            warnings.simplefilter("ignore")
            wb = openpyxl.load_workbook(io.BytesIO(data), read_only=True, data_only=True)
    except Exception as exc:  # zipfile, XML and openpyxl errors of a corrupt file
        log.add(None, None, f"is not a readable .xlsx workbook ({type(exc).__name__}: {exc})")
        return None
    try:
        names = list(wb.sheetnames)
        if sheet is None:
            if len(names) != 1:
                kw = keyword("sheet", "NAME")
                log.add(
                    None,
                    None,
                    f"has {len(names)} sheets ({', '.join(map(repr, names))}): name the one to read ({kw})",
                    keywords=(kw,),
                )
                return None
            sheet = names[0]
        elif sheet not in names:
            log.add(None, None, f"has no sheet {sheet!r}; its sheets are {', '.join(map(repr, names))}")
            return None
        ws = wb[sheet]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            grid = [(i, list(r)) for i, r in enumerate(ws.iter_rows(min_row=1, values_only=True), start=1)]
    except Exception as exc:
        log.add(None, None, f"sheet {sheet!r} cannot be read ({type(exc).__name__}: {exc})")
        return None
    finally:
        wb.close()
    return _table_from_grid(file, sheet, grid, log)


def _is_blank(cell: Cell) -> bool:
    return cell is None or (isinstance(cell, str) and not cell.strip())


def _table_from_grid(file: str, sheet: str, grid: list[tuple[int, list[Cell]]], log: ProblemLog) -> RawTable | None:
    comments: list[tuple[int, str]] = []
    blank: list[int] = []
    body: list[tuple[int, list[Cell]]] = []
    for i, cells in grid:
        while cells and _is_blank(cells[-1]):
            cells.pop()
        if not cells:
            blank.append(i)
        elif isinstance(cells[0], str) and cells[0].strip().startswith("#"):
            text = " ".join(cell_text(c) for c in cells if not _is_blank(c))
            comments.append((i, text.strip()[1:].strip()))
        else:
            body.append((i, cells))
    if not body:
        log.add(None, None, f"sheet {sheet!r} is empty: no header row and no data rows")
        return None
    header_line, header_cells = body[0]
    if any(isinstance(c, (int, float)) and not isinstance(c, bool) for c in header_cells):
        log.add(
            header_line,
            None,
            f"sheet {sheet!r}: no header row: the first non-comment row "
            "holds numbers; add a row naming the columns, e.g. 'V [mm/s]', 'G [kJ/m^2]'",
        )
        return None
    header = [cell_text(c).strip() for c in header_cells]
    n = len(header)
    rows = []
    for line, cells in body[1:]:
        if len(cells) > n:
            refs = ", ".join(get_column_letter(j + 1) for j in range(n, len(cells)) if not _is_blank(cells[j]))
            log.add(
                line,
                None,
                f"has values right of the last header column (in {refs}); "
                "give those columns a header or delete the values",
            )
            continue
        padded = [None if _is_blank(c) else c for c in cells] + [None] * (n - len(cells))
        rows.append(RawRow(line, tuple(padded)))
    return RawTable(
        file=file,
        format="xlsx",
        header=tuple(header),
        header_line=header_line,
        column_refs=tuple(get_column_letter(j + 1) for j in range(n)),
        rows=tuple(rows),
        comments=tuple(comments),
        sheet=sheet,
        blank_lines=tuple(blank),
    )
