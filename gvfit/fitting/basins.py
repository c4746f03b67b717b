r"""Rival readings of the jump: one sampler per basin of G_c, combined by evidence.

When least squares finds rival optima with distinct transition energies G_c (typically the
"threshold rival" of a window with no slow branch: the points read as the fast branch above
its floor G_c, or as the threshold end of the slow branch with the floor at G0 and G_c above
every point), the DE ensembles of :mod:`gvfit.fitting.sampling` do not cross between them:
started together they sit in different modes and the gate fails on R-hat. Instead:

1. **Basins.** The optima, sorted by G_c, are grouped: optima whose G_c both exceed the
   largest measured G are one reading (the threshold reading, where the data do not see G_c
   at all, only that it lies above the points) and are merged; the others are their own
   basins. The log10 G_c axis is cut at the geometric midpoints between neighbouring basins,
   so the basins *partition* the support (:func:`basins_of`).
2. **One run per piece of a basin.** Each basin's posterior is the full posterior restricted
   to its slice of G_c (``-inf`` outside; the same unnormalised density, so no constant
   differs between basins). A basin holds two arms that the DE move does not connect well
   (lam -> inf, and Lam -> inf with the jump velocity the window does not see running free),
   so it is cut further by that velocity into pieces (:func:`pieces_of`; for the fast reading
   at the lam arm's lower edge read off the start draws, :func:`lam_arm_edge`). Each piece's four
   ensembles start from approximate-posterior draws inside it and run to the gate
   (:func:`gvfit.fitting.sampling.sample`); the pieces of a basin are combined by their
   evidence exactly as the basins are (steps 3 and 4), which is exact wherever the cuts lie.
3. **Evidence.** Z_b, the posterior mass of each slice (up to the common constant), by
   bridge sampling (:func:`gvfit.fitting.scene.bridge_log_ratio`) between the restricted
   posterior and a normal fitted to its draws; its standard error from the spread of the
   estimates of the independent ensembles. The weights are w_b = Z_b / sum Z, with the
   standard error by the delta method.
4. **Combined draws.** Each basin's kept draws enter one pooled chain in proportion to its
   weight (cells of consecutive steps of one walker, 1/(10 W n_ens) of the chain each), so the draws
   are of the whole posterior whichever basins the data favour, wherever the cuts lie: the
   slices partition the support, so sum_b w_b p(. | slice b) is p exactly. A basin of
   weight < :data:`DROP_WEIGHT` is left out of the draws and its entry says so.

The result is final only when every kept basin's run (every kept piece's) passed the gate and
every weight is determined (standard error <= :data:`WEIGHT_SE_MAX`); a basin or piece of weight
below :data:`MINOR_WEIGHT` need not pass (it cannot move the pooled draws' probabilities by more
than their Monte-Carlo error) and its entry says so.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array
from gvfit.fitting.sampling import Gate, GateCriteria, Posterior, sample
from gvfit.fitting.scene import bridge_log_ratio

DROP_WEIGHT = 1e-3
"""A basin whose evidence weight is below this is left out of the combined draws (with a note)."""
MINOR_WEIGHT = 0.005
"""A kept basin or piece whose weight is below this (by two standard errors) need not pass the
gate itself: whatever its own draws, it moves any probability of the pooled draws by at most
its weight, below the Monte-Carlo error of a 2.5 % tail probability at the gate's ESS of 400
(sqrt(0.025 * 0.975 / 400) = 0.008). Its entry says so and names its reasons."""
WEIGHT_SE_MAX = 0.02
"""Weights are 'determined' when every weight's standard error is at most this."""
BRIDGE_DRAWS = 2000
"""Draws of each ensemble (and of the normal) per bridge estimate."""


def log10_g_c(obj: Objective, x: Array) -> Array:
    """log10(G_c / (1 J/m^2)) of each row of ``x`` (G_c = lam G0 where it is not a coordinate).

    Parameters
    ----------
    obj : Objective
        The objective whose coordinates ``x`` are.
    x : numpy.ndarray
        Coordinate vectors, shape (n, k).

    Returns
    -------
    numpy.ndarray
        Shape (n,).
    """
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        p = obj.physical(x)
        g = p["G_c"] if "G_c" in p else p["lam"] * p["G0"]
        return np.log10(g)


