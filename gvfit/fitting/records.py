"""Typed sub-records of a :class:`~gvfit.fitting.result.FitResult` (the parts of ``result.json``).

Each record is a frozen dataclass with the JSON field names as attributes. Reading by key
(``record["passed"]``, ``record.get("tau")``) is kept so that code written against the JSON
layout reads the typed record unchanged; fields a newer writer adds that this version does
not know are kept in ``extra`` and written back, never dropped.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, fields, is_dataclass
from typing import Any, ClassVar, Literal, TypeVar

import numpy as np

from gvfit.fitting.errors import FitError

Status = Literal["final", "not-converged", "least-squares-only"]
STATUSES: tuple[Status, ...] = ("final", "not-converged", "least-squares-only")

R = TypeVar("R", bound="Record")


def plain(obj: Any) -> Any:
    """JSON-ready form of records, dataclasses, tuples, numpy scalars and arrays, recursively.

    The one JSON normaliser of gvfit. Objects with a ``to_json`` method use it; other
    dataclasses become dicts of their fields. Non-finite floats become None: JSON has no NaN
    or infinity, and a diagnostic that could not be estimated (e.g. tau of a chain too short
    for it) is unknown, not a number.

    Parameters
    ----------
    obj : object
        A record, dataclass, mapping, sequence, numpy value or plain JSON value.

    Returns
    -------
    object
        The same content built of dict, list, str, int, float, bool and None only.
    """
    kind = type(obj)
    if kind is float:  # the common leaves first (a record holds arrays of them)
        return obj if math.isfinite(obj) else None
    if kind is str or kind is int or kind is bool or obj is None:
        return obj
    if kind is list:
        return [plain(v) for v in obj]
    if isinstance(obj, Record):
        return obj.to_json()
    if hasattr(obj, "to_json") and callable(obj.to_json):
        return plain(obj.to_json())
    if is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: plain(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, Mapping):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        return float(obj) if np.isfinite(obj) else None
    return obj


@dataclass(frozen=True)
class Record(Mapping[str, Any]):
    """Base of the sub-records: typed fields, read access by JSON key, lossless round trip.

    Attributes
    ----------
    extra : Mapping[str, Any]
        Fields of the JSON record this version does not know (kept, written back).
    """

    extra: Mapping[str, Any] = field(default_factory=dict, kw_only=True, repr=False, compare=False)

    _nested: ClassVar[dict[str, type[Record]]] = {}
    _sequences: ClassVar[frozenset[str]] = frozenset()

    def _names(self) -> list[str]:
        return [f.name for f in fields(self) if f.name != "extra"]

    def __getitem__(self, key: str) -> Any:
        if key != "extra" and key in self._names():
            return getattr(self, key)
        if key in self.extra:
            return self.extra[key]
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return iter([*self._names(), *self.extra])

    def __len__(self) -> int:
        return len(self._names()) + len(self.extra)

    def to_json(self) -> dict[str, Any]:
        """The record as JSON-ready dict (the layout of ``result.json``)."""
        out = {name: plain(getattr(self, name)) for name in self._names()}
        out.update({k: plain(v) for k, v in self.extra.items()})
        return out

    @classmethod
    def from_json(cls: type[R], d: Mapping[str, Any]) -> R:
        """Build from a JSON dict.

        Unknown keys go to ``extra``; missing optional fields get their defaults; a missing
        required field raises :class:`FitError` naming it.

        Parameters
        ----------
        d : mapping of str to object
            The record as decoded from JSON; nested records may be mappings.

        Returns
        -------
        Record
            An instance of the class it is called on.

        Raises
        ------
        FitError
            If a required field is missing.
        """
        known = {f.name: f for f in fields(cls) if f.name != "extra"}
        kwargs: dict[str, Any] = {}
        for name, value in d.items():
            if name not in known:
                continue
            if name in cls._nested and value is not None:
                value = cls._nested[name].coerce(value)
            elif name in cls._sequences and value is not None:
                value = list(value)  # JSON arrays stay lists (code compares them with lists)
            kwargs[name] = value
        extra = {k: v for k, v in d.items() if k not in known}
        try:
            return cls(**kwargs, extra=extra)
        except TypeError as exc:
            raise FitError(f"{cls.__name__} record incomplete: {exc}") from exc

    @classmethod
    def coerce(cls: type[R], value: Any) -> R:
        """``value`` if it is already this record, else :meth:`from_json` of the mapping.

        Parameters
        ----------
        value : Record or mapping
            This record, or its JSON dict.

        Returns
        -------
        Record
            An instance of the class it is called on.

        Raises
        ------
        FitError
            If ``value`` is neither, or the mapping lacks a required field.
        """
        if isinstance(value, cls):
            return value
        if isinstance(value, Mapping):
            return cls.from_json(value)
        raise FitError(f"{cls.__name__} must be a mapping or a {cls.__name__}, got {type(value).__name__}")


@dataclass(frozen=True)
class GateRecord(Record):
    """The MCMC convergence gate: verdict and the numbers it was made from (None without MCMC).

    Attributes
    ----------
    passed : bool
        Whether the gate passed (False without MCMC).
    tau : dict[str, float] | None
        Integrated autocorrelation time per coordinate, steps.
    ess : dict[str, float] | None
        Bulk effective sample size per coordinate.
    acceptance : float | None
        Mean acceptance fraction over the walkers.
    rhat : dict[str, float] | None
        Rank-normalised split-R-hat of each coordinate.
    n_steps : int | None
        Steps run per walker.
    discard : int | None
        Burn-in steps dropped before any summary.
    n_walkers : int | None
        Walkers of all ensembles together (the chain's second axis).
    seconds : float | None
        Wall time of the sampling stage, s.
    criteria : dict[str, float] | None
        The gate's thresholds (:class:`gvfit.fitting.sampling.GateCriteria` as a dict).
    """

    passed: bool
    tau: dict[str, float] | None = None
    ess: dict[str, float] | None = None
    acceptance: float | None = None
    rhat: dict[str, float] | None = None
    n_steps: int | None = None
    discard: int | None = None
    n_walkers: int | None = None
    seconds: float | None = None
    criteria: dict[str, float] | None = None


@dataclass(frozen=True)
class LeastSquaresRecord(Record):
    """The least-squares stage: convergence, cost, optimum in the fitted coordinates.

    Attributes
    ----------
    success : bool
        Whether the best start's optimiser reported success.
    message : str
        The best start's optimiser message.
    nfev : int | None
        Function evaluations of the best start.
    cost : float | None
        Sum of squared residuals at the optimum (-2 ln posterior up to a constant).
    n_starts : int | None
        Number of starts run.
    n_reached_optimum : int | None
        Number of starts that reached the best cost.
    at_bound : list[str]
        Parameters whose optimum lies at a bound of their box.
    covariance_condition : float | None
        Condition number of the Laplace covariance; None when not finite.
    optimum : dict[str, float]
        The optimum's parameters by name, in their SI units.
    coordinates : list[str]
        The fitted coordinate of each free parameter, e.g. ``log10(lam-1)``.
    """

    success: bool
    message: str = ""
    nfev: int | None = None
    cost: float | None = None
    n_starts: int | None = None
    n_reached_optimum: int | None = None
    at_bound: list[str] = field(default_factory=list)
    covariance_condition: float | None = None
    optimum: dict[str, float] = field(default_factory=dict)
    coordinates: list[str] = field(default_factory=list)

    _sequences: ClassVar[frozenset[str]] = frozenset({"at_bound", "coordinates"})


@dataclass(frozen=True)
class DiagnosticsRecord(Record):
    """Convergence of the whole fit: the verdict, every reason against it, both stages.

    Attributes
    ----------
    converged : bool
        Whether the fit may be reported as final (every reason against it is in ``reasons``).
    gate : GateRecord
        The MCMC convergence gate.
    reasons : list[str]
        One sentence per reason against convergence (empty when converged).
    rival_optima : list[dict[str, Any]]
        Other least-squares optima: G_c (J/m^2), their -2 ln posterior above the best's, unit.
    least_squares : LeastSquaresRecord | None
        The least-squares stage; None when not recorded.
    outliers : dict[str, Any] | None
        The residual screen at the best fit (:func:`gvfit.fitting.outliers.screen`): threshold,
        robust scale, and the points beyond it (``flagged``); advice only, nothing is dropped.
        None in records written before the screen.
    """

    converged: bool
    gate: GateRecord
    reasons: list[str] = field(default_factory=list)
    rival_optima: list[dict[str, Any]] = field(default_factory=list)
    least_squares: LeastSquaresRecord | None = None
    outliers: dict[str, Any] | None = None

    def flagged_points(self, lines: list[int] | None = None) -> list[dict[str, Any]]:
        """The points the outlier screen flags, each with its file line where known.

        Parameters
        ----------
        lines : list of int, optional
            1-based file line of each point (``data.points.lines``), for points whose
            record carries no line.

        Returns
        -------
        list of dict
            ``{index, line, V, G, G_fit, z}`` per flagged point, in file order (empty when
            none, or when no screen was recorded).
        """
        out = []
        for p in (self.outliers or {}).get("flagged", []):
            line = p.get("line")
            if line is None and lines is not None:
                line = int(lines[p["index"]])
            out.append({**p, "line": line})
        return out

    _nested: ClassVar[dict[str, type[Record]]] = {"gate": GateRecord, "least_squares": LeastSquaresRecord}
    _sequences: ClassVar[frozenset[str]] = frozenset({"reasons", "rival_optima"})


@dataclass(frozen=True)
class SelectionRecord(Record):
    """The model ladder: Kelvin-Voigt against Zener by information criteria.

    Attributes
    ----------
    preferred : str | None
        Model the information criteria prefer.
    chosen : str | None
        Model fitted: the preferred one under "auto", else the one asked for.
    statement : str | None
        One sentence stating the ladder's verdict.
    criteria : dict[str, dict[str, Any]]
        Information criteria (k, n, log_likelihood, aic, bic) of each candidate model, by name.
    """

    preferred: str | None = None
    chosen: str | None = None
    statement: str | None = None
    criteria: dict[str, dict[str, Any]] = field(default_factory=dict)


@dataclass(frozen=True)
class AdviceRecord(Record):
    """Where one extra measurement would narrow the w_c interval most.

    Attributes
    ----------
    G : float
        Fracture energy of the suggested point, J/m^2.
    V_expected : float
        Crack velocity expected there, m/s.
    ci95_shrink : float
        Expected 95 % width of w_c after the point, over the width now (dimensionless).
    """

    G: float
    V_expected: float
    ci95_shrink: float


@dataclass(frozen=True)
class IdentifiabilityRecord(Record):
    """How well the data constrain one parameter (posterior width against prior width).

    Attributes
    ----------
    name : str
        The parameter, G_c or jump velocity concerned.
    status : str
        "constrained", "weakly constrained", "bounded below only", "bounded above only", "not constrained", or (for G_c
        and the jump velocities) "extrapolated".
    message : str
        The verdict in words.
    width_ratio : float | None
        95 % posterior width / prior width, in the fitted coordinate (None for the "extrapolated" statements, which
        have no prior width).
    """

    name: str
    status: str
    message: str = ""
    width_ratio: float | None = None


@dataclass(frozen=True)
class PointsRecord(Record):
    """The fitted points themselves, SI, in file order (so a saved fit never needs its file).

    Attributes
    ----------
    V : list[float]
        Crack velocity, m/s.
    G : list[float]
        Fracture energy, J/m^2.
    V_err : list[float] | None
        Per-point uncertainty of V, m/s; None when the file gives none.
    G_err : list[float] | None
        Per-point uncertainty of G, J/m^2; None when the file gives none.
    lines : list[int] | None
        1-based line (spreadsheet row) of each point in the file.
    G_formula : str | None
        How G was computed from the raw columns, described; None when given directly.
    unit : dict[str, str]
        Units of the point values, by column.
    """

    V: list[float]
    G: list[float]
    V_err: list[float] | None = None
    G_err: list[float] | None = None
    lines: list[int] | None = None
    G_formula: str | None = None
    unit: dict[str, str] = field(default_factory=lambda: {"V": "m/s", "G": "J/m^2"})

    _sequences: ClassVar[frozenset[str]] = frozenset({"V", "G", "V_err", "G_err", "lines"})

    @property
    def n(self) -> int:
        """Number of points."""
        return len(self.V)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """``(V, G)`` as float arrays, m/s and J/m^2."""
        return np.asarray(self.V, dtype=float), np.asarray(self.G, dtype=float)


@dataclass(frozen=True)
class DataRecord(Record):
    """What was fitted: provenance, the points, how the file was read, its metadata.

    Attributes
    ----------
    file : str
        The file as the user named it.
    sha256 : str
        SHA-256 hex digest of the file.
    n_points : int
        Number of points fitted.
    rows_excluded : list[Any]
        1-based file lines left out on purpose (the data layer's ``exclude`` column).
    formulation : str | None
        The formulation fitted; None when not named.
    sample_height : float | None
        Sample height L, m.
    synthetic : bool
        Whether the data are synthetic.
    points : PointsRecord | None
        The fitted points themselves; None in records written before they were stored.
    read : dict[str, Any] | None
        How the file was read: format, sheet, delimiter, encoding, each column's header, role and unit as written, and
        how G was obtained.
    metadata : dict[str, dict[str, Any]] | None
        The measurement's metadata, ``key -> {value (SI), unit, text, source}``.
    """

    file: str
    sha256: str
    n_points: int
    rows_excluded: list[Any] = field(default_factory=list)
    formulation: str | None = None
    sample_height: float | None = None
    synthetic: bool = False
    points: PointsRecord | None = None
    read: dict[str, Any] | None = None
    metadata: dict[str, dict[str, Any]] | None = None

    _nested: ClassVar[dict[str, type[Record]]] = {"points": PointsRecord}
    _sequences: ClassVar[frozenset[str]] = frozenset({"rows_excluded"})


def records(cls: type[R], items: Any) -> tuple[R, ...]:
    """A tuple of records from a list of mappings or records (None -> empty).

    Parameters
    ----------
    cls : type
        The :class:`Record` subclass of the items.
    items : iterable of (Record or mapping), or None
        The items.

    Returns
    -------
    tuple of Record
        One ``cls`` per item, in order.
    """
    return tuple(cls.coerce(x) for x in (items or ()))
