"""The fitted parameters: typed records with unit, coordinate, bounds, prior and fixed value.

Fitting happens in well-scaled coordinates, each O(1) and unbounded in spirit:

=========  ==============  ==================  ===========================================
name       unit            coordinate          default bounds (the prior's support)
=========  ==============  ==================  ===========================================
G0         J/m^2           log10 G0            1e-3 .. 1e6  (gels to tough rubbers)
V0         m/s             log10 V0            1e-12 .. 1e3
lam        1 (E_inf/E0)    log10(lam - 1)      1.01 .. 1e8 + 1
Lam        1 (L/l)         log10 Lam           1 .. 1e14   (model verified to 1e14)
sigma      1 (sd of ln G)  log10 sigma         1e-4 .. 3
sigma_V    1 (sd of ln V)  log10 sigma_V       1e-4 .. 10  (errors-in-variables only)
=========  ==============  ==================  ===========================================

The bounds are wide and fixed before the data are seen (they are not fitted to the file), so
that "posterior against prior width" (:mod:`gvfit.fitting.selection`) means something.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.priors import Array, LogUniform, Prior, Transform

MODEL_PARAMETERS = ("G0", "V0", "lam", "Lam")


@dataclass(frozen=True)
class ParameterSpec:
    """One row of :data:`PARAMETER_TABLE`: a parameter's fixed definition.

    Attributes
    ----------
    name : str
        The parameter's name, e.g. ``"G0"``.
    unit : str
        SI unit of its value ("1" when dimensionless).
    lower : float
        Default lower bound, in ``unit``.
    upper : float
        Default upper bound, in ``unit``.
    transform : Transform
        Coordinate: "log10" (u = log10 x) or "log10m1" (u = log10(x - 1)).
    description : str
        One line saying what it is, for tables.
    """

    name: str
    unit: str
    lower: float
    upper: float
    transform: Transform
    description: str


PARAMETER_TABLE: tuple[ParameterSpec, ...] = (
    ParameterSpec("G0", "J/m^2", 1e-3, 1e6, "log10", "propagation threshold G0 = w0 L (slow-branch onset)"),
    ParameterSpec("V0", "m/s", 1e-12, 1e3, "log10", "velocity scale V0 = (l/eta) sqrt((1 - 1/Lam) E0 mu / 2)"),
    ParameterSpec("lam", "1", 1.0 + 1e-2, 1.0 + 1e8, "log10m1", "modulus ratio lam = E_inf/E0 (G_c = lam G0)"),
    ParameterSpec("Lam", "1", 1.0, 1e14, "log10", "length ratio Lam = L/l (jump ends at sqrt(Lam) V0)"),
    ParameterSpec("sigma", "1", 1e-4, 3.0, "log10", "scatter of ln G about the model (relative scatter in G)"),
    ParameterSpec("sigma_V", "1", 1e-4, 10.0, "log10", "scatter of ln V about the model (errors-in-variables only)"),
)
"""The one definition of every fitted parameter (the table in the module docstring)."""

SPECS: dict[str, ParameterSpec] = {p.name: p for p in PARAMETER_TABLE}
# views of the table, for callers that want one column
DEFAULT_BOUNDS: dict[str, tuple[float, float]] = {p.name: (p.lower, p.upper) for p in PARAMETER_TABLE}
UNITS: dict[str, str] = {p.name: p.unit for p in PARAMETER_TABLE}
DESCRIPTIONS: dict[str, str] = {p.name: p.description for p in PARAMETER_TABLE}


@dataclass(frozen=True)
class Parameter:
    """One parameter: physical value x, coordinate u = T(x), bounds on x, prior, fixed value.

    Attributes
    ----------
    name : str
        The parameter's name, e.g. ``"G0"``.
    unit : str
        SI unit of x ("1" when dimensionless).
    description : str
        One line saying what it is, for tables.
    transform : Transform
        Coordinate T: "log10" (u = log10 x) or "log10m1" (u = log10(x - 1)).
    lower : float
        Lower bound of x, in ``unit``.
    upper : float
        Upper bound of x, in ``unit``.
    prior : Prior
        Prior on x (log-uniform between the bounds by default).
    fixed : float | None
        Value x is held at, in ``unit``; None when free.
    """

    name: str
    unit: str
    description: str
    transform: Transform
    lower: float
    upper: float
    prior: Prior = field(default_factory=LogUniform)
    fixed: float | None = None

    @property
    def coordinate(self) -> str:
        """The coordinate u as a formula, ``log10(name)`` or ``log10(name-1)``."""
        return f"log10({self.name}-1)" if self.transform == "log10m1" else f"log10({self.name})"

    def to_coord(self, x: Array | float) -> Array:
        """Map physical values to the coordinate, u = T(x).

        Parameters
        ----------
        x : array_like or float
            Physical value(s) in the parameter's SI ``unit``.

        Returns
        -------
        ndarray
            log10(x), or log10(x - 1) for the ``log10m1`` transform (lam).
        """
        x = np.asarray(x, dtype=float)
        return np.log10(x - 1.0) if self.transform == "log10m1" else np.log10(x)

    def from_coord(self, u: Array | float) -> Array:
        """Map coordinates back to physical values, x = T^-1(u) (inverse of :meth:`to_coord`).

        Parameters
        ----------
        u : array_like or float
            Coordinate value(s) (log10 units).

        Returns
        -------
        ndarray
            10**u, or 1 + 10**u for the ``log10m1`` transform, in the parameter's SI ``unit``.
        """
        u = np.asarray(u, dtype=float)
        return 1.0 + 10.0**u if self.transform == "log10m1" else 10.0**u

    @property
    def coord_bounds(self) -> tuple[float, float]:
        """The bounds ``lower``, ``upper`` mapped to the coordinate u."""
        return float(self.to_coord(self.lower)), float(self.to_coord(self.upper))


def default_parameter(name: str) -> Parameter:
    """The parameter ``name`` as :data:`PARAMETER_TABLE` defines it (no fix, default prior).

    Parameters
    ----------
    name : str
        A parameter of :data:`PARAMETER_TABLE`, e.g. ``"G0"``.

    Returns
    -------
    Parameter
        Its unit, description, transform and default bounds.

    Raises
    ------
    KeyError
        If ``name`` is not in the table.
    """
    spec = SPECS[name]
    return Parameter(
        name=spec.name,
        unit=spec.unit,
        description=spec.description,
        transform=spec.transform,
        lower=spec.lower,
        upper=spec.upper,
    )


def build_parameters(
    names: tuple[str, ...],
    fix: dict[str, float] | None = None,
    priors: dict[str, Prior] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
) -> tuple[Parameter, ...]:
    """Parameters ``names`` with user fixes, priors and bounds applied and checked.

    A fixed value must lie inside the bounds, a name must be one of ``names``: the errors say
    which name and which rule, nothing is clipped.

    Parameters
    ----------
    names : tuple of str
        The model's parameters, in order (names of :data:`PARAMETER_TABLE`).
    fix : dict of str to float, optional
        Values (SI units) to hold fixed.
    priors : dict of str to Prior, optional
        Priors replacing the default (log-uniform within the bounds).
    bounds : dict of str to (float, float), optional
        (lower, upper) in SI units replacing the default bounds.

    Returns
    -------
    tuple of Parameter
        One per name, in order.

    Raises
    ------
    FitError
        For an unknown name, bounds not increasing or outside the parameter's domain, or a
        fixed value outside the bounds.
    """
    fix, priors, bounds = dict(fix or {}), dict(priors or {}), dict(bounds or {})
    for what, given in (("fix", fix), ("priors", priors), ("bounds", bounds)):
        unknown = sorted(set(given) - set(names))
        if unknown:
            raise FitError(
                f"{what}: unknown parameter(s) {unknown}; valid names are {list(names)}",
                value=unknown,
            )
    out = []
    for name in names:
        p = default_parameter(name)
        if name in bounds:
            lo, hi = (float(b) for b in bounds[name])
            if not (lo < hi) or p.to_coord(lo) != p.to_coord(lo) or (name == "lam" and lo <= 1):
                raise FitError(
                    f"bounds for {name} {bounds[name]!r} must satisfy lower < upper inside the parameter's domain",
                    value=bounds[name],
                )
            p = replace(p, lower=lo, upper=hi)
        if name in priors:
            p = replace(p, prior=priors[name])
        if name in fix:
            v = float(fix[name])
            if not (p.lower <= v <= p.upper):
                raise FitError(
                    f"fixed {name} = {v!r} must lie within its bounds [{p.lower:g}, {p.upper:g}]",
                    value=v,
                )
            p = replace(p, fixed=v)
        out.append(p)
    return tuple(out)