def log10_velocity(obj: Objective, x: Array, name: str) -> Array:
    """log10(V / (1 m/s)) of jump velocity ``name`` of each row of ``x``.

    V1 = sqrt(lam) V0 and V2 = sqrt(Lam) V0 where they are not coordinates.

    Parameters
    ----------
    obj : Objective
        The objective whose coordinates ``x`` are.
    x : numpy.ndarray
        Coordinate vectors, shape (n, k).
    name : {"V1", "V2"}
        Which jump velocity.

    Returns
    -------
    numpy.ndarray
        Shape (n,).
    """
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        p = obj.physical(x)
        v = p[name] if name in p else np.sqrt(p["lam" if name == "V1" else "Lam"]) * p["V0"]
        return np.log10(v)


@dataclass(frozen=True)
class Basin:
    """One reading of the jump: a slice lo <= log10 G_c < hi and the optima inside it.

    Attributes
    ----------
    optima : tuple[float, ...]
        G_c of the least-squares optima in the slice, J/m^2, best (lowest cost) first.
    lo : float
        Lower edge of the slice, log10(G_c / (1 J/m^2)); -inf for the lowest basin.
    hi : float
        Upper edge of the slice; +inf for the highest basin.
    threshold : bool
        Whether the basin is the threshold reading (its optima above every measured G).
    cut : str
        The jump velocity ("V1" or "V2") whose range bounds this piece of the slice
        (:func:`pieces_of`); "" for a whole slice.
    cut_lo : float
        Lower edge of the piece, log10(velocity / (1 m/s)); -inf for none.
    cut_hi : float
        Upper edge of the piece; +inf for none.
    """

    optima: tuple[float, ...]
    lo: float
    hi: float
    threshold: bool
    cut: str = ""
    cut_lo: float = -np.inf
    cut_hi: float = np.inf


def basins_of(optima: list[tuple[float, float]], g_max: float) -> list[Basin]:
    """Group rival optima into basins that partition the log10 G_c axis.

    Parameters
    ----------
    optima : list of (float, float)
        (G_c in J/m^2, -2 ln p above the best) of every optimum, the best included.
    g_max : float
        Largest measured G, J/m^2: optima above it are the threshold reading (one basin).

    Returns
    -------
    list of Basin
        Sorted by G_c; adjacent slices share their edge, the outer edges are infinite.
    """
    pts = sorted(optima)
    groups: list[list[tuple[float, float]]] = []
    for gc, d in pts:
        if groups and gc > g_max and groups[-1][-1][0] > g_max:
            groups[-1].append((gc, d))
        else:
            groups.append([(gc, d)])
    out = []
    for i, grp in enumerate(groups):
        lo = -np.inf if i == 0 else 0.5 * (np.log10(groups[i - 1][-1][0]) + np.log10(grp[0][0]))
        hi = np.inf if i == len(groups) - 1 else 0.5 * (np.log10(grp[-1][0]) + np.log10(groups[i + 1][0][0]))
        best_first = tuple(g for g, _ in sorted(grp, key=lambda t: t[1]))
        out.append(Basin(best_first, float(lo), float(hi), bool(grp[0][0] > g_max)))
    return out


