"""The parameters of a joint fit: one declarative table, built from the groups and options.

A joint fit over several groups (files, temperatures, formulations, specimens) has:

==================  ==========================  ==============  ==============================
name                unit                        coordinate      bounds (the prior's support)
==================  ==========================  ==============  ==============================
G0 | G0[g]          J/m^2                       log10           1e-3 .. 1e6
V0 | V0[g]          m/s (at Tref when shifted)  log10           1e-12 .. 1e3
lam | lam[g]        1 (E_inf/E0)                log10(x - 1)    1.01 .. 1e8 + 1
Lam | Lam[g]        1 (L/l)                     log10           1 .. 1e14
sigma[g]            1 (sd of ln G)              log10           1e-4 .. 3
C1, C2              1, K (WLF)                  log10           0.1 .. 100, 1 .. 1000
Ea                  J/mol (Arrhenius)           log10           1e3 .. 1e7
log10_aT[g]         1 (free shift)              linear          -40 .. 40
tau_Gc[p] ...       1 (sd of ln G_c, ln V1,     log10           1e-3 .. 3, half-normal(0.5)
                    ln V2 between specimens)
dGc[s], dV1[s] ...  1 (specimen offset, ln)     linear          -10 .. 10, Normal(0, tau)
E0_dma              Pa                          log10           1e2 .. 1e12
t_fast              s (at Tref)                 log10           1e-15 .. 1e6
sigma_dma           1 (sd of ln E', ln E'')     log10           1e-4 .. 3
==================  ==========================  ==============  ==============================

A name without a bracket is *shared*: one object that every group's model reads (as refnx's
``GlobalObjective`` shares one Parameter between models); ``q[g]`` belongs to group g only.
The bounds of the four model parameters and the scatter are those of the single-file fit,
so a joint posterior and single-file posteriors answer to the same prior.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.parameters import PARAMETER_TABLE
from gvfit.fitting.priors import Array, LogNormal, LogUniform

JointTransform = Literal["log10", "log10m1", "linear"]
MATERIAL = ("G0", "V0", "lam", "Lam")

_TABLE: dict[str, tuple[str, JointTransform, float, float, str]] = {
    # the model parameters and the scatter: the single-file fit's rows (one prior for both)
    **{p.name: (p.unit, p.transform, p.lower, p.upper, p.description) for p in PARAMETER_TABLE if p.name != "sigma_V"},
    "C1": ("1", "log10", 0.1, 100.0, "WLF constant C1"),
    "C2": ("K", "log10", 1.0, 1000.0, "WLF constant C2"),
    "Ea": ("J/mol", "log10", 1e3, 1e7, "Arrhenius activation energy"),
    "log10_aT": ("1", "linear", -40.0, 40.0, "free shift factor log10 a_T"),
    "tau": ("1", "log10", 1e-3, 3.0, "between-specimen sd (ln units)"),
    "offset": ("1", "linear", -10.0, 10.0, "specimen offset from its formulation (ln units)"),
    "E0_dma": ("Pa", "log10", 1e2, 1e12, "rubbery modulus E0 of the DMA specimen"),
    "t_fast": ("s", "log10", 1e-15, 1e6, "Zener time eta/E1 at Tref"),
    "sigma_dma": ("1", "log10", 1e-4, 3.0, "scatter of ln E' and ln E'' about the Zener element"),
}
TAU_SCALE = 0.5
"""Scale of the half-normal prior of the between-specimen sds (ln units): specimen spreads of
a few to tens of percent are expected, > 100 % is implausible (Gelman 2006's advice for few
groups: a weakly informative half-normal, not a log-uniform that piles up at zero)."""


@dataclass(frozen=True)
class Normal:
    """Normal prior on a linear coordinate (e.g. a free log10 a_T known from DMA).

    Attributes
    ----------
    mean : float
        Mean, in the coordinate.
    sd : float
        Standard deviation, in the coordinate.
    kind : Literal['normal']
        Always "normal" (tags the prior in records).
    """

    mean: float
    sd: float
    kind: Literal["normal"] = "normal"

    def __post_init__(self) -> None:
        if not (np.isfinite(self.mean) and np.isfinite(self.sd) and self.sd > 0):
            raise FitError(f"normal prior ({self.mean!r}, {self.sd!r}) needs a finite mean and sd > 0")

    def components(self, x: Array, transform: JointTransform) -> list[Array]:  # noqa: ARG002
        """Residual components of the prior, -2 ln p = sum c^2 + const.

        Parameters
        ----------
        x : numpy.ndarray
            Physical values of the parameter.
        transform : {"log10", "log10m1", "linear"}
            The parameter's transform (not used).

        Returns
        -------
        list of numpy.ndarray
            One component, (x - mean)/sd.
        """
        return [(x - self.mean) / self.sd]

    def to_json(self) -> dict[str, object]:
        """The prior as a JSON object."""
        return {"kind": self.kind, "mean": self.mean, "sd": self.sd}


@dataclass(frozen=True)
class HalfNormal:
    """Half-normal prior on a positive x sampled in log10 x: p(u) ~ x exp(-x^2/(2 s^2)).

    Components x/s and sqrt(2 ln(upper/x)) (the Jacobian x, written >= 0 below the bound).

    Attributes
    ----------
    scale : float
        Scale s of x, in x's unit.
    upper : float
        Upper bound of x, in x's unit.
    kind : Literal['half-normal']
        Always "half-normal" (tags the prior in records).
    """

    scale: float
    upper: float
    kind: Literal["half-normal"] = "half-normal"

    def components(self, x: Array, transform: JointTransform) -> list[Array]:  # noqa: ARG002
        """Residual components of the prior, -2 ln p = sum c^2 + const.

        Parameters
        ----------
        x : numpy.ndarray
            Physical values of the parameter (a scale such as tau, > 0, below ``upper``).
        transform : {"log10", "log10m1", "linear"}
            The parameter's transform (not used: the Jacobian of log10 x is built in).

        Returns
        -------
        list of numpy.ndarray
            Two components: x/scale, and sqrt(2 ln(upper/x)) (the Jacobian x of sampling in
            log10 x, written >= 0 below the bound).
        """
        return [x / self.scale, np.sqrt(2.0 * np.maximum(np.log(self.upper / x), 0.0))]

    def to_json(self) -> dict[str, object]:
        """The prior as a JSON object."""
        return {"kind": self.kind, "scale": self.scale}


JointPrior = LogUniform | LogNormal | Normal | HalfNormal


@dataclass(frozen=True)
class JointParameter:
    """One parameter of the joint table; ``group`` None means shared by all groups.

    Attributes
    ----------
    name : str
        Its name, e.g. ``"lam"`` or ``"G0[A]"``.
    quantity : str
        The quantity it stands for (a key of the module's table).
    group : str | None
        The group (or pool) it belongs to; None: shared by all groups.
    unit : str
        SI unit of its value ("1" when dimensionless).
    transform : JointTransform
        Coordinate it is sampled in: "log10" (log10 x), "log10m1" (log10(x - 1)) or "linear".
    lower : float
        Lower bound of its value, in ``unit``.
    upper : float
        Upper bound of its value, in ``unit``.
    description : str
        One line saying what it is, for tables.
    prior : JointPrior
        Prior on its coordinate (log-uniform by default).
    fixed : float | None
        Value it is held at, in ``unit``; None when free.
    """

    name: str
    quantity: str
    group: str | None
    unit: str
    transform: JointTransform
    lower: float
    upper: float
    description: str
    prior: JointPrior = field(default_factory=LogUniform)
    fixed: float | None = None

    def to_coord(self, x: Array | float) -> Array:
        """Coordinate of a physical value.

        Parameters
        ----------
        x : array_like
            Physical value(s) in the parameter's unit.

        Returns
        -------
        numpy.ndarray
            log10 x, log10(x - 1) or x by the transform.
        """
        x = np.asarray(x, dtype=float)
        if self.transform == "log10m1":
            return np.log10(x - 1.0)
        return np.log10(x) if self.transform == "log10" else x

    def from_coord(self, u: Array | float) -> Array:
        """Physical value of a coordinate.

        Parameters
        ----------
        u : array_like
            Coordinate value(s).

        Returns
        -------
        numpy.ndarray
            The physical value(s) in the parameter's unit.
        """
        u = np.asarray(u, dtype=float)
        if self.transform == "log10m1":
            return 1.0 + 10.0**u
        return 10.0**u if self.transform == "log10" else u

    @property
    def coord_bounds(self) -> tuple[float, float]:
        """The bounds in the coordinate."""
        return float(self.to_coord(self.lower)), float(self.to_coord(self.upper))


def make_parameter(quantity: str, group: str | None = None, name: str | None = None) -> JointParameter:
    """A parameter of ``quantity`` (a key of the module table) for ``group`` (None: shared).

    Parameters
    ----------
    quantity : str
        A key of the module's parameter table, e.g. ``"G0"`` or ``"tau"``.
    group : str or None, optional
        The group (or pool) it belongs to; None: shared.
    name : str or None, optional
        Its name; None: ``quantity`` or ``quantity[group]``.

    Returns
    -------
    JointParameter
        With the table's unit, transform, bounds and description, and the default prior
        (half-normal for ``tau``, log-uniform otherwise).
    """
    unit, transform, lo, hi, desc = _TABLE[quantity]
    label = name or (quantity if group is None else f"{quantity}[{group}]")
    prior: JointPrior = LogUniform()
    if quantity == "tau":
        prior = HalfNormal(TAU_SCALE, hi)
    return JointParameter(label, quantity, group, unit, transform, lo, hi, desc, prior)


def apply_user(
    params: list[JointParameter], fix: dict[str, float], priors: dict[str, JointPrior]
) -> tuple[JointParameter, ...]:
    """Apply ``fix`` and ``priors`` by parameter name.

    Unknown names and values outside the
    bounds are errors naming the parameter and the valid names (nothing is clipped).

    Parameters
    ----------
    params : list of JointParameter
        The objective's parameters.
    fix : dict of str to object
        Values to hold fixed, by name: numbers in the parameter's SI unit, or quantities with
        a unit (``"3 J/m^2"``, pint) converted by :func:`gvfit.data.quantity.to_si`.
    priors : dict of str to JointPrior
        Priors, by name (a log-normal median may carry a unit, converted likewise).

    Returns
    -------
    tuple of JointParameter
        The parameters with fixes and priors applied.

    Raises
    ------
    FitError
        For an unknown name, a log-normal prior on a linear coordinate, or a fixed value
        outside the bounds.
    """
    names = [p.name for p in params]
    for what, given in (("fix", fix), ("priors", priors)):
        unknown = sorted(set(given) - set(names))
        if unknown:
            raise FitError(
                f"{what}: unknown parameter(s) {unknown}; the joint fit's parameters are {names}", value=unknown
            )
    from gvfit.data.quantity import QuantityError, to_si

    out = []
    for p in params:
        if p.name in priors:
            pr = priors[p.name]
            if isinstance(pr, LogNormal) and p.transform == "linear":
                raise FitError(f"priors: {p.name} is a linear coordinate; give a Normal prior, not log-normal")
            if isinstance(pr, LogNormal):
                pr = pr.in_si(p.unit, f"prior of {p.name}")
            p = replace(p, prior=pr)
        if p.name in fix:
            try:
                v = to_si(fix[p.name], p.unit, f"fixed {p.name}")
            except QuantityError as exc:
                raise FitError(str(exc), value=fix[p.name]) from None
            if not (p.lower <= v <= p.upper):
                raise FitError(f"fixed {p.name} = {v!r} must lie within its bounds [{p.lower:g}, {p.upper:g}]", value=v)
            p = replace(p, fixed=v)
        out.append(p)
    return tuple(out)
