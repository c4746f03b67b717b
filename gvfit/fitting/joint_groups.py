"""The groups of a joint fit: one G-V dataset each, with its label, temperature and pool.

A group is one file (or one formulation and temperature of a long-format file, or one
in-memory measurement). Its name is the specimen or formulation label, else the temperature
(``23C``), else both (``A@23C``), else the file stem, whichever first tells every group apart.
Temperatures come from the measurement's metadata (``temperature``: header line, sidecar,
keyword, or a temperature column of a long-format file, which the loader splits into one
measurement per temperature; SI kelvin). Replicate specimens of one formulation name the formulation
in ``formulation`` and the specimen in ``specimen`` metadata; they form one *pool*.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.priors import Array


@dataclass(frozen=True)
class Group:
    """One G-V dataset of a joint fit (SI units).

    Attributes
    ----------
    name : str
        The group's label.
    V : Array
        Crack velocity, m/s.
    lnG : Array
        ln of the fracture energy in J/m^2.
    u_lnG : Array
        Per-point sd of ln G from the file (zeros when absent).
    temperature : float | None
        Test temperature, K.
    pool : str
        Formulation label: specimens with the same pool are replicates of one formulation.
    sample_height : float | None
        Unstrained sample height L, m; None when not given.
    file : str
        The file the points were read from, as the user named it.
    sha256 : str
        SHA-256 hex digest of the file.
    synthetic : bool
        Whether the data are synthetic (made by a script, labelled so).
    """

    name: str
    V: Array
    lnG: Array
    u_lnG: Array
    temperature: float | None
    pool: str
    sample_height: float | None
    file: str
    sha256: str
    synthetic: bool

    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.V.size)


def _meta(obj: Any, key: str) -> Any:
    meta = getattr(obj, "metadata", None) or {}
    entry = meta.get(key) if hasattr(meta, "get") else None
    if entry is None:
        return getattr(obj, key, None) if key != "metadata" else None
    return getattr(entry, "value", entry)


def _temperature_label(T: float) -> str:
    c = T - 273.15
    return f"{c:.0f}C" if abs(c - round(c)) < 1e-6 else f"{c:.1f}C"


def _is_synthetic(obj: Any) -> bool:
    v = getattr(obj, "synthetic", None)
    if v is None:
        v = _meta(obj, "synthetic")
    return str(v).strip().lower() in ("true", "yes", "1")


def make_groups(measurements: Iterable[Any], names: Iterable[str] | None = None) -> tuple[Group, ...]:
    """Groups from measurements (``gvfit.data.Measurement`` or anything with SI ``.V``/``.G``).

    Parameters
    ----------
    measurements : iterable
        Measurements (or one long-format MeasurementSet); V in m/s, G in J/m^2.
    names : iterable of str or None, optional
        The groups' names; None: from the formulation, file and temperature.

    Returns
    -------
    tuple of Group
        One per measurement.

    Raises
    ------
    FitError
        Fewer than two groups, duplicate names, a temperature that is not > 0 K.
    """
    ms = list(measurements)
    if hasattr(ms[0] if len(ms) == 1 else None, "measurements"):
        ms = list(ms[0].measurements)  # one long-format MeasurementSet
    if len(ms) < 2:
        raise FitError(
            f"a joint fit needs at least two groups (files, formulations or temperatures); got {len(ms)}", value=len(ms)
        )
    given = list(names) if names is not None else None
    if given is not None and len(given) != len(ms):
        raise FitError(f"{len(given)} names for {len(ms)} measurements", value=given)
    rows = []
    for i, m in enumerate(ms):
        d = as_fit_data(m)
        T = _meta(m, "temperature")
        if T is not None:
            T = float(T)
            if not (np.isfinite(T) and T > 0):
                raise FitError(f"measurement {i} ({d.file or 'in memory'}): temperature {T!r} K must be > 0", value=T)
        f, s = _meta(m, "formulation"), _meta(m, "specimen")
        stem = Path(d.file).stem if d.file else f"group{i + 1}"
        rows.append((m, d, T, None if f is None else str(f), None if s is None else str(s), stem))

    def unique(labels: list[str | None]) -> bool:
        return None not in labels and len(set(labels)) == len(labels)

    # the first label kind that tells every group apart names them
    t_labels = [None if r[2] is None else _temperature_label(r[2]) for r in rows]
    both = [None if f is None or t is None else f"{f}@{t}" for f, t in zip((r[3] for r in rows), t_labels, strict=True)]
    kinds: list[list[str | None]] = [[r[4] for r in rows], [r[3] for r in rows], t_labels, both, [r[5] for r in rows]]
    labels: list[str | None] = list(given) if given is not None else next((k for k in kinds if unique(k)), kinds[-1])
    out: list[Group] = []
    for (m, d, T, f, _s, _stem), name in zip(rows, labels, strict=True):
        out.append(
            Group(
                name=str(name),
                V=d.V,
                lnG=d.lnG,
                u_lnG=d.u_lnG,
                temperature=T,
                pool=f if f is not None else str(name),
                sample_height=d.sample_height,
                file=d.file or "<in-memory>",
                sha256=d.sha256,
                synthetic=_is_synthetic(m),
            )
        )
    seen: dict[str, int] = {}
    for g in out:
        seen[g.name] = seen.get(g.name, 0) + 1
    dup = sorted(k for k, v in seen.items() if v > 1)
    if dup:
        raise FitError(
            f"group names must be unique, {dup} repeat: label the files (formulation, specimen "
            "or temperature metadata) or pass names=",
            value=dup,
        )
    return tuple(out)


def parse_temperature(text: str, what: str) -> float:
    """A temperature quantity ('23 degC', '296.15 K') in K; errors name the option.

    Parameters
    ----------
    text : str
        A temperature with its unit, e.g. ``"23 degC"`` or ``"296.15 K"``.
    what : str
        How the message names the value (the option it came from).

    Returns
    -------
    float
        The temperature, K.

    Raises
    ------
    FitError
        Without a unit, for an unknown or non-temperature unit, or at or below absolute zero.
    """
    from gvfit.data.units import UnitParseError, quantity_to_si, split_quantity

    q = split_quantity(text.strip())
    if q is None or not q[1]:
        raise FitError(f"{what} {text!r} must be a temperature with a unit, e.g. '23 degC' or '296 K'")
    try:
        T = quantity_to_si(q[0], q[1], "K")
    except UnitParseError as exc:
        raise FitError(f"{what} {text!r}: {exc}") from None
    if not T > 0:
        raise FitError(f"{what} {text!r} is not above absolute zero")
    return T