class _Slice:
    """The objective's posterior restricted to one basin's slice of G_c (and piece).

    Every attribute but :meth:`log_posterior` is the objective's. In data coordinates the
    slice is a box of the coordinates (log10 G_c and log10 V1 or V2 are coordinates), given
    as ``_support``: the sampler's compiled block then takes it as the support
    (:func:`gvfit.fitting.sampling._block_kernel`). Otherwise ``_fused`` is None and the
    sampler runs its numpy loop, which calls this :meth:`log_posterior`.
    """

    def __init__(self, obj: Objective, basin: Basin) -> None:
        self._obj = obj
        self._basin = basin
        self._fused: Any = None
        self._support: tuple[Array, Array] | None = None
        f = getattr(obj, "_fused", None)
        names = list(getattr(obj, "names", ()))
        if f is not None and getattr(obj, "system", None) == "data" and "G_c" in names:
            lo, hi = np.array(f.lower, dtype=float), np.array(f.upper, dtype=float)
            cols = [(names.index("G_c"), basin.lo, basin.hi)]
            if basin.cut:
                cols.append((names.index(basin.cut), basin.cut_lo, basin.cut_hi))
            for j, a, b in cols:
                lo[j], hi[j] = max(lo[j], a), min(hi[j], b)
            self._fused, self._support = f, (lo, hi)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._obj, name)

    def inside(self, x: Array) -> np.ndarray:
        x = np.atleast_2d(x)
        g = log10_g_c(self._obj, x)
        ok = (g >= self._basin.lo) & (g < self._basin.hi)
        if self._basin.cut:
            v = log10_velocity(self._obj, x, self._basin.cut)
            ok &= (v >= self._basin.cut_lo) & (v < self._basin.cut_hi)
        return ok

    def log_posterior(self, x: Array) -> Array:
        x = np.atleast_2d(np.asarray(x, dtype=float))
        lp = self._obj.log_posterior(x)
        return np.where(self.inside(x), lp, -np.inf)


@dataclass(frozen=True)
class BasinRun:
    """One basin's sampler run and its evidence.

    Attributes
    ----------
    basin : Basin
        The slice sampled.
    run : Posterior
        The run of its four ensembles (restricted to the slice).
    ln_z : float
        ln of the slice's posterior mass, up to the constant common to every basin.
    ln_z_se : float
        Standard error of ``ln_z`` (spread of the ensembles' estimates over sqrt(ensembles)).
    """

    basin: Basin
    run: Posterior
    ln_z: float
    ln_z_se: float


def _evidence(sl: _Slice, run: Posterior, rng: np.random.Generator) -> tuple[float, float]:
    """The slice's ln Z and its standard error, by bridge sampling against a fitted normal."""
    kept = run.chain[run.gate.discard :]
    kept_lp = run.log_prob[run.gate.discard :]
    n_ens, W = run.gate.n_ensembles, run.gate.n_walkers
    k = kept.shape[-1]
    flat = kept.reshape(-1, k)
    mean = flat.mean(axis=0)
    cov = np.cov(flat.T) + 1e-12 * np.eye(k)
    chol = np.linalg.cholesky(cov)
    ln_det = float(np.sum(np.log(np.diag(chol))))

    def ln_q(x: Array) -> Array:
        z = np.linalg.solve(chol, (x - mean).T).T
        return -0.5 * np.sum(z * z, axis=1) - ln_det - 0.5 * k * np.log(2.0 * np.pi)

    per, l1s, l0s = [], [], []
    for e in range(n_ens):
        x = kept[:, e * W : (e + 1) * W].reshape(-1, k)
        lp = kept_lp[:, e * W : (e + 1) * W].reshape(-1)
        pick = np.linspace(0, x.shape[0] - 1, min(BRIDGE_DRAWS, x.shape[0])).astype(int)  # evenly thinned
        l1 = lp[pick] - ln_q(x[pick])
        x0 = mean + rng.standard_normal((BRIDGE_DRAWS, k)) @ chol.T
        with np.errstate(invalid="ignore"):
            l0 = sl.log_posterior(x0) - ln_q(x0)
        l0 = np.where(np.isnan(l0), -np.inf, l0)
        per.append(bridge_log_ratio(l1, l0))
        l1s.append(l1)
        l0s.append(l0)
    ln_z = bridge_log_ratio(np.concatenate(l1s), np.concatenate(l0s))
    se = float(np.std(per, ddof=1) / np.sqrt(n_ens)) if n_ens > 1 else float("nan")
    return float(ln_z), se


