r"""The one-branch scenes in the fit: when a window sees one branch only, and what it reports.

**When.** The slow reading (:mod:`gvfit.fitting.branches`) is the scaling limit restricted
to the slow side of the jump, the fast reading the exact relation at finite lam restricted to
the fast side (lam marginalised on its grid: the limit misplaces the top of a fast branch at
lab values of lam), each with the unseen end's distance t = log10(V2/V1) free; the top
reading is the limit's V2/V1 -> inf end. They are candidates when the readings
that carry the evidence fit as well as the full model's and the scaling limit's
least-squares optima: the likelihood ratio 2 (ln L_both - ln L_one) is below
:data:`ONE_BRANCH_DELTA` (6.63, the 1 % point of chi-square with 1 degree of freedom: the
full model has one more direction, lam; the readings are judged here in the limit, lam ->
inf, the fast one too). Below it the extra direction is not demanded by the data; a window
with both branches fails the screen by hundreds, and so does a slow branch reaching down
to its threshold, where the curve shows lam (at finite lam the fast reading would fit that
window as well as the full model: it is judged in the limit, and marginalises lam only for
what it reports). The window must also show the
branch (its lowest point below G*/2 on the slow curve, or its highest above 2 G* on the
fast one): points on the plateau alone straddle the jump and fit any reading.

**What.** The readings are weighed by their evidences (exact grids; every reading is its
own mode, computed on its own grid, so no sampler has to move between them). A window
flattening onto a plateau from below (slow reading, or the top of the fast branch)
determines the plateau G* and its velocity; a window rising from a floor (fast reading)
determines the floor and its velocity. When the leading reading carries
:data:`DECIDED_WEIGHT` of the evidence it is reported:

* slow reading: G_c = G* (median and intervals extrapolate the approach to G_c) with the
  bound G_c >= its one-sided 95 % lower limit (the jump is not reached: without scatter the
  highest measured G would be the bound), V_jump_start = V1; V_jump_end is null with the
  bound V2 > ... (the 2.5 % quantile of its posterior);
* fast reading: G_c = the floor, V_jump_end = V2; V_jump_start null with the bound V1 < ...
  (the 97.5 % quantile). The same curve is the threshold end of the slow branch in the
  scaling limit (then the floor is G0 and G_c lies above every point); at finite lam the
  data weigh the two. When least squares of the full model finds an optimum in that
  threshold reading, the screen does not decide (:func:`threshold_rival`): the fit weighs
  both readings as basins of the full model, one prior for both, by bridge sampling
  (:mod:`gvfit.fitting.basins`; G_c noted "not decided" by :func:`undecided_note` unless
  one reading carries DECIDED_WEIGHT). Otherwise the rival is named with weight null (not
  weighed: the full model found no optimum there);
* G0, V0, lam, Lam are null with a note (a one-branch window does not determine them).

Otherwise (e.g. slow branch against the top of the fast branch, both near 0.5) G_c is
not determined as one interval: ``derived.G_c`` is null with a note giving each reading's
G_c (an interval, "G_c >= ..." on the slow reading, "G_c < lowest G" on the top reading)
and its weight; the record's draws mix the readings in proportion to their weights, and
``diagnostics.mode_weights`` lists them.

**Final.** A one-branch fit is final when the grid of every reading it samples holds that
reading's posterior (no mass at a grid edge that is not a prior bound, enough cells across
the 68 % interval): it has then converged on what the data determine, decided or not, and
the rest is reported as bounds. Every reading, its weight and what it determines
(``determines``: intervals, one-sided bounds, names not determined) are in
``selection.scene.readings``, and in the statement printed by ``gvfit fit``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit.fitting.branches import (
    READINGS,
    BranchReadings,
    branch_posterior,
    ln_like_bound,
    log_shape,
    read_branches,
)
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array

ONE_BRANCH_DELTA = 6.63
SCREEN_MARGIN = 4.0
"""Slack (in 2 ln L) of the cheap pre-screen (:func:`_screened_out`) over ONE_BRANCH_DELTA:
the grids are skipped only when the readings' best ln likelihoods miss the screen by 2 nats
more."""
SHOWN_BRANCH = 0.5
"""A one-branch window reaches below G*/2 (slow) or above 2 G* (fast) on its curve: it shows
the branch's bend, not only the plateau. A window spanning less than a factor 2 below (above)
its fitted plateau is as well read as the plateau itself with the jump inside it (points
straddling G_c), a reading the one-branch curves do not include."""
SLOW_LOG_R = (0.5, 8.0)
"""Prior range of log10(V2/V1) for the slow reading (Lam/lam = (V2/V1)^2 >= 10)."""
DECIDED_WEIGHT = 0.95
"""The leading reading decides the window when it carries this share of the evidence: its
95 % interval is then at least a 90 % interval of the whole posterior."""
MODE_FLOOR = 1e-3
"""Readings below this evidence weight are named in the record but not sampled."""


@dataclass(frozen=True)
class BranchScene:
    """A one-branch scene adopted for the fit.

    Attributes
    ----------
    readings : BranchReadings
        The readings of the window (slow, top, fast) with their posteriors and evidence weights.
    delta : float
        2 (ln L_both - ln L_one) at the least-squares optima (below ONE_BRANCH_DELTA).
    reading : str
        The leading side: "slow" (a window flattening onto a plateau from below, read as the slow branch or as the top
        of the fast branch) or "fast" (a window rising from a floor).
    unseen_bound : float
        log10 of the bound on the unseen jump velocity (V2 lower bound for "slow", V1 upper bound for "fast"), m/s.
    samples : Array
        Draws in the full model's data coordinates (log10 G_c, V1, V2, t, sigma): every sampled reading (:attr:`modes`)
        in proportion to its weight, lam from the prior's conditional.
    resolved : bool
        True when the grid of every sampled reading holds its posterior.
    decided : bool
        True when the leading reading carries DECIDED_WEIGHT of the evidence; otherwise G_c is reported per reading (a
        bound or an interval each) and not as one interval.
    modes : tuple[str, ...]
        The readings sampled into :attr:`samples`.
    """

    readings: BranchReadings
    delta: float
    reading: str
    unseen_bound: float
    samples: Array
    resolved: bool
    decided: bool
    modes: tuple[str, ...] = ()

    @property
    def scene(self) -> str:
        """The record's scene name."""
        return "slow-branch" if self.reading == "slow" else "fast-branch"

    def lower_limit_G_c(self) -> float:
        """The one-sided 95 % lower limit of G_c on the slow reading (its 5 % quantile), J/m^2."""
        return float(10.0 ** np.quantile(self.readings.posteriors["slow"].samples[:, 0], 0.05))

    def determines(self, reading: str, G: Array, V: Array) -> dict[str, object]:
        """What a reading determines: intervals, one-sided bounds, and what it leaves open.

        Parameters
        ----------
        reading : {"slow", "top", "fast"}
            The reading.
        G, V : ndarray
            The measured energies (J/m^2) and velocities (m/s) (the bounds of the readings
            that put the jump outside the window).

        Returns
        -------
        dict
            ``intervals`` (quantity -> {median, ci68, ci95, unit}), ``bounds`` (quantity ->
            {"lower" or "upper": value, unit}) and ``not_determined`` (names).
        """
        p = self.readings.posteriors[reading].samples
        g, v, t = p[:, 0], p[:, 1], p[:, 3]

        def iv(x: Array, unit: str) -> dict[str, object]:
            q = 10.0 ** np.quantile(x, [0.5, 0.16, 0.84, 0.025, 0.975])
            return {
                "median": float(q[0]),
                "ci68": [float(q[1]), float(q[2])],
                "ci95": [float(q[3]), float(q[4])],
                "unit": unit,
            }

        g_lo, g_hi, v_lo = float(np.min(G)), float(np.max(G)), float(np.min(V))
        if reading == "slow":
            return {
                "intervals": {"G_c": iv(g, "J/m^2"), "V_jump_start": iv(v, "m/s")},
                "bounds": {
                    "G_c": {"lower": float(10.0 ** np.quantile(g, 0.05)), "unit": "J/m^2"},
                    "V_jump_end": {"lower": float(10.0 ** np.quantile(v + t, 0.025)), "unit": "m/s"},
                },
                "not_determined": ["G0", "V0", "lam", "Lam", "G_inf"],
            }
        if reading == "top":
            return {
                "intervals": {"G_inf": iv(g, "J/m^2")},
                "bounds": {"G_c": {"upper": g_lo, "unit": "J/m^2"}, "V_jump_end": {"upper": v_lo, "unit": "m/s"}},
                "not_determined": ["G0", "V0", "lam", "Lam", "V_jump_start"],
            }
        out: dict[str, object] = {
            "intervals": {"G_c": iv(g, "J/m^2"), "V_jump_end": iv(v, "m/s")},
            "bounds": {"V_jump_start": {"upper": float(10.0 ** np.quantile(v - t, 0.975)), "unit": "m/s"}},
            "not_determined": ["G0", "V0", "lam", "Lam"],
            "threshold_rival": {"G_c": {"lower": g_hi, "unit": "J/m^2"}},
        }
        tau = p[:, 4] if p.shape[1] > 4 else np.full(p.shape[0], np.nan)
        if np.all(np.isfinite(tau)):  # lam on the reading's grid: an interval, or the bound it is
            lg_lam = np.log10(1.0 + 10.0**tau)
            if "lam" in self.readings.posteriors[reading].at_edge:  # runs out to lam -> inf
                out["bounds"]["lam"] = {"lower": float(10.0 ** np.quantile(lg_lam, 0.05)), "unit": "1"}  # type: ignore[index]
            else:
                out["intervals"]["lam"] = iv(lg_lam, "1")  # type: ignore[index]
            out["not_determined"] = ["G0", "V0", "Lam"]
        return out

    def readings_json(self, G: Array, V: Array) -> list[dict[str, object]]:
        """Every reading with its weight and what it determines, for ``selection.scene.readings``.

        Parameters
        ----------
        G, V : ndarray
            The measured energies (J/m^2) and velocities (m/s).

        Returns
        -------
        list of dict
            One entry per reading (and the unweighed threshold rival of the fast reading).
        """
        out: list[dict[str, object]] = []
        for r, p in self.readings.posteriors.items():
            gs = 10.0 ** np.quantile(p.samples[:, 0], [0.5, 0.025, 0.975])
            out.append(
                {
                    "reading": r,
                    "weight": self.readings.weights[r],
                    "ln_evidence": p.ln_evidence,
                    "G_star": {"median": float(gs[0]), "ci95": [float(gs[1]), float(gs[2])], "unit": "J/m^2"},
                    "meaning": _MEANING[r],
                    "sampled": r in self.modes,
                    "resolved": bool(p.resolved),
                    "determines": self.determines(r, G, V),
                }
            )
        if self.reading == "fast":
            out.append(
                {
                    "reading": "threshold",
                    "weight": None,
                    "ln_evidence": None,
                    "G_star": None,
                    "meaning": "the threshold end of the slow branch: in the scaling limit the same "
                    "curve as the fast reading with G* = G0, so G_c lies above every measured point; "
                    "not weighed (least squares of the full model found no optimum in it; a point "
                    "below the floor, or lam from DMA, decides)",
                    "sampled": False,
                    "determines": {
                        "intervals": {},
                        "bounds": {"G_c": {"lower": float(np.max(G)), "unit": "J/m^2"}},
                        "not_determined": ["V_jump_start", "V_jump_end", "lam", "Lam"],
                    },
                }
            )
        return out

    def mode_weights(self, G: Array, V: Array) -> list[dict[str, object]]:
        """The sampled readings as the record's ``diagnostics.mode_weights`` entries.

        Parameters
        ----------
        G, V : ndarray
            The measured energies (J/m^2) and velocities (m/s).

        Returns
        -------
        list of dict
            Per sampled reading: its name, G_c median (None where the reading bounds G_c only)
            and bound, its weight among the sampled readings, and the unit. Empty when one
            reading decides the window.
        """
        if len(self.modes) < 2:
            return []
        tot = sum(self.readings.weights[r] for r in self.modes)
        out: list[dict[str, object]] = []
        for r in self.modes:
            det = self.determines(r, G, V)
            ivs: dict[str, dict[str, object]] = det["intervals"]  # type: ignore[assignment]
            bnd: dict[str, dict[str, object]] = det["bounds"]  # type: ignore[assignment]
            gc = ivs.get("G_c", {}).get("median")
            out.append(
                {
                    "reading": r,
                    "G_c": gc,
                    "G_c_bound": {k: v for k, v in bnd.get("G_c", {}).items() if k != "unit"} or None,
                    "weight": self.readings.weights[r] / tot,
                    "unit": "J/m^2",
                }
            )
        return out


