"""What ``gvfit.fit`` does around the pipeline for a Python user.

* **Units everywhere**: ``sample_height="10 mm"``, ``cutoff_length="20 nm"``,
  ``fix={"G0": "3 J/m^2"}``, ``bounds={"V0": ("1 nm/s", "1 m/s")}``,
  ``known={"E0": "1.2 MPa"}``, ``priors={"G0": LogNormal("3 J/m^2", 0.2)}`` and pint
  quantities are converted to SI (:mod:`gvfit.data.quantity`); plain numbers are SI.
* **A MeasurementSet** (a long-format file with several formulations) is fitted member by
  member and returned as ``{name: FitResult}`` in file order, ready for :func:`gvfit.compare`.
* **A self-contained record**: the fitted points, how the file was read and the metadata are
  added to ``result.data`` so a saved fit never needs its data file again.
* **NotFinalWarning** when the result is not final, so a script that ignores ``status`` still
  hears about it. Only :func:`fit` (``gvfit.fit``, the Python entry) warns; the command line
  and the batch runner call the pipeline directly and report the status themselves.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any, TypeVar

from gvfit.data.quantity import QuantityError, to_si
from gvfit.fitting.errors import FitError, NotFinalWarning
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.parameters import UNITS
from gvfit.fitting.records import PointsRecord

F = TypeVar("F", bound=Callable[..., Any])
KNOWN_UNITS = {"E0": "Pa", "E_inf": "Pa", "eps_c": "1", "mu": "Pa", "eta": "Pa s"}


def _si(value: Any, unit: str, what: str) -> float:
    try:
        return to_si(value, unit, what)
    except QuantityError as exc:
        raise FitError(str(exc), value=value) from None


def _param_unit(name: str, what: str) -> str:
    if name not in UNITS:
        raise FitError(f"{what}: unknown parameter {name!r}; valid names are {list(UNITS)}", value=name)
    return UNITS[name]


def si_arguments(kwargs: dict[str, Any]) -> dict[str, Any]:
    """``fit`` keyword arguments with every quantity converted to SI floats.

    Parameters
    ----------
    kwargs : dict of str to object
        Keyword arguments of :func:`gvfit.fit`; ``sample_height``, ``cutoff_length``, ``fix``,
        ``bounds``, ``known`` and the medians of ``priors`` (``LogNormal("3 J/m^2", 0.2)``)
        may hold strings with units or pint quantities.

    Returns
    -------
    dict of str to object
        A copy with those in SI units (m, J/m^2, m/s, Pa, ...) and ``known`` as
        :class:`KnownPhysical`.

    Raises
    ------
    FitError
        For a quantity that cannot be read or converted, or an unknown name in ``fix``,
        ``bounds``, ``priors`` or ``known``.
    """
    out = dict(kwargs)
    for name, unit, what in (("sample_height", "m", "sample height"), ("cutoff_length", "m", "cutoff length")):
        if out.get(name) is not None:
            out[name] = _si(out[name], unit, what)
    if out.get("fix"):
        out["fix"] = {k: _si(v, _param_unit(k, "fix"), f"fixed {k}") for k, v in out["fix"].items()}
    if out.get("bounds"):
        out["bounds"] = {
            k: tuple(_si(b, _param_unit(k, "bounds"), f"bound of {k}") for b in v) for k, v in out["bounds"].items()
        }
    if out.get("priors"):
        from gvfit.fitting.priors import LogNormal

        out["priors"] = {
            k: v.in_si(_param_unit(k, "priors"), f"prior of {k}") if isinstance(v, LogNormal) else v
            for k, v in out["priors"].items()
        }
    known = out.get("known")
    if isinstance(known, Mapping):
        from gvfit.fitting.derived import KnownPhysical

        bad = sorted(set(known) - set(KNOWN_UNITS))
        if bad:
            raise FitError(f"known: unknown quantities {bad}; valid names are {list(KNOWN_UNITS)}", value=bad)
        out["known"] = KnownPhysical(**{k: _si(v, KNOWN_UNITS[k], f"known {k}") for k, v in known.items()})
    return out


def _read_record(measurement: Any) -> dict[str, Any] | None:
    """How the data were read (the provenance's read options, each column's source).

    For each column: whether its unit and its role came from the header or from the
    ``units=`` / ``columns=`` overrides.
    """
    prov = getattr(measurement, "provenance", None)
    if prov is None:
        return None
    units = getattr(prov, "units_given", None)  # None: the reader did not record them
    roles = getattr(prov, "columns_given", None)
    units, roles = (None if x is None else dict(x) for x in (units, roles))
    cols = [
        {
            "header": c.header,
            "role": c.role,
            "unit": c.unit,
            "si_unit": c.si_unit,
            "factor": c.factor,
            "unit_from": None if units is None else ("units" if (c.header in units or c.role in units) else "header"),
            "role_from": None if roles is None else ("columns" if c.header in roles else "header"),
        }
        for c in getattr(prov, "columns", ())
    ]
    return {
        "format": prov.format,
        "decimal": getattr(prov, "decimal", None),
        "units": units,
        "columns_given": roles,
        "sheet": prov.sheet,
        "delimiter": prov.delimiter,
        "encoding": prov.encoding,
        "sidecar": prov.sidecar,
        "columns": cols,
        "G_source": prov.G_source,
        "G_formula": prov.G_formula,
        "curve": prov.curve,
    }


def _metadata_record(measurement: Any) -> dict[str, dict[str, Any]] | None:
    meta = getattr(measurement, "metadata", None)
    if not isinstance(meta, Mapping):
        return None
    out = {}
    for key, entry in meta.items():
        value = getattr(entry, "value", entry)
        if not isinstance(value, str | int | float | bool) and value is not None:
            value = str(value)
        src = getattr(entry, "source", None)
        out[str(key)] = {
            "value": value,
            "unit": getattr(entry, "unit", None),
            "text": getattr(entry, "text", None),
            "source": getattr(src, "label", None) if src is not None else None,
        }
    return out


def points_record(measurement: Any) -> PointsRecord:
    """The points the fit used (SI), with per-point uncertainties and file lines when known.

    Parameters
    ----------
    measurement : Measurement or FitData
        The data fitted.

    Returns
    -------
    PointsRecord
        V (m/s), G (J/m^2), their uncertainties, file lines and G formula where known.
    """
    d = as_fit_data(measurement, None)
    prov = getattr(measurement, "provenance", None)
    lines = getattr(prov, "lines", None)
    G_err = getattr(measurement, "G_err", None)
    V_err = getattr(measurement, "V_err", None)
    return PointsRecord(
        V=[float(v) for v in d.V],
        G=[float(g) for g in d.G],
        V_err=None if V_err is None else [float(x) for x in V_err],
        G_err=None if G_err is None else [float(x) for x in G_err],
        lines=None if lines is None else [int(x) for x in lines],
        G_formula=getattr(prov, "G_formula", None),
    )


def complete_record(result: Any, measurement: Any) -> Any:
    """``result`` with the points, read options and metadata of ``measurement`` in its record.

    Parameters
    ----------
    result : FitResult
        The pipeline's result.
    measurement : Measurement or FitData
        The data it fitted.

    Returns
    -------
    FitResult
        A copy of ``result`` whose data record holds the points, read options and metadata.
    """
    from gvfit.fitting.outliers import with_lines

    points = points_record(measurement)
    data = replace(result.data, points=points, read=_read_record(measurement), metadata=_metadata_record(measurement))
    diagnostics = result.diagnostics
    if diagnostics.outliers is not None:  # the flagged points' file lines, now that the record has them
        diagnostics = replace(diagnostics, outliers=with_lines(diagnostics.outliers, points.lines))
    return replace(result, data=data, diagnostics=diagnostics)


def warn_if_not_final(result: Any, stacklevel: int = 3) -> None:
    """Emit :class:`NotFinalWarning` for a result whose status is not "final".

    Parameters
    ----------
    result : FitResult
        A fit.
    stacklevel : int, optional
        Passed to :func:`warnings.warn`, so the warning points at the user's call.
    """
    if result.status != "final":
        reasons = "; ".join(result.diagnostics.reasons[:2])
        warnings.warn(
            f"fit status is {result.status!r}, not final: do not report these numbers as "
            f"results" + (f" ({reasons})" if reasons else ""),
            NotFinalWarning,
            stacklevel=stacklevel,
        )


def _members(measurement: Any) -> list[tuple[str, Any]] | None:
    from gvfit.data.measurement import MeasurementSet

    if isinstance(measurement, MeasurementSet):
        return list(measurement.items())
    return None


def python_front(fit: F) -> F:
    """Wrap the pipeline ``fit`` with what a Python user expects (see the module notes).

    Parameters
    ----------
    fit : callable
        The fitting pipeline, ``fit(measurement, **si_kwargs) -> FitResult``.

    Returns
    -------
    callable
        ``fit`` accepting quantities with units, fitting each member of a
        :class:`MeasurementSet` (a dict of results by formulation) and completing the record
        with the points and read options.
    """

    @functools.wraps(fit)
    def wrapper(measurement: Any, **kwargs: Any) -> Any:
        members = _members(measurement)
        if members is not None:
            if not members:
                raise FitError("the MeasurementSet is empty: nothing to fit")
            out = {}
            for name, m in members:
                try:
                    out[name] = wrapper(m, **kwargs)
                except FitError as exc:
                    raise FitError(
                        f"formulation {name!r} of the MeasurementSet: {exc} (fit one "
                        f"member alone with gvfit.fit(measurements[{name!r}]))",
                        value=exc.value,
                    ) from exc
            return out
        result = fit(measurement, **si_arguments(kwargs))
        return complete_record(result, measurement)

    return wrapper  # type: ignore[return-value]


def _pipeline() -> Callable[..., Any]:
    from gvfit.fitting.api import fit as pipeline

    return pipeline


def fit(measurement: Any, **kwargs: Any) -> Any:
    """Fit G-V data (see :func:`gvfit.fitting.api.fit` for every option); warn when not final.

    Parameters
    ----------
    measurement : Measurement, MeasurementSet or (V, G)
        A MeasurementSet is fitted member by member: the result is then ``{name: FitResult}``.
    **kwargs
        The options of :func:`gvfit.fitting.api.fit`; quantities may carry units
        (``sample_height="10 mm"``, ``fix={"G0": "3 J/m^2"}``, pint quantities).

    Returns
    -------
    FitResult or dict of str to FitResult

    Warns
    -----
    NotFinalWarning
        For each result whose status is not "final".
    """
    out = _pipeline()(measurement, **kwargs)
    for r in out.values() if isinstance(out, dict) else (out,):
        warn_if_not_final(r)
    return out