FAST_CUTS = (-1.0, -0.75)
"""The fast reading is cut at log10 V1 = log10(lowest measured V) + each of these (:func:`pieces_of`)."""
THRESHOLD_CUTS = (0.0, 0.25, 0.5)
"""The threshold reading is cut at log10 V2 = log10(highest measured V) + each of these (:func:`pieces_of`)."""


def pieces_of(basin: Basin, v_min: float, v_max: float, corner: float | None = None) -> list[Basin]:
    """The basin cut in two by the jump velocity the window does not see.

    A window that sees one branch leaves the far end of the jump free: with no slow branch
    (the fast reading) V1 can lie anywhere below the points, and in the threshold reading (the
    points are the slow branch's threshold end) V2 anywhere above them. Each such basin holds
    two arms that meet at a corner: lam -> inf with that velocity fixed near the points (the
    scaling limit; in the threshold reading G_c, V1 and lam slide together), and Lam -> inf at
    a lam the data fix, with the free velocity running out to where Lam meets its bound. The
    DE move mixes within each arm (its steps are differences of walkers in the same arm) but
    rarely turns the corner, so a run of the whole basin has tau of ~1000 steps; sampled
    apart, each arm mixes in ~150 (``reports/benchmarks/basins.md``). The cut
    :data:`CUT_DECADES` beyond the points (V1 below the lowest V for the fast reading, V2 above
    the highest for the threshold reading) separates the free arm from the rest. Wherever
    it lies, the pieces partition the basin, so their evidence-weighted draws are the basin's
    posterior exactly: only the speed of mixing depends on the cut.

    Parameters
    ----------
    basin : Basin
        The basin.
    v_min : float
        Lowest measured V, m/s.
    v_max : float
        Highest measured V, m/s.
    corner : float or None, optional
        For the fast reading, log10 V1 (m/s) of the lower edge of the lam arm
        (:func:`lam_arm_edge`): the cuts are then placed there and :data:`CORNER_STEP` below
        it instead of at :data:`FAST_CUTS` from the lowest V (the arm's V1 is the scaling
        limit's, which the data place anywhere from a few tenths to more than a decade below
        the lowest V).

    Returns
    -------
    list of Basin
        The pieces, lowest first.
    """
    if basin.threshold:
        cut, at = "V2", [float(np.log10(v_max)) + d for d in THRESHOLD_CUTS]
    elif corner is not None:
        cut, at = "V1", [corner - CORNER_STEP, corner]
    else:
        cut, at = "V1", [float(np.log10(v_min)) + d for d in FAST_CUTS]
    edges = [-np.inf, *sorted(at), np.inf]
    return [replace(basin, cut=cut, cut_lo=lo, cut_hi=hi) for lo, hi in zip(edges[:-1], edges[1:], strict=True)]


CORNER_STEP = max(FAST_CUTS) - min(FAST_CUTS)
"""Width in decades of the fast reading's middle piece, below the lam arm's lower edge (:func:`pieces_of`)."""
CORNER_QUANTILE = 0.05
"""The lam arm's lower edge: this quantile of log10 V1 over its start draws (:func:`lam_arm_edge`)."""
ARM_T_SPAN = 1.5
"""The start draws show a lam arm when t = log10(lam - 1) spans at least this many decades (5-95 %) ..."""
ARM_V1_IQR = 0.5
"""... and log10 V1 of the upper half of t at most this interquartile range (decades)."""