def threshold_rival(b: BranchScene, optima_G_c: list[float], g_max: float) -> str | None:
    """Why a fast-branch scene must be weighed against the threshold reading in the full model.

    The fast reading and the threshold end of the slow branch are one curve only in the
    scaling limit; at finite lam the data weigh them (a window at the threshold end of the
    slow branch, e.g. 40 C of the synthetic temperature series, fits the full model better by
    2 Delta ln L ~ 5-6, below the screen's cut, which is a likelihood ratio and not evidence).
    When least squares of the full model finds an optimum of the threshold reading (G_c above
    every point), both readings are basins of the *full* model under its one prior, so their
    weights by bridge sampling (:mod:`gvfit.fitting.basins`) are valid where the grids'
    evidences are not (the threshold reading has no grid, and the screen compares optima).

    Parameters
    ----------
    b : BranchScene
        The one-branch scene the screen adopted.
    optima_G_c : list of float
        G_c of the full model's least-squares optima (the best and every rival), J/m^2.
    g_max : float
        The largest measured G, J/m^2.

    Returns
    -------
    str or None
        The statement for the record's scene reason when the fast reading has a threshold
        rival in the full model (the fit then weighs both there); None otherwise.
    """
    above = [g for g in optima_G_c if g > g_max]
    if b.reading != "fast" or not above:
        return None
    floor = float(10.0 ** np.median(b.readings.posteriors["fast"].samples[:, 0]))
    return (
        f"the one-branch screen reads this window as the fast branch rising from its floor (G_c ~ {floor:.3g} "
        f"J/m^2; 2 Delta ln L = {b.delta:.2f} < {ONE_BRANCH_DELTA:g}), but the full model has an optimum in the "
        f"threshold reading (the slow branch from its threshold G0, G_c ~ {min(above):.3g} J/m^2 above every "
        "point); at finite lam the data weigh the two, so both are weighed by evidence in the full model under "
        "its one prior (one sampler per reading, bridge sampling; diagnostics.mode_weights), not decided by the "
        "screen."
    )


