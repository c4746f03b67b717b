"""Options that say how to read a file, as opposed to metadata about the measurement."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from gvfit.data.cells import DECIMALS, Decimal
from gvfit.errors import GvfitError


@dataclass(frozen=True)
class ReadOptions:
    """How to read a table.

    Attributes
    ----------
    sheet : str or None
        Spreadsheet sheet to read; None: the only sheet.
    decimal : {".", ","}
        Decimal separator of numbers written as text. With ``","`` a CSV is expected to
        separate fields by ``;`` (found from the header line).
    delimiter : str or None
        Field delimiter of a text table; None: ``\\t`` for .tsv, whitespace for .txt, and
        for .csv the most frequent of ``,``, ``;`` and tab in the header line.
    units : mapping of str to str
        Unit of a column whose header states none, by header text or role (``{"V": "mm/s"}``).
        A header that states a different unit is an error.
    columns : mapping of str to str
        Role of a column whose name gvfit does not recognise, by header text
        (``{"v_crack [mm/s]": "V"}``); the role ``"ignore"`` keeps the column as an unused
        text column.
    """

    sheet: str | None = None
    decimal: Decimal = "."
    delimiter: str | None = None
    units: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    columns: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self) -> None:
        if self.decimal not in DECIMALS:
            raise GvfitError(f"decimal={self.decimal!r}; valid: {', '.join(map(repr, DECIMALS))}")
        if self.delimiter is not None and len(self.delimiter) != 1:
            raise GvfitError(f"delimiter={self.delimiter!r} must be one character")
        object.__setattr__(self, "units", MappingProxyType(dict(self.units)))
        object.__setattr__(self, "columns", MappingProxyType(dict(self.columns)))