def lam_arm_edge(obj: Objective, x: Array, v_min: float) -> float | None:
    """log10 V1 (m/s) of the lower edge of the fast reading's lam arm, from start draws ``x``.

    The start draws (:func:`gvfit.fitting.start.posterior_draws`) spread lam over the
    interval the prior allows around the least-squares optima; those in the upper half of
    t = log10(lam - 1) lie on the lam arm, whose V1 the data fix (the scaling limit's). Its
    :data:`CORNER_QUANTILE` quantile is where the arm meets the free one (V1 running down at
    a fixed lam). The edge returned is that or the upper fixed cut (:data:`FAST_CUTS`),
    whichever is lower: the cuts must not lie above the arm's lower edge, or the piece below
    them holds the corner and mixes as slowly as the whole basin. No edge (None: the fixed
    cuts) when the draws show no arm: t spanning less than :data:`ARM_T_SPAN` decades (the
    data fix lam) or V1 spread over more than :data:`ARM_V1_IQR`.

    Parameters
    ----------
    obj : Objective
        The objective in data coordinates (``lam`` holds t).
    x : numpy.ndarray
        Start draws inside the basin, shape (n, k).
    v_min : float
        Lowest measured V, m/s.

    Returns
    -------
    float or None
        The edge, or None: no arm (above), lam not sampled, or fewer than 20 draws on the arm.
    """
    if "lam" not in obj.names:  # lam fixed: no lam arm
        return None
    t = x[:, obj.names.index("lam")]
    arm = t >= np.median(t)
    v1 = log10_velocity(obj, x[arm], "V1")
    v1 = v1[np.isfinite(v1)]
    if v1.size < 20:
        return None
    t_span = float(np.quantile(t, 0.95) - np.quantile(t, 0.05))
    v1_iqr = float(np.quantile(v1, 0.75) - np.quantile(v1, 0.25))
    if t_span < ARM_T_SPAN or v1_iqr > ARM_V1_IQR:  # lam is fixed by the data: no lam arm
        return None
    return float(min(np.quantile(v1, CORNER_QUANTILE), np.log10(v_min) + max(FAST_CUTS)))


PIECE_CANDIDATES = 20
"""Candidates per start point of the whole basin when a piece's starts are drawn from them (:func:`_start`)."""


def _start(obj: Objective, basin: Basin, start: Any, rng: np.random.Generator) -> Array:
    """Start points inside a slice or piece: the approximate-posterior draws of ``start``.

    When none of those fall inside a piece (its free arm lies beyond the approximate
    posterior's reach), the whole basin's draws are repeated :data:`PIECE_CANDIDATES` times
    with the cut velocity uniform over the piece's part of its box (the direction the data
    leave free there, as :func:`gvfit.fitting.start.posterior_draws` spreads lam) and resampled
    without replacement in proportion to the posterior.
    """
    sl = _Slice(obj, basin)
    try:
        return np.asarray(start(sl), dtype=float)
    except FitError:
        if not basin.cut:
            raise
    whole = np.asarray(start(_Slice(obj, replace(basin, cut="", cut_lo=-np.inf, cut_hi=np.inf))), dtype=float)
    n = whole.shape[0]
    j = obj.names.index(basin.cut)
    lo, hi = max(float(obj.lower[j]), basin.cut_lo), min(float(obj.upper[j]), basin.cut_hi)
    cand = np.repeat(whole, PIECE_CANDIDATES, axis=0)
    cand[:, j] = lo + (hi - lo) * rng.random(cand.shape[0])
    lp = sl.log_posterior(cand)
    ok = np.nonzero(np.isfinite(lp))[0]
    if ok.size < n:
        raise FitError(f"{ok.size} start candidates inside {_label(basin)}, {n} needed", value=ok.size)
    w = np.exp(lp[ok] - np.max(lp[ok]))
    if np.count_nonzero(w) < n:
        return cand[ok[np.argsort(lp[ok])[-n:]]]
    return cand[rng.choice(ok, size=n, replace=False, p=w / w.sum())]


def _run_slice(
    obj: Objective,
    basin: Basin,
    start: Any,
    rng: np.random.Generator,
    n_ensembles: int,
    min_steps: int,
    max_steps: int,
    criteria: GateCriteria | None,
) -> BasinRun:
    """One slice (or piece) sampled to the gate, with its evidence."""
    sl = _Slice(obj, basin)
    run = sample(sl, _start(obj, basin, start, rng), rng, n_ensembles, min_steps, max_steps, criteria, slide=True)  # type: ignore[arg-type]
    ln_z, se = _evidence(sl, run, rng)
    return BasinRun(basin, run, ln_z, se)


