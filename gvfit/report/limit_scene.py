r"""The report under the scaling-limit scene: guidance from what the window determines.

When the fit chooses the scaling limit (record ``selection.scene.scene == "limit"``; see
:mod:`gvfit.fitting.scene`), the data determine G_c = lam G0, V1 = sqrt(lam) V0 and
V2 = sqrt(Lam) V0 (and the scatter), and lam only as a lower bound: the curve is the limit
lam, Lam -> inf at fixed (G_c, V1, V2) (:mod:`gvfit.model.scaling`), whose shape depends on
r = V2/V1 alone. The chain's own lam, Lam draws then follow the prior along the ridge and say
nothing; G0 = G_c/lam, V0 = V1/sqrt(lam), l = L/Lam and E_inf = lam E0 inherit that.

So the guidance is computed from draws that carry G_c, V1, V2 only, with lam and Lam replaced
by the limit: lam = :data:`LIMIT_LAM`, Lam = LIMIT_LAM r^2 (the full model there is the limit
curve to ~1/LIMIT_LAM = 1e-8 relative, so the flattest point, P(jump) and the routes of the
target advice are the limit's). In the limit:

* Theorem 3's number (lam - 1)/sqrt(lam Lam) -> V1/V2, the plateau spans log10(V2/V1);
* raising E_inf or l by F multiplies V1/V2 by sqrt(F) (lam' = F lam or Lam' = Lam/F);
* the implied critical strain eps_c = sqrt(2 G0/(E0 l)) = (V2/V1) sqrt(2 G_c/(E0 L)) is
  determined (lam cancels), while l, G0, V0 and E_inf are not.

The lower bound on lam is the 5 % quantile of the chain's lam (as in the record's note).
"""

from __future__ import annotations

import re

import numpy as np

from gvfit.fitting.draws import coordinate_draws
from gvfit.report.draws import Array, Draws, lognormal_from_summary
from gvfit.report.guidance_records import Caveat, finite, fmt

LIMIT_LAM = 1e8
"""lam at which the full model stands for its scaling limit (distance ~ 1/lam = 1e-8)."""
KEEP = ("G_c", "w_c", "V_jump_start", "V_jump_end", "sigma", "sigma_V")
"""Draws the limit determines; every other quantity is left out (or replaced, lam and Lam)."""
THRESHOLD_REACH = 3.0
"""A point 'near the threshold' lies within this factor of G0 (the calibration's lab window
has none within 3x of G0)."""


def is_limit(result) -> bool:
    """True when the record's chosen scene is the scaling limit.

    Parameters
    ----------
    result : FitResult
        The fit record (its ``selection["scene"]["scene"]``).

    Returns
    -------
    bool
        Whether the chosen scene is ``"limit"``.
    """
    return ((result.selection or {}).get("scene") or {}).get("scene") == "limit"


_BOUND = re.compile(r"lam >= ([0-9][0-9.]*(?:e[+-]?[0-9]+)?)")


def lam_lower_bound(result, draws: Draws) -> float | None:
    """The lower bound on lam: the record's (its note on lam), else the chain's 5 % quantile.

    The record's bound is the quantile over the unthinned chain; a saved chain is thinned, so
    recomputing it would print a slightly different number beside the record's.

    Parameters
    ----------
    result : FitResult
        The fit record (its ``parameters["lam"].note`` and saved chain).
    draws : Draws
        Posterior draws; their ``lam`` is the last resort (MCMC draws only).

    Returns
    -------
    float or None
        The lower bound on lam (dimensionless), None without a note, chain or MCMC draws.
    """
    lam_s = (result.parameters or {}).get("lam")
    found = _BOUND.search(getattr(lam_s, "note", None) or "")
    if found:
        return float(found.group(1))
    coords = coordinate_draws(result, max_draws=None)
    if coords is not None and "lam" in coords:  # coordinate log10(lam - 1), as the record's note
        return float(1.0 + 10.0 ** np.quantile(coords["lam"], 0.05))
    lam = finite(draws.get("lam"))
    return None if lam is None or draws.source != "mcmc" else float(np.quantile(lam, 0.05))


