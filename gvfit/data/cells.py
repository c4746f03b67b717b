"""Reading one table cell as a number or a flag, or saying exactly why it is not one.

Numbers are matched by a strict pattern (no thousands separators, no ``1_000``, no ``inf``),
so that nothing a lab did not write is read into a cell. A decimal comma (``0,52``) is read
only when the caller says the file uses one (``decimal=","``); otherwise the rule says so.
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from typing import Literal

from gvfit.errors import keyword

Decimal = Literal[".", ","]
DECIMALS: tuple[str, ...] = (".", ",")
DECIMAL_COMMA = keyword("decimal", ",")
DECIMAL_POINT = keyword("decimal", ".")
CELL_KEYWORDS = (DECIMAL_COMMA, DECIMAL_POINT)
"""The keywords the rules of :func:`parse_number` may name."""

_NUMBER = re.compile(r"^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")
_COMMA_NUMBER = re.compile(r"^[+-]?(?:\d+,?\d*|,\d+)(?:[eE][+-]?\d+)?$")
_NOT_A_NUMBER = {
    "nan",
    "na",
    "n/a",
    "#n/a",
    "null",
    "none",
    "-",
    "--",
    "?",
    "#value!",
    "#div/0!",
    "#num!",
    "#ref!",
    "#name?",
}
_INFINITE = {"inf", "+inf", "-inf", "infinity", "+infinity", "-infinity", "∞"}

Cell = str | float | int | bool | _dt.datetime | _dt.date | _dt.time | None


def cell_text(cell: Cell) -> str:
    """The cell as a user would see it (for messages and the provenance).

    Parameters
    ----------
    cell : str, float, int, bool, datetime, date, time or None
        A cell as the reader returned it.

    Returns
    -------
    str
        Its text: ``""`` for a blank cell, ``repr`` for integral floats (``3.0``), else ``str``.
    """
    if cell is None:
        return ""
    if isinstance(cell, float) and cell.is_integer() and abs(cell) < 1e15:
        return repr(cell)
    return str(cell)


def parse_number(cell: Cell, decimal: Decimal = ".") -> float | str:
    """The finite number in ``cell``, or a string saying which rule it breaks.

    Returns a ``str`` (the rule) rather than raising, so the caller can collect every problem
    of a file before failing.

    Parameters
    ----------
    cell : str, float, int, bool, datetime, date, time or None
        A cell as the reader returned it.
    decimal : {".", ","}, optional
        Decimal separator of numbers written as text.

    Returns
    -------
    float or str
        The finite value, or the rule the cell breaks (blank, boolean, NaN, infinite, date,
        not a number).
    """
    if cell is None:
        return "blank cell: every used cell needs a value (mark a row to leave out in an 'exclude' column)"
    if isinstance(cell, bool):
        return f"{cell!r} is a boolean, not a number"
    if isinstance(cell, (int, float)):
        value = float(cell)
        if math.isnan(value):
            return "NaN is not a measured value (mark the row in an 'exclude' column instead)"
        if math.isinf(value):
            return f"{value} is not a finite number (a number beyond the largest double, such as 1e400, reads as inf)"
        return value
    if isinstance(cell, (_dt.datetime, _dt.date, _dt.time)):
        return f"{cell} is a date/time, not a number (the spreadsheet may have reformatted it)"
    text = str(cell).strip()
    if not text:
        return parse_number(None)
    low = text.lower()
    if low in _NOT_A_NUMBER:
        return f"{text!r} is not a measured value (leave the row out with an 'exclude' column)"
    if low in _INFINITE:
        return f"{text!r} is not a finite number"
    if decimal == ".":
        if _NUMBER.match(text):
            return _finite(text, float(text))
        if _COMMA_NUMBER.match(text) and "," in text:
            return (
                f"{text!r} has a decimal comma: if the file uses decimal commas pass "
                f"{DECIMAL_COMMA}, otherwise write {text.replace(',', '.')!r}"
            )
        return f"{text!r} is not a number"
    if _COMMA_NUMBER.match(text):
        return _finite(text, float(text.replace(",", ".")))
    if _NUMBER.match(text) and "." in text:
        return (
            f"{text!r} has a decimal point but a decimal comma was asked for (a point may be a "
            f"thousands separator there); write it with a comma or read it with "
            f"{DECIMAL_POINT}"
        )
    return f"{text!r} is not a number"


_PLAIN = re.compile(_NUMBER.pattern[1:-1])  # the same, for fullmatch


def parse_column(cells: list[Cell], decimal: Decimal = ".") -> list[float] | None:
    """Every cell of a column as :func:`parse_number` reads it, when all are plain numbers.

    A column of texts that are decimal numbers (no blank, no space, no decimal comma, all
    finite) is read with a pattern match and ``float`` per cell, in C; any other column gives
    None, and its cells are then read one by one by :func:`parse_number`, which says what
    is wrong with each. For the columns it reads, the values are those of
    :func:`parse_number`.

    Parameters
    ----------
    cells : list of str, float, int, bool, datetime, date, time or None
        The column's cells as the reader returned them.
    decimal : {".", ","}, optional
        Decimal separator of numbers written as text; "," is left to :func:`parse_number`.

    Returns
    -------
    list of float or None
        The values, or None when some cell is not a plain decimal number as text.
    """
    if decimal != "." or not all(type(c) is str for c in cells):
        return None
    if not all(map(_PLAIN.fullmatch, cells)):  # type: ignore[arg-type]  # (all str, checked above)
        return None
    values = list(map(float, cells))  # type: ignore[arg-type]
    return values if all(map(math.isfinite, values)) else None


def _finite(text: str, value: float) -> float | str:
    """``value`` if finite; a number too large for a double (``1e400``) reads as inf."""
    if math.isinf(value):
        return f"{text!r} is not a finite number (beyond the largest double, about 1.8e308; a typo in the exponent?)"
    return value


def parse_flag(cell: Cell, true_words: list[str], false_words: list[str]) -> bool | str:
    """A yes/no cell (the ``exclude`` column), or the rule it breaks; blank means no.

    Parameters
    ----------
    cell : str, float, int, bool, datetime, date, time or None
        A cell of the ``exclude`` column.
    true_words : list of str
        Lower-case words that mean yes.
    false_words : list of str
        Lower-case words that mean no.

    Returns
    -------
    bool or str
        The flag (blank, 0 and False are no; 1 and True are yes), or the rule the cell breaks.
    """
    if cell is None:
        return False
    if isinstance(cell, bool):
        return cell
    if isinstance(cell, (int, float)) and cell in (0, 1):
        return bool(cell)
    text = cell_text(cell).strip().lower()
    if text in true_words:
        return True
    if text in false_words:
        return False
    return (
        f"{cell_text(cell)!r} is not a yes/no value; use one of "
        f"{', '.join(repr(w) for w in true_words)} or leave blank / "
        f"{', '.join(repr(w) for w in false_words if w)}"
    )