def run_basin(
    obj: Objective,
    basin: Basin,
    start: Any,
    rng: np.random.Generator,
    n_ensembles: int,
    min_steps: int,
    max_steps: int,
    criteria: GateCriteria | None,
) -> BasinRun:
    """Sample one basin's slice to the gate and estimate its evidence.

    A basin of several pieces (:func:`pieces_of`) runs each piece to the gate and returns
    their evidence-weighted combination (:func:`combine`): its ``run`` is then a
    :class:`BasinPosterior` over the pieces, whose gate passes only when every kept piece
    passed and the pieces' weights are determined, and its ln Z is the sum of the pieces'.

    Parameters
    ----------
    obj : Objective
        The full objective.
    basin : Basin
        The slice to sample.
    start : callable
        ``start(sliced_objective) -> (n_ensembles * W, k)`` start points inside the slice.
    rng : numpy.random.Generator
        Source of the random numbers.
    n_ensembles : int
        Independent ensembles.
    min_steps : int
        Steps before the first gate check.
    max_steps : int
        Most steps.
    criteria : GateCriteria or None
        The gate's thresholds.

    Returns
    -------
    BasinRun
        The run and the slice's ln evidence with its standard error.
    """
    data = getattr(obj, "data", None)
    data_coords = getattr(obj, "system", None) == "data" and {"V1", "V2"} <= set(obj.names)
    parts = [basin]
    if data is not None and data_coords:
        v_min, corner = float(np.min(data.V)), None
        if not basin.threshold:
            try:
                corner = lam_arm_edge(obj, np.asarray(start(_Slice(obj, basin)), dtype=float), v_min)
            except FitError:
                corner = None
        parts = pieces_of(basin, v_min, float(np.max(data.V)), corner)
    if len(parts) == 1:
        return _run_slice(obj, basin, start, rng, n_ensembles, min_steps, max_steps, criteria)
    try:
        runs = [_run_slice(obj, p, start, rng, n_ensembles, min_steps, max_steps, criteria) for p in parts]
    except FitError:  # no start draw inside a piece: sample the basin whole
        return _run_slice(obj, basin, start, rng, n_ensembles, min_steps, max_steps, criteria)
    ln_z = np.array([r.ln_z for r in runs])
    total = float(np.logaddexp.reduce(ln_z))
    w = np.exp(ln_z - total)
    se = float(np.sqrt(np.sum((w * np.array([r.ln_z_se for r in runs])) ** 2)))
    return BasinRun(basin, combine(obj, runs), total, se)


def weights(runs: list[BasinRun]) -> tuple[Array, Array]:
    """Evidence weights of the basins and their standard errors (delta method).

    Parameters
    ----------
    runs : list of BasinRun
        Every basin's run.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Weights (summing to 1) and their standard errors.
    """
    ln_z = np.array([r.ln_z for r in runs])
    s = np.array([r.ln_z_se for r in runs])
    w = np.exp(ln_z - np.logaddexp.reduce(ln_z))
    # d ln w_b / d ln Z_c = delta_bc - w_c
    jac = np.eye(w.size) - w[None, :]
    se = w * np.sqrt(np.sum(jac**2 * s[None, :] ** 2, axis=1))
    return w, se


def _summary(obj: Objective, x: Array) -> dict[str, Any]:
    """Median and 68/95 % intervals of G_c, V1, V2 of one basin's draws (those the coordinates give)."""
    p = obj.physical(x)
    if "G_c" not in p and {"G0", "V0", "lam", "Lam"} <= set(p):
        p = {**p, "G_c": p["lam"] * p["G0"], "V1": np.sqrt(p["lam"]) * p["V0"], "V2": np.sqrt(p["Lam"]) * p["V0"]}
    out: dict[str, Any] = {}
    for name, key, unit in (("G_c", "G_c", "J/m^2"), ("V_jump_start", "V1", "m/s"), ("V_jump_end", "V2", "m/s")):
        if key not in p:
            continue
        q = np.quantile(p[key], [0.5, 0.16, 0.84, 0.025, 0.975])
        out[name] = {
            "median": float(q[0]),
            "ci68": [float(q[1]), float(q[2])],
            "ci95": [float(q[3]), float(q[4])],
            "unit": unit,
        }
    return out