def undecided_note(modes: list[dict[str, object]]) -> str | None:
    """The note on G_c when no reading of an evidence-weighted fit carries DECIDED_WEIGHT.

    Parameters
    ----------
    modes : list of dict
        ``diagnostics.mode_weights`` of a rival-basin fit (:func:`gvfit.fitting.basins.combine`:
        entries with ``weight``, ``weight_se``, ``threshold_reading`` and ``summaries``).

    Returns
    -------
    str or None
        Each reading's G_c (median and 95 % interval, or "above every point" for the
        threshold reading) with its weight and standard error; None when one reading
        decides (or the weights are not evidence: entries without ``weight_se``).
    """
    if len(modes) < 2 or any("weight_se" not in m for m in modes):
        return None
    if max(float(m["weight"]) for m in modes) >= DECIDED_WEIGHT:  # type: ignore[arg-type]
        return None
    per = []
    for m in modes:
        g: dict[str, object] = m.get("summaries", {}).get("G_c", {})  # type: ignore[attr-defined]
        ci = g.get("ci95") or [float("nan"), float("nan")]
        kind = "threshold reading (G_c above every point)" if m.get("threshold_reading") else "reading"
        per.append(
            f"{kind} G_c = {float(g.get('median', float('nan'))):.4g} J/m^2 (95 %: {ci[0]:.4g} .. {ci[1]:.4g}),"  # type: ignore[index, arg-type]
            f" weight {float(m['weight']):.2f} +- {float(m['weight_se']):.1g}"  # type: ignore[arg-type]
        )
    return (
        f"not decided: no reading carries {DECIDED_WEIGHT:.0%} of the evidence (bridge sampling in the full "
        "model): " + "; ".join(per) + ". The median and intervals pool the readings by weight; measure below "
        "the lowest G (or give lam from DMA) to decide"
    )


