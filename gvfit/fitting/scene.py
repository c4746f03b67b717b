r"""Which model the scene calls for: the full Zener model or its scaling limit, by evidence.

The scaling limit (:mod:`gvfit.model.scaling`; lam, Lam -> inf at fixed G_c, V1, V2) is the
full model at the boundary lam = inf of its parameter space, so BIC at the maximum is not
valid for it. The evidence ratio is computed by bridge sampling (Meng & Wong 1996; the
iterative optimal bridge, as in Gronau et al. 2017) from the two posteriors' samples, in
one space: the limit's samples are extended by t = log10(lam - 1) drawn from the full prior's
conditional, uniform on the interval the bounds allow at that (G_c, V1, V2). Because the
limit's prior is the full prior's marginal (:mod:`gvfit.fitting.coords`), the extended
density is q0(x) = L0(G_c, V1, V2) on the full model's support and the ratio of the
normalising constants is Z_full / Z_limit directly.

The full model is chosen when the Bayes factor exceeds :data:`FULL_MODEL_FACTOR` (3, the
"substantial" step of Jeffreys' scale): the data then see lam (a point near the threshold,
or the fast branch's end), and the limit would misplace V2. Otherwise the limit is
reported, and lam as the bound its full-model posterior gives.

What the limit scene reports. The limit is the boundary 1/lam = 0 of the full model, not a
rival physics: a real material has a finite lam, which a lab window does not see. At fixed
(G_c, V1, V2) the exact curve differs from the limit by O(1/lam) in ln G, growing along the
fast branch like -2 (G/G_c)/lam (and like 1/(lam (V/V1)^2) at the low end of the slow
branch). Fitted to noise-free windows (slow branch 0.15-0.9 G_c, fast branch 1.1-30 G_c,
V2/V1 = 30-300) the limit's optimum is off by +18/lam to +27/lam in ln V2 and +6/lam to
+9/lam in ln G_c (``tests/fitting/test_scene.py``), the bias of V2 comparable with its
statistical error (3-5 %) for lam of a few hundred. So in the limit scene
G_c, w_c, the jump velocities, G_inf and the jump width are the full model's posterior
summaries, marginalised over every lam the data allow (the limit included): they carry the
1/lam dependence instead of setting it to zero (:data:`LIMIT_SHIFT_NOTE`); the limit scene
says that lam is not seen, reports it as a bound and leaves G0, V0, Lam null.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array

FULL_MODEL_FACTOR = 3.0
MAX_BRIDGE_SAMPLES = 2000
LIMIT_SHIFT_NOTE = (
    "full model's posterior marginalised over the lam the data allow: the scaling limit (lam = inf) "
    "would move it by O(1/lam), most for V_jump_end"
)
"""Note on G_c, w_c, V_jump_start, V_jump_end, G_inf and jump_decades in the limit scene."""


@dataclass(frozen=True)
class SceneChoice:
    """The scene chosen, the evidence it rests on, and why (a sentence).

    Attributes
    ----------
    scene : str
        "full" (Zener, lam finite), "limit" (scaling limit lam, Lam -> inf), "slow-branch" or "fast-branch" (one-branch
        windows, :mod:`gvfit.fitting.branch_scene`).
    ln_bayes_factor : float | None
        ln Z_full / Z_limit by bridge sampling; None when the limit was not a candidate.
    reason : str
        Why, in one sentence.
    readings : tuple[dict[str, object], ...]
        One-branch scenes: every reading of the window with its evidence weight.
    method : str | None
        How the evidence was computed; None: bridge sampling when ``ln_bayes_factor`` is set.
    """

    scene: str
    ln_bayes_factor: float | None
    reason: str
    readings: tuple[dict[str, object], ...] = ()
    method: str | None = None

    def to_json(self) -> dict[str, object]:
        """The record's ``selection.scene`` entry."""
        method = self.method or ("bridge sampling (Meng-Wong iterative)" if self.ln_bayes_factor is not None else None)
        out: dict[str, object] = {
            "scene": self.scene,
            "ln_bayes_factor_full_vs_limit": self.ln_bayes_factor,
            "method": method,
            "reason": self.reason,
        }
        if self.readings:
            out["readings"] = list(self.readings)
        return out


def _thin(x: Array, n: int, rng: np.random.Generator) -> Array:
    return x if x.shape[0] <= n else x[rng.choice(x.shape[0], n, replace=False)]