def limit_draws(result, draws: Draws, seed: int = 0) -> Draws:
    """Draws of what the limit determines, lam and Lam set to the limit at each draw's V2/V1.

    Without a chain (log-normal fallback draws) V1 and V2 are log-normals matched to the
    record's summaries, like the other fallback draws.

    Parameters
    ----------
    result : FitResult
        The fit record (its derived summaries of V1, V2 for fallback draws).
    draws : Draws
        The fit's posterior draws.
    seed : int
        Seed of the fallback log-normal draws.

    Returns
    -------
    Draws
        The draws of :data:`KEEP`, with lam = :data:`LIMIT_LAM`, Lam = LIMIT_LAM (V2/V1)^2
        and G_inf = G_c (V2/V1)^2 where V1 and V2 are known.
    """
    values: dict[str, Array] = {k: draws.values[k] for k in KEEP if k in draws.values}
    if draws.source != "mcmc":
        for k in ("V_jump_start", "V_jump_end"):
            x = lognormal_from_summary(result.derived.get(k), n=draws.n, seed=seed + 1) if draws.n else None
            if x is not None:
                values[k] = x
    V1, V2 = finite(values.get("V_jump_start")), finite(values.get("V_jump_end"))
    if V1 is not None and V2 is not None:
        r = V2 / V1
        values["lam"] = np.full(r.size, LIMIT_LAM)
        values["Lam"] = LIMIT_LAM * r**2
        if "G_c" in values:
            values["G_inf"] = values["G_c"] * r**2
    return Draws(values=values, source=draws.source, n=draws.n)


def eps_c_draws(draws: Draws, E0: Array | None, L: float | None) -> Array | None:
    """eps_c = (V2/V1) sqrt(2 G_c/(E0 L)) per draw (needs E0 and L); None otherwise.

    Parameters
    ----------
    draws : Draws
        Draws of G_c (J/m^2), V_jump_start = V1 and V_jump_end = V2 (m/s).
    E0 : ndarray or None
        Rubbery modulus E0 per draw (or a constant), Pa.
    L : float or None
        Specimen height L, m.

    Returns
    -------
    ndarray or None
        The implied critical strain per draw (dimensionless), None when anything is missing.
    """
    G_c, V1, V2 = (finite(draws.get(k)) for k in ("G_c", "V_jump_start", "V_jump_end"))
    if E0 is None or L is None or G_c is None or V1 is None or V2 is None:
        return None
    return (V2 / V1) * np.sqrt(2.0 * G_c / (E0 * L))


def lam_caveat(result, draws: Draws, bound: float | None) -> Caveat:
    """What the window does not determine (lam, hence G0, V0, l, E_inf) and what would.

    Parameters
    ----------
    result : FitResult
        The fit record (its scene selection, for the Bayes factor quoted).
    draws : Draws
        Limit draws of G_c, V1 and V2.
    bound : float or None
        The lower bound on lam (:func:`lam_lower_bound`), None when unknown.

    Returns
    -------
    Caveat
        The ``"lam-not-determined"`` warning.
    """
    scene = (result.selection or {}).get("scene") or {}
    lnb = scene.get("ln_bayes_factor_full_vs_limit")
    why = "" if lnb is None else f" (chosen by evidence: Z_full/Z_limit = {np.exp(lnb):.3g}, bridge sampling)"
    G_c, V1, V2 = (finite(draws.get(k)) for k in ("G_c", "V_jump_start", "V_jump_end"))
    ratio = "" if V1 is None or V2 is None else f" and Λ/λ = (V2/V1)² = {fmt(float(np.median((V2 / V1) ** 2)))}"
    gc = None if G_c is None else float(np.median(G_c))
    if bound is not None and gc is not None:
        said = f"λ ≥ {bound:.3g} (5 % quantile) is all it says, so G0 = G_c/λ ≤ {fmt(gc / bound, 'J/m^2')}"
        near = (
            f"slow cracks at G within {THRESHOLD_REACH:g}× of G0, i.e. below about "
            f"{fmt(THRESHOLD_REACH * gc / bound, 'J/m^2')} if λ is as small as the data allow, "
            "where the curve leaves its scaling limit"
        )
    else:
        said = "it gives no value of λ"
        near = "slow cracks near the threshold G0, where the curve leaves its scaling limit"
    return Caveat(
        "lam-not-determined",
        "warning",
        f"Scaling-limit scene{why}: this window determines G_c, the jump velocities "
        f"V1 = √λ·V0 and V2 = √Λ·V0{ratio}, but not λ = E∞/E0 itself: {said}. Hence "
        "G0, V0, Λ, the cutoff l = L/Λ, E∞ = λ·E0 and the glassy zone at the tip are not "
        "determined by these data; the guidance above uses G_c, V1 and V2 only. What would "
        f"determine λ: points near the threshold — {near} — or a DMA value of λ (glassy over "
        "rubbery modulus), given to the fit as a DMA sweep (gvfit.fit_joint(..., dma=FILE)), a "
        "prior on lam (priors=) or a known value (fix={'lam': VALUE}); the command line has the "
        "same three options (see gvfit fit -h).",
    )


def l_caveat() -> Caveat:
    """The cutoff l is not determined (replaces the molecular-scale reading of a fitted l)."""
    return Caveat(
        "no-l",
        "info",
        "The cutoff l = L/Λ is not determined by this window (Λ → ∞ in the "
        "scaling limit; only Λ/λ is): it can be read neither as a structural length nor used "
        "to rank formulations. Compare formulations by G_c itself.",
    )