_MEANING = {
    "slow": "slow branch below the jump: G* = G_c (G_c >= highest measured G)",
    "top": "top of the fast branch: G* = G_inf, G_c below every measured point",
    "fast": "fast branch above the jump: G* = G_c (the floor)",
}


def _boxes(obj: Objective) -> tuple[dict[str, tuple[tuple[float, float], ...]], tuple[float, float]]:
    lo, hi = obj.lower, obj.upper
    j = obj.names.index("sigma")
    bs, bg, b1, b2 = (lo[j], hi[j]), (lo[0], hi[0]), (lo[1], hi[1]), (lo[2], hi[2])
    lam_lg = np.log10(np.array([obj.param("lam").lower, obj.param("lam").upper]))
    Lam_lg = np.log10(np.array([obj.param("Lam").lower, obj.param("Lam").upper]))
    top_g = (bg[0], bg[1] + float(Lam_lg[1] - lam_lg[0]))
    top_v = (2 * b2[0] - b1[1], 2 * b2[1] - b1[0])
    return {"slow": (bg, b1, bs), "fast": (bg, b2, bs), "top": (top_g, top_v, bs)}, tuple(obj.param("lam").coord_bounds)  # type: ignore[return-value]


def _full_draws(obj: Objective, reading: str, draws: Array, rng: np.random.Generator) -> Array:
    """A reading's grid draws in the full model's data coordinates (log10 G_c, V1, V2, t, sigma).

    "slow" and "fast" carry t = log10(V2/V1), so both jump velocities follow; "top" (G* =
    G_inf = G_c r^2, V* = V2^2/V1, r = V2/V1) leaves r to the prior's conditional: log10 r
    uniform on SLOW_LOG_R above the value that puts G_c below the lowest measured G. lam is
    the fast reading's own draw (its grid has lam), else drawn from the prior's conditional at
    each (G_c, V1, V2); draws outside the bounds (e.g. a grid lam that puts G0 or V0 outside
    theirs) are redrawn from that conditional, and those that never fit are dropped.
    """
    d = obj.data
    k = draws.shape[0]
    x = np.zeros((k, obj.nfree))
    g, v, sig, t = draws[:, 0], draws[:, 1], draws[:, 2], draws[:, 3]
    x[:, obj.names.index("sigma")] = sig
    jl = obj.names.index("lam")
    todo = np.ones(k, dtype=bool)
    first = True
    for _ in range(20):
        n = int(todo.sum())
        if reading == "slow":
            x[todo, 0], x[todo, 1], x[todo, 2] = g[todo], v[todo], v[todo] + t[todo]
        elif reading == "fast":
            x[todo, 0], x[todo, 1], x[todo, 2] = g[todo], v[todo] - t[todo], v[todo]
        else:
            r_lo = np.maximum(SLOW_LOG_R[0], 0.5 * (g[todo] - np.log10(float(np.min(d.G)))))
            lr = r_lo + (SLOW_LOG_R[1] - r_lo) * rng.random(n)
            x[todo, 0], x[todo, 1], x[todo, 2] = g[todo] - 2.0 * lr, v[todo] - 2.0 * lr, v[todo] - lr
        t_lo, t_hi = obj.coords.lam_interval(x[todo])
        x[todo, jl] = t_lo + (t_hi - t_lo) * rng.random(n)  # lam: the prior's conditional
        if first and draws.shape[1] > 4:  # the fast reading's lam from its grid
            x[todo, jl] = np.where(np.isfinite(draws[todo, 4]), draws[todo, 4], x[todo, jl])
        first = False
        todo[todo] = np.logical_not(obj.in_bounds(x[todo]))
        if not todo.any():
            break
    return x[~todo]


