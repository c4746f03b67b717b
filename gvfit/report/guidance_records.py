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
    """A posterior probability: fraction of draws, with its Monte-Carlo error."""

    value: float
    mc_error: float
    n_draws: int
    statement: str


@dataclass(frozen=True)
class TargetRoute:
    """One way to reach the target, with the jump criterion at the new parameters."""

    name: str
    criterion: Estimate
    """(lam' - 1)/sqrt(lam' Lam') at the new parameters (unit 1)."""
    flattest_slope: Estimate
    """Flattest log-slope at the new parameters (inf where no plateau is left)."""
    has_jump: Probability
    statement: str


@dataclass(frozen=True)
class TargetAdvice:
    """What raising G_c to a target takes: the factor F, its routes and what they imply."""

    target_G_c: float
    """J/m^2."""
    factor: Estimate
    """F = target / G_c: the factor by which E_inf * l must rise (unit 1)."""
    already_met: Probability
    required_E_inf: Estimate | None
    """E_inf needed at fixed l (Pa), when E_inf is known."""
    required_l: Estimate | None
    """l needed at fixed E_inf (m), when l is known (needs L)."""
    assumption: str
    statement: str
    routes: tuple[TargetRoute, ...] = ()


@dataclass(frozen=True)
class ServiceCheck:
    """A service load (a fracture energy or a strain) against G_c."""

    kind: str
    """"G" (J/m^2) or "strain" (1)."""
    value: float
    unit: str
    G_equivalent: Estimate | None
    """A service strain as a fracture energy E0 eps^2 L / 2, J/m^2 (None for a service G)."""
    exceeds_G_c: Probability | None
    statement: str


@dataclass(frozen=True)
class JumpMargin:
    """Whether there is a jump (P(jump)), Theorem 3's number and the plateau level."""

    criterion: Estimate | None
    """(lam - 1)/sqrt(lam Lam): << 1 for a jump."""
    plateau_decades: Estimate | None
    has_jump: Probability | None
    """P(jump): flattest log-slope <= JUMP_MAX_SLOPE."""
    statement: str
    flattest_slope: Estimate | None = None
    """d ln G/d ln V at the flattest point of the plateau (inf where there is none)."""
    plateau_G: Estimate | None = None
    """G at the flattest point, J/m^2: the level a lab reads (over draws with a plateau)."""


@dataclass(frozen=True)
class Caveat:
    """One thing the model cannot say, or says with care (keyed, with a severity)."""

    key: str
    severity: str
    """"limit" (the model cannot say), "warning" (read with care) or "info"."""
    message: str


@dataclass(frozen=True)
class Guidance:
    """The toughness guidance of one fit: G_c, the jump, target, service checks, caveats."""

    status: str
    draws_source: str
    G_c: Estimate
    w_c: Estimate
    critical_strain: Estimate | None
    """eps at which the applied w reaches w_c, sqrt(2 w_c / E0) (needs E0)."""
    principle: str
    target: TargetAdvice | None
    service: tuple[ServiceCheck, ...]
    jump: JumpMargin
    caveats: tuple[Caveat, ...]
    eps_c: Estimate | None = None
    """Implied critical strain sqrt(2 G0/(E0 l)) (needs E0 and L)."""
    G_c_used: str = "G_c = λ·G0"
    """Which transition level the target, service checks and principle use."""
    scene: str = "full"
    """"full" or "limit" (scaling limit: lam, Lam not determined; the guidance uses G_c, V1, V2)."""

    def to_json(self) -> dict[str, object]:
        """Plain JSON (Estimate records as ``{median, ci68, ci95, unit, fixed}``)."""
        return to_plain(self)  # type: ignore[return-value]


def to_plain(x: object) -> object:
    """A record's fields as JSON-ready values, by the one JSON normaliser of gvfit.

    (:func:`gvfit.fitting.records.plain`; this walks the fields of ``x`` itself, so a record's
    ``to_json`` can call it.)
    """
    if is_dataclass(x) and not isinstance(x, type) and not isinstance(x, Estimate):
        return {f.name: plain(getattr(x, f.name)) for f in fields(x)}
    return plain(x)


def probability(mask: NDArray[np.bool_], n_eff: float, statement: str) -> Probability:
    """Fraction of draws where ``mask`` holds, with its Monte-Carlo error sqrt(p(1-p)/n_eff)."""
    p = float(np.mean(mask))
    return Probability(
        p, float(np.sqrt(max(p * (1 - p), 0.25 / max(n_eff, 1)) / max(n_eff, 1))), int(mask.size), statement
    )


def finite(x: Array | None) -> Array | None:
    """``x`` as a float array when it is non-empty and all finite, else None."""
    if x is None:
        return None
    x = np.asarray(x, dtype=float)
    return x if x.size and np.all(np.isfinite(x)) else None


def fmt(x: float | None, unit: str = "") -> str:
    """Four significant figures and the unit (the format every report view uses)."""
    if x is None or not np.isfinite(x):
        return "—"
    s = f"{x:.4g}"
    return f"{s} {unit}".strip() if unit and unit != "1" else s


def fmt_summary(s: Estimate | None) -> str:
    """'median unit (95 %: [lo, hi])', or the note saying why there is no number."""
    if s is None:
        return "—"
    if s.median is None or s.ci95 is None:
        return f"— ({s.note})" if s.note else "—"
    txt = f"{fmt(s.median, s.unit)} (95 %: [{s.ci95[0]:.4g}, {s.ci95[1]:.4g}])"
    return txt + (" (fixed)" if s.fixed else "")