@dataclass(frozen=True)
class BasinPosterior(Posterior):
    """Every basin's kept draws pooled by evidence weight into one chain, with the joint gate.

    ``chain``/``log_prob`` are the pooled chain (:func:`_pooled_chain`; burn-in already
    dropped, so ``gate.discard`` is 0), hence :attr:`samples` and everything read from the
    chain (the record's draws, predictions, plots) describe every reading. ``gate`` carries
    the leading basin's tau, R-hat and ESS, passes only when every kept basin's run passed and
    every weight is determined, and lists the failures by basin; each basin's own verdict is in
    :attr:`modes`.

    Attributes
    ----------
    modes : tuple[dict[str, Any], ...]
        One record entry per basin (``diagnostics.mode_weights``).
    runs : tuple[BasinRun, ...]
        Every basin's run.
    """

    modes: tuple[dict[str, Any], ...] = ()
    runs: tuple[BasinRun, ...] = ()


SEGMENTS = 10
"""Each basin's kept chain is cut into this many segments per walker: the pooled chain's cells."""


def _allocate(w: Array, n: int) -> np.ndarray:
    """Integers summing to n, proportional to w (largest remainder)."""
    share = w / w.sum() * n
    out = np.floor(share).astype(int)
    out[np.argsort(out - share)[: n - int(out.sum())]] += 1
    return out


def _pooled_chain(runs: list[BasinRun], cells: np.ndarray) -> tuple[Array, Array]:
    """Chain (SEGMENTS * m, W, k) pooled from the basins' kept chains, cell by cell.

    A cell is m consecutive steps of one walker; ``cells[b]`` of them come from basin b's kept
    chain (evenly spaced among its own). Every run has the same number of walkers; m is the
    shortest kept chain over SEGMENTS.
    """
    used = [i for i in range(len(runs)) if cells[i] > 0]
    m = min(runs[i].run.chain.shape[0] - runs[i].run.gate.discard for i in used) // SEGMENTS
    nw, k = runs[used[0]].run.chain.shape[1:]
    xs, ls = [], []
    for i in used:
        c, lp = runs[i].run.chain[-m * SEGMENTS :], runs[i].run.log_prob[-m * SEGMENTS :]
        cx = c.reshape(SEGMENTS, m, nw, k).transpose(0, 2, 1, 3).reshape(SEGMENTS * nw, m, k)
        cl = lp.reshape(SEGMENTS, m, nw).transpose(0, 2, 1).reshape(SEGMENTS * nw, m)
        pick = np.floor(np.arange(cells[i]) * (SEGMENTS * nw / cells[i])).astype(int)
        xs.append(cx[pick])
        ls.append(cl[pick])
    x = np.concatenate(xs).reshape(SEGMENTS, nw, m, k).transpose(0, 2, 1, 3).reshape(SEGMENTS * m, nw, k)
    lp = np.concatenate(ls).reshape(SEGMENTS, nw, m).transpose(0, 2, 1).reshape(SEGMENTS * m, nw)
    return x, lp


def _label(b: Basin) -> str:
    out = (
        f"threshold reading (G_c above every measured G; optima at {', '.join(f'{g:.3g}' for g in b.optima)} J/m^2)"
        if b.threshold
        else f"G_c ~ {b.optima[0]:.3g} J/m^2"
    )
    if b.cut:
        lo = f"{10.0**b.cut_lo:.3g} m/s <= " if np.isfinite(b.cut_lo) else ""
        hi = f" < {10.0**b.cut_hi:.3g} m/s" if np.isfinite(b.cut_hi) else ""
        out += f", piece {lo}{b.cut}{hi}"
    return out


def _edges(lo: float, hi: float) -> list[float | None]:
    return [None if not np.isfinite(lo) else lo, None if not np.isfinite(hi) else hi]


