"""Priors on the model's parameters, written as residual components.

Every parameter is sampled in a well-scaled coordinate u (``log10 x`` or ``log10(x - 1)``,
see :mod:`gvfit.fitting.parameters`). A prior contributes components ``c_k(u)`` with
``-2 ln p(u) = sum_k c_k(u)^2 + const`` (in the coordinate, Jacobian included), so that one
definition serves the least-squares residual vector and the MCMC log-posterior
(:mod:`gvfit.fitting.likelihood`). Outside its parameter's bounds every prior is zero: the
bounds are part of the prior and are stated in :data:`gvfit.fitting.parameters.DEFAULT_BOUNDS`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from gvfit._types import Array
from gvfit.fitting.errors import FitError

Transform = Literal["log10", "log10m1"]


@dataclass(frozen=True)
class LogUniform:
    """Log-uniform between the parameter's bounds: flat in the coordinate u.

    For ``lam`` (coordinate ``log10(lam - 1)``) this is log-uniform in ``lam - 1``, which is
    log-uniform in ``lam`` for lam >> 1 and keeps the Kelvin-Voigt direction (lam -> inf)
    and the no-viscosity-contrast direction (lam -> 1) equally open.

    Attributes
    ----------
    kind : Literal['log-uniform']
        Always "log-uniform" (tags the prior in records).
    """

    kind: Literal["log-uniform"] = "log-uniform"

    def components(self, x: Array, transform: Transform) -> list[Array]:  # noqa: ARG002
        """Residual components of the prior for physical values ``x``.

        Their squares sum to -2 ln(prior density in the coordinate u) up to a constant, so
        they append to the data residuals of least squares.

        Parameters
        ----------
        x : ndarray
            Physical values, shape (batch,), in the parameter's SI unit.
        transform : {"log10", "log10m1"}
            The parameter's coordinate transform.

        Returns
        -------
        list of ndarray
            Empty: the density is flat in u.
        """
        return []

    def to_json(self) -> dict[str, object]:
        """The prior as a JSON-ready dict (``{"kind": "log-uniform"}``)."""
        return {"kind": self.kind}


def _check_positive(field: str, value: object, what: str) -> None:
    """Raise FitError unless ``value`` is a finite real number > 0; ``what`` says what it may be."""
    x = _real(value)
    if x is None:
        raise FitError(f"log-normal prior {field} {value!r} must be {what}", value=value)
    if not (np.isfinite(x) and x > 0):
        raise FitError(f"log-normal prior {field} {value!r} must be finite and > 0", value=value)


@dataclass(frozen=True)
class LogNormal:
    """Log-normal on the physical value: ln x ~ Normal(ln median, sigma_ln).

    The lab's prior knowledge, e.g. lam = E_inf/E0 from DMA as ``LogNormal(800, 0.2)``
    (median 800, 20 % scatter). In the coordinate ``log10(x - 1)`` the density picks up the
    Jacobian (x - 1)/x, i.e. the extra component sqrt(-2 ln(1 - 1/x)) >= 0.

    The median may carry a unit (``LogNormal("3 J/m^2", 0.2)`` or a pint Quantity): it stays
    as given until :func:`gvfit.fit` knows the parameter and converts it to the parameter's SI
    unit (:meth:`in_si`); a plain number is in that SI unit already.

    Attributes
    ----------
    median : float, str or pint.Quantity
        Median of x: a number in x's SI unit, or a quantity with a unit (see above).
    sigma_ln : float
        Standard deviation of ln x (0.2: about 20 % scatter).
    kind : Literal['log-normal']
        Always "log-normal" (tags the prior in records).
    """

    median: float
    sigma_ln: float
    kind: Literal["log-normal"] = "log-normal"

    def __post_init__(self) -> None:
        if not _is_quantity(self.median):
            _check_positive(
                "median",
                self.median,
                "a number (in the parameter's SI unit), a string with a unit ('3 J/m^2') or a pint Quantity",
            )
        _check_positive("sigma_ln", self.sigma_ln, "a number (the standard deviation of ln x, e.g. 0.2)")

    def in_si(self, unit: str, what: str) -> LogNormal:
        """The same prior with its median converted to ``unit`` (a plain number is kept).

        Parameters
        ----------
        unit : str
            The parameter's SI unit, e.g. ``"J/m^2"``.
        what : str
            Names the prior in errors, e.g. ``"prior of G0"``.

        Returns
        -------
        LogNormal
            The same prior, median a float in ``unit``.

        Raises
        ------
        FitError
            When the median does not read as a quantity of that unit's dimension.
        """
        from gvfit.data.quantity import QuantityError, to_si

        try:
            return LogNormal(to_si(self.median, unit, f"{what}: median"), float(self.sigma_ln))
        except QuantityError as exc:
            raise FitError(str(exc), value=self.median) from None

    def components(self, x: Array, transform: Transform) -> list[Array]:
        """Residual components of the prior for physical values ``x``.

        Their squares sum to -2 ln(prior density in the coordinate u) up to a constant, so
        they append to the data residuals of least squares.

        Parameters
        ----------
        x : ndarray
            Physical values, shape (batch,), in the parameter's SI unit.
        transform : {"log10", "log10m1"}
            The parameter's coordinate transform.

        Returns
        -------
        list of ndarray
            (ln x - ln median)/sigma_ln, each shape (batch,), and for ``log10m1`` the
            Jacobian component sqrt(-2 ln(1 - 1/x)).
        """
        if _is_quantity(self.median):
            raise FitError(
                f"log-normal prior median {self.median!r} has not been converted to SI: give "
                "the prior to gvfit.fit, which knows its parameter's unit",
                value=self.median,
            )
        out = [(np.log(x) - np.log(self.median)) / self.sigma_ln]
        if transform == "log10m1":
            out.append(np.sqrt(-2.0 * np.log1p(-1.0 / x)))
        return out

    def to_json(self) -> dict[str, object]:
        """The prior as a JSON-ready dict: ``kind``, ``median`` (SI) and ``sigma_ln``."""
        return {"kind": self.kind, "median": self.median, "sigma_ln": self.sigma_ln}


Prior = LogUniform | LogNormal


def _is_quantity(value: object) -> bool:
    """A value with a unit still to convert: text or a pint Quantity."""
    return isinstance(value, str) or (hasattr(value, "magnitude") and hasattr(value, "units"))


def _real(value: object) -> float | None:
    """``value`` as a float when it is a real number (not a bool), else None."""
    if isinstance(value, bool | str):
        return None
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return None


def prior_from_json(obj: dict[str, object]) -> Prior:
    """Inverse of ``to_json`` (used when a result record is reloaded).

    Parameters
    ----------
    obj : dict
        A prior's JSON form, ``{"kind": "log-uniform"}`` or ``{"kind": "log-normal", "median":
        ..., "sigma_ln": ...}`` (median in the parameter's SI unit).

    Returns
    -------
    Prior
        The prior.

    Raises
    ------
    FitError
        For an unknown kind.
    """
    kind = obj.get("kind")
    if kind == "log-uniform":
        return LogUniform()
    if kind == "log-normal":
        return LogNormal(float(obj["median"]), float(obj["sigma_ln"]))  # type: ignore[arg-type]
    raise FitError(f"prior kind {kind!r} must be one of 'log-uniform', 'log-normal'")
