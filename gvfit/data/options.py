"""Options that say how to read a file, as opposed to metadata about the measurement."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from gvfit.data.cells import DECIMALS, Decimal
from gvfit.data.plausible import check_names
from gvfit.errors import GvfitError


@dataclass(frozen=True)
class ReadOptions:
    r"""How to read a table.

    Attributes
    ----------
    sheet : str or None
        Spreadsheet sheet to read; None: the only sheet.
    decimal : {".", ","}
        Decimal separator of numbers written as text. With ``","`` a CSV is expected to
        separate fields by ``;`` (found from the header line).
    delimiter : str or None
        Field delimiter of a text table; None: ``\t`` for .tsv, whitespace for .txt, and
        for .csv the most frequent of ``,``, ``;`` and tab in the header line.
    units : mapping of str to str
        Unit of a column whose header states none, by header text or role (``{"V": "mm/s"}``).
        A header that states a different unit is an error.
    columns : mapping of str to str
        Role of a column whose name gvfit does not recognise, by header text
        (``{"v_crack [mm/s]": "V"}``); the role ``"ignore"`` keeps the column as an unused
        text column.
    accept_range : frozenset of str
        Quantities (keys of :data:`gvfit.data.plausible.PLAUSIBLE`: ``"G"``, ``"V"``,
        ``"sample_height"``, ...) whose values may lie outside their plausible range; each
        one used is recorded in the provenance.
    """

    sheet: str | None = None
    decimal: Decimal = "."
    delimiter: str | None = None
    units: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    columns: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    accept_range: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        if self.decimal not in DECIMALS:
            raise GvfitError(f"decimal={self.decimal!r}; valid: {', '.join(map(repr, DECIMALS))}")
        if self.delimiter is not None and len(self.delimiter) != 1:
            raise GvfitError(f"delimiter={self.delimiter!r} must be one character")
        object.__setattr__(self, "units", MappingProxyType(dict(self.units)))
        object.__setattr__(self, "columns", MappingProxyType(dict(self.columns)))
        if isinstance(self.accept_range, str):  # one name, not its letters
            object.__setattr__(self, "accept_range", frozenset([self.accept_range]))
        object.__setattr__(self, "accept_range", check_names(self.accept_range))


def read_options(kwargs: dict[str, Any]) -> tuple[ReadOptions, dict[str, Any]]:
    """Split keyword arguments of :func:`gvfit.load` into read options and metadata.

    Parameters
    ----------
    kwargs : dict of str to object
        Keyword arguments of :func:`gvfit.load` (as the command line's ``load_kwargs`` or a
        batch plan's load settings give them); read options not given get their defaults.

    Returns
    -------
    options : ReadOptions
        The read options (``sheet``, ``decimal``, ``delimiter``, ``units``, ``columns``,
        ``accept_range``).
    metadata : dict of str to object
        The remaining keyword arguments: metadata.
    """
    kw = dict(kwargs)
    options = ReadOptions(
        sheet=kw.pop("sheet", None),
        decimal=kw.pop("decimal", "."),
        delimiter=kw.pop("delimiter", None),
        units=kw.pop("units", {}),
        columns=kw.pop("columns", {}),
        accept_range=frozenset(kw.pop("accept_range", ())),
    )
    return options, kw