def _bridge_step(l1: Array, l0: Array, r: float) -> float:
    """One Meng-Wong update of ln r (``bridge_log_ratio``'s fixed-point map)."""
    n1, n0 = l1.size, l0.size
    s1, s0 = n1 / (n1 + n0), n0 / (n1 + n0)
    # numerator: mean over p0 of l/(s1 l + s0 r); denominator: mean over p1 of 1/(s1 l + s0 r)
    num = np.logaddexp.reduce(l0 - np.logaddexp(np.log(s1) + l0, np.log(s0) + r)) - np.log(n0)
    den = np.logaddexp.reduce(-np.logaddexp(np.log(s1) + l1, np.log(s0) + r)) - np.log(n1)
    return float(num - den)


def bridge_log_ratio(l1: Array, l0: Array, n_iter: int = 200) -> float:
    """ln(Z1/Z0) from ln q1/q0 at draws of p1 (``l1``) and of p0 (``l0``), Meng-Wong.

    The fixed point of the Meng-Wong map (:func:`bridge_fixed_point`).

    Parameters
    ----------
    l1 : numpy.ndarray
        ln(q1/q0) at draws of p1.
    l0 : numpy.ndarray
        ln(q1/q0) at draws of p0.
    n_iter : int, optional
        Most fixed-point iterations of each kind (stops when ln r changes by less than 1e-10).

    Returns
    -------
    float
        The estimate of ln(Z1/Z0).
    """
    return bridge_fixed_point(l1, l0, n_iter)[0]


def bridge_fixed_point(l1: Array, l0: Array, n_iter: int = 200) -> tuple[float, bool]:
    """The Meng-Wong estimate of ln(Z1/Z0) and whether the plain iteration converged.

    When the two posteriors overlap the plain iteration converges. When they do not, the
    map's slope in ln r is -1 (with no draw of either in the other's mass, r -> C/r) and the
    plain iteration alternates between two values for ever; the damped map
    r -> (r + f(r))/2, which has the same fixed point and contracts, then finds it, and the
    second value returned is False: the estimate rests on no common draws and measures
    nothing (the earlier code returned the last of the alternating values, ~0).

    Parameters
    ----------
    l1 : numpy.ndarray
        ln(q1/q0) at draws of p1.
    l0 : numpy.ndarray
        ln(q1/q0) at draws of p0.
    n_iter : int, optional
        Most plain iterations, and as many damped ones after them.

    Returns
    -------
    ln_r : float
        The fixed point.
    converged : bool
        Whether the plain iteration reached it (change of ln r below 1e-10).
    """
    r = 0.0  # ln r
    for _ in range(n_iter):
        new = _bridge_step(l1, l0, r)
        if abs(new - r) < 1e-10:
            return new, True
        r = new
    for _ in range(n_iter):
        new = 0.5 * (r + _bridge_step(l1, l0, r))
        if abs(new - r) < 1e-10:
            break
        r = new
    return r, False


def bridge_relative_error(l1: Array, l0: Array, ln_r: float) -> float:
    """Relative standard error of the bridge estimate exp(ln_r), as for independent draws.

    Fruhwirth-Schnatter (2004), eq. 15: the squared coefficients of variation of the
    numerator's and the denominator's terms over their draws, each divided by its number of
    draws; that is 1/ESS - 1/n of each side's importance weights. Where the two posteriors
    do not overlap, one draw carries each side and the value is ~sqrt(2): the ratio is then
    not measured at all. Autocorrelated draws make it an underestimate.

    Parameters
    ----------
    l1 : numpy.ndarray
        ln(q1/q0) at draws of p1.
    l0 : numpy.ndarray
        ln(q1/q0) at draws of p0.
    ln_r : float
        The estimate of ln(Z1/Z0) (:func:`bridge_log_ratio`).

    Returns
    -------
    float
        The relative standard error (~ the standard error of ln(Z1/Z0) when small).
    """
    n1, n0 = l1.size, l0.size
    s1, s0 = n1 / (n1 + n0), n0 / (n1 + n0)
    out = 0.0
    for a, n in (
        (l0 - np.logaddexp(np.log(s1) + l0, np.log(s0) + ln_r), n0),
        (-np.logaddexp(np.log(s1) + l1, np.log(s0) + ln_r), n1),
    ):
        w = np.exp(a - np.max(a))
        out += float(np.sum(w**2) / np.sum(w) ** 2) - 1.0 / n
    return float(np.sqrt(max(out, 0.0)))


