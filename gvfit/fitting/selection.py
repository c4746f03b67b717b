"""Model ladder (Kelvin-Voigt vs Zener), identifiability, and where to measure next.

* **Information criteria** from the maximum of the one likelihood
  (:meth:`Objective.log_likelihood`): AIC = 2k - 2 ln L, BIC = k ln n - 2 ln L, k counting
  the scatter too. The verdict uses the BIC difference on the Kass & Raftery (1995) scale
  (2 / 6 / 10: positive / strong / very strong); within 2 the simpler Kelvin-Voigt model is
  preferred ("model no more than the data need"). A lower BIC for Zener says the curve
  has the Zener *shape*, not that it jumps: every "jump" word of the verdict is conditioned
  on ``p_jump``, the fraction of posterior draws whose (lam, Lam) give a plateau flat
  enough to be a jump (flattest log-slope <= :data:`gvfit.model.plateau.JUMP_MAX_SLOPE`;
  :func:`jump_probability`, :func:`jump_verdict`).
* **Identifiability**: each free parameter's 95 % posterior width against its prior width
  (both in the fitted coordinate), and whether the posterior piles up at a prior bound —
  then the data bound it from one side only.
* **Next measurement**: for candidate G levels (the lab sets G through the strain), the
  expected reduction of var(ln G_c) from one more point, by the Sherman-Morrison update of
  the posterior covariance with that point's Fisher information.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array
from gvfit.model.plateau import JUMP_MAX_SLOPE, flattest_point

# posterior quantile this close to a bound (fraction of the prior width) "touches" it
TOUCH_FRACTION = 0.05
# 95 % posterior width below this fraction of the prior width: "constrained"
CONSTRAINED_FRACTION = 0.5
# ... and spanning at most this many decades (a factor 10): an interval of several decades
# is not "constrained" for a lab, whatever the prior width (the bounds are wide on purpose)
CONSTRAINED_DECADES = 1.0


@dataclass(frozen=True)
class Criteria:
    """Information criteria of one model's best fit.

    ``k`` free coordinates, ``n`` data points, ``log_likelihood`` the normalised ln
    likelihood of ln G at the best fit, ``aic`` = 2k - 2 ln L and ``bic`` = k ln n - 2 ln L.

    Attributes
    ----------
    model : str
        The model: "zener" or "kelvin-voigt".
    k : int
        Number of free coordinates.
    n : int
        Number of data points.
    log_likelihood : float
        Normalised ln likelihood of ln G at the best fit.
    aic : float
        2k - 2 ln L.
    bic : float
        k ln n - 2 ln L.
    """

    model: str
    k: int
    n: int
    log_likelihood: float
    aic: float
    bic: float


def information_criteria(obj: Objective, theta: Array) -> Criteria:
    """AIC and BIC of a fit at the coordinate vector ``theta``.

    Parameters
    ----------
    obj : Objective
        The model and data of the fit.
    theta : ndarray
        Best-fit coordinate vector (shape (k,) or (1, k)), in ``obj``'s coordinates.

    Returns
    -------
    Criteria
        The model name, k, n, ln L, AIC and BIC.
    """
    lnl = float(obj.log_likelihood(theta)[0])
    k, n = obj.nfree, obj.ndata
    return Criteria(obj.model, k, n, lnl, 2 * k - 2 * lnl, float(k * np.log(n) - 2 * lnl))


def ladder_verdict(kv: Criteria | None, zener: Criteria | None) -> tuple[str, str]:
    """The preferred model and a plain statement, from the two BICs.

    The statement speaks of the model form only; once the chosen model's posterior is known,
    :func:`jump_verdict` gives the record's statement, conditioned on p_jump.

    Parameters
    ----------
    kv : Criteria or None
        Information criteria of the Kelvin-Voigt fit; None if not fitted.
    zener : Criteria or None
        Information criteria of the Zener fit; None if not fitted (at least one is given).

    Returns
    -------
    model : {"zener", "kelvin-voigt"}
        The preferred model (Zener only on positive evidence, BIC lower by more than 2).
    statement : str
        The verdict in words.
    """
    if kv is None or zener is None:
        only = zener or kv
        assert only is not None
        return only.model, f"only the {only.model} model was fitted"
    d = kv.bic - zener.bic
    if d > 10:
        word = "very strong"
    elif d > 6:
        word = "strong"
    elif d > 2:
        word = "positive"
    else:
        word = ""
    if word:
        return "zener", (
            f"the data prefer the Zener form over Kelvin-Voigt: BIC lower by {d:.1f}, {word} evidence (Kass-Raftery)"
        )
    if d < -2:
        return "kelvin-voigt", (f"the data prefer the Kelvin-Voigt model: BIC lower by {-d:.1f} than Zener")
    return "kelvin-voigt", (
        f"the data do not distinguish the models (BIC difference {d:+.1f}); the simpler Kelvin-Voigt model suffices"
    )


JUMP_DRAWS = 2000
"""Posterior draws used for p_jump (evenly thinned): Monte-Carlo error <= 0.5/sqrt(2000) = 0.011."""
# p_jump at or above this: "a velocity jump"; at or below 1 - this: "no velocity jump"
JUMP_CONFIDENT = 0.95


def jump_probability(lam: Array, Lam: Array, max_draws: int = JUMP_DRAWS) -> float:
    """Posterior probability that a velocity jump exists.

    The fraction of draws (lam, Lam) whose flattest log-slope of w(nu) is <= JUMP_MAX_SLOPE
    (0 for Kelvin-Voigt draws), over at most ``max_draws`` evenly thinned draws.

    Parameters
    ----------
    lam : array_like
        Draws of E_inf/E0, dimensionless (inf for Kelvin-Voigt draws).
    Lam : array_like
        Draws of L/l, dimensionless, broadcastable with ``lam``.
    max_draws : int, optional
        At most this many evenly thinned draws are evaluated.

    Returns
    -------
    float
        The probability, in [0, 1]; NaN without draws.
    """
    lam, Lam = np.broadcast_arrays(np.asarray(lam, dtype=float).ravel(), np.asarray(Lam, dtype=float).ravel())
    if lam.size == 0:
        return float("nan")
    if lam.size > max_draws:
        idx = np.linspace(0, lam.size - 1, max_draws).round().astype(int)
        lam, Lam = lam[idx], Lam[idx]
    return float(np.mean(np.asarray(flattest_point(lam, Lam).has_jump)))


def jump_verdict(kv: Criteria | None, zener: Criteria | None, chosen: str, p_jump: float) -> str:
    """The selection statement with every "jump" word conditioned on p_jump.

    Parameters
    ----------
    kv, zener : Criteria or None
        Information criteria of the two rungs (None: not fitted).
    chosen : {"zener", "kelvin-voigt"}
        The model whose posterior was sampled.
    p_jump : float
        :func:`jump_probability` of that posterior (0 for Kelvin-Voigt).

    Returns
    -------
    str
        The statement for the record.
    """
    p_txt = (
        f"P(jump) = {p_jump:.2f} (fraction of posterior draws whose plateau is flat enough "
        f"to be a jump: flattest log-slope d ln G/d ln V ≤ {JUMP_MAX_SLOPE:g})"
    )
    if chosen == "kelvin-voigt":
        jump = "the Kelvin-Voigt model has no velocity jump"
    elif p_jump >= JUMP_CONFIDENT:
        jump = f"the fitted Zener curve has a velocity jump: {p_txt}"
    elif p_jump <= 1.0 - JUMP_CONFIDENT:
        jump = (
            f"the fitted Zener curve has no velocity jump, only a smooth bend: {p_txt}; "
            "G_c = λ·G0 is then a parameter of the curve, not a transition"
        )
    else:
        jump = f"the data do not settle whether there is a velocity jump: {p_txt}"
    if kv is None or zener is None:
        only = zener or kv
        assert only is not None
        return f"only the {only.model} model was fitted; {jump}"
    d = kv.bic - zener.bic
    word = "very strong" if d > 10 else "strong" if d > 6 else "positive" if d > 2 else ""
    if word:
        head = f"the data prefer the Zener form over Kelvin-Voigt: BIC lower by {d:.1f}, {word} evidence (Kass-Raftery)"
    elif d < -2:
        head = f"the data prefer the Kelvin-Voigt model: BIC lower by {-d:.1f} than Zener"
    else:
        head = (
            f"the data do not distinguish the models (BIC difference {d:+.1f}); the simpler Kelvin-Voigt model suffices"
        )
    return f"{head}; {jump}"


@dataclass(frozen=True)
class Identifiability:
    """How well the posterior pins one parameter (or G_c or a jump velocity), in words.

    Attributes
    ----------
    name : str
        The parameter, G_c or jump velocity concerned.
    status : str
        "constrained", "weakly constrained", "bounded below only", "bounded above only", "not constrained", or (for G_c
        and the jump velocities) "extrapolated".
    width_ratio : float | None
        95 % posterior width / prior width, in the fitted coordinate (None for the "extrapolated" statements about G_c
        and the jump, which have no prior width).
    message : str
        The verdict in words.
    """

    name: str
    status: str
    width_ratio: float | None
    message: str


_HINTS = {
    ("lam", "bounded below only"): "no data above the jump (fast branch) or near the threshold G0 to fix "
    "G_c = lam G0 from both sides",
    ("Lam", "bounded below only"): "the fast branch is not seen to end: no data near G_inf",
    ("Lam", "bounded above only"): "no data on the fast branch to place the jump's end",
    ("V0", "bounded above only"): "no slow-branch data near the threshold G0",
    ("G0", "bounded above only"): "no data near the threshold: G0 is only below the lowest G",
}


_LAM_HINT_THRESHOLD = (
    "no data near the threshold G0 = G_c/lam (within ~3x of it), where the curve leaves its scaling "
    "limit: at fixed G_c and jump velocities the curve depends on lam only through terms ~1/lam"
)


def hint(name: str, status: str, obj: Objective, samples: Array) -> str | None:
    """What measurement is missing for parameter ``name`` judged ``status``, or None.

    Parameters
    ----------
    name, status : str
        The parameter and its identifiability status (see :func:`identifiability`).
    obj : Objective
        The fit's objective (its data pick the lam hint).
    samples : ndarray
        Posterior samples in ``obj``'s coordinates.

    Returns
    -------
    str or None
        For lam bounded below only with a measured fast branch (a point above 2 G_c), the
        missing threshold end; otherwise the fixed hint of ``(name, status)``.
    """
    if (name, status) == ("lam", "bounded below only"):
        phys = obj.physical(samples)
        G_c = phys["G_c"] if "G_c" in phys else phys["lam"] * phys["G0"]
        if float(np.max(obj.data.G)) > 2.0 * float(np.median(G_c)):
            return _LAM_HINT_THRESHOLD
    return _HINTS.get((name, status))


def identifiability(obj: Objective, samples: Array) -> list[Identifiability]:
    """Classify each free coordinate by its 95 % posterior interval against the prior box.

    An interval within ``TOUCH_FRACTION`` of a bound touches it: both ends (or a width over
    90 % of the box) is "not constrained", the upper end only "bounded below only", the lower
    end only "bounded above only". Otherwise it is "constrained" when narrower than
    ``CONSTRAINED_FRACTION`` of the box and at most ``CONSTRAINED_DECADES`` wide, else
    "weakly constrained". Messages add what data would help where that is known.

    Parameters
    ----------
    obj : Objective
        The fit's objective (its free coordinates and their box).
    samples : ndarray
        Posterior samples in ``obj``'s coordinates (log10 units), shape (n_samples, k).

    Returns
    -------
    list of Identifiability
        One entry per free coordinate, in the order of ``obj.free``.
    """
    out = []
    for j, p in enumerate(obj.free):
        lo, hi = obj.lower[j], obj.upper[j]
        width = hi - lo
        q = np.quantile(samples[:, j], [0.025, 0.975])
        ratio = float((q[1] - q[0]) / width)
        at_lo = q[0] - lo < TOUCH_FRACTION * width
        at_hi = hi - q[1] < TOUCH_FRACTION * width
        if at_lo and at_hi or ratio > 0.9:
            status = "not constrained"
        elif at_hi:
            status = "bounded below only"
        elif at_lo:
            status = "bounded above only"
        elif ratio < CONSTRAINED_FRACTION and q[1] - q[0] <= CONSTRAINED_DECADES:
            status = "constrained"
        else:
            status = "weakly constrained"
        why = hint(p.name, status, obj, samples)
        msg = f"{p.name} is {status} (95 % interval = {ratio:.0%} of the prior width, {q[1] - q[0]:.1f} decades)"
        if why:
            msg += f": {why}"
        out.append(Identifiability(p.name, status, ratio, msg))
    return out


def jump_in_data(obj: Objective, G_c: Array, V_start: Array, V_end: Array) -> list[Identifiability]:
    """Whether the jump lies inside the measured range or extrapolates the model's form.

    A posterior can be tight and still rest on no data: with no slow-branch points, the
    lowest plateau in the data (really w_c) can be read as the threshold w0, putting G_c
    lam times above every measured G -- an equally good fit. So G_c and the jump
    velocities are compared with the data's range; an interval wholly outside it is
    reported as ``"extrapolated"``, with what to measure to tell the readings apart. The jump
    is reported outside the measured velocities when it is so in 97.5 % of the draws, with
    the bound on its near end; when the draws mix readings that put it on different sides
    (a one-branch window), each side's weight and bound is quoted, never a mixture's median.

    Parameters
    ----------
    obj : Objective
        The fit's objective (its data and model).
    G_c : numpy.ndarray
        Posterior draws of G_c, J/m^2.
    V_start : numpy.ndarray
        Posterior draws of the velocity where the jump starts, m/s.
    V_end : numpy.ndarray
        Posterior draws of the velocity where it ends, m/s.

    Returns
    -------
    list of Identifiability
        One ``"extrapolated"`` item per quantity whose 95 % interval lies wholly outside the
        data's range; empty for Kelvin-Voigt or without draws.
    """
    if obj.model != "zener" or G_c.size == 0:
        return []
    G_lo, G_hi = float(np.min(obj.data.G)), float(np.max(obj.data.G))
    V_lo, V_hi = float(np.min(obj.data.V)), float(np.max(obj.data.V))
    q = np.quantile(G_c, [0.025, 0.975])
    out = []
    if q[0] > G_hi:
        out.append(
            Identifiability(
                "G_c",
                "extrapolated",
                None,
                f"G_c (95 %: {q[0]:.3g} .. {q[1]:.3g} J/m^2) lies above every measured G (max {G_hi:.3g} J/m^2): "
                "the jump is not in the data and this G_c rests on the model's form alone. If the data lack the "
                "slow branch, their lowest plateau may be the jump itself (G_c ~ lowest G); measure slower cracks "
                f"at G below {G_lo:.3g} J/m^2 to tell",
            )
        )
    elif q[1] < G_lo:
        out.append(
            Identifiability(
                "G_c",
                "extrapolated",
                None,
                f"G_c (95 %: {q[0]:.3g} .. {q[1]:.3g} J/m^2) lies below every measured G (min {G_lo:.3g} J/m^2): "
                "the jump is not in the data; measure at lower G",
            )
        )
    # the jump outside the data in (nearly) every draw: what every reading of the posterior
    # agrees on (a one-branch window read both as the slow branch, jump above the data, and
    # as the top of the fast branch, jump below them, mixes two readings: medians of the
    # mixture would quote the jump velocities of neither)
    below = V_end < V_lo
    above = V_start > V_hi
    p_below, p_above = float(np.mean(below)), float(np.mean(above))
    if not out and p_below + p_above >= 0.975:
        if p_below >= 0.975:
            where = f"below them: V_jump_end < {float(np.quantile(V_end, 0.975)):.3g} m/s (97.5 % quantile)"
        elif p_above >= 0.975:
            where = f"above them: V_jump_start > {float(np.quantile(V_start, 0.025)):.3g} m/s (2.5 % quantile)"
        else:
            where = (
                f"the readings disagree on the side: below them with posterior weight {p_below:.2f} "
                f"(V_jump_end < {float(np.quantile(V_end[below], 0.975)):.3g} m/s), above them with weight "
                f"{p_above:.2f} (V_jump_start > {float(np.quantile(V_start[above], 0.025)):.3g} m/s)"
            )
        out.append(
            Identifiability(
                "V_jump",
                "extrapolated",
                None,
                f"the jump lies outside the measured velocities ({V_lo:.3g} .. {V_hi:.3g} m/s), {where}: "
                "the jump is not in the data",
            )
        )
    return out
