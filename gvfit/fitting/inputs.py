"""What the fit needs from a measurement, in one typed record (:class:`FitData`).

Accepts a :class:`gvfit.data.Measurement` (or any object with SI arrays ``.V`` [m/s] and
``.G`` [J/m^2]) or a plain ``(V, G)`` pair. Per-point standard uncertainties, when present,
are converted to relative ones (sd of ln G = dG/G, sd of ln V = dV/V) because the
likelihood lives in log-log space.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from gvfit.data.digest import sha256_arrays
from gvfit.fitting.errors import FitError
from gvfit.fitting.priors import Array

# attribute names tried, in order, for per-point absolute uncertainties
_G_ERR_NAMES = ("G_err", "G_sigma", "sigma_G", "dG", "G_unc")
_V_ERR_NAMES = ("V_err", "V_sigma", "sigma_V", "dV", "V_unc")
_HEIGHT_NAMES = ("sample_height", "L", "height")

MIN_POINTS = 6


@dataclass(frozen=True)
class FitData:
    """Measured crack velocities and fracture energies, SI, with provenance.

    Attributes
    ----------
    V : Array
        Crack velocity, m/s, > 0.
    G : Array
        Fracture energy, J/m^2, > 0.
    u_lnG : Array
        Per-point sd of ln G (relative uncertainty of G); zeros when the file has none.
    u_lnV : Array
        Per-point sd of ln V; zeros when the file has none.
    sample_height : float | None
        Sample height L, m (needed for w = G/L and l = L/Lam).
    file : str | None
        The file the points were read from, as the user named it; None for arrays given directly.
    sha256 : str
        SHA-256 hex digest of the file, or of the SI arrays when the measurement carries no file hash.
    rows_excluded : tuple[int, ...]
        1-based file lines left out on purpose (the data layer's ``exclude`` column).
    formulation : str | None
        The formulation the points belong to; None when not named.
    has_G_uncertainty : bool
        Whether the source gave per-point uncertainties of G.
    has_V_uncertainty : bool
        Whether the source gave per-point uncertainties of V.
    """

    V: Array
    G: Array
    u_lnG: Array
    u_lnV: Array
    sample_height: float | None
    file: str | None
    sha256: str
    rows_excluded: tuple[int, ...]
    formulation: str | None
    has_G_uncertainty: bool
    has_V_uncertainty: bool

    @property
    def n(self) -> int:
        """Number of (V, G) points in the fit."""
        return int(self.V.size)

    @property
    def lnV(self) -> Array:
        """Natural log of the crack velocities (V in m/s)."""
        return np.log(self.V)

    @property
    def lnG(self) -> Array:
        """Natural log of the fracture energies (G in J/m^2)."""
        return np.log(self.G)


def _first_attr(obj: Any, names: tuple[str, ...]) -> Any:
    for holder in (obj, getattr(obj, "metadata", None), getattr(obj, "provenance", None)):
        if holder is None:
            continue
        for name in names:
            if isinstance(holder, Mapping) and holder.get(name) is not None:
                entry = holder[name]
                return getattr(entry, "value", entry)  # data layer's MetadataEntry
            value = getattr(holder, name, None)
            if value is not None and not callable(value):
                return value
    return None


def _as_positive(x: Any, name: str, n: int | None = None) -> Array:
    try:
        arr = np.asarray(x, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise FitError(f"{name} must be an array of numbers ({exc})") from exc
    if n is not None and arr.size != n:
        raise FitError(f"{name} has {arr.size} values but V has {n}", value=arr.size)
    bad = ~(np.isfinite(arr) & (arr > 0))
    if bad.any():
        i = int(np.argmax(bad))
        raise FitError(f"{name}[{i}] = {float(arr[i])!r} must be finite and > 0", value=arr[i])
    return arr


def data_hash(V: Array, G: Array) -> str:
    """sha256 of the SI arrays (used when the measurement carries no file hash).

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities, m/s.
    G : numpy.ndarray
        Fracture energies, J/m^2.

    Returns
    -------
    str
        Hex SHA-256 of the two arrays as little-endian float64.
    """
    return sha256_arrays(V, G)


def as_fit_data(measurement: Any, sample_height: float | None = None) -> FitData:
    """Coerce a Measurement-like object or a ``(V, G)`` pair into :class:`FitData`.

    Parameters
    ----------
    measurement : Measurement, FitData, SyntheticMeasurement or (V, G)
        An object with ``.V`` (m/s) and ``.G`` (J/m^2) (and optionally uncertainties, sample
        height, file, hash, excluded rows, formulation), or a pair of arrays in SI units.
    sample_height : float or None, optional
        Sample height L, m; None: the measurement's own, if any.

    Returns
    -------
    FitData
        The data in SI units with relative uncertainties of ln G and ln V.

    Raises
    ------
    FitError
        For another type, values not finite and > 0, arrays of unequal length, fewer than
        :data:`MIN_POINTS` points, or a sample height not finite and > 0.
    """
    if isinstance(measurement, FitData):
        if sample_height is None:
            return measurement
        return replace(measurement, sample_height=float(sample_height))
    if isinstance(measurement, tuple | list) and len(measurement) == 2:
        V_raw, G_raw, obj = measurement[0], measurement[1], None
    elif hasattr(measurement, "V") and hasattr(measurement, "G"):
        V_raw, G_raw, obj = measurement.V, measurement.G, measurement
    else:
        raise FitError(
            "measurement must be a gvfit Measurement (with .V and .G) or a (V, G) pair, "
            f"got {type(measurement).__name__}"
        )
    V = _as_positive(V_raw, "V (crack velocity, m/s)")
    G = _as_positive(G_raw, "G (fracture energy, J/m^2)", n=V.size)
    if V.size < MIN_POINTS:
        raise FitError(
            f"{V.size} data points: a fit needs at least {MIN_POINTS} (4 model parameters "
            "and the scatter, with at least one degree of freedom)",
            value=V.size,
        )
    uG = np.zeros_like(G)
    uV = np.zeros_like(V)
    has_uG = has_uV = False
    if obj is not None:
        gerr = _first_attr(obj, _G_ERR_NAMES)
        verr = _first_attr(obj, _V_ERR_NAMES)
        if gerr is not None:
            uG = _as_positive(gerr, "G uncertainty (J/m^2)", V.size) / G
            has_uG = True
        if verr is not None:
            uV = _as_positive(verr, "V uncertainty (m/s)", V.size) / V
            has_uV = True
    if sample_height is None and obj is not None:
        sample_height = _first_attr(obj, _HEIGHT_NAMES)
    if sample_height is not None:
        sample_height = float(sample_height)
        if not (np.isfinite(sample_height) and sample_height > 0):
            raise FitError(f"sample height {sample_height!r} m must be finite and > 0", value=sample_height)
    file = _first_attr(obj, ("file", "path", "source")) if obj is not None else None
    sha = _first_attr(obj, ("sha256", "data_hash", "hash")) if obj is not None else None
    excluded = _first_attr(obj, ("excluded", "rows_excluded")) if obj is not None else None
    lines = tuple(int(getattr(e, "line", e)) for e in (excluded or ()))
    formulation = getattr(obj, "formulation", None) if obj is not None else None
    return FitData(
        V=V,
        G=G,
        u_lnG=uG,
        u_lnV=uV,
        sample_height=sample_height,
        file=None if file is None else str(file),
        sha256=str(sha) if sha is not None else data_hash(V, G),
        rows_excluded=lines,
        formulation=None if formulation is None else str(formulation),
        has_G_uncertainty=has_uG,
        has_V_uncertainty=has_uV,
    )