def choose_scene(
    full: Objective, limit: Objective, full_samples: Array, limit_samples: Array, rng: np.random.Generator
) -> SceneChoice:
    """Full model or scaling limit, from both posteriors' samples (data coordinates).

    Parameters
    ----------
    full : Objective
        The full Zener model in the data coordinates.
    limit : Objective
        Its scaling limit (no lam coordinate).
    full_samples : numpy.ndarray
        Posterior samples of ``full``, shape (draws, k).
    limit_samples : numpy.ndarray
        Posterior samples of ``limit``, shape (draws, k - 1).
    rng : numpy.random.Generator
        Source of the thinning and of the t draws that extend the limit's samples.

    Returns
    -------
    SceneChoice
        The scene chosen, the bridge estimate of the log evidence ratio (None when it could not
        be built) and a statement.
    """
    j = full.names.index("lam")
    x1 = _thin(full_samples, MAX_BRIDGE_SAMPLES, rng)
    phi0 = _thin(limit_samples, MAX_BRIDGE_SAMPLES, rng)
    # extend the limit's draws by t from the full prior's conditional
    t_lo, t_hi = full.coords.lam_interval(phi0)
    x0 = np.insert(phi0, j, t_lo + (t_hi - t_lo) * rng.random(phi0.shape[0]), axis=1)

    def ln_q0(x: Array) -> Array:  # L0 on the full support: limit posterior / its prior factor
        phi = np.delete(x, j, axis=1)
        return limit.log_posterior(phi) - limit.coords.log_prior_extra(phi)

    with np.errstate(invalid="ignore"):
        l1 = full.log_posterior(x1) - ln_q0(x1)
        l0 = full.log_posterior(x0) - ln_q0(x0)
    l1, l0 = l1[np.isfinite(l1)], l0[np.isfinite(l0)]
    if l1.size < 10 or l0.size < 10:
        return SceneChoice(
            "full",
            None,
            "the bridge between the full model and its scaling limit "
            "could not be built (too few common draws): the full model is reported",
        )
    lnb, overlap = bridge_fixed_point(l1, l0)
    if not overlap:
        err = bridge_relative_error(l1, l0, lnb)
        g1, g0 = (float(10.0 ** np.median(x[:, 0])) for x in (full_samples, limit_samples))
        return SceneChoice(
            "full",
            None,
            "the full model's and the scaling limit's posteriors do not overlap (the bridge has no common "
            f"draws: its iteration does not converge, relative error {err:.2g}): they are different "
            "readings of the window "
            f"(G_c ~ {g1:.3g} J/m^2 with lam finite, against G_c ~ {g0:.3g} J/m^2 with lam -> inf), so "
            "their evidence ratio is not measured; the full model's reading is reported, in which the "
            "data see lam",
            method="bridge sampling (Meng-Wong iterative): no overlap",
        )
    if lnb > np.log(FULL_MODEL_FACTOR):
        why = (
            f"the data see lam: the full model's evidence is {np.exp(min(lnb, 700)):.3g} times the "
            "scaling limit's (bridge sampling); the limit would misplace the jump's end"
        )
        return SceneChoice("full", lnb, why)
    why = (
        f"the data do not see lam (evidence ratio full/limit = {np.exp(lnb):.3g} < {FULL_MODEL_FACTOR:g}, "
        "bridge sampling): the window lies where the curve has reached its scaling limit "
        "lam, Lam -> inf at fixed G_c, V1, V2; lam is reported as the bound its posterior gives"
    )
    return SceneChoice("limit", lnb, why)


def mode_weights(log10_gc: Array, optima: list[float]) -> list[dict[str, Any]]:
    """Posterior mass of each reading of the jump.

    Samples are assigned to the nearest optimum in log10 G_c (``optima`` in J/m^2).

    Parameters
    ----------
    log10_gc : numpy.ndarray
        Posterior draws of log10(G_c / (1 J/m^2)).
    optima : list of float
        G_c of each least-squares optimum (reading), J/m^2.

    Returns
    -------
    list of dict
        Per optimum ``{"G_c", "weight", "unit"}``; empty for fewer than two optima.
    """
    if len(optima) < 2:
        return []
    c = np.log10(np.asarray(optima, dtype=float))
    k = np.argmin(np.abs(log10_gc[:, None] - c[None, :]), axis=1)
    w = np.bincount(k, minlength=c.size) / k.size
    return [{"G_c": float(g), "weight": float(x), "unit": "J/m^2"} for g, x in zip(optima, w, strict=True)]
