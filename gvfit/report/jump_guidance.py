"""Is there a jump, where is its plateau, and what would a target G_c take (guidance parts).

The jump and plateau numbers solve an equation per draw (:func:`gvfit.model.plateau.
flattest_point`), so they use at most :data:`JUMP_DRAWS` evenly thinned draws.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gvfit.fitting.derived import Estimate
from gvfit.model.plateau import JUMP_MAX_SLOPE, flattest_point
from gvfit.report.draws import Array, Draws
from gvfit.report.guidance_records import (
    Caveat,
    JumpMargin,
    Probability,
    TargetAdvice,
    TargetRoute,
    finite,
    fmt,
    fmt_summary,
    probability,
)

JUMP_DRAWS = 2000
"""Draws (evenly thinned) for the jump, plateau and route computations, which solve an
equation per draw: Monte-Carlo error of a probability <= 0.5/sqrt(2000) = 0.011."""

FACTOR_ASSUMPTION = (
    "G_c = λ·G0 = E∞·ε_c²·l/2, so the specimen height L does not enter; F = "
    "G_c,target / G_c (draw by draw) is the factor on E∞·ε_c²·l, and the E∞ and l "
    "routes assume ε_c stays the same, so that G_c ∝ l·E∞"
)


def _thin(n: int) -> Array:
    """Evenly spaced indices of at most JUMP_DRAWS of n draws."""
    return np.unique(np.linspace(0, n - 1, min(n, JUMP_DRAWS)).round().astype(int))


def _jump_prob(
    lam: Array, Lam: Array, n_eff: float, label: str, exclude: NDArray[np.bool_] | None = None
) -> tuple[Probability, Estimate, Array]:
    """P(jump), the flattest-slope summary and the flattest level w/w0 per draw.

    Draws in ``exclude`` count as no jump; the slope is inf where there is no plateau.
    """
    fp = flattest_point(lam, Lam)
    has = np.asarray(fp.has_jump, dtype=bool)
    if exclude is not None:
        has = has & ~exclude
    slope = np.where(np.isfinite(fp.slope), fp.slope, np.inf)
    p = probability(has, min(n_eff, lam.size), label)
    return p, Estimate.of(slope, "1"), np.asarray(fp.w_ratio)


def _criterion(lam: Array, Lam: Array) -> Array:
    return (1.0 - 1.0 / lam) * np.sqrt(lam / Lam)


def target_advice(
    result, draws: Draws, G_c: Array, target: float, n_eff: float, p_now: Probability | None, limit: bool = False
) -> TargetAdvice:
    """Advice for a target G_c (J/m^2) from the draws' G_c; ``p_now`` is the current P(jump).

    Only called when a jump is likely: without one there is no G_c to move.

    Parameters
    ----------
    result : FitResult
        The fit (its ``settings["known"]`` supplies a known E_inf, Pa, when there are no E_inf
        draws).
    draws : Draws
        Posterior draws (``E_inf``, ``l``, ``lam``, ``Lam`` are used where present).
    G_c : ndarray
        Draws of the transition fracture energy G_c, J/m^2.
    target : float
        The target G_c, J/m^2 (> 0).
    n_eff : float
        Effective number of independent draws, for the Monte-Carlo errors.
    p_now : Probability or None
        The current P(jump), quoted beside each route's.
    limit : bool
        The draws stand for the scaling limit (:mod:`gvfit.report.limit_scene`), where the jump
        criterion is V1/V2.

    Returns
    -------
    TargetAdvice
        The factor F = target / G_c, what E_inf and l would have to be, and the routes.
    """
    F = target / G_c
    fs = Estimate.of(F, "1")
    met = probability(
        G_c >= target, n_eff, f"P(G_c ≥ {fmt(target, 'J/m^2')}) — the material already reaches the target"
    )
    E_inf = finite(draws.get("E_inf"))
    known_E_inf = (result.settings.get("known") or {}).get("E_inf")
    if E_inf is None and known_E_inf is not None:
        E_inf = np.full(draws.n, float(known_E_inf))
    l = finite(draws.get("l"))  # noqa: E741
    req_E = None if E_inf is None else Estimate.of(F * E_inf, "Pa")
    req_l = None if l is None else Estimate.of(F * l, "m")
    crit = "V1/V2 (the scaling limit of (λ−1)/√(λΛ))" if limit else "(λ−1)/√(λΛ)"
    routes = _routes(draws, F, n_eff, p_now, "V1/V2" if limit else "(λ−1)/√(λΛ)")
    lo, hi = fs.ci95 or (np.nan, np.nan)
    statement = (
        f"To move the jump to G_c = {fmt(target, 'J/m^2')}, E∞·ε_c²·l must rise by a factor "
        f"F = {fmt(fs.median)} (95 %: [{lo:.3g}, {hi:.3g}]): G_c = λ·G0 = E∞·ε_c²·l/2, "
        "independent of the specimen height L; E0 may stay. Raising E∞ or l raises the "
        f"jump criterion {crit} by about √F and narrows the plateau (routes below); "
        "raising the critical strain ε_c by √F (the ε_c² lever) moves G_c without changing "
        "λ or Λ, so the jump stays as sharp as it is."
    )
    if any(r.has_jump.value < 0.5 for r in routes):
        statement += (
            " On some routes the jump would no longer exist at the new parameters: "
            "there the target is not a G_c the material would have."
        )
    return TargetAdvice(target, fs, met, req_E, req_l, FACTOR_ASSUMPTION, statement, tuple(routes))


def _routes(
    draws: Draws, F: Array, n_eff: float, p_now: Probability | None, crit_name: str = "(λ−1)/√(λΛ)"
) -> list[TargetRoute]:
    lam, Lam = finite(draws.get("lam")), finite(draws.get("Lam"))
    if lam is None or Lam is None or not np.all(np.isfinite(lam)):
        return []
    idx = _thin(lam.size)
    lam, Lam, Fk = lam[idx], Lam[idx], np.maximum(F[idx], 1.0)  # F <= 1: already met, unchanged
    now = _criterion(lam, Lam)
    out = []
    for name, lam2, Lam2 in (
        ("E∞ × F (l fixed)", Fk * lam, Lam),
        ("l × F (E∞ fixed)", lam, Lam / Fk),
        ("E∞ and l each × √F", np.sqrt(Fk) * lam, Lam / np.sqrt(Fk)),
        ("ε_c × √F (E∞, l fixed)", lam, Lam),
    ):
        short = Lam2 < 1.0  # l would exceed the specimen height
        Lam2 = np.maximum(Lam2, 1.0)
        crit = _criterion(lam2, Lam2)
        p, slope, _ = _jump_prob(lam2, Lam2, n_eff, "P(jump) at the new parameters", short)
        cs = Estimate.of(crit, "1")
        grow = float(np.median(crit / now))
        txt = (
            f"{name}: {crit_name} {fmt(float(np.median(now)))} → {fmt(cs.median)} (× {grow:.3g}; "
            f"√F = {float(np.sqrt(np.median(Fk))):.3g}), flattest log-slope → {fmt(slope.median)}, "
            f"P(jump) {'' if p_now is None else f'{p_now.value:.2f} '}→ {p.value:.2f}"
        )
        if short.any():
            txt += f"; l would exceed L in {np.mean(short):.0%} of draws"
        if p.value < 0.5:
            txt += " — no velocity jump at the new parameters"
        out.append(TargetRoute(name, cs, slope, p, txt + "."))
    return out


def jump_margin(result, draws: Draws, n_eff: float, limit: bool = False) -> tuple[JumpMargin, Array | None]:
    """P(jump), the flattest slope, Theorem 3's number and the plateau level of G.

    Parameters
    ----------
    result : FitResult
        The fit; a Kelvin-Voigt fit has no jump.
    draws : Draws
        Posterior draws (``lam``, ``Lam`` and ``G_c`` are used).
    n_eff : float
        Effective number of independent draws, for the Monte-Carlo error of P(jump).
    limit : bool
        The draws stand for the scaling limit (:mod:`gvfit.report.limit_scene`), where
        Theorem 3's number is V1/V2 and the plateau spans log10(V2/V1) decades.

    Returns
    -------
    margin : JumpMargin
        P(jump), the flattest slope, Theorem 3's number and the plateau level.
    plateau : ndarray or None
        The thinned plateau-level draws of G (J/m^2), or None where there is no plateau
        (Kelvin-Voigt, or no plateau in most draws).
    """
    lam, Lam = finite(draws.get("lam")), finite(draws.get("Lam"))
    if result.model == "kelvin-voigt" or lam is None or Lam is None or not np.all(np.isfinite(lam)):
        return JumpMargin(
            None,
            None,
            None,
            "Kelvin-Voigt fit (λ = E∞/E0 = ∞): the model has no velocity jump, so "
            "λ ≪ Λ cannot hold; G_c and w_c do not exist for this fit.",
        ), None
    crit = _criterion(lam, Lam)
    dec = -np.log10(crit)
    idx = _thin(lam.size)
    p, slope, level = _jump_prob(
        lam[idx],
        Lam[idx],
        n_eff,
        f"P(jump): the plateau is flat enough to be a jump (flattest log-slope d ln G/d ln V ≤ {JUMP_MAX_SLOPE:g})",
    )
    cs, ds = Estimate.of(crit, "1"), Estimate.of(dec, "1")
    lo, hi = ds.ci95 or (np.nan, np.nan)
    G_c = finite(draws.get("G_c"))
    plateau = None
    plateau_s = None
    if G_c is not None:
        ratio = level / lam[idx]
        ok = np.isfinite(ratio)
        if ok.mean() >= 0.5:
            plateau = G_c[idx][ok] * ratio[ok]
            note = None if ok.all() else f"over the {ok.mean():.0%} of draws that have a plateau"
            plateau_s = Estimate.of(plateau, "J/m^2", note=note)
    sl = slope.ci95 or (np.nan, np.nan)
    number = (
        "In the scaling limit (λ, Λ → ∞ at fixed V1, V2) Theorem 3's number (λ−1)/√(λΛ) is V1/V2"
        if limit
        else "Theorem 3's number (λ−1)/√(λΛ)"
    )
    statement = (
        f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g}; flattest log-slope "
        f"{fmt(slope.median)} (95 %: [{sl[0]:.3g}, {sl[1]:.3g}]). {number} = {fmt(cs.median)} "
        f"(λ ≪ Λ needs it ≪ 1): the plateau spans about "
        f"{ds.median:.3g} decades of velocity (95 %: [{lo:.3g}, {hi:.3g}])."
    )
    return JumpMargin(cs, ds, p, statement, slope, plateau_s), plateau


def plateau_caveat(G_c: Estimate, plateau: Estimate | None) -> Caveat | None:
    """A warning when the plateau level lies outside G_c's 95 % interval (else None).

    Parameters
    ----------
    G_c : Estimate
        Posterior summary of G_c = λ·G0, J/m^2.
    plateau : Estimate or None
        Posterior summary of the flattest level of G, J/m^2 (None: no plateau).

    Returns
    -------
    Caveat or None
        The ``"plateau-level"`` warning, or None when the plateau lies within G_c's 95 %
        interval or a number is missing.
    """
    if plateau is None or plateau.median is None or G_c.median is None or G_c.ci95 is None:
        return None
    lo, hi = G_c.ci95
    if lo <= plateau.median <= hi:
        return None
    below = 1.0 - plateau.median / G_c.median
    return Caveat(
        "plateau-level",
        "warning",
        f"The curve's flattest level, where a lab reads the plateau, is G = {fmt_summary(plateau)}: "
        f"{below:.1%} below G_c = λ·G0 = {fmt_summary(G_c)}, more than the 95 % interval of "
        "G_c (the plateau is too narrow for the curve to reach λ·G0). The guidance uses "
        "G_c = λ·G0, the paper's transition point, the level that scales as E∞·ε_c²·l; the "
        "service check also gives the probability against the plateau level.",
    )
