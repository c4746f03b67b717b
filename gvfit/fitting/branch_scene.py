r"""The one-branch scenes in the fit: when a window sees one branch only, and what it reports.

**When.** The one-branch curves (:mod:`gvfit.fitting.branches`) are the both-branch models
at a boundary of their space (V2 -> inf or V1 -> 0). They are candidates when their best fit
is as good as the full model's and the scaling limit's least-squares optima: the likelihood
ratio 2 (ln L_both - ln L_one) is below :data:`ONE_BRANCH_DELTA` (9.21, the 1 % point of
chi-square with 2 degrees of freedom: the both-branch models have two more directions).
Below it the extra directions are not demanded by the data, and their evidence carries an
Occam factor (the unseen end's prior range against the part the data allow) that only
strengthens the choice; a window with both branches fails the screen by hundreds. The window
must also show the branch (its lowest point below G*/2 on the slow curve, or its highest
above 2 G* on the fast one): points on the plateau alone straddle the jump and fit any
reading.

**What.** The readings are weighed by their evidences (exact grids). A window flattening
onto a plateau from below (slow reading, or the top of the fast branch) determines the
plateau G* and its velocity; a window rising from a floor (fast reading) determines the
floor and its velocity. Reported:

* slow reading (the slow branch of the scaling limit with V2/V1 free: its bend as it nears
  the jump matters for windows reaching close to G_c): G_c = G* (median and intervals
  extrapolate the approach to G_c) with the
  bound G_c >= its one-sided 95 % lower limit (the jump is not reached: without scatter the
  highest measured G would be the bound), V_jump_start = V1;
  V_jump_end is null with the bound V2 > ... (the 2.5 % quantile of its posterior);
* fast reading: G_c = the floor, V_jump_end = V2; V_jump_start null with its bound. The
  same curve is the threshold end of the slow branch (then the floor is G0 and G_c lies
  above every point): that rival reading is named with weight null (the data cannot weigh
  it; only a point below the floor, or lam from DMA, can);
* G0, V0, lam, Lam are null with a note (a one-branch window does not determine them).

**Final.** A one-branch fit is final when the grid holds the posterior of the reading it
reports and that reading leads by evidence: it has converged on what the data determine,
and the rest is reported as bounds. A window flattening onto a plateau that reads as the
top of the fast branch at least as well as the slow branch is not final (the data do not
decide whether G_c is above or below the points); it reports the slow reading with the
rival and its weight. Rival readings and their weights are in
``selection.scene.readings`` and in the statement printed by ``gvfit fit``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import logsumexp

from gvfit.fitting.branches import BranchReadings, branch_posterior, log_shape, read_branches
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array

ONE_BRANCH_DELTA = 9.21
SHOWN_BRANCH = 0.5
"""A one-branch window reaches below G*/2 (slow) or above 2 G* (fast) on its curve: it shows
the branch's bend, not only the plateau. A window spanning less than a factor 2 below (above)
its fitted plateau is as well read as the plateau itself with the jump inside it (points
straddling G_c), a reading the one-branch curves do not include."""
SLOW_LOG_R = (0.5, 8.0)
"""Prior range of log10(V2/V1) for the slow reading (Lam/lam = (V2/V1)^2 >= 10)."""
BOUND_DELTA = 4.0
"""-2 ln L rise (at the reading's best G*, V*, sigma) that places the bound on the unseen end."""
N_BOUND = 400


@dataclass(frozen=True)
class BranchScene:
    """A one-branch scene adopted for the fit."""

    readings: BranchReadings
    delta: float
    """2 (ln L_both - ln L_one) at the least-squares optima (below ONE_BRANCH_DELTA)."""
    reading: str
    """The reported reading: "slow" or "fast"."""
    unseen_bound: float
    """log10 of the bound on the unseen jump velocity (V2 lower bound for "slow", V1 upper
    bound for "fast"), m/s."""
    samples: Array
    """Draws in the full model's data coordinates (log10 G_c, V1, V2, t, sigma): the reading's
    posterior, the unseen end drawn from the prior beyond its bound and lam from the prior's
    conditional."""
    resolved: bool
    decided: bool
    """False when a window flattening onto a plateau is read as the top of the fast branch at
    least as well as the slow branch (the reported reading does not lead)."""

    @property
    def scene(self) -> str:
        """The record's scene name."""
        return "slow-branch" if self.reading == "slow" else "fast-branch"

    def lower_limit_G_c(self) -> float:
        """The one-sided 95 % lower limit of G_c (its 5 % quantile), J/m^2."""
        return float(10.0 ** np.quantile(self.samples[:, 0], 0.05))

    def readings_json(self) -> list[dict[str, object]]:
        """Every reading with its weight, for ``selection.scene.readings``."""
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
                }
            )
        if self.reading == "fast":
            out.append(
                {
                    "reading": "threshold",
                    "weight": None,
                    "ln_evidence": None,
                    "G_star": None,
                    "meaning": "the threshold end of the slow branch: the same curve as the fast "
                    "reading with G* = G0, so G_c lies above every measured point; the "
                    "G-V data cannot weigh it (a point below the floor, or lam from DMA, can)",
                }
            )
        return out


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


