"""Starting values from the data, and a global grid stage, so no user guess is needed.

Two sources of starts, both refined by least squares (:mod:`gvfit.fitting.leastsq`):

1. **Read off the curve** (:func:`data_start`): G0 from the lowest G (slow-branch onset),
   V0 where G first reaches 2 G0 (w/w0 = 2 at nu ~ 0.7), G_c = lam G0 from the widest gap
   in ln V (in a fixed-grip test the jump shows up as velocities nobody can hold), and
   Lam from where the fast branch starts, V ~ sqrt(Lam) V0.
2. **Global grid** (:func:`grid_starts`): a grid over ln V0, log(lam - 1), log Lam spanning
   the prior bounds near the data, with ln G0 and sigma profiled out in closed form; all grid
   points go through the model in one vectorised call, on at most :data:`GRID_POINTS` data
   points spread evenly over the measured velocities. The best few well-separated grid
   points become further starts.

The optimum is taken over all starts; the fit reports how many starts reached it.
"""

from __future__ import annotations

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array
from gvfit.model import w_ratio


def _coord(obj: Objective, phys: dict[str, float]) -> Array:
    """Coordinate vector from physical values, kept inside the support (for a start only)."""
    if obj.system == "native":
        out = []
        for p in obj.free:
            lo, hi = p.coord_bounds
            pad: float | Array = 1e-3 * (hi - lo)
            out.append(float(np.clip(p.to_coord(phys[p.name]), lo + pad, hi - pad)))
        return np.array(out)
    theta = obj.coords.from_physical(phys)
    pad = 1e-3 * (obj.upper - obj.lower)
    theta = np.clip(theta, obj.lower + pad, obj.upper - pad)
    return obj._pull_inside(theta)


def _defaults(obj: Objective, phys: dict[str, float]) -> dict[str, float]:
    for p in obj.parameters:
        if p.fixed is not None:
            phys[p.name] = p.fixed
    phys.setdefault("sigma", 0.1)
    phys.setdefault("sigma_V", 0.1)
    return phys


def data_start(obj: Objective) -> Array:
    """Heuristic start read off the G-V curve (see module docstring).

    Parameters
    ----------
    obj : Objective
        The objective whose data are read and in whose coordinates the start is given.

    Returns
    -------
    numpy.ndarray
        A coordinate vector, shape (k,), inside the bounds (fixed parameters honoured).
    """
    d = obj.data
    order = np.argsort(d.V)
    lnV, lnG = d.lnV[order], d.lnG[order]
    G0 = float(np.exp(lnG.min()))
    above = np.nonzero(lnG >= np.log(2.0 * G0))[0]
    V0 = float(np.exp(lnV[above[0]])) if above.size else float(np.exp(lnV[-1]))
    gaps = np.diff(lnV)
    j = int(np.argmax(gaps)) if gaps.size else 0
    if gaps.size and gaps[j] > np.log(5.0):
        G_c = float(np.exp(0.5 * (lnG[j] + lnG[j + 1])))
        V_end = float(np.exp(lnV[j + 1]))
    else:
        G_c = float(np.exp(lnG.max()))
        V_end = float(np.exp(lnV[-1]))
    lam = max(G_c / G0, 1.5)
    Lam = max((V_end / V0) ** 2, 4.0 * lam)
    resid = np.std(lnG - np.log(G0))
    phys = {"G0": G0, "V0": V0, "lam": lam, "Lam": Lam, "sigma": float(max(resid, 1e-2))}
    return _coord(obj, _defaults(obj, phys))


GRID_CHUNK = 2_000_000
"""model values per vectorised grid call (~16 MB per temporary array)."""

# mean-square residual of a grid point, relative to the best one, up to which another
# reading of the jump is refined as a start (the grid is coarse: ~1/3 decade in lam)
READING_COST_FACTOR = 4.0


GRID_POINTS = 256
"""Data points the grid is evaluated on at most (the grid only picks starts)."""


def _grid_points(V: Array, lnG: Array) -> tuple[Array, Array]:
    """At most GRID_POINTS points, evenly spaced in the order of V (all of them when fewer).

    The grid's profiled cost is a mean square over points, so a thinned set that spans the
    same velocities ranks the grid points as the whole set does, at a fixed cost per grid
    point: the grid stage no longer grows with the number of points.
    """
    if V.size <= GRID_POINTS:
        return V, lnG
    order = np.argsort(V, kind="stable")
    keep = order[np.round(np.linspace(0, V.size - 1, GRID_POINTS)).astype(int)]
    return V[keep], lnG[keep]