def combine(obj: Objective, runs: list[BasinRun]) -> BasinPosterior:
    """Evidence-weighted draws of every basin, the per-basin record entries and the joint gate.

    Parameters
    ----------
    obj : Objective
        The full objective (for the per-basin summaries).
    runs : list of BasinRun
        Every basin's run, in the order of :func:`basins_of`.

    Returns
    -------
    BasinPosterior
        The pooled chain of every kept basin (in proportion to its weight) and a gate that passes only when every
        kept basin of weight >= :data:`MINOR_WEIGHT` passed and every weight's standard error is
        <= :data:`WEIGHT_SE_MAX`.
    """
    w, se = weights(runs)
    keep = w >= DROP_WEIGHT
    lead = int(np.argmax(w))
    cells = _allocate(np.where(keep, w, 0.0), SEGMENTS * runs[lead].run.chain.shape[1])
    modes: list[dict[str, Any]] = []
    reasons: list[str] = []
    for i, r in enumerate(runs):
        pool = r.run.samples
        entry: dict[str, Any] = {
            "G_c": float(r.basin.optima[0]),
            "weight": float(w[i]),
            "unit": "J/m^2",
            "weight_se": float(se[i]),
            "ln_evidence": float(r.ln_z - runs[lead].ln_z),
            "ln_evidence_se": float(r.ln_z_se),
            "log10_G_c_slice": _edges(r.basin.lo, r.basin.hi),
            "optima_G_c": list(r.basin.optima),
            "threshold_reading": r.basin.threshold,
            "gate_passed": r.run.gate.passed,
            "n_steps": r.run.gate.n_steps,
            "summaries": _summary(obj, pool),
        }
        if r.basin.cut:
            entry[f"log10_{r.basin.cut}_slice"] = _edges(r.basin.cut_lo, r.basin.cut_hi)
        if isinstance(r.run, BasinPosterior):  # a basin sampled in pieces (pieces_of)
            entry["pieces"] = list(r.run.modes)
        if keep[i]:
            entry["pooled_fraction"] = float(cells[i] / cells.sum())
            if not r.run.gate.passed and w[i] + 2.0 * se[i] < MINOR_WEIGHT:
                entry["note"] = (
                    f"its own run did not pass the gate ({'; '.join(r.run.gate.reasons)}), but its weight "
                    f"{w[i]:.2g} +- {se[i]:.1g} is below {MINOR_WEIGHT:g}: it moves any probability of the "
                    "combined draws by less than their Monte-Carlo error at the gate's ESS"
                )
            elif not r.run.gate.passed:
                pieced = isinstance(r.run, BasinPosterior)  # its reasons name the pieces already
                reasons.extend(why if pieced else f"basin {_label(r.basin)}: {why}" for why in r.run.gate.reasons)
        else:
            entry["pooled_fraction"] = 0.0
            entry["note"] = f"dropped from the combined draws: evidence weight {w[i]:.2g} < {DROP_WEIGHT:g}" + (
                "" if r.run.gate.passed else " (its own run did not pass the gate)"
            )
        modes.append(entry)
    bad = [i for i in range(len(runs)) if keep[i] and not se[i] <= WEIGHT_SE_MAX]
    if bad:
        reasons.append(
            "basin weights not determined: "
            + "; ".join(f"{_label(runs[i].basin)} weight {w[i]:.3f} +- {se[i]:.3f}" for i in bad)
            + f" (standard error > {WEIGHT_SE_MAX:g})"
        )
    lead_run = runs[lead].run
    chain, log_prob = _pooled_chain(runs, cells)
    gate: Gate = replace(
        lead_run.gate, passed=not reasons, reasons=tuple(reasons), discard=0, n_steps=int(chain.shape[0])
    )
    return BasinPosterior(
        names=lead_run.names,
        chain=chain,
        log_prob=log_prob,
        gate=gate,
        seconds=float(sum(r.run.seconds for r in runs)),
        n_evaluations=int(sum(r.run.n_evaluations for r in runs)),
        modes=tuple(modes),
        runs=tuple(runs),
    )