def _unseen_bound(obj: Objective, reading: str, best: Array) -> float:
    """Return log10 of the bound on the unseen end of the jump.

    Where the scaling limit at the reading's best point departs from the one-branch curve
    by BOUND_DELTA in -2 ln L.
    """
    from gvfit.model.scaling import g_ratio_limit

    d = obj.data
    g, v, s = best[:3]
    sig2 = d.u_lnG**2 + (10.0**s) ** 2
    base = np.log(10.0) * g + log_shape(reading, d.V, np.array([v]))[0]
    j = 2 if reading == "slow" else 1
    grid = np.linspace(v, obj.upper[j], N_BOUND) if reading == "slow" else np.linspace(obj.lower[j], v, N_BOUND)
    V1 = np.full_like(grid, 10.0**v) if reading == "slow" else 10.0**grid
    V2 = 10.0**grid if reading == "slow" else np.full_like(grid, 10.0**v)
    with np.errstate(all="ignore"):
        m = np.log(10.0) * g + np.log(g_ratio_limit(d.V[None, :], V1[:, None], V2[:, None]))
    chi = np.sum((m - base[None, :]) ** 2 / sig2[None, :], axis=1)
    ok = np.isfinite(chi) & (chi <= BOUND_DELTA)
    if not ok.any():
        return float(grid[-1] if reading == "slow" else grid[0])
    return float(grid[ok].min() if reading == "slow" else grid[ok].max())


def one_branch_scene(obj: Objective, lnl_both: float, rng: np.random.Generator) -> BranchScene | None:
    """The one-branch scene for this window, or None when the window sees both branches.

    ``obj``: the Zener objective in the data coordinates (lognormal noise); ``lnl_both``:
    the best normalised ln likelihood of the full model and the scaling limit.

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
    boxes, _ = _boxes(obj)
    br = read_branches(d.V, d.G, d.u_lnG * np.ones(d.n), boxes, rng)
    delta = 2.0 * (lnl_both - br.ln_like_max)
    if delta > ONE_BRANCH_DELTA:
        return None
    w = br.weights
    reading = "slow" if w["slow"] + w["top"] > w["fast"] else "fast"
    post = br.posteriors[reading]
    if reading == "slow":
        # the slow branch of the scaling limit at finite V2/V1: its bend as it nears the jump
        # is seen by windows that reach close to G_c, and biases G_c when ignored
        b = boxes["slow"]
        post = branch_posterior("slow", d.V, d.G, d.u_lnG * np.ones(d.n), b[0], b[1], b[2], rng, box_t=SLOW_LOG_R)
        lz = np.array([post.ln_evidence, br.posteriors["top"].ln_evidence, br.posteriors["fast"].ln_evidence])
        wz = np.exp(lz - logsumexp(lz))
        br = BranchReadings(
            {"slow": post, "top": br.posteriors["top"], "fast": br.posteriors["fast"]},
            {"slow": float(wz[0]), "top": float(wz[1]), "fast": float(wz[2])},
        )
        w = br.weights
    decided = reading == "fast" or w["slow"] >= w["top"]
    draws = post.samples
    k = draws.shape[0]
    mid = np.median(draws, axis=0)
    # the window must show the branch, not only its plateau: a window on the plateau (around
    # G_c, where the jump is) fits any reading and says nothing about which side it is on
    v_end = np.array([d.V.min() if reading == "slow" else d.V.max()])
    reach = float(np.exp(log_shape(reading, v_end, np.array([mid[1]]))[0, 0]))
    if (reading == "slow" and reach > SHOWN_BRANCH) or (reading == "fast" and reach < 1.0 / SHOWN_BRANCH):
        return None
    bound = _unseen_bound(obj, reading, mid)
    j_seen, j_unseen = (1, 2) if reading == "slow" else (2, 1)
    x = np.zeros((k, obj.nfree))
    x[:, 0] = draws[:, 0]
    x[:, j_seen] = draws[:, 1]
    lo, hi = (bound, obj.upper[2]) if reading == "slow" else (obj.lower[1], bound)
    x[:, obj.names.index("sigma")] = draws[:, 2]
    jl = obj.names.index("lam")
    todo = np.ones(k, dtype=bool)
    v2 = draws[:, 1] + draws[:, 3] if reading == "slow" else None  # log10 V2 = log10 V1 + log10(V2/V1)
    if v2 is not None:
        bound = float(np.quantile(v2, 0.025))
    for _ in range(20):  # the unseen end (its posterior, or its prior beyond the bound), lam allowed
        x[todo, j_unseen] = v2[todo] if v2 is not None else lo + (hi - lo) * rng.random(int(todo.sum()))
        t_lo, t_hi = obj.coords.lam_interval(x[todo])
        x[todo, jl] = t_lo + (t_hi - t_lo) * rng.random(int(todo.sum()))  # lam: the prior's conditional
        todo[todo] = np.logical_not(obj.in_bounds(x[todo]))
        if not todo.any():
            break
    x = x[~todo]
    return BranchScene(br, delta, reading, bound, x, bool(post.resolved) and x.shape[0] >= k // 2, decided)