def grid_starts(obj: Objective, n_best: int = 4, separation: float = 1.0, n_readings: int = 4) -> list[Array]:
    """Best well-separated points of a profiled grid over (V0, lam, Lam).

    ``separation`` (decades, max-norm over the grid coordinates) keeps the starts in
    different basins. Fixed parameters are not gridded. In addition, the best grid point
    of each of up to ``n_readings`` further decades of G_c = lam G0 becomes a start: data
    covering only part of the curve can be read with the jump at different plateaus (the
    w_c plateau taken for the threshold w0, or the approach to w_inf taken for w_c), and
    each reading needs a start in its own basin or the optimiser never sees it. Only
    readings whose grid cost is within READING_COST_FACTOR of the best grid point's are
    tried (a reading that fits much worse on the grid will not become a rival).

    Parameters
    ----------
    obj : Objective
        The objective (its data, free parameters and bounds).
    n_best : int, optional
        Most well-separated best grid points returned (besides the readings).
    separation : float, optional
        Least distance between two starts, decades (max-norm over the grid coordinates).
    n_readings : int, optional
        Most extra starts, one per further decade of G_c.

    Returns
    -------
    list of numpy.ndarray
        Coordinate vectors, each shape (k,), best first.
    """
    d = obj.data
    lvmin, lvmax = np.log10(d.V.min()), np.log10(d.V.max())
    span_G = np.log10(d.G.max() / d.G.min())
    V_g, lnG_g = _grid_points(d.V, d.lnG)
    axes: dict[str, Array] = {}
    for p in obj.free:
        lo, hi = p.coord_bounds
        if p.name == "V0":
            axes["V0"] = np.linspace(max(lo, lvmin - 3.0), min(hi, lvmax + 0.5), 19)
        elif p.name == "lam":
            axes["lam"] = np.linspace(max(lo, -1.0), min(hi, span_G + 1.0), 13)
        elif p.name == "Lam":
            axes["Lam"] = np.linspace(max(lo, 0.0), min(hi, 2 * (lvmax - lvmin) + 6.0), 15)
    fixed = {p.name: p.fixed for p in obj.parameters if p.fixed is not None}
    grids = np.meshgrid(*axes.values(), indexing="ij")
    cols = {name: g.ravel() for name, g in zip(axes, grids, strict=True)}
    m = next(iter(cols.values())).size if cols else 1
    V0 = 10.0 ** cols["V0"] if "V0" in cols else np.full(m, fixed["V0"])
    if obj.model == "kelvin-voigt":
        lam = np.full(m, np.inf)
    else:
        lam = 1.0 + 10.0 ** cols["lam"] if "lam" in cols else np.full(m, fixed["lam"])
    Lam = 10.0 ** cols["Lam"] if "Lam" in cols else np.full(m, fixed["Lam"])
    # grid points x data points in chunks of at most GRID_CHUNK model values: one vectorised
    # call per chunk, and memory bounded for large datasets (1e5 points x 3700 grid points
    # at once would need tens of GB)
    lnG0 = np.empty(m)
    cost = np.empty(m)
    step = max(1, GRID_CHUNK // V_g.size)
    for a in range(0, m, step):
        sl = slice(a, min(m, a + step))
        lnw = np.log(w_ratio(V_g[None, :] / V0[sl, None], lam[sl, None], Lam[sl, None]))
        if "G0" in fixed:
            lnG0[sl] = np.log(fixed["G0"])
        else:
            lnG0[sl] = np.mean(lnG_g[None, :] - lnw, axis=1)
        cost[sl] = np.mean((lnG_g[None, :] - lnw - lnG0[sl, None]) ** 2, axis=1)
    keys = np.stack([cols[k] for k in cols], axis=1) if cols else np.zeros((m, 0))
    picked: list[int] = []
    for i in np.argsort(cost):
        if not np.isfinite(cost[i]):
            break
        if all(np.max(np.abs(keys[i] - keys[j])) >= separation for j in picked):
            picked.append(int(i))
        if len(picked) == n_best:
            break
    if obj.model == "zener" and "lam" in cols:
        decade = np.floor(np.log10(lam) + lnG0 / np.log(10.0))
        taken = {float(decade[i]) for i in picked}
        n_target = len(picked) + n_readings
        best_cost = float(np.nanmin(cost))
        for i in np.argsort(cost):
            if len(picked) >= n_target or not np.isfinite(cost[i]) or cost[i] > READING_COST_FACTOR * best_cost:
                break
            if float(decade[i]) not in taken:
                taken.add(float(decade[i]))
                picked.append(int(i))
    starts = []
    for i in picked:
        phys = {
            "G0": float(np.exp(lnG0[i])),
            "V0": float(V0[i]),
            "Lam": float(Lam[i]),
            "sigma": float(max(np.sqrt(cost[i]), 2e-4)),
        }
        if obj.model == "zener":
            phys["lam"] = float(lam[i])
        starts.append(_coord(obj, _defaults(obj, phys)))
    return starts


def _capped_chol(obj: Objective, cov: Array | None, k: int, widths: Array) -> Array:
    """Cholesky factor of cov (1.5x inflated), each sd capped at a quarter of the box width."""
    if cov is None or not np.all(np.isfinite(cov)):
        cov = np.diag(np.full(k, 0.1**2))
    sd = np.sqrt(np.clip(np.diag(cov), 1e-12, None))
    cap = np.minimum(sd, 0.25 * widths)
    corr = cov / np.outer(sd, sd)
    c = 1.5**2 * corr * np.outer(cap, cap)
    try:
        return np.linalg.cholesky(0.5 * (c + c.T) + 1e-12 * np.eye(k))
    except np.linalg.LinAlgError:
        return np.diag(1.5 * cap)


def posterior_draws(
    obj: Objective,
    anchors: list[tuple[Array, Array | None, bool]],
    n: int,
    rng: np.random.Generator,
    n_candidates: int = 4000,
) -> Array:
    """Draw ``n`` points of an approximate posterior by importance resampling (sampler starts).

    The proposal is an equal mixture over ``anchors``, each (mean, covariance, partial): a
    normal (covariance inflated 1.5x, each sd capped at a quarter of its coordinate's box)
    over all coordinates, or -- ``partial`` -- over every coordinate but lam, with
    t = log10(lam - 1) uniform over the interval the prior allows at that (G_c, V1, V2)
    (the direction a lab window leaves to the prior, spread over its whole range). Candidates
    are weighted by posterior / proposal (one batched model call) and resampled
    systematically; repeated draws get a 1e-4-decade jitter so no two walkers coincide.

    Parameters
    ----------
    obj : Objective
        The objective whose posterior is approximated.
    anchors : list of (numpy.ndarray, numpy.ndarray or None, bool)
        The mixture components: mean (k,), covariance (k, k) or None, and whether lam is drawn
        from its prior interval instead.
    n : int
        Number of points wanted.
    rng : numpy.random.Generator
        Source of the random numbers.
    n_candidates : int, optional
        Proposal draws in total, shared among the anchors (at least ``n`` each).

    Returns
    -------
    numpy.ndarray
        Points of the support, shape (n, k).

    Raises
    ------
    FitError
        If no proposal draw falls inside the prior support.
    """
    k = obj.nfree
    j_lam = obj.names.index("lam") if (obj.system == "data" and "lam" in obj.names) else None
    rest = [j for j in range(k) if j != j_lam]
    widths = obj.upper - obj.lower
    m = max(n_candidates // max(len(anchors), 1), n)
    cands, logq_parts = [], []
    comps = []
    for mean, cov, partial in anchors:
        if partial and j_lam is not None:
            ch = _capped_chol(obj, cov, len(rest), widths[rest])
            comps.append((np.asarray(mean, float), ch, True))
        else:
            ch = _capped_chol(obj, cov, k, widths)
            comps.append((np.asarray(mean, float), ch, False))
    for mean, ch, partial in comps:
        x = np.empty((m, k))
        if partial:
            x[:, rest] = mean + rng.standard_normal((m, len(rest))) @ ch.T
            t_lo, t_hi = obj.coords.lam_interval(x)
            x[:, j_lam] = t_lo + (t_hi - t_lo) * rng.random(m)
        else:
            x[:] = mean + rng.standard_normal((m, k)) @ ch.T
        cands.append(x)
    X = np.concatenate(cands)
    for mean, ch, partial in comps:
        cols = rest if partial else list(range(k))
        z = np.linalg.solve(ch, (X[:, cols] - mean).T).T
        lq = -0.5 * np.sum(z * z, axis=1) - np.sum(np.log(np.diag(ch)))
        if partial:
            t_lo, t_hi = obj.coords.lam_interval(X)
            with np.errstate(divide="ignore", invalid="ignore"):
                inside = (X[:, j_lam] >= t_lo) & (X[:, j_lam] <= t_hi)
                lq = np.where(inside, lq - np.log(np.maximum(t_hi - t_lo, 1e-300)), -np.inf)
        logq_parts.append(lq)
    logq = np.logaddexp.reduce(np.stack(logq_parts), axis=0) - np.log(len(comps))
    lp = obj.log_posterior(X)
    with np.errstate(invalid="ignore"):
        lw = np.where(np.isfinite(lp), lp - logq, -np.inf)
    if not np.any(np.isfinite(lw)):
        raise FitError("no draw of the approximate posterior falls inside the prior support")
    w = np.exp(lw - np.max(lw))
    w /= w.sum()
    u = (rng.random() + np.arange(n)) / n
    idx = np.minimum(np.searchsorted(np.cumsum(w), u), X.shape[0] - 1)
    out = X[idx].copy()
    seen: set[int] = set()
    for r, i in enumerate(idx):
        if int(i) in seen:
            for _ in range(50):
                y = out[r] + 1e-4 * rng.standard_normal(k)
                if np.isfinite(obj.log_posterior(y)[0]):
                    out[r] = y
                    break
        seen.add(int(i))
    return out
