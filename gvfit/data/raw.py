"""A table as read from a file, before any column is interpreted.

Every reader (:mod:`~gvfit.data.text_table`, :mod:`~gvfit.data.xlsx_table`,
:mod:`~gvfit.data.json_table`) produces a :class:`RawTable`: the header cells, every data row
with its 1-based line, comment lines and any inline metadata, each with where it was found.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from gvfit.data.cells import Cell

Format = Literal["csv", "tsv", "txt", "xlsx", "json"]
FORMATS: tuple[str, ...] = ("csv", "tsv", "txt", "xlsx", "json")


@dataclass(frozen=True)
class RawRow:
    """One data row: its 1-based line (spreadsheet row) and its cells, padded to the header.

    Attributes
    ----------
    line : int
        1-based line (spreadsheet row) of the row.
    cells : tuple[Cell, ...]
        Its cells in header order, padded to the header's length.
    """

    line: int
    cells: tuple[Cell, ...]


@dataclass(frozen=True)
class RawTable:
    """A table as read, cells uninterpreted.

    Attributes
    ----------
    file : str
        The file as the user named it.
    format : Format
    header : tuple of str
        Header cells as written.
    header_line : int
        1-based line of the header.
    column_refs : tuple of str
        How an editor names each column: ``"1"``, ``"2"``, ... for text and JSON, ``"A"``,
        ``"B"``, ... for a spreadsheet.
    rows : tuple of RawRow
    comments : tuple of (int, str)
        ``#`` comment lines (text after the ``#``) with their lines.
    metadata : dict or None
        Inline metadata (the ``metadata`` object of a JSON table).
    metadata_line : int or None
        Line where the inline metadata starts.
    sheet : str or None
        Spreadsheet sheet the table came from.
    encoding : str or None
        Text encoding used to decode a text file.
    delimiter : str or None
        Field delimiter of a text file (``None``: whitespace).
    blank_lines : tuple of int
        1-based lines that were blank (they hold no numbers and are only recorded).
    """

    file: str
    format: Format
    header: tuple[str, ...]
    header_line: int
    column_refs: tuple[str, ...]
    rows: tuple[RawRow, ...]
    comments: tuple[tuple[int, str], ...] = ()
    metadata: dict[str, Any] | None = None
    metadata_line: int | None = None
    sheet: str | None = None
    encoding: str | None = None
    delimiter: str | None = None
    blank_lines: tuple[int, ...] = field(default=())
