"""The records a loader returns.

:class:`Measurement`, its :class:`Provenance`, and :class:`MeasurementSet` for long-format
files holding several formulations.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from gvfit._types import Array
from gvfit.data.columns import Column
from gvfit.data.metadata import MetadataEntry
from gvfit.data.rows import ExcludedRow

GSource = Literal["measured", "w*L", "stress-strain curve"]


@dataclass(frozen=True, eq=False)
class Provenance:
    """Where every number of a :class:`Measurement` came from.

    Attributes
    ----------
    file : str
        Data file as the user named it.
    sha256 : str
        SHA-256 of the file's bytes (hex).
    format : str
        ``"csv"``, ``"tsv"``, ``"txt"``, ``"xlsx"`` or ``"json"``; ``"dataframe"`` for a pandas
        DataFrame (:func:`gvfit.data.frame.load_frame`).
    lines : ndarray of int
        1-based line (spreadsheet row) of each point, in the order of ``Measurement.V``.
    columns : tuple of Column
        Every interpreted column: header, role, unit as written, SI unit, factor.
    G_source : {"measured", "w*L", "stress-strain curve"}
    G_formula : str
        How G was obtained, in words and symbols, with the values used.
    excluded : tuple of ExcludedRow
        Rows left out on purpose (``exclude`` column), with their cells as written.
    comments : tuple of (int, str)
        Comment lines of the file with their lines.
    ignored_columns : tuple of str
        Headers of columns gvfit did not use; their cells are in ``Measurement.extra``.
    sheet, encoding, delimiter : str or None
        How the file was read.
    sidecar : str or None
        Sidecar metadata file that was read.
    curve : str or None
        Stress-strain curve used for G, described.
    gvfit_version : str
    accepted_ranges : tuple of str
        Values outside their plausible range (:mod:`gvfit.data.plausible`) that were
        accepted on request (``accept_range`` / ``--accept-range``), one line each.
    accept_range : frozenset of str
        Every quantity the user allowed outside its plausible range, used or not (the
        fitting layer checks the fitted ``G_c`` with
        ``gvfit.data.plausible.check_value("G_c", value, accept_range)``).
    decimal : str or None
        The decimal separator the numbers were read with (``decimal=``); None where the
        reader did not say.
    units_given, columns_given : mapping of str to str or None
        The ``units=`` and ``columns=`` overrides the data were read with (empty: every unit
        and role came from the header); None where the reader did not say.
    """

    file: str
    sha256: str
    format: str
    lines: NDArray[np.int64]
    columns: tuple[Column, ...]
    G_source: GSource
    G_formula: str
    excluded: tuple[ExcludedRow, ...] = ()
    comments: tuple[tuple[int, str], ...] = ()
    ignored_columns: tuple[str, ...] = ()
    sheet: str | None = None
    encoding: str | None = None
    delimiter: str | None = None
    sidecar: str | None = None
    curve: str | None = None
    gvfit_version: str = ""
    accepted_ranges: tuple[str, ...] = ()
    accept_range: frozenset[str] = frozenset()
    decimal: str | None = None
    units_given: Mapping[str, str] | None = None
    columns_given: Mapping[str, str] | None = None

    def __post_init__(self) -> None:
        self.lines.setflags(write=False)

    def column(self, role: str) -> Column | None:
        """The column holding ``role`` (``"V"``, ``"G"``, ...), if any.

        Parameters
        ----------
        role : str
            A column role, e.g. ``"V"``, ``"G"``, ``"w"`` or ``"strain"``.

        Returns
        -------
        Column or None
            The first column with that role; None when the table has none.
        """
        return next((c for c in self.columns if c.role == role), None)


def _frozen(a: Array | None, n: int, name: str) -> None:
    if a is None:
        return
    if a.shape != (n,):
        raise ValueError(f"{name} has shape {a.shape}, V has ({n},)")
    a.setflags(write=False)


@dataclass(frozen=True, eq=False)
class Measurement:
    """One specimen's (or formulation's) fixed-grip G-V data in SI units.

    Attributes
    ----------
    V : ndarray
        Crack velocity, m/s, in file order.
    G : ndarray
        Fracture (tearing) energy, J/m^2, measured or derived (see ``provenance.G_formula``).
    V_err, G_err : ndarray or None
        Per-point standard uncertainties, m/s and J/m^2, when the file gives them.
    strain : ndarray or None
        Applied strain (dimensionless), when the file gives it.
    w : ndarray or None
        Energy density, J/m^3, when given or derived from the stress-strain curve.
    metadata : mapping of str to MetadataEntry
        Keys of ``measurement_metadata.schema.json``; each entry has SI ``value``, ``unit``,
        the ``text`` as written and its ``source``.
    provenance : Provenance
    extra : mapping of str to tuple of str
        Cells (as text) of columns gvfit did not use, by header, one per point.
    """

    V: Array
    G: Array
    metadata: Mapping[str, MetadataEntry]
    provenance: Provenance
    V_err: Array | None = None
    G_err: Array | None = None
    strain: Array | None = None
    w: Array | None = None
    extra: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self) -> None:
        n = self.V.shape[0] if self.V.ndim == 1 else -1
        for name in ("V", "G", "V_err", "G_err", "strain", "w"):
            _frozen(getattr(self, name), n, name)
        if self.provenance.lines.shape != (n,):
            raise ValueError("provenance.lines must have one line per point")
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))
        object.__setattr__(self, "extra", MappingProxyType(dict(self.extra)))

    def __len__(self) -> int:
        return int(self.V.shape[0])

    @property
    def n(self) -> int:
        """Number of points."""
        return len(self)

    @property
    def formulation(self) -> str | None:
        """The formulation name, if the metadata or a formulation column gives one."""
        e = self.metadata.get("formulation")
        return None if e is None else str(e.value)

    @property
    def sample_height(self) -> float | None:
        """Unstrained specimen height L, m, if given."""
        e = self.metadata.get("sample_height")
        return None if e is None else float(e.value)  # type: ignore[arg-type]

    @property
    def name(self) -> str:
        """The formulation, or else the file's stem: a label for plots and reports.

        When a temperature column split the file, the temperature follows: ``"SBR-1 @ 23 degC"``.
        """
        base = self.formulation or Path(self.provenance.file).stem
        t = self.metadata.get("temperature")
        if t is not None and t.source.label.startswith("column "):
            return f"{base} @ {t.text}"
        return base

    def metadata_value(self, key: str) -> object | None:
        """SI value (or plain value) of a metadata key, None if not given.

        Parameters
        ----------
        key : str
            A key of the metadata schema, e.g. ``"sample_height"`` (m) or ``"temperature"`` (K).

        Returns
        -------
        object or None
        """
        e = self.metadata.get(key)
        return None if e is None else e.value

    def __repr__(self) -> str:
        return (
            f"Measurement({self.name!r}, n={self.n}, V={self.V.min():.3g}..{self.V.max():.3g}"
            f" m/s, G={self.G.min():.3g}..{self.G.max():.3g} J/m^2, "
            f"file={self.provenance.file!r})"
        )


@dataclass(frozen=True, eq=False)
class MeasurementSet:
    """The measurements of a long-format file, in order of appearance.

    One per formulation (and per temperature, when a temperature column gives one per row).

    Iterating yields the measurements; indexing takes a formulation name or a position.

    Attributes
    ----------
    measurements : tuple of Measurement
    file : str
    """

    measurements: tuple[Measurement, ...]
    file: str

    def __post_init__(self) -> None:
        names = [m.name for m in self.measurements]
        if len(set(names)) != len(names):
            raise ValueError(f"formulation names must be unique: {names}")

    @property
    def names(self) -> tuple[str, ...]:
        """Formulation names."""
        return tuple(m.name for m in self.measurements)

    @property
    def name(self) -> str:
        """Not defined: a MeasurementSet holds several named measurements.

        Raises
        ------
        AttributeError
            Always, saying how to pick a member (``ms["NAME"]``, ``ms.names``, ``ms.items()``).
        """
        first = repr(self.names[0]) if self.names else "'NAME'"
        raise AttributeError(
            f"a MeasurementSet has no single name: it holds the formulations {list(self.names)} of "
            f"{self.file!r}; pick one with ms[{first}] (or ms[0]), or iterate ms.items()"
        )

    def __len__(self) -> int:
        return len(self.measurements)

    def __iter__(self) -> Iterator[Measurement]:
        return iter(self.measurements)

    def __getitem__(self, key: str | int) -> Measurement:
        if isinstance(key, int):
            return self.measurements[key]
        for m in self.measurements:
            if m.name == key:
                return m
        raise KeyError(f"no formulation {key!r}; formulations: {', '.join(self.names)}")

    def __contains__(self, key: object) -> bool:
        return key in self.names

    def items(self) -> Iterator[tuple[str, Measurement]]:
        """(name, measurement) pairs."""
        return ((m.name, m) for m in self.measurements)

    def __repr__(self) -> str:
        return f"MeasurementSet({list(self.names)}, file={self.file!r})"
