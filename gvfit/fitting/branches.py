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

The slow and fast readings carry the unseen end's distance t = log10(V2/V1) on their grids.
The fast reading also carries lam (tau = log10(lam - 1), the fit's lam coordinate, uniform on
its prior range) and uses the exact relation (Theorem 1, :func:`log_shape_lam`), not the
scaling limit: at fixed G_c, V1, V2 the limit's distance to the exact curve is ~1/lam and
largest at the top of the fast branch (0.2-0.75 in ln G at 30 G_c for lam = 130-300, far
above a lab's scatter), where it biased the limit's reading of G_c and V2 (+0.04 and +0.07 in
ln over lab windows). The slow reading keeps the limit: its correction is O(1/(lam a^2)) on a
window at 0.15-0.9 G_c, and its calibration shows no bias.

Each reading's posterior over (log10 G*, log10 V*, log10 sigma) is computed on a grid that
is refined until it holds the posterior (edge mass below :data:`EDGE_MASS`, at least
:data:`MIN_CELLS` cells across the 68 % interval of each axis); its evidence is the grid sum
under log-uniform priors on the boxes the full model's bounds give. The readings are
weighted by their evidences. Lognormal noise (with the file's dG/G when given) only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from gvfit.fitting.optimizers import nelder_mead_many
from gvfit.fitting.priors import Array
from gvfit.fitting.special import logsumexp
from gvfit.model import log_w_ratio_rows, w_inf_ratio
from gvfit.model.scaling import g_ratio_fast, g_ratio_limit, g_ratio_slow, g_ratio_top, limit_unchecked

Reading = Literal["slow", "top", "fast"]
READINGS: tuple[str, ...] = get_args(Reading)
STAR_NAMES = {"slow": ("G_c", "V1"), "top": ("G_inf", "V2^2/V1"), "fast": ("G_c", "V2")}
EDGE_MASS = 1e-4
MIN_CELLS = 8
N_V, N_T, N_S = 161, 33, 48
"""Cells in log10 V*, in t = log10(V2/V1) (slow and fast readings), in log10 sigma."""
LN10 = float(np.log(10.0))
TAU_STEP, TAU_FINE = 0.5, 25
"""The fast reading's lam axis, tau = log10(lam - 1): coarse nodes every TAU_STEP decades over
the prior box, refined (TAU_FINE nodes over the bulk of the mass) like V*."""
PRUNE = 30.0
"""Rows of the fast reading's grid whose best ln likelihood is this far below the best are left
out of its sums (each adds below e^-30 of the evidence)."""
X_STEP = 0.02
"""Node spacing (decades of V/V2) of the fast reading's exact-shape table: linear
interpolation of ln(G/G_c) between nodes errs by <= 2.1e-4 (measured over the boxes,
``tests/fitting/test_branches.py``), far below the 3 % scatter of the least noisy lab data."""


def log_shape_lam(V: Array, v: Array, t: Array, tau: Array) -> Array:
    """ln(G/G_c) of the exact relation (Theorem 1) on the fast reading's coordinates.

    G_c = lam G0, V2 = 10^v = sqrt(Lam) V0, V1 = V2 10^-t = sqrt(lam) V0 and lam = 1 + 10^tau
    (tau: the fit's lam coordinate), so Lam = lam 10^(2t) and G/G_c = w_ratio(V/V0)/lam. At
    fixed (v, t) it tends to the scaling limit as lam -> inf, with a distance ~1/lam that is
    largest at the top of the fast branch (0.75 in ln G at 30 G_c for lam = 130).

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities, m/s, shape (n,).
    v, t, tau : numpy.ndarray
        log10 V2 (m/s), log10(V2/V1) and log10(lam - 1), each shape (m,).

    Returns
    -------
    numpy.ndarray
        ln(G/G_c), shape (m, n).
    """
    lam = 1.0 + 10.0 ** np.asarray(tau, float)
    V0 = 10.0 ** (np.asarray(v, float) - np.asarray(t, float)) / np.sqrt(lam)
    Lam = lam * 10.0 ** (2.0 * np.asarray(t, float))
    return log_w_ratio_rows(np.asarray(V, float), V0, lam, Lam) - np.log(lam)[:, None]


def log_half_range(t: Array, tau: Array) -> Array:
    """The floor half's top, ln sqrt(G_inf/G_c), at t = log10(V2/V1) and tau = log10(lam - 1).

    The fast reading puts its lowest point on the floor half of the fast branch, G_c <= G <=
    sqrt(G_c G_inf). In the scaling limit G_inf/G_c = (V2/V1)^2 (so t ln 10); at finite lam
    G_inf = G0 w_inf_ratio(lam, Lam) is far lower (lam = 100, Lam/lam = 1e3: e^4.1 against
    e^6.9), and the limit's bound would let the top half of a short fast branch in -- the top
    reading's window, so the readings would overlap.

    Parameters
    ----------
    t, tau : numpy.ndarray
        log10(V2/V1) and log10(lam - 1), broadcastable.

    Returns
    -------
    numpy.ndarray
        0.5 ln(G_inf/G_c), the broadcast shape.
    """
    lam = 1.0 + 10.0 ** np.asarray(tau, float)
    Lam = lam * 10.0 ** (2.0 * np.asarray(t, float))
    return 0.5 * (np.log(w_inf_ratio(lam, Lam)) - np.log(lam))


class _FastTable:
    """ln(G/G_c) of :func:`log_shape_lam` tabulated in x = log10(V/V2) per (t, tau) node.

    At fixed (t, tau) the fast reading's shape depends on V only through V/V2, so one table
    row per (t, tau) serves every V* of the grid by linear interpolation (X_STEP).
    """

    def __init__(self, t: Array, lg_V: Array, box_v: tuple[float, float]) -> None:
        self.t = t
        self.x = np.arange(float(np.min(lg_V)) - box_v[1] - X_STEP, float(np.max(lg_V)) - box_v[0] + 2 * X_STEP, X_STEP)
        self.rows: dict[float, Array] = {}
        self.halves: dict[float, Array] = {}

    def half(self, tau: float) -> Array:
        """:func:`log_half_range` at the t nodes, one tau."""
        if tau not in self.halves:
            self.halves[tau] = log_half_range(self.t, np.full(self.t.size, tau))
        return self.halves[tau]

    def row(self, tau: float) -> Array:
        """The table at one tau node: shape (t nodes, x nodes)."""
        if tau not in self.rows:
            k = self.t.size
            self.rows[tau] = log_shape_lam(10.0**self.x, np.zeros(k), self.t, np.full(k, tau))
        return self.rows[tau]

    def locate(self, lg_V: Array, v: Array) -> tuple[np.ndarray, Array]:
        """Table cell and fraction of x = log10 V (n,) - v (m,): two arrays of shape (m, n)."""
        u = (lg_V[None, :] - v[:, None] - self.x[0]) / X_STEP
        i = np.clip(np.floor(u).astype(np.intp), 0, self.x.size - 2)
        return i, np.clip(u - i, 0.0, 1.0)

    def gather(self, it: np.ndarray, i: np.ndarray, f: Array, tau: float) -> Array:
        """ln(G/G_c) at the located cells ``i``, ``f`` (m, n) of t-node rows ``it`` (m,)."""
        tab = self.row(tau)
        r = tab[it[:, None], i]
        return r + f * (tab[it[:, None], i + 1] - r)

    def shape(self, lg_V: Array, v: Array, it: np.ndarray, tau: float) -> Array:
        """ln(G/G_c) at log10 V (n,), rows of log10 V2 ``v`` (m,) and t-node indices ``it`` (m,)."""
        return self.gather(it, *self.locate(lg_V, v), tau)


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
    box_tau: tuple[float, float] | None = None,
    lam_support: tuple[float, float, float] | None = None,
) -> BranchPosterior:
    """Posterior and evidence of one reading (see the module notes).

    ln G* and sigma are integrated on each (V*, t) grid point (ln G* analytically, sigma on
    a grid); V* (and t for "slow" and "fast", when ``box_t`` is given) on a grid refined to
    hold the posterior. For "fast" with ``box_t`` and ``box_tau`` the shape is the exact
    relation at finite lam (:func:`log_shape_lam`) and tau = log10(lam - 1) is one more grid
    axis, refined like V* and marginalised under its uniform prior on ``box_tau``.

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
    box_tau : (float, float), optional
        Prior range of tau = log10(lam - 1) for "fast" with ``box_t`` (None: lam -> inf, the
        scaling limit).
    lam_support : (float, float, float), optional
        With lam on the grid: the full model's upper bound of log10 Lam and bounds of
        log10 V0 (m/s); grid cells outside them (Lam = lam 10^(2t), V0 = V1/sqrt(lam)) are
        outside the prior's support (likelihood 0; the prior density stays the boxes').

    Returns
    -------
    BranchPosterior
        The ln evidence (nats), the largest ln likelihood, ``n_draws`` draws of log10 G*,
        log10 V*, log10 sigma, t (inf without ``box_t``) and tau (NaN without lam on the grid),
        and whether the grid resolved the posterior.

    Raises
    ------
    ValueError
        For an unknown ``reading``.
    """
    if reading not in READINGS:
        raise ValueError(f"reading {reading!r} must be one of {list(READINGS)}")
    lnG = np.log(np.asarray(G, float))
    V = np.asarray(V, float)
    lgV = np.log10(V)
    u2 = np.asarray(u_lnG, float) ** 2 * np.ones_like(lnG)
    n = lnG.size
    t_grid = None if (reading == "top" or box_t is None) else np.linspace(*box_t, N_T)
    with_lam = reading == "fast" and t_grid is not None and box_tau is not None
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
    i_lo = int(np.argmin(V))

    def side_of(ls: Array, tt: Array) -> np.ndarray:
        # the reading: every point below the jump, G_model(V_max) <= G_c ("slow"), or every
        # point above it and the lowest on the floor half of the fast branch, G_c <=
        # G_model(V_min) <= G_c r = sqrt(G_c G_inf) ("fast"; a window on the upper half only is
        # the top reading: kept apart, the readings are disjoint modes)
        if reading == "slow":
            return ls[:, int(np.argmax(V))] <= 0.0
        lo = ls[:, i_lo]
        return (lo >= 0.0) & (lo <= LN10 * tt)

    def support(v: Array, tt: Array, tau_k: float) -> np.ndarray:
        # the fast reading with lam: Lam and V0 within the full model's bounds
        if lam_support is None:
            return np.ones(v.shape, dtype=bool)
        lg_lam = float(np.log10(1.0 + 10.0**tau_k))
        lg_v0 = v - tt - 0.5 * lg_lam
        return (2.0 * tt + lg_lam <= lam_support[0]) & (lg_v0 >= lam_support[1]) & (lg_v0 <= lam_support[2])

    def evaluate(v: Array) -> tuple[Array, Array, Array, Array]:
        if t_grid is None:
            lm, ab, sd, lx = _marginal(lnG[None, :] - log_shape(reading, V, v), u2, s)
            return lm[:, None, :], ab[:, None, :], sd[:, None, :], lx[:, None, :]
        vv, tt = np.meshgrid(v, t_grid, indexing="ij")
        ls = log_shape(reading, V, vv.ravel(), tt.ravel())
        lm, ab, sd, lx = _marginal(lnG[None, :] - ls, u2, s)
        side = side_of(ls, tt.ravel())
        lm = np.where(side[:, None], lm, -np.inf)
        lx = np.where(side[:, None], lx, -np.inf)  # the reading's best fit: on its side only
        shp = (v.size, t_grid.size, s.size)
        return lm.reshape(shp), ab.reshape(shp), sd.reshape(shp), lx.reshape(shp)

    if with_lam:
        assert t_grid is not None and box_tau is not None
        table = _FastTable(t_grid, lgV, box_v)
        tau = np.linspace(box_tau[0], box_tau[1], int(round((box_tau[1] - box_tau[0]) / TAU_STEP)) + 1)
        it_all = np.arange(t_grid.size)
        # no per-point uncertainty: every point has variance sigma^2, and ln M, ln L follow
        # from each row's residual sum of squares about its best ln G* (as in _marginal)
        homo = not np.any(u2)
        sig = 10.0**s
        sig2 = sig**2
        base_h = -n * np.log(sig) - 0.5 * n * np.log(2 * np.pi)
        half_h = 0.5 * np.log(2 * np.pi * sig2 / n)

        def evaluate_lam(v: Array) -> tuple[Array, Array, Array]:
            """Return ln M summed over the tau cells (v, t, s), the best ln L, ln mass per tau node.

            Only the rows on the reading's side are evaluated, and (without per-point
            uncertainties) only those whose profile ln L (ln G* and sigma at their best within
            the sigma grid's range: an upper bound of the grid's) is within PRUNE nats of the
            best grid value so far.
            """
            vv, it = np.repeat(v, t_grid.size), np.tile(it_all, v.size)
            i, f = table.locate(lgV, vv)
            wtau = _widths(tau)
            acc = np.zeros((vv.size, s.size))  # sum over tau of M exp(-ref), linear
            best = np.full((vv.size, s.size), -np.inf)
            ref, top = -np.inf, -np.inf
            m_tau = np.full(tau.size, -np.inf)
            wv_rows = np.repeat(_widths(v), t_grid.size)
            for k in range(tau.size - 1, -1, -1):  # from lam -> inf down: the best rows come first
                tk = tau[k]
                lo = table.gather(it, i[:, i_lo : i_lo + 1], f[:, i_lo : i_lo + 1], float(tk))[:, 0]
                ok = (lo >= 0.0) & (lo <= table.half(float(tk))[it]) & support(vv, t_grid[it], float(tk))
                rows = np.flatnonzero(ok)
                if rows.size == 0:
                    continue
                e = lnG[None, :] - table.gather(it[rows], i[rows], f[rows], float(tk))
                if homo:  # sigma alone: ln M and ln L from the residual sum of squares
                    rss = np.sum((e - e.mean(axis=1, keepdims=True)) ** 2, axis=1)
                    # the best over ln G* and over sigma within the grid's range of sigma
                    sc = np.clip(np.sqrt(rss / n), sig[0], sig[-1])
                    prof = -n * np.log(sc) - 0.5 * rss / sc**2 - 0.5 * n * np.log(2 * np.pi)
                    keep = prof >= top - PRUNE
                    if not keep.any():
                        continue
                    rows, rss = rows[keep], rss[keep]
                    lx = base_h[None, :] - 0.5 * rss[:, None] / sig2[None, :]
                    lm = lx + half_h[None, :]
                else:
                    lm, _, _, lx = _marginal(e, u2, s)
                    lm = np.where(np.isfinite(lm), lm, -np.inf)
                best[rows] = np.maximum(best[rows], lx)
                top = max(top, float(np.max(lx)))
                hi = float(np.max(lm))
                if hi > ref:
                    acc *= np.exp(ref - hi) if np.isfinite(ref) else 0.0
                    ref = hi
                contrib = np.exp(lm - ref)
                acc[rows] += contrib * wtau[k]
                m_tau[k] = ref + np.log(np.sum(contrib * wv_rows[rows, None]))
            with np.errstate(divide="ignore"):
                tot = np.log(acc) + ref
            shp = (v.size, t_grid.size, s.size)
            return tot.reshape(shp), best.reshape(shp), m_tau

    # coarse V* scan over the box, then a fine grid over the bulk of the mass added to it (the
    # coarse points outside keep the tails, e.g. a small-lam tail towards the box edge, in the
    # sums) until the V* marginal (and tau's, with lam on the grid) is resolved; cells have the
    # widths of their neighbourhoods
    v = v_scan[:: max(1, v_scan.size // 200)]
    resolved = False
    tau_ok = True
    for _ in range(5):
        with np.errstate(all="ignore"):
            if with_lam:
                lm, lx, m_tau = evaluate_lam(v)
            else:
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
        v_ok = edge_ok and hi68 - lo68 >= MIN_CELLS * step
        if with_lam:
            assert box_tau is not None
            p_tau = np.exp(m_tau - logsumexp(m_tau))
            c_tau = np.cumsum(p_tau)
            t68 = np.interp([0.16, 0.84], c_tau, tau)
            wtau = _widths(tau)
            in_tau = (tau >= t68[0]) & (tau <= t68[1])
            step_tau = float(np.max(wtau[in_tau])) if in_tau.any() else float(np.max(wtau))
            tau_ok = t68[1] - t68[0] >= MIN_CELLS * step_tau
        if v_ok and tau_ok:
            resolved = True
            break
        if not v_ok:
            lo, hi = np.interp([1e-4, 1.0 - 1e-4], c, v)
            pad = max(0.15 * (hi - lo), 2.0 * step / N_V)
            # reach at least the grid points beyond the cells holding the ends: a wide coarse
            # cell next to the fine grid can hold the peak, which the fine grid must then cover
            j_lo = int(np.clip(np.searchsorted(v, lo) - 1, 0, v.size - 1))
            j_hi = int(np.clip(np.searchsorted(v, hi) + 1, 0, v.size - 1))
            fine = np.linspace(max(box_v[0], min(lo - pad, v[j_lo])), min(box_v[1], max(hi + pad, v[j_hi])), N_V)
            v = np.union1d(v[(v < fine[0]) | (v > fine[-1])], fine)
        if not tau_ok:
            assert box_tau is not None
            # fine nodes over the core (1-99 %; the tails stay on the coarse nodes, e.g. the
            # flat run-out towards lam -> inf), spaced to put MIN_CELLS + 2 across the 68 %
            lo, hi = np.interp([0.01, 0.99], c_tau, tau)
            h = max((t68[1] - t68[0]) / (MIN_CELLS + 2), 1e-3)
            lo, hi = max(box_tau[0], lo - 2 * h), min(box_tau[1], hi + 2 * h)
            fine = np.linspace(lo, hi, int(np.clip(np.ceil((hi - lo) / h), TAU_FINE, 4 * TAU_FINE)) + 1)
            tau = np.union1d(tau[(tau < fine[0]) | (tau > fine[-1])], fine)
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
    if with_lam and p_tau[-1] > EDGE_MASS:
        at_edge.append("lam")  # lam -> inf (the scaling limit) is not excluded: lam is bounded below only
    # ln Z: grid sums; priors log-uniform on the boxes (ln G* integrated: density 1/(width ln 10))
    dt = 1.0 if t_grid is None else t_grid[1] - t_grid[0]
    wt = 1.0 if t_grid is None else box_t[1] - box_t[0]  # type: ignore[index]
    w_tau = 1.0 if not with_lam else box_tau[1] - box_tau[0]  # type: ignore[index]
    lmw = lm + np.log(wv)[:, None, None]
    ln_z = float(
        logsumexp(lmw)
        + np.log(dt * ds)
        - np.log((box_v[1] - box_v[0]) * wt * w_tau * (box_s[1] - box_s[0]) * (box_g[1] - box_g[0]) * LN10)
    )
    # draws: a cell by its mass, jittered; ln G* from its conditional normal (with lam on the
    # grid: tau from its conditional over the tau nodes at the cell first)
    flat = np.exp(lmw - logsumexp(lmw)).ravel()
    idx = rng.choice(flat.size, size=n_draws, p=flat / flat.sum())
    iv, it, is_ = np.unravel_index(idx, lm.shape)
    taud = np.full(n_draws, np.nan)
    if with_lam:
        a, sd_a, taud = _tau_draws(table, tau, lnG, lgV, u2, v[iv], it, s[is_], i_lo, support, rng)
        a = a + sd_a * rng.standard_normal(n_draws)
    else:
        a = ab.ravel()[idx] + sd.ravel()[idx] * rng.standard_normal(n_draws)
    vd = v[iv] + (rng.random(n_draws) - 0.5) * wv[iv]
    sdraw = s[is_] + (rng.random(n_draws) - 0.5) * ds
    td = np.full(n_draws, np.inf) if t_grid is None else t_grid[it] + (rng.random(n_draws) - 0.5) * dt
    g = a / LN10
    if np.quantile(g, 0.001) < box_g[0] or np.quantile(g, 0.999) > box_g[1]:
        at_edge.append("G*")
    cols = [np.clip(g, *box_g), np.clip(vd, *box_v), np.clip(sdraw, *box_s), np.clip(td, *(box_t or (-np.inf, np.inf)))]
    cols.append(np.clip(taud, *box_tau) if with_lam else taud)  # type: ignore[misc]
    draws = np.column_stack(cols)
    return BranchPosterior(reading, ln_z, float(np.max(lx)), draws, resolved, tuple(at_edge))


def _tau_draws(
    table: _FastTable,
    tau: Array,
    lnG: Array,
    lgV: Array,
    u2: Array,
    v: Array,
    it: np.ndarray,
    s: Array,
    i_lo: int,
    support: Callable[[Array, Array, float], np.ndarray],
    rng: np.random.Generator,
) -> tuple[Array, Array, Array]:
    """Draw tau per drawn (V*, t, sigma) cell from its conditional over the tau nodes.

    Returns the conditional mean and sd of ln G* at the drawn tau node, and tau jittered
    within its cell.
    """
    k = v.size
    var = u2[None, :] + (10.0**s)[:, None] ** 2  # (k, n)
    w = 1.0 / var
    sw = w.sum(axis=1)
    lw = np.empty((tau.size, k))
    abar = np.empty((tau.size, k))
    wtau = _widths(tau)
    for j, tj in enumerate(tau):
        ls = table.shape(lgV, v, it, float(tj))
        e = lnG[None, :] - ls
        swe = np.sum(w * e, axis=1)
        abar[j] = swe / sw
        q = np.sum(w * e * e, axis=1) - swe * abar[j]
        lo = ls[:, i_lo]
        ok = (lo >= 0.0) & (lo <= table.half(float(tj))[it]) & support(v, table.t[it], float(tj)) & np.isfinite(q)
        lw[j] = np.where(ok, -0.5 * q + np.log(wtau[j]), -np.inf)
    cum = np.cumsum(np.exp(lw - np.max(lw, axis=0)), axis=0)
    u = rng.random(k) * cum[-1]
    j = np.minimum(np.sum(cum < u[None, :], axis=0), tau.size - 1)
    cols = np.arange(k)
    taud = tau[j] + (rng.random(k) - 0.5) * wtau[j]
    return abar[j, cols], 1.0 / np.sqrt(sw), taud


PRUNE_POINTS, PRUNE_BINS = 800, 200
"""From PRUNE_POINTS points on, :func:`ln_like_bound`'s scan of a reading with t computes the
exact profile only on the rows a binned lower bound (PRUNE_BINS bins in V) cannot rule out."""
_SLACK = 1e-9
"""Absolute slack (nats) added to the binned bound's intervals and constraints: far above the
few ulp by which one shape value may differ between two array layouts."""


def _rss_floor_rows(reading: str, V: Array, lnG: Array, pts: Array) -> Array:
    """A lower bound on each scan row's -ln likelihood in :func:`ln_like_bound`, from PRUNE_BINS+1 shape values.

    The points, in order of V, fall into PRUNE_BINS bins of consecutive points. Every shape
    h(V) = ln(G/G*) is non-decreasing in V (to a few ulp where it saturates, far inside
    _SLACK; checked over 28 decades of V/V* at the scan's t nodes in
    ``tests/fitting/test_screen_prune.py``), so on bin b it lies in [h at its first point,
    h at the next bin's first point] = m_b +- rho_b. With e = ln G - h, the residual sum of
    squares about the best ln G* splits into the bins' own sums W_b and the between-bin
    sum, and by the triangle inequality for centred (weighted) norms

        W_b >= (S_b - sqrt(n_b) rho_b)_+^2,   between >= (|P y|_w - |rho|_w)_+^2,

    S_b the spread of ln G about its bin mean, y_b = mean ln G - m_b. The side constraints
    use the same shape values at the lowest and highest V with a slack: a row the bound
    rules out is ruled out by the exact profile too (a NaN there is +inf in both). A bound
    that is NaN gives -inf: the row is computed exactly.
    """
    n = lnG.size
    order = np.argsort(V, kind="stable")
    g = lnG[order]
    k = np.round(np.linspace(0, n, PRUNE_BINS + 1)).astype(int)
    edges = np.append(k[:-1], n - 1)
    nb = np.diff(k).astype(float)
    seg = np.repeat(np.arange(PRUNE_BINS), np.diff(k))
    gbar = np.bincount(seg, g, PRUNE_BINS) / nb
    S = np.sqrt(np.bincount(seg, (g - gbar[seg]) ** 2, PRUNE_BINS))
    v, t = pts[:, 0], pts[:, 1]
    with np.errstate(all="ignore"):
        H = log_shape(reading, V[order[edges]], v, t)
        mid = 0.5 * (H[:, :-1] + H[:, 1:])
        rho = 0.5 * np.abs(H[:, 1:] - H[:, :-1]) + _SLACK
        W = np.sum(np.maximum(0.0, S - np.sqrt(nb) * rho) ** 2, axis=1)
        y = gbar - mid
        yc = y - (y @ nb / n)[:, None]
        between = np.maximum(0.0, np.sqrt((yc * yc) @ nb) - np.sqrt((rho * rho) @ nb)) ** 2
        rss = (W + between) * (1.0 - _SLACK)
        out = 0.5 * n * (np.log(np.maximum(rss, 1e-300) / n) + 1.0 + np.log(2 * np.pi))
        if reading == "slow":
            ok = H[:, -1] <= _SLACK
        else:
            ok = (H[:, 0] >= -_SLACK) & (H[:, 0] <= LN10 * t + _SLACK)
    return np.where(ok, np.where(np.isnan(out), -np.inf, out), np.inf)


def _pruned_scan(neg: Callable[[Array], Array], pts: Array, floor: Array, keep: int = 3) -> Array:
    """``neg(pts)`` on the rows that can be among the ``keep`` smallest; +inf on the others.

    ``floor`` is a lower bound of ``neg`` per row. Rows are computed in order of their floor
    (in growing chunks) until the next floor exceeds the keep-th smallest value computed:
    every row left out has a value above it, so the ``keep`` smallest values, their rows and
    the minimum are those of the full scan.
    """
    f = np.full(pts.shape[0], np.inf)
    order = np.argsort(floor, kind="stable")
    pos, chunk = 0, 64
    while pos < order.size and np.isfinite(floor[order[pos]]):
        rows = order[pos : pos + chunk]
        f[rows] = neg(pts[rows])
        pos += rows.size
        chunk *= 2
        done = f[order[:pos]]
        fin = done[np.isfinite(done)]
        if fin.size >= keep and pos < order.size and floor[order[pos]] > np.partition(fin, keep - 1)[keep - 1]:
            break
    return f


def ln_like_bound(
    reading: str,
    V: Array,
    G: Array,
    box_v: tuple[float, float],
    box_t: tuple[float, float] | None = None,
    box_tau: tuple[float, float] | None = None,
) -> float:
    """A reading's largest ln likelihood, cheaply: a screen before its grid posterior.

    With no known per-point uncertainty, ln G* and sigma profile out in closed form: at
    (V*, t) the best ln likelihood is -n/2 (ln(RSS/n) + 1 + ln 2 pi), RSS the residual sum of
    squares about the best ln G*. It is maximised over the (V*, t) points on the reading's
    side (as in :func:`branch_posterior`) of a scan of the boxes, polished by Nelder-Mead
    from the scan's best points (their searches batched). With sigma unbounded and continuous it is at least the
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
    box_tau : (float, float), optional
        Prior range of tau = log10(lam - 1) for "fast" with ``box_t`` (lam on the grid, as in
        :func:`branch_posterior`); None: the scaling limit.

    Returns
    -------
    float
        The largest ln likelihood found, normalised as in :func:`branch_posterior` (nats);
        -inf when no scanned point lies on the reading's side.
    """
    lnG = np.log(np.asarray(G, float))
    V = np.asarray(V, float)
    n = lnG.size
    with_t = reading != "top" and box_t is not None
    i_hi, i_lo = int(np.argmax(V)), int(np.argmin(V))

    with_lam = reading == "fast" and with_t and box_tau is not None

    def neg_of(ls: Array, t: Array | None, half: Array | None = None) -> Array:
        with np.errstate(all="ignore"):
            e = lnG[None, :] - ls
            rss = np.sum((e - e.mean(axis=1, keepdims=True)) ** 2, axis=1)
            out = 0.5 * n * (np.log(np.maximum(rss, 1e-300) / n) + 1.0 + np.log(2 * np.pi))
        if reading == "slow" and with_t:
            out = np.where(ls[:, i_hi] <= 0.0, out, np.inf)
        elif reading == "fast" and with_t:
            lo = ls[:, i_lo]
            top = LN10 * t if half is None else half  # type: ignore[operator]
            out = np.where((lo >= 0.0) & (lo <= top), out, np.inf)
        return np.where(np.isfinite(out), out, np.inf)

    def neg(x: Array) -> Array:
        v, t = x[:, 0], (x[:, 1] if with_t else None)
        with np.errstate(all="ignore"):
            ls = log_shape_lam(V, v, x[:, 1], x[:, 2]) if with_lam else log_shape(reading, V, v, t)
        return neg_of(ls, t, log_half_range(x[:, 1], x[:, 2]) if with_lam else None)

    def neg_rows(x: Array) -> Array:
        """``neg`` at rows of points of the box (the polish: one call per round of its searches).

        For the slow and fast readings with t: the same operations as :func:`log_shape`
        without the model function's input checks (the same bits, less dispatch).
        """
        rows = np.clip(x, lo_b, hi_b)
        if not with_t or with_lam:
            return neg(rows)
        v, t = rows[:, 0], rows[:, 1]
        with np.errstate(all="ignore"):
            Vs = 10.0 ** v[:, None]
            if reading == "fast":
                ls = np.log(limit_unchecked(V[None, :], Vs * 10.0 ** -t[:, None], Vs))
            else:
                ls = np.log(limit_unchecked(V[None, :], Vs, Vs * 10.0 ** t[:, None]))
        return neg_of(ls, t)

    v_scan = np.linspace(*box_v, 201)
    if box_t is not None and with_t:
        t_nodes = np.linspace(box_t[0], box_t[1], N_T)
        vv, tt = np.meshgrid(v_scan, t_nodes, indexing="ij")
        pts = np.column_stack([vv.ravel(), tt.ravel()])
        lo_b, hi_b = np.array([box_v[0], box_t[0]]), np.array([box_v[1], box_t[1]])
    else:
        pts = v_scan[:, None]
        lo_b, hi_b = np.array([box_v[0]]), np.array([box_v[1]])
    if with_lam:  # the scan on the exact-shape table, over the coarse tau nodes of the grid
        assert box_tau is not None
        table = _FastTable(t_nodes, np.log10(V), box_v)
        it = np.tile(np.arange(N_T), v_scan.size)
        tau = np.linspace(box_tau[0], box_tau[1], int(round((box_tau[1] - box_tau[0]) / TAU_STEP)) + 1)
        i, fr = table.locate(np.log10(V), pts[:, 0])
        f = np.concatenate(
            [neg_of(table.gather(it, i, fr, float(tk)), pts[:, 1], table.half(float(tk))[it]) for tk in tau]
        )
        pts = np.column_stack([np.tile(pts, (tau.size, 1)), np.repeat(tau, pts.shape[0])])
        lo_b, hi_b = np.append(lo_b, box_tau[0]), np.append(hi_b, box_tau[1])
    elif with_t and n >= PRUNE_POINTS:
        f = _pruned_scan(neg, pts, _rss_floor_rows(reading, V, lnG, pts))
    else:
        f = neg(pts)
    best = float(np.min(f))
    # stable: among rows of equal value the first, however many rows the scan computed;
    # a bound to 1e-4 nats is ample for a screen with a margin of SCREEN_MARGIN nats
    top3 = [i for i in np.argsort(f, kind="stable")[:3] if np.isfinite(f[i])]
    for r in nelder_mead_many(neg_rows, pts[top3], xatol=1e-4, fatol=1e-4) if top3 else []:
        best = min(best, r.fun)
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
    box_tau: tuple[float, float] | None = None,
    lam_support: tuple[float, float, float] | None = None,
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
    box_tau : tuple of (float, float) or None, optional
        Prior range of tau = log10(lam - 1) of the fast reading (lam on its grid, the exact
        relation); None: the scaling limit (lam -> inf).
    lam_support : tuple of (float, float, float) or None, optional
        The full model's upper bound of log10 Lam and bounds of log10 V0 for the fast reading
        with lam (see :func:`branch_posterior`).

    Returns
    -------
    BranchReadings
        Each reading's posterior and its evidence weight (the weights sum to 1).
    """
    post = {
        r: branch_posterior(
            r,
            V,
            G,
            u_lnG,
            boxes[r][0],
            boxes[r][1],
            boxes[r][2],
            rng,
            box_t=box_t if r != "top" else None,
            box_tau=box_tau if r == "fast" else None,
            lam_support=lam_support if r == "fast" else None,
        )
        for r in READINGS
    }
    lz = np.array([post[r].ln_evidence for r in READINGS])
    w = np.exp(lz - logsumexp(lz))
    return BranchReadings(post, {r: float(x) for r, x in zip(READINGS, w, strict=True)})
