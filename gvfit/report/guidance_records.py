"""The records of the toughness guidance, and how their numbers are formatted.

Typed, frozen records (:class:`Guidance` and its parts), JSON conversion, the 4-significant-
figure format every report view uses, and the two helpers every guidance computation shares
(a posterior probability with its Monte-Carlo error; finite draws or None).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass

import numpy as np
from numpy.typing import NDArray

from gvfit.fitting.derived import Estimate
from gvfit.fitting.records import plain
from gvfit.report.draws import Array


@dataclass(frozen=True)
class Probability:
    """A posterior probability: fraction of draws, with its Monte-Carlo error.

    Attributes
    ----------
    value : float
        Fraction of the draws where the event holds, in [0, 1].
    mc_error : float
        Its Monte-Carlo standard error (see :func:`probability`).
    n_draws : int
        Number of draws the fraction is over.
    statement : str
        What the probability is of, in words.
    """

    value: float
    mc_error: float
    n_draws: int
    statement: str


@dataclass(frozen=True)
class TargetRoute:
    """One way to reach the target, with the jump criterion at the new parameters.

    Attributes
    ----------
    name : str
        The route (e.g. ``"E∞ × F (l fixed)"``).
    criterion : Estimate
        (lam' - 1)/sqrt(lam' Lam') at the new parameters (unit 1).
    flattest_slope : Estimate
        Flattest log-slope d ln G/d ln V at the new parameters (inf where no plateau is left).
    has_jump : Probability
        P(jump) at the new parameters.
    statement : str
        The route's numbers in one sentence.
    """

    name: str
    criterion: Estimate
    flattest_slope: Estimate
    has_jump: Probability
    statement: str


@dataclass(frozen=True)
class TargetAdvice:
    """What raising G_c to a target takes: the factor F, its routes and what they imply.

    Attributes
    ----------
    target_G_c : float
        The target transition energy, J/m^2.
    factor : Estimate
        F = target / G_c: the factor by which E_inf * l must rise (unit 1).
    already_met : Probability
        P(G_c >= target).
    required_E_inf : Estimate or None
        E_inf needed at fixed l (Pa), when E_inf is known.
    required_l : Estimate or None
        l needed at fixed E_inf (m), when l is known (needs L).
    assumption : str
        What the factor assumes (:data:`gvfit.report.jump_guidance.FACTOR_ASSUMPTION`).
    statement : str
        The advice in words.
    routes : tuple of TargetRoute
        The ways of raising G_c, each with the jump at its new parameters.
    """

    target_G_c: float
    factor: Estimate
    already_met: Probability
    required_E_inf: Estimate | None
    required_l: Estimate | None
    assumption: str
    statement: str
    routes: tuple[TargetRoute, ...] = ()


@dataclass(frozen=True)
class ServiceCheck:
    """A service load (a fracture energy or a strain) against G_c.

    Attributes
    ----------
    kind : str
        ``"G"`` (a fracture energy, J/m^2) or ``"strain"`` (dimensionless).
    value : float
        The service load, in ``unit``.
    unit : str
        ``"J/m^2"`` or ``"1"``.
    G_equivalent : Estimate or None
        A service strain as a fracture energy E0 eps^2 L / 2, J/m^2 (None for a service G).
    exceeds_G_c : Probability or None
        P(service load > G_c); None when it cannot be computed.
    statement : str
        The check in words.
    """

    kind: str
    value: float
    unit: str
    G_equivalent: Estimate | None
    exceeds_G_c: Probability | None
    statement: str


@dataclass(frozen=True)
class JumpMargin:
    """Whether there is a jump (P(jump)), Theorem 3's number and the plateau level.

    Attributes
    ----------
    criterion : Estimate or None
        (lam - 1)/sqrt(lam Lam) (unit 1): << 1 for a jump; None for Kelvin-Voigt.
    plateau_decades : Estimate or None
        -log10 of the criterion: the decades of velocity the plateau spans.
    has_jump : Probability or None
        P(jump): flattest log-slope <= :data:`gvfit.model.plateau.JUMP_MAX_SLOPE`.
    statement : str
        The margin in words.
    flattest_slope : Estimate or None
        d ln G/d ln V at the flattest point of the plateau (inf where there is none).
    plateau_G : Estimate or None
        G at the flattest point, J/m^2: the level a lab reads (over draws with a plateau).
    """

    criterion: Estimate | None
    plateau_decades: Estimate | None
    has_jump: Probability | None
    statement: str
    flattest_slope: Estimate | None = None
    plateau_G: Estimate | None = None


@dataclass(frozen=True)
class Caveat:
    """One thing the model cannot say, or says with care (keyed, with a severity).

    Attributes
    ----------
    key : str
        Stable identifier of the caveat (e.g. ``"plateau-level"``).
    severity : str
        ``"limit"`` (the model cannot say), ``"warning"`` (read with care) or ``"info"``.
    message : str
        The caveat in words.
    """

    key: str
    severity: str
    message: str


@dataclass(frozen=True)
class Guidance:
    """The toughness guidance of one fit: G_c, the jump, target, service checks, caveats.

    Attributes
    ----------
    status : str
        The fit's status (``"final"`` or why not).
    draws_source : str
        Where the draws came from: ``"mcmc"`` (the kept chain) or ``"laplace-lognormal"``.
    G_c : Estimate
        Transition fracture energy G_c, J/m^2.
    w_c : Estimate
        Transition energy density w_c = G_c / L, J/m^3.
    critical_strain : Estimate or None
        eps at which the applied w reaches w_c, sqrt(2 w_c / E0) (needs E0).
    principle : str
        The design principle the numbers imply, in words.
    target : TargetAdvice or None
        Advice for a target G_c, when one was asked for and a jump is likely.
    service : tuple of ServiceCheck
        The service loads checked against G_c.
    jump : JumpMargin
        Whether there is a jump and the plateau level.
    caveats : tuple of Caveat
        What the model cannot say, or says with care.
    eps_c : Estimate or None
        Implied critical strain sqrt(2 G0/(E0 l)) (needs E0 and L).
    G_c_used : str
        Which transition level the target, service checks and principle use.
    scene : str
        ``"full"`` or ``"limit"`` (scaling limit: lam, Lam not determined; the guidance uses
        G_c, V1, V2).
    """

    status: str
    draws_source: str
    G_c: Estimate
    w_c: Estimate
    critical_strain: Estimate | None
    principle: str
    target: TargetAdvice | None
    service: tuple[ServiceCheck, ...]
    jump: JumpMargin
    caveats: tuple[Caveat, ...]
    eps_c: Estimate | None = None
    G_c_used: str = "G_c = λ·G0"
    scene: str = "full"

    def to_json(self) -> dict[str, object]:
        """Plain JSON (Estimate records as ``{median, ci68, ci95, unit, fixed}``)."""
        return to_plain(self)  # type: ignore[return-value]


def to_plain(x: object) -> object:
    """A record's fields as JSON-ready values, by the one JSON normaliser of gvfit.

    (:func:`gvfit.fitting.records.plain`; this walks the fields of ``x`` itself, so a record's
    ``to_json`` can call it.)

    Parameters
    ----------
    x : object
        A dataclass instance (its fields are converted one by one) or any value
        :func:`gvfit.fitting.records.plain` accepts.

    Returns
    -------
    object
        A dict of field names to JSON-ready values, or ``plain(x)``.
    """
    if is_dataclass(x) and not isinstance(x, type) and not isinstance(x, Estimate):
        return {f.name: plain(getattr(x, f.name)) for f in fields(x)}
    return plain(x)


def probability(mask: NDArray[np.bool_], n_eff: float, statement: str) -> Probability:
    """Fraction of draws where ``mask`` holds, with its Monte-Carlo error.

    The error is sqrt(max(p (1 - p), 0.25/n) / n) with n = max(n_eff, 1): the binomial
    standard error, floored so that p = 0 or 1 does not claim an exact probability.

    Parameters
    ----------
    mask : ndarray of bool
        Per draw, whether the event holds.
    n_eff : float
        Effective number of independent draws (e.g. the chain's effective sample size).
    statement : str
        What the probability is of, kept in the record.

    Returns
    -------
    Probability
        The fraction, its Monte-Carlo error and the number of draws.
    """
    p = float(np.mean(mask))
    return Probability(
        p, float(np.sqrt(max(p * (1 - p), 0.25 / max(n_eff, 1)) / max(n_eff, 1))), int(mask.size), statement
    )


def finite(x: Array | None) -> Array | None:
    """``x`` as a float array when it is non-empty and all finite, else None.

    Parameters
    ----------
    x : array_like or None
        Draws of one quantity.

    Returns
    -------
    ndarray or None
        ``x`` as floats; None when ``x`` is None, empty, or has a non-finite value.
    """
    if x is None:
        return None
    x = np.asarray(x, dtype=float)
    return x if x.size and np.all(np.isfinite(x)) else None


def fmt(x: float | None, unit: str = "") -> str:
    """Four significant figures and the unit (the format every report view uses).

    Parameters
    ----------
    x : float or None
        The number; None or non-finite gives ``"—"``.
    unit : str
        Unit appended after a space; ``""`` and ``"1"`` (dimensionless) append none.

    Returns
    -------
    str
        E.g. ``"12.35 J/m^2"``.
    """
    if x is None or not np.isfinite(x):
        return "—"
    s = f"{x:.4g}"
    return f"{s} {unit}".strip() if unit and unit != "1" else s


def fmt_summary(s: Estimate | None) -> str:
    """'median unit (95 %: [lo, hi])', or the note saying why there is no number.

    Parameters
    ----------
    s : Estimate or None
        A posterior summary; ``" (fixed)"`` is appended for a fixed parameter.

    Returns
    -------
    str
        The formatted summary, or ``"—"`` (with the summary's note when it has one).
    """
    if s is None:
        return "—"
    if s.median is None or s.ci95 is None:
        return f"— ({s.note})" if s.note else "—"
    txt = f"{fmt(s.median, s.unit)} (95 %: [{s.ci95[0]:.4g}, {s.ci95[1]:.4g}])"
    return txt + (" (fixed)" if s.fixed else "")