def _screened_out(
    V: Array,
    G: Array,
    boxes: dict[str, tuple[tuple[float, float], ...]],
    lnl_both: float,
    box_tau: tuple[float, float] | None = None,
) -> bool:
    """True when no reading comes near the screen, judged without the grids.

    Every reading's best ln likelihood (:func:`gvfit.fitting.branches.ln_like_bound`, sigma
    profiled in closed form) is more than (ONE_BRANCH_DELTA + SCREEN_MARGIN)/2 below the
    both-branch optimum: the grid posteriors would be computed only to be rejected. This is
    most windows that see both branches; the grids cost ~20 % of a 30-point fit and grow
    with the number of points.
    """
    bound = max(
        ln_like_bound(r, V, G, boxes[r][1], SLOW_LOG_R if r != "top" else None, box_tau if r == "fast" else None)
        for r in READINGS
    )
    return 2.0 * (lnl_both - bound) > ONE_BRANCH_DELTA + SCREEN_MARGIN


def one_branch_scene(obj: Objective, lnl_both: float, rng: np.random.Generator) -> BranchScene | None:
    """The one-branch scene for this window, or None when the window sees both branches.

    ``obj``: the Zener objective in the data coordinates (lognormal noise); ``lnl_both``:
    the best normalised ln likelihood of the full model and the scaling limit.

    The slow and fast readings are the scaling limit restricted to one side of the jump,
    with the unseen end's distance t = log10(V2/V1) on the grid (its bend near the jump, and
    the fast branch's approach to G_inf, are seen by windows reaching close to either end
    and bias G_c and the seen velocity when ignored).

    Parameters
    ----------
    obj : Objective
        The Zener objective in the data coordinates (lognormal noise).
    lnl_both : float
        Best normalised ln likelihood of the full model and the scaling limit.
    rng : numpy.random.Generator
        Source of the random numbers.

    Returns
    -------
    BranchScene or None
        The reading, its draws in the objective's coordinates and whether they are resolved;
        None when a one-branch reading fits worse than both branches or the data show the
        branch's end.
    """
    d = obj.data
    boxes, box_tau = _boxes(obj)
    # the scene is decided in the scaling limit (lam -> inf on every reading): a one-branch
    # window is one whose readings need no lam; the fast reading then marginalises lam on its
    # grid for what it reports (at finite lam it would also fit a window that sees lam, e.g.
    # the slow branch down to its threshold, which the full model must read)
    if not np.any(d.u_lnG) and _screened_out(d.V, d.G, boxes, lnl_both):
        return None
    support = (
        float(np.log10(obj.param("Lam").upper)),
        float(np.log10(obj.param("V0").lower)),
        float(np.log10(obj.param("V0").upper)),
    )
    br = read_branches(
        d.V, d.G, d.u_lnG * np.ones(d.n), boxes, rng, box_t=SLOW_LOG_R, box_tau=box_tau, lam_support=support
    )
    w = br.weights
    reading = "slow" if w["slow"] + w["top"] > w["fast"] else "fast"
    # the screen compares the both-branch optimum with the readings that carry the evidence
    # (a reading of negligible weight can reach a high likelihood on a sliver of its grid)
    lnl = {r: p.ln_like_max for r, p in br.posteriors.items()}
    if w["fast"] >= MODE_FLOOR:  # the fast reading's best in the limit, on its limit grid
        bf = boxes["fast"]
        lnl["fast"] = branch_posterior(
            "fast", d.V, d.G, d.u_lnG * np.ones(d.n), bf[0], bf[1], bf[2], rng.spawn(1)[0], box_t=SLOW_LOG_R, n_draws=8
        ).ln_like_max
    lnl_one = max(lnl[r] for r in br.posteriors if w[r] >= MODE_FLOOR)
    delta = 2.0 * (lnl_both - lnl_one)
    if delta > ONE_BRANCH_DELTA:
        return None
    post = br.posteriors[reading]
    draws = post.samples
    mid = np.median(draws, axis=0)
    # the window must show the branch, not only its plateau: a window on the plateau (around
    # G_c, where the jump is) fits any reading and says nothing about which side it is on
    v_end = np.array([d.V.min() if reading == "slow" else d.V.max()])
    reach = float(np.exp(log_shape(reading, v_end, np.array([mid[1]]))[0, 0]))
    if (reading == "slow" and reach > SHOWN_BRANCH) or (reading == "fast" and reach < 1.0 / SHOWN_BRANCH):
        return None
    # the bound on the unseen end: the 2.5 % quantile of log10 V2 (slow) or the 97.5 % one of
    # log10 V1 (fast), from the reading's posterior of t
    bound = float(
        np.quantile(draws[:, 1] + draws[:, 3], 0.025)
        if reading == "slow"
        else np.quantile(draws[:, 1] - draws[:, 3], 0.975)
    )
    decided = w[reading] >= DECIDED_WEIGHT
    # the modes sampled: the leading reading when it decides, else every reading of weight
    # MODE_FLOOR or more; the record's draws mix them in proportion to their weights
    modes = (reading,) if decided else tuple(r for r in READINGS if w[r] >= MODE_FLOOR)
    k = draws.shape[0]
    tot = sum(w[r] for r in modes)
    parts = []
    for r in modes:
        p = br.posteriors[r].samples
        n = int(round(k * w[r] / tot))
        parts.append(_full_draws(obj, r, p[rng.choice(p.shape[0], n, replace=n > p.shape[0])], rng))
    x = np.concatenate(parts) if parts else np.zeros((0, obj.nfree))
    resolved = all(br.posteriors[r].resolved for r in modes) and x.shape[0] >= k // 2
    return BranchScene(br, delta, reading, bound, x, resolved, decided, modes)
