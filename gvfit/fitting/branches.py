r"""One-branch scenes: a window on one branch only, read by evidence on an exact grid.

A window with every point below the jump (slow branch) or above it (fast branch) does not
see the jump. The data then determine a 2-parameter curve, a scale G* and a velocity V*
(:mod:`gvfit.model.scaling`), and nothing about the other end. Three readings compete:

``"slow"``
    G = G_c p(V/V1)^2: the slow branch flattening onto G_c (G* = G_c, V* = V1); the jump
    has not been reached, so G_c lies at or above the highest measured G.
``"top"``
    G = G_inf (c/(1+c))^2, c = V V1/V2^2: the top of the fast branch flattening onto G_inf
    (G* = G_inf); G_c then lies below every measured point and is not determined.
``"fast"``
    G = G_c / X(V/V2)^2: the fast branch rising from its floor G_c (G* = G_c, V* = V2).
    The same curve is the threshold end of the slow branch (G* = G0, and G_c above every
    point, :mod:`gvfit.model.scaling`): by shape the data cannot tell the two apart, so
    that rival is named in the record and weighed by its prior volume alone.

Each reading's posterior over (log10 G*, log10 V*, log10 sigma) is computed on a grid that
is refined until it holds the posterior (edge mass below :data:`EDGE_MASS`, at least
:data:`MIN_CELLS` cells across the 68 % interval of each axis); its evidence is the grid sum
under log-uniform priors on the boxes the full model's bounds give. The readings are
weighted by their evidences. Lognormal noise (with the file's dG/G when given) only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from scipy.special import logsumexp

from gvfit.fitting.priors import Array
from gvfit.model.scaling import g_ratio_fast, g_ratio_limit, g_ratio_slow, g_ratio_top

Reading = Literal["slow", "top", "fast"]
READINGS: tuple[str, ...] = get_args(Reading)
STAR_NAMES = {"slow": ("G_c", "V1"), "top": ("G_inf", "V2^2/V1"), "fast": ("G_c", "V2")}
EDGE_MASS = 1e-4
MIN_CELLS = 8
N_V, N_T, N_S = 161, 33, 48
"""Cells in log10 V*, in t = log10(V2/V1) (slow and fast readings), in log10 sigma."""
LN10 = float(np.log(10.0))


def log_shape(reading: str, V: Array, v: Array, t: Array | None = None) -> Array:
    """ln(G/G*) of a reading at velocities V (n,), log10 V* (m,) and, for "slow"/"fast", t (m,).

    ``t`` = log10(V2/V1), the unseen end's distance: "slow" is then the scaling limit with
    V1 = V*, V2 = V* 10^t, and "fast" the scaling limit with V2 = V*, V1 = V* 10^-t (its
    fast branch bends near the jump end and flattens towards G_inf = G_c 10^(2t)); t = None
    gives the one-branch limits p^2 (V2 -> inf) and 1/X^2 (V1 -> 0).

    Parameters
    ----------
    reading : {"slow", "top", "fast"}
        Which branch form.
    V : numpy.ndarray
        Crack velocities, m/s, shape (n,).
    v : numpy.ndarray
        log10(V* / (1 m/s)) draws, shape (m,).
    t : numpy.ndarray or None, optional
        log10(V2/V1) draws for "slow" and "fast", shape (m,); None: the one-branch limits.

    Returns
    -------
    numpy.ndarray
        ln(G/G*), shape (m, n).
    """
    Vs = 10.0 ** v[:, None]
    if reading == "top":
        return np.log(g_ratio_top(V[None, :], Vs))
    if t is None:
        return np.log(g_ratio_fast(V[None, :], Vs) if reading == "fast" else g_ratio_slow(V[None, :], Vs))
    if reading == "fast":
        return np.log(g_ratio_limit(V[None, :], Vs * 10.0 ** -t[:, None], Vs))  # V1 = V2 10^-t
    return np.log(g_ratio_limit(V[None, :], Vs, Vs * 10.0 ** t[:, None]))  # V2 = V1 10^t


@dataclass(frozen=True)
class BranchPosterior:
    """The posterior of one reading on its grid, and its evidence.

    Attributes
    ----------
    reading : str
        Which reading: "slow", "top" or "fast".
    ln_evidence : float
        ln Z under log-uniform priors on the reading's boxes (nats).
    ln_like_max : float
        Largest normalised ln likelihood (same normalisation as Objective.log_likelihood).
    samples : Array
        (n, 4) draws of log10 G*, log10 V*, log10 sigma, t = log10(V2/V1) (t = inf: the unseen end at infinite distance;
        only the slow and fast readings have finite t).
    resolved : bool
        True when the grid holds the posterior of G* and V* (see the module notes).
    at_edge : tuple[str, ...]
        Axes whose posterior runs to the prior box ("G*", "V*", "sigma", "t").
    """

    reading: str
    ln_evidence: float
    ln_like_max: float
    samples: Array
    resolved: bool
    at_edge: tuple[str, ...]


def _marginal(e: Array, u2: Array, s: Array) -> tuple[Array, Array, Array, Array]:
    """Log-likelihood integrated over a = ln G* (flat), per residual row and sigma.

    ``e`` (m, n): ln G - ln shape. Returns (ln M (m, ns), conditional mean of a (m, ns), its
    sd (ns,) or (m, ns), max ln L (m, ns)).
    """
    n = e.shape[1]
    var = u2[None, :] + (10.0**s)[:, None] ** 2  # (ns, n)
    w = 1.0 / var
    sw = w.sum(axis=1)  # (ns,)
    swe = e @ w.T  # (m, ns)
    swe2 = (e * e) @ w.T
    abar = swe / sw[None, :]
    q = swe2 - swe * abar  # weighted residual sum of squares at the best a
    base = -0.5 * np.sum(np.log(var), axis=1)[None, :] - 0.5 * n * np.log(2 * np.pi)
    lnl_max = base - 0.5 * q
    ln_m = lnl_max + 0.5 * np.log(2 * np.pi / sw)[None, :]
    return ln_m, abar, np.broadcast_to(1.0 / np.sqrt(sw), abar.shape), lnl_max


def _widths(v: Array) -> Array:
    """Cell widths of sorted grid points (half-way to each neighbour; edge cells mirrored)."""
    mid = 0.5 * (v[1:] + v[:-1])
    edges = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    return np.diff(edges)


def branch_posterior(
    reading: str,
    V: Array,
    G: Array,
    u_lnG: Array,
    box_g: tuple[float, float],
    box_v: tuple[float, float],
    box_s: tuple[float, float],
    rng: np.random.Generator,
    box_t: tuple[float, float] | None = None,
    n_draws: int = 4000,
) -> BranchPosterior:
    """Posterior and evidence of one reading (see the module notes).

    ln G* and sigma are integrated on each (V*, t) grid point (ln G* analytically, sigma on
    a grid); V* (and t for "slow" and "fast", when ``box_t`` is given) on a grid refined to
    hold the posterior.

    Parameters
    ----------
    reading : {"slow", "top", "fast"}
        Which curve the window is read as (see the module notes).
    V, G : ndarray
        Velocities (m/s) and energies (J/m^2) of the points.
    u_lnG : ndarray
        The file's relative uncertainty of G per point (0 when absent).
    box_g, box_v, box_s : (float, float)
        Prior ranges of log10 G* (J/m^2), log10 V* (m/s), log10 sigma.
    box_t : (float, float), optional
        Prior range of t = log10(V2/V1) ("slow" and "fast" only; None: the one-branch limit,
        V2/V1 -> inf).
    rng : numpy.random.Generator
        Source of the posterior draws.
    n_draws : int
        Number of draws taken from the grid posterior (jittered uniformly within each cell).

    Returns
    -------
    BranchPosterior
        The ln evidence (nats), the largest ln likelihood, ``n_draws`` draws of log10 G*,
        log10 V*, log10 sigma and t (inf without ``box_t``), and whether the grid resolved the
        posterior.

    Raises
    ------
    ValueError
        For an unknown ``reading``.
    """
    if reading not in READINGS:
        raise ValueError(f"reading {reading!r} must be one of {list(READINGS)}")
    lnG = np.log(np.asarray(G, float))
    V = np.asarray(V, float)
    u2 = np.asarray(u_lnG, float) ** 2 * np.ones_like(lnG)
    n = lnG.size
    t_grid = None if (reading == "top" or box_t is None) else np.linspace(*box_t, N_T)
    # sigma range from the best profile of the limit shape over the whole V* box
    v_scan = np.linspace(*box_v, 601)
    if t_grid is None:
        e = lnG[None, :] - log_shape(reading, V, v_scan)
    else:  # the best profile over (V*, t): a finite t can fit far better than its limit
        vv, tt = np.meshgrid(v_scan, t_grid[::4], indexing="ij")
        with np.errstate(all="ignore"):
            e = lnG[None, :] - log_shape(reading, V, vv.ravel(), tt.ravel())
        e = e[np.all(np.isfinite(e), axis=1)]
    rss = np.sum((e - e.mean(axis=1, keepdims=True)) ** 2, axis=1)
    sig_hat = float(np.sqrt(max(rss.min(), 1e-12) / n))
    lo_s = np.log10(max(sig_hat, 10.0 ** box_s[0])) - 0.8
    s = np.linspace(max(box_s[0], lo_s), min(box_s[1], np.log10(max(sig_hat, 1e-4)) + 0.7), N_S)
    ds = s[1] - s[0]

    def evaluate(v: Array) -> tuple[Array, Array, Array, Array]:
        if t_grid is None:
            lm, ab, sd, lx = _marginal(lnG[None, :] - log_shape(reading, V, v), u2, s)
            return lm[:, None, :], ab[:, None, :], sd[:, None, :], lx[:, None, :]
        vv, tt = np.meshgrid(v, t_grid, indexing="ij")
        ls = log_shape(reading, V, vv.ravel(), tt.ravel())
        lm, ab, sd, lx = _marginal(lnG[None, :] - ls, u2, s)
        # the reading: every point below the jump, G_model(V_max) <= G_c ("slow"), or every
        # point above it and the lowest on the floor half of the fast branch, G_c <=
        # G_model(V_min) <= G_c r = sqrt(G_c G_inf) ("fast"; a window on the upper half only is
        # the top reading: kept apart, the readings are disjoint modes)
        if reading == "slow":
            side = ls[:, int(np.argmax(V))] <= 0.0
        else:
            lo = ls[:, int(np.argmin(V))]
            side = (lo >= 0.0) & (lo <= LN10 * tt.ravel())
        lm = np.where(side[:, None], lm, -np.inf)
        lx = np.where(side[:, None], lx, -np.inf)  # the reading's best fit: on its side only
        shp = (v.size, t_grid.size, s.size)
        return lm.reshape(shp), ab.reshape(shp), sd.reshape(shp), lx.reshape(shp)

    # coarse V* scan over the box, then a fine grid over the bulk of the mass added to it (the
    # coarse points outside keep the tails, e.g. a small-lam tail towards the box edge, in the
    # sums) until the V* marginal is resolved; cells have the widths of their neighbourhoods
    v = v_scan[:: max(1, v_scan.size // 200)]
    resolved = False
    for _ in range(5):
        with np.errstate(all="ignore"):
            lm, ab, sd, lx = evaluate(v)
        lm = np.where(np.isfinite(lm), lm, -np.inf)
        wv = _widths(v)
        mv = logsumexp(lm, axis=(1, 2)) + np.log(wv)
        pv = np.exp(mv - logsumexp(mv))
        c = np.cumsum(pv)
        lo68, hi68 = np.interp([0.16, 0.84], c, v)
        inside = (v >= lo68) & (v <= hi68)
        step = float(np.max(wv[inside])) if inside.any() else float(np.max(wv))
        edge_ok = (pv[0] <= EDGE_MASS or v[0] <= box_v[0] + 1e-9) and (pv[-1] <= EDGE_MASS or v[-1] >= box_v[1] - 1e-9)
        if edge_ok and hi68 - lo68 >= MIN_CELLS * step:
            resolved = True
            break
        lo, hi = np.interp([1e-4, 1.0 - 1e-4], c, v)
        pad = max(0.15 * (hi - lo), 2.0 * step / N_V)
        # reach at least the grid points beyond the cells holding the ends: a wide coarse
        # cell next to the fine grid can hold the peak, which the fine grid must then cover
        i_lo = int(np.clip(np.searchsorted(v, lo) - 1, 0, v.size - 1))
        i_hi = int(np.clip(np.searchsorted(v, hi) + 1, 0, v.size - 1))
        fine = np.linspace(max(box_v[0], min(lo - pad, v[i_lo])), min(box_v[1], max(hi + pad, v[i_hi])), N_V)
        v = np.union1d(v[(v < fine[0]) | (v > fine[-1])], fine)
    at_edge = []
    if pv[0] > EDGE_MASS and v[0] <= box_v[0] + 1e-9 or pv[-1] > EDGE_MASS and v[-1] >= box_v[1] - 1e-9:
        at_edge.append("V*")
    ps = np.exp(logsumexp(lm + np.log(wv)[:, None, None], axis=(0, 1)) - logsumexp(lm + np.log(wv)[:, None, None]))
    if ps[0] > EDGE_MASS or ps[-1] > EDGE_MASS:
        at_edge.append("sigma")
        resolved = (
            resolved
            and (s[0] <= box_s[0] + 1e-9 or ps[0] <= EDGE_MASS)
            and (s[-1] >= box_s[1] - 1e-9 or ps[-1] <= EDGE_MASS)
        )
    if t_grid is not None:
        pt = np.exp(logsumexp(lm + np.log(wv)[:, None, None], axis=(0, 2)) - logsumexp(lm + np.log(wv)[:, None, None]))
        if pt[-1] > EDGE_MASS:
            at_edge.append("t")
    # ln Z: grid sums; priors log-uniform on the boxes (ln G* integrated: density 1/(width ln 10))
    dt = 1.0 if t_grid is None else t_grid[1] - t_grid[0]
    wt = 1.0 if t_grid is None else box_t[1] - box_t[0]  # type: ignore[index]
    lmw = lm + np.log(wv)[:, None, None]
    ln_z = float(
        logsumexp(lmw)
        + np.log(dt * ds)
        - np.log((box_v[1] - box_v[0]) * wt * (box_s[1] - box_s[0]) * (box_g[1] - box_g[0]) * LN10)
    )
    # draws: a cell by its mass, jittered; ln G* from its conditional normal
    flat = np.exp(lmw - logsumexp(lmw)).ravel()
    idx = rng.choice(flat.size, size=n_draws, p=flat / flat.sum())
    iv, it, is_ = np.unravel_index(idx, lm.shape)
    a = ab.ravel()[idx] + sd.ravel()[idx] * rng.standard_normal(n_draws)
    vd = v[iv] + (rng.random(n_draws) - 0.5) * wv[iv]
    sdraw = s[is_] + (rng.random(n_draws) - 0.5) * ds
    td = np.full(n_draws, np.inf) if t_grid is None else t_grid[it] + (rng.random(n_draws) - 0.5) * dt
    g = a / LN10
    if np.quantile(g, 0.001) < box_g[0] or np.quantile(g, 0.999) > box_g[1]:
        at_edge.append("G*")
    draws = np.column_stack(
        [np.clip(g, *box_g), np.clip(vd, *box_v), np.clip(sdraw, *box_s), np.clip(td, *(box_t or (-np.inf, np.inf)))]
    )
    return BranchPosterior(reading, ln_z, float(np.max(lx)), draws, resolved, tuple(at_edge))


def ln_like_bound(
    reading: str,
    V: Array,
    G: Array,
    box_v: tuple[float, float],
    box_t: tuple[float, float] | None = None,
) -> float:
    """A reading's largest ln likelihood, cheaply: a screen before its grid posterior.

    With no known per-point uncertainty, ln G* and sigma profile out in closed form: at
    (V*, t) the best ln likelihood is -n/2 (ln(RSS/n) + 1 + ln 2 pi), RSS the residual sum of
    squares about the best ln G*. It is maximised over the (V*, t) points on the reading's
    side (as in :func:`branch_posterior`) of a scan of the boxes, polished by Nelder-Mead
    from the scan's best points. With sigma unbounded and continuous it is at least the
    ``ln_like_max`` of :func:`branch_posterior` up to the scan's and the polish's reach.

    Parameters
    ----------
    reading : {"slow", "top", "fast"}
        Which curve the window is read as.
    V, G : ndarray
        Velocities (m/s) and energies (J/m^2) of the points.
    box_v : (float, float)
        Prior range of log10 V* (m/s).
    box_t : (float, float), optional
        Prior range of t = log10(V2/V1) ("slow" and "fast"; None: the one-branch limit).

    Returns
    -------
    float
        The largest ln likelihood found, normalised as in :func:`branch_posterior` (nats);
        -inf when no scanned point lies on the reading's side.
    """
    from scipy.optimize import minimize

    lnG = np.log(np.asarray(G, float))
    V = np.asarray(V, float)
    n = lnG.size
    with_t = reading != "top" and box_t is not None
    i_hi, i_lo = int(np.argmax(V)), int(np.argmin(V))

    def neg(x: Array) -> Array:
        v, t = x[:, 0], (x[:, 1] if with_t else None)
        with np.errstate(all="ignore"):
            ls = log_shape(reading, V, v, t)
            e = lnG[None, :] - ls
            rss = np.sum((e - e.mean(axis=1, keepdims=True)) ** 2, axis=1)
            out = 0.5 * n * (np.log(np.maximum(rss, 1e-300) / n) + 1.0 + np.log(2 * np.pi))
        if reading == "slow" and with_t:
            out = np.where(ls[:, i_hi] <= 0.0, out, np.inf)
        elif reading == "fast" and with_t:
            lo = ls[:, i_lo]
            out = np.where((lo >= 0.0) & (lo <= LN10 * x[:, 1]), out, np.inf)
        return np.where(np.isfinite(out), out, np.inf)

    v_scan = np.linspace(*box_v, 201)
    if box_t is not None and with_t:
        vv, tt = np.meshgrid(v_scan, np.linspace(box_t[0], box_t[1], N_T), indexing="ij")
        pts = np.column_stack([vv.ravel(), tt.ravel()])
        lo_b, hi_b = np.array([box_v[0], box_t[0]]), np.array([box_v[1], box_t[1]])
    else:
        pts = v_scan[:, None]
        lo_b, hi_b = np.array([box_v[0]]), np.array([box_v[1]])
    f = neg(pts)
    best = float(np.min(f))
    for i in np.argsort(f)[:3]:
        if np.isfinite(f[i]):
            r = minimize(
                lambda x: float(neg(np.clip(x, lo_b, hi_b)[None, :])[0]),
                pts[i],
                method="Nelder-Mead",
                options={"xatol": 1e-7, "fatol": 1e-9},
            )
            best = min(best, float(r.fun))
    return -best


@dataclass(frozen=True)
class BranchReadings:
    """Every reading of a one-branch window, with its evidence weight.

    Attributes
    ----------
    posteriors : dict[str, BranchPosterior]
        The posterior of each reading, by reading name.
    weights : dict[str, float]
        Evidence weight of each reading (they sum to 1), by reading name.
    """

    posteriors: dict[str, BranchPosterior]
    weights: dict[str, float]

    @property
    def best(self) -> BranchPosterior:
        """The reading with the largest evidence."""
        return self.posteriors[max(self.weights, key=self.weights.__getitem__)]

    @property
    def ln_like_max(self) -> float:
        """The best normalised ln likelihood over all readings."""
        return max(p.ln_like_max for p in self.posteriors.values())


def read_branches(
    V: Array,
    G: Array,
    u_lnG: Array,
    boxes: dict[str, tuple[tuple[float, float], ...]],
    rng: np.random.Generator,
    box_t: tuple[float, float] | None = None,
) -> BranchReadings:
    """All readings (``boxes[reading]`` = (box of log10 G*, of log10 V*, of log10 sigma)).

    ``box_t``: the prior range of t = log10(V2/V1) for the slow and fast readings at a finite
    distance of the unseen end (None: the one-branch limits).

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities, m/s, shape (n,).
    G : numpy.ndarray
        Fracture energies, J/m^2, shape (n,).
    u_lnG : numpy.ndarray
        Known relative uncertainty of each G (of ln G), shape (n,).
    boxes : dict of str to tuple of (float, float)
        Per reading the prior boxes of log10 G*, log10 V* and log10 sigma.
    rng : numpy.random.Generator
        Source of the random numbers of the posteriors.
    box_t : tuple of (float, float) or None, optional
        Prior range of t = log10(V2/V1) for the slow and fast readings; None: the one-branch
        limits (V2/V1 -> inf).

    Returns
    -------
    BranchReadings
        Each reading's posterior and its evidence weight (the weights sum to 1).
    """
    post = {
        r: branch_posterior(
            r, V, G, u_lnG, boxes[r][0], boxes[r][1], boxes[r][2], rng, box_t=box_t if r != "top" else None
        )
        for r in READINGS
    }
    lz = np.array([post[r].ln_evidence for r in READINGS])
    w = np.exp(lz - logsumexp(lz))
    return BranchReadings(post, {r: float(x) for r, x in zip(READINGS, w, strict=True)})
