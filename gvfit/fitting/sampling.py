"""Posterior sampling: independent differential-evolution ensembles and an honest gate.

* **Ensembles.** ``n_ensembles`` (default 4) independent ensembles of ``n_walkers`` walkers
  each, split into two halves that move in turn. The moves, exactly:

  1. **Differential evolution** (ter Braak 2006; emcee's ``DEMove``), every half-step for
     every walker of the moving half: x' = x + g (x_j - x_k) + e with x_j != x_k two walkers
     drawn uniformly from the other half of *its own* ensemble, g = 2.38 / sqrt(2 d) (d the
     number of coordinates) and, with probability 1/10 per walker and half-step, g = 1
     (lets a walker jump between modes the ensemble spans), e ~ N(0, (1e-5)^2) per
     coordinate; Metropolis accept/reject.
  2. **Prior redraw** (data coordinates only), at the start of every third step
     (steps 2, 5, 8, ...), for all walkers at once, of one coordinate in turn
     t = log10(lam - 1), log10 V1, log10 V2 (those that are sampled): t' uniform on the
     interval the bounds allow at the walker's (G_c, V1, V2), V1' or V2' uniform on its box.
     These are independence Metropolis moves whose proposal density is the same at x and
     x', so the acceptance is the posterior ratio. Where the data leave a direction to the
     prior (lam in a lab window, V2 without a fast branch, V1 without a slow one) it is
     crossed in one step instead of a random walk over decades.

  3. **Lam slide** (only with ``slide=True``, :func:`_slide_lam`), at the start of every
     step divisible by 3, for all walkers: t' uniform on its box with G0 = G_c/lam and
     V0 = V1/sqrt(lam) kept (log10 G_c and log10 V1 move with log10 lam), an independence
     proposal of unit Jacobian, accepted by the posterior ratio. It crosses the ridge of the
     threshold reading of rival optima (:mod:`gvfit.fitting.basins`).

  No other move is used (no snooker, no stretch, no KDE). The ensembles never share
  walkers, so their agreement is evidence of convergence (R-hat over ensembles), which it
  is not for groups of coupled walkers of one ensemble.
* **Vectorised, then compiled.** The random numbers of up to :data:`BLOCK` steps are drawn
  in one numpy call per kind (:func:`_draw_block`). With the fused log-posterior compiled
  (:mod:`gvfit.fitting.fused`), the whole block of steps (redraws and both half-steps of
  every ensemble) then runs as one compiled loop on those numbers
  (:func:`gvfit.fitting._fused_numba.de_block`), so a step costs its log-posterior
  evaluations and no Python; from :data:`THREADS_MIN_POINTS` data points on, each half-step's
  moving walkers (and each redraw's walkers) run in numba's threads (``de_block_threads``;
  each proposal reads only the other half and its own numbers, so the chain is the same);
  otherwise the numpy loop :func:`_de_block_python` runs, which
  evaluates every moving walker of every ensemble in one :meth:`Objective.log_posterior`
  call. Both consume the same numbers in the same order: same seed, same chain (to
  rounding: the t interval of the lam redraw is computed by numpy in one and by the C
  library in the other; tested in ``tests/fitting/test_sampling_block.py``). With the lam
  slide the block is cut at each sliding step: the slide runs in numpy, the steps up to the
  next one compiled (:func:`_with_slides`); an objective restricted to a box of its
  coordinates (a basin's slice, :mod:`gvfit.fitting.basins`) gives the kernel that box as
  its support (``tests/fitting/test_basin_block.py``).
* **Why not emcee.** The same 4 independent ensembles run through
  ``emcee.EnsembleSampler(vectorize=True, moves=[(DEMove(), 0.8), (DESnookerMove(), 0.2)])``,
  one sampler per ensemble (emcee cannot batch the walkers of independent samplers into one
  call, so it evaluates 6 walkers per call where this sampler evaluates 24, and its Python
  overhead per step exceeds the compiled log-posterior's cost), take 16x more wall time per
  effective sample (median over 4 SYNTHETIC lab-window sets x 2 repeats, range 9-53x; same
  posterior, starts, walkers, steps and ESS estimator; ``scripts/bench_sampler_choice.py``,
  ``reports/benchmarks/sampler_choice.json``). The rule set before measuring was to switch
  at <= 1.25x, so this sampler is kept; emcee's DE move is the reference it follows.
* **Starts** come from draws of an approximate posterior (:func:`gvfit.fitting.start.posterior_draws`),
  never from a Laplace ball around a degenerate optimum.
* **Gate** (:class:`GateCriteria`, :func:`evaluate_gate`): burn-in of 5 tau discarded; the kept
  chain must be >= 30 tau (see :class:`GateCriteria`); for *every* sampled coordinate the
  rank-normalised split-R-hat (bulk and folded, Vehtari et al. 2021) over the ensembles
  <= 1.01 and the bulk and tail ESS >= 400 (both on the kept chain thinned by a quarter of
  the smallest tau, :data:`GATE_THIN_TAU`); every walker must have spent its kept chain in
  the bulk (a walker whose median ln p lies below the bulk's 0.01 % level is *stranded* and
  named); the walkers must not be parked in rival readings of the window that they never
  leave (:func:`split_readings`: walker medians of log10 G_c in groups > 1 decade apart and
  fewer crossings than walkers; the shares are then the starts', whatever R-hat says);
  acceptance within bounds. Directions the data leave to the prior are gated like
  the others: passing means they were explored. Otherwise the chain is extended up to
  ``max_steps``; a chain that still fails carries the reasons and is never reported final.
  An intermediate check whose kept chain is already shorter than 30 tau stops there (the
  gate fails whatever the rest says) and the chain is extended; the last check is complete.
  An extension at most doubles the chain. When two successive checks, both after at least
  :data:`STALL_MIN_FRACTION` of ``max_steps``, find that the chain would need more than
  :data:`STALL_FACTOR` times ``max_steps`` to hold 30 tau (tau from the chain so far, which
  underestimates a tau still growing), the gate cannot be met within the cap: the run stops
  there with a complete check and says so by name (typically ensembles parked in rival
  modes that the moves do not connect) rather than running on to ``max_steps``. Likewise
  when, after :data:`STALL_RHAT_FRACTION` of ``max_steps``, two successive complete checks
  find the ensembles disagreeing by rank split-R-hat > :data:`STALL_RHAT` (ensembles in
  different modes of the posterior), or the walkers parked in rival readings.
* Randomness comes from one seeded ``numpy.random.Generator``: same seed, same chain.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from gvfit.fitting.diagnostics import autocorr_time, ess_tail, rhat_and_ess_bulk
from gvfit.fitting.errors import FitError
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array
from gvfit.fitting.special import chi2_isf

MAX_STEPS = 30000
"""Default cap on steps per walker, the same for ``gvfit.fit``, ``fit_joint``, the batch and the CLI."""

STALL_FACTOR = 1.0
"""Stop early when the steps the gate needs exceed this multiple of ``max_steps`` at two
successive checks."""
STALL_MIN_FRACTION = 0.1
"""... judged only once the chain has run this fraction of ``max_steps`` (and min_steps)."""
STALL_RHAT = 1.2
"""Ensembles whose rank split-R-hat exceeds this at two successive complete checks (after
STALL_RHAT_FRACTION of the cap) sit in different modes: the run stops."""
STALL_RHAT_FRACTION = 0.2
"""... judged only once the chain has run this fraction of ``max_steps`` (and min_steps)."""
GATE_THIN_TAU = 4.0
"""R-hat and ESS are computed on the kept chain thinned by the smallest tau over this (and
to at most ~1000 steps per walker). Draws closer than a quarter of the autocorrelation time
carry little information of their own: thinned so, the ESS of an AR(1) chain is 2 % below
that of every draw at tau = 20, and their cost (ranks of every draw) falls by the factor."""


@dataclass(frozen=True)
class GateCriteria:
    """Thresholds of the convergence gate (defaults follow emcee's and Stan's advice).

    Attributes
    ----------
    min_tau_multiple : float
        Kept chain length over the largest integrated autocorrelation time. emcee's docs ask for 50 tau from a single
        ensemble, whose only convergence check is tau itself; here four independent ensembles must also agree (rank
        R-hat <= 1.01) with bulk and tail ESS >= 400, which do not rely on the tau estimate, so 30 tau suffices for that
        estimate.
    burn_tau_multiple : float
        Burn-in discarded, in units of the largest integrated autocorrelation time.
    max_rhat : float
        Rank-normalised split-R-hat threshold of Vehtari et al. (2021), over ensembles.
    min_ess : float
        Bulk and tail ESS per coordinate (Vehtari et al. 2021: 100 per chain, 4 chains).
    min_acceptance : float
        Lowest mean acceptance fraction accepted.
    max_acceptance : float
        Highest mean acceptance fraction accepted.
    stranded_p : float
        A walker whose median ln p is below the bulk's level of posterior mass stranded_p (chi-square with k dof) is
        stranded.
    """

    min_tau_multiple: float = 30.0
    burn_tau_multiple: float = 5.0
    max_rhat: float = 1.01
    min_ess: float = 400.0
    min_acceptance: float = 0.1
    max_acceptance: float = 0.9
    stranded_p: float = 1e-4


@dataclass(frozen=True)
class Gate:
    """The gate's verdict and the numbers it was made from.

    Attributes
    ----------
    passed : bool
        Whether every criterion holds.
    reasons : tuple[str, ...]
        One sentence per criterion that failed (empty when passed).
    tau : dict[str, float]
        Integrated autocorrelation time of each coordinate, steps.
    ess : dict[str, float]
        Bulk effective sample size of each coordinate.
    ess_tail : dict[str, float]
        Tail effective sample size of each coordinate.
    rhat : dict[str, float]
        Rank-normalised split-R-hat of each coordinate, over ensembles.
    acceptance : float
        Mean acceptance fraction over the walkers.
    n_steps : int
        Steps run per walker.
    discard : int
        Burn-in steps discarded per walker.
    n_walkers : int
        Walkers per ensemble.
    n_ensembles : int
        Number of independent ensembles.
    stranded : tuple[str, ...]
        Walkers whose median ln p lies below the bulk (see ``GateCriteria.stranded_p``).
    """

    passed: bool
    reasons: tuple[str, ...]
    tau: dict[str, float]
    ess: dict[str, float]
    ess_tail: dict[str, float]
    rhat: dict[str, float]
    acceptance: float
    n_steps: int
    discard: int
    n_walkers: int
    n_ensembles: int
    stranded: tuple[str, ...]


@dataclass(frozen=True)
class Posterior:
    """A run: chain (steps, ensembles * walkers, k), its log-probabilities, the gate.

    Attributes
    ----------
    names : tuple[str, ...]
        Names of the sampled coordinates, in the chain's last axis order.
    chain : Array
        Coordinates per step and walker, shape (steps, ensembles * walkers, k).
    log_prob : Array
        ln posterior per step and walker, shape (steps, ensembles * walkers).
    gate : Gate
        The convergence gate's verdict.
    seconds : float
        Wall time of the run, s.
    n_evaluations : int
        Number of log-posterior evaluations (walker moves) made.
    """

    names: tuple[str, ...]
    chain: Array
    log_prob: Array
    gate: Gate
    seconds: float
    n_evaluations: int

    @property
    def samples(self) -> Array:
        """Kept samples (burn-in discarded), flattened, shape (n, k)."""
        return self.chain[self.gate.discard :].reshape(-1, self.chain.shape[-1])

    @property
    def samples_log_prob(self) -> Array:
        """Log-probabilities of :attr:`samples`."""
        return self.log_prob[self.gate.discard :].reshape(-1)


BLOCK = 256
"""Steps whose random numbers are drawn in one call per kind (bounds their memory)."""


@dataclass(frozen=True)
class _Draws:
    """The random numbers of one block of steps (see :func:`_draw_block`)."""

    jj: tuple[Array, Array]
    """Partners (nb, movers, 2) of each half, walker indices."""
    g: tuple[Array, Array]
    jitter: tuple[Array, Array]
    log_u: tuple[Array, Array]
    red_col: np.ndarray
    """Column redrawn at each step of the block (nb,), -1 for none."""
    red_lam: np.ndarray
    """Whether that column is t = log10(lam - 1) (its interval depends on the walker)."""
    red_u: Array
    red_log_u: Array
    slide_u: Array | None = None
    """Slides of lam at fixed G0, V0 (steps % 3 == 0; :func:`_slide_lam`), uniforms (n_slide, walkers)."""
    slide_log_u: Array | None = None
    slide_at: np.ndarray | None = None
    """Whether step i of the block slides lam (steps % 3 == 0)."""


def _draw_block(
    rng: np.random.Generator,
    b0: int,
    nb: int,
    halves: list[Array],
    base: Array,
    n_ens: int,
    k: int,
    nw: int,
    redraw: list[int],
    j_lam: int,
    slide: bool = False,
) -> _Draws:
    """Draw the random numbers of steps b0 .. b0 + nb - 1 (same calls, same order, any backend).

    ``slide``: also the numbers of the lam slides (drawn last, so the others are unchanged).
    """
    g0 = 2.38 / np.sqrt(2.0 * k)
    jj, gs, jit, lu = [], [], [], []
    for h in (0, 1):
        # partners j, k from the other half of the walker's own ensemble, j != k
        other = halves[1 - h]
        m = halves[h].size
        pick = rng.integers(0, other.size, size=(nb, n_ens, m, 2))
        same = pick[..., 0] == pick[..., 1]
        pick[..., 1] = np.where(same, (pick[..., 1] + 1) % other.size, pick[..., 1])
        jj.append(np.ascontiguousarray((base[None, :, :, None] + other[pick]).reshape(nb, n_ens * m, 2)))
        gs.append(np.where(rng.random((nb, n_ens * m)) < 0.1, 1.0, g0))
        jit.append(1e-5 * rng.standard_normal((nb, n_ens * m, k)))
        lu.append(np.log(rng.random((nb, n_ens * m))))
    steps = np.arange(b0, b0 + nb)
    red_col = np.full(nb, -1, dtype=np.int64)
    if redraw:
        at = steps % 3 == 2
        red_col[at] = np.asarray(redraw, dtype=np.int64)[(steps[at] // 3) % len(redraw)]
    n_red = int(np.sum(red_col >= 0))
    red_u = rng.random((n_red, nw))
    red_log_u = np.log(rng.random((n_red, nw)))
    slide_u = slide_log_u = slide_at = None
    if slide:
        slide_at = steps % 3 == 0
        n_slide = int(np.sum(slide_at))
        slide_u = rng.random((n_slide, nw))
        slide_log_u = np.log(rng.random((n_slide, nw)))
    return _Draws(
        (jj[0], jj[1]),
        (gs[0], gs[1]),
        (jit[0], jit[1]),
        (lu[0], lu[1]),
        red_col,
        red_col == j_lam,
        red_u,
        red_log_u,
        slide_u,
        slide_log_u,
        slide_at,
    )


def _slide_lam(obj: Objective, x: Array, u: Array) -> Array:
    """Proposal: t = log10(lam - 1) uniform on its box, G0 = G_c/lam and V0 = V1/sqrt(lam) kept.

    In the data coordinates log10 G_c and log10 V1 move with log10 lam (by 1 and 1/2 times its
    change). The map from (log10 G_c - log10 lam, log10 V1 - log10 lam / 2, t, ...) to the data
    coordinates is a shear of unit Jacobian, and t' does not depend on t, so the move is an
    independence proposal of equal density both ways: its acceptance is the posterior ratio.
    It crosses the ridge of the threshold reading (the points are the slow branch's threshold
    end: the data see G0 and V0, not lam, so G_c = lam G0 and V1 run along it together), which
    neither the DE move nor the redraws at fixed G_c cross.
    """
    j_g, j_1, j_t = (obj.names.index(n) for n in ("G_c", "V1", "lam"))
    t_new = obj.lower[j_t] + (obj.upper[j_t] - obj.lower[j_t]) * u
    d = np.log10(1.0 + 10.0**t_new) - np.log10(1.0 + 10.0 ** x[:, j_t])
    prop = x.copy()
    prop[:, j_g] += d
    prop[:, j_1] += 0.5 * d
    prop[:, j_t] = t_new
    return prop


def _accept(x: Array, lp: Array, prop: Array, lp_new: Array, log_u: Array) -> int:
    """Metropolis step of every walker at once, for a proposal of equal density both ways.

    Walker i moves to ``prop[i]`` when log_u[i] < lp_new[i] - lp[i]; x and lp are updated in
    place. Returns the evaluations made (one per walker).
    """
    ok = log_u < lp_new - lp
    x[ok] = prop[ok]
    lp[ok] = lp_new[ok]
    return x.shape[0]


def _de_block_python(
    obj: Objective, x: Array, lp: Array, acc: Array, chain: Array, lps: Array, movers: list[Array], d: _Draws
) -> int:
    """One block of steps in numpy (the reference loop); x, lp, acc updated in place; returns evaluations."""
    lower, upper = obj.lower, obj.upper
    log_posterior = obj.log_posterior
    n_eval = 0
    r = 0
    q = 0
    for i in range(chain.shape[0]):
        if d.slide_u is not None and d.slide_log_u is not None and d.slide_at is not None and d.slide_at[i]:
            prop = _slide_lam(obj, x, d.slide_u[q])
            n_eval += _accept(x, lp, prop, log_posterior(prop), d.slide_log_u[q])
            q += 1
        j = int(d.red_col[i])
        if j >= 0:
            prop = x.copy()
            if d.red_lam[i]:
                t_lo, t_hi = obj.coords.lam_interval(x)
                prop[:, j] = t_lo + (t_hi - t_lo) * d.red_u[r]
            else:
                prop[:, j] = lower[j] + (upper[j] - lower[j]) * d.red_u[r]
            # independence proposals whose density is the same at x and x' (the interval of t
            # depends only on G_c, V1, V2, unchanged; the box of V1/V2 is fixed)
            n_eval += _accept(x, lp, prop, log_posterior(prop), d.red_log_u[r])
            r += 1
        for h in (0, 1):
            idx = movers[h]
            jj, g, jitter, log_u = d.jj[h][i], d.g[h][i], d.jitter[h][i], d.log_u[h][i]
            prop = x[idx] + g[:, None] * (x[jj[:, 0]] - x[jj[:, 1]]) + jitter
            lp_new = log_posterior(prop)
            n_eval += idx.size
            ok = log_u < lp_new - lp[idx]
            moved = idx[ok]
            x[moved] = prop[ok]
            lp[moved] = lp_new[ok]
            acc[moved] += 1
        chain[i] = x
        lps[i] = lp
    return n_eval


_THREADS_LOCK = threading.Lock()

THREADS_MIN_POINTS = 400
"""Data points from which the compiled block runs each half-step's walkers in threads
(:data:`gvfit.fitting._fused_numba.de_block_threads`; the same chain). Below it a walker's
evaluation is too short to pay for handing the walkers to threads."""


def _block_kernel(obj: Objective) -> Any:
    """The compiled block loop bound to ``obj``'s fused constants, or None (then numpy runs).

    An objective without fused constants (any object with the Objective's sampling methods,
    e.g. a test target) runs the numpy loop.
    """
    from gvfit.fitting import fused

    f = getattr(obj, "_fused", None)
    if f is None or fused.compiled() is None:
        return None
    # an objective restricted to a box inside its own (a basin's slice in data coordinates,
    # gvfit.fitting.basins) gives that box as its support
    support = getattr(obj, "_support", None)
    lower, upper = (f.lower, f.upper) if support is None else support
    from gvfit.fitting import _fused_numba
    from gvfit.model._kernel import lean_cache

    serial = lean_cache(_fused_numba.de_block)  # cached machine code loads without numba's context refresh
    # a half-step's moving walkers run in threads when each has enough points to evaluate
    threaded = lean_cache(_fused_numba.de_block_threads) if f.V.shape[0] >= THREADS_MIN_POINTS else None
    consts = f.kernel_args(lower, upper)
    box_lo = np.ascontiguousarray(obj.lower, dtype=float)
    box_hi = np.ascontiguousarray(obj.upper, dtype=float)

    def run(x: Array, lp: Array, acc: Array, chain: Array, lps: Array, movers: list[Array], d: _Draws) -> int:
        # numba's thread pool takes one caller at a time (its workqueue layer aborts the process
        # on concurrent use, e.g. fits in threads of one Dask worker): a second caller runs the
        # serial loop, which gives the same chain
        use_threads = threaded is not None and _THREADS_LOCK.acquire(blocking=False)
        try:
            return _call(threaded if use_threads else serial, x, lp, acc, chain, lps, movers, d)
        finally:
            if use_threads:
                _THREADS_LOCK.release()

    def _call(
        de_block: Any, x: Array, lp: Array, acc: Array, chain: Array, lps: Array, movers: list[Array], d: _Draws
    ) -> int:
        return int(
            de_block(
                x,
                lp,
                acc,
                chain,
                lps,
                movers[0],
                movers[1],
                d.jj[0],
                d.g[0],
                d.jitter[0],
                d.log_u[0],
                d.jj[1],
                d.g[1],
                d.jitter[1],
                d.log_u[1],
                d.red_col,
                d.red_lam,
                d.red_u,
                d.red_log_u,
                box_lo,
                box_hi,
                *consts,
            )
        )

    return run


def _with_slides(
    obj: Objective,
    kernel: Any,
    x: Array,
    lp: Array,
    acc: Array,
    chain: Array,
    lps: Array,
    movers: list[Array],
    d: _Draws,
) -> int:
    """A block with lam slides: each slide in numpy, the steps between them compiled.

    The slide of step i comes first in that step (as in :func:`_de_block_python`), so the
    block is cut at every sliding step: slide, then the compiled kernel runs that step's
    redraw and DE half-steps and those of the following steps up to the next slide, on the
    same random numbers. Same moves in the same order: the same chain as the numpy loop to
    rounding. Returns the kernel's status (0 ok; 1 an input outside the model's domain).
    """
    assert d.slide_at is not None and d.slide_u is not None and d.slide_log_u is not None
    nb = chain.shape[0]
    starts = np.nonzero(d.slide_at)[0]
    edges = sorted({0, *starts.tolist(), nb})
    r = 0
    q = 0
    for i, j in zip(edges[:-1], edges[1:], strict=True):
        if d.slide_at[i]:
            prop = _slide_lam(obj, x, d.slide_u[q])
            _accept(x, lp, prop, obj.log_posterior(prop), d.slide_log_u[q])
            q += 1
        n_red = int(np.sum(d.red_col[i:j] >= 0))
        sub = _Draws(
            (d.jj[0][i:j], d.jj[1][i:j]),
            (d.g[0][i:j], d.g[1][i:j]),
            (d.jitter[0][i:j], d.jitter[1][i:j]),
            (d.log_u[0][i:j], d.log_u[1][i:j]),
            d.red_col[i:j],
            d.red_lam[i:j],
            d.red_u[r : r + n_red],
            d.red_log_u[r : r + n_red],
        )
        r += n_red
        if kernel(x, lp, acc, chain[i:j], lps[i:j], movers, sub) != 0:
            return 1
    return 0


def _de_steps(
    obj: Objective,
    x: Array,
    lp: Array,
    n_steps: int,
    n_ens: int,
    rng: np.random.Generator,
    backend: Literal["auto", "numpy"] = "auto",
    slide: bool = False,
) -> tuple[Array, Array, Array, int]:
    """Advance (n_ens * W, k) walkers n_steps; returns chain, log_prob, accepted, evaluations.

    The random numbers of up to :data:`BLOCK` steps are drawn together (partners, g, jitter,
    acceptance uniforms, redraws; :func:`_draw_block`). With the fused log-posterior compiled
    (``backend`` "auto"), each block then runs as one compiled loop
    (:func:`gvfit.fitting._fused_numba.de_block`: the same moves on the same random numbers,
    so the same chain as the numpy loop :func:`_de_block_python` to rounding); otherwise, or
    when the compiled loop meets an input outside the model's domain, the numpy loop runs the
    block from its start (and raises the model's error).
    """
    nw, k = x.shape
    W = nw // n_ens
    half = W // 2
    chain = np.empty((n_steps, nw, k))
    lps = np.empty((n_steps, nw))
    acc = np.zeros(nw)
    n_eval = 0
    base = (np.arange(n_ens) * W)[:, None]
    halves = [np.arange(half), np.arange(half, W)]
    movers = [np.ascontiguousarray((base + h[None, :]).ravel()) for h in halves]  # ensemble-major
    redraw = [obj.names.index(n) for n in ("lam", "V1", "V2") if obj.system == "data" and n in obj.names]
    j_lam = obj.names.index("lam") if "lam" in obj.names else -2
    slide = slide and obj.system == "data" and all(n in obj.names for n in ("G_c", "V1", "lam"))
    kernel = _block_kernel(obj) if backend == "auto" else None
    x = np.ascontiguousarray(x, dtype=float)
    lp = np.ascontiguousarray(lp, dtype=float)
    for b0 in range(0, n_steps, BLOCK):
        nb = min(BLOCK, n_steps - b0)
        d = _draw_block(rng, b0, nb, halves, base, n_ens, k, nw, redraw, j_lam, slide)
        c, lc = chain[b0 : b0 + nb], lps[b0 : b0 + nb]
        if kernel is not None:
            x0, lp0, acc0 = x.copy(), lp.copy(), acc.copy()
            status = (
                _with_slides(obj, kernel, x, lp, acc, c, lc, movers, d)
                if slide
                else kernel(x, lp, acc, c, lc, movers, d)
            )
            if status == 0:
                n_eval += nb * (movers[0].size + movers[1].size) + d.red_u.size
                n_eval += 0 if d.slide_u is None else d.slide_u.size
                continue
            x[:], lp[:], acc[:] = x0, lp0, acc0
        n_eval += _de_block_python(obj, x, lp, acc, c, lc, movers, d)
    return chain, lps, acc, n_eval


def _ensemble_chains(kept: Array, n_ens: int) -> Array:
    """(ensembles, steps * walkers, k): each ensemble's walkers pooled, time-major."""
    steps, nw, k = kept.shape
    W = nw // n_ens
    x = kept.reshape(steps, n_ens, W, k)
    return np.transpose(x, (1, 0, 2, 3)).reshape(n_ens, steps * W, k)


def _walker_name(i: int, W: int) -> str:
    return f"walker {i % W} of ensemble {i // W}"


SPLIT_DECADES = 1.0
"""Walkers whose medians of log10 G_c fall into groups this many decades apart sit in
different readings of the window (:func:`split_readings`)."""
SPLIT_CROSSINGS = 1.0
"""... and they do not move between them when the kept chain crosses the gap fewer than
this many times per walker in all."""
SPLIT_REASON = "the walkers sit in two readings of the window that they do not move between"


def split_readings(obj: Objective, kept: Array, n_ens: int) -> str | None:
    """Why the walkers describe no single posterior: they sit in rival readings they never leave.

    A window that sees one branch and its end (the threshold, or the top of the fast branch)
    has two readings in the full model, e.g. the floor G_c of the fast branch with lam large,
    or the threshold G0 with the slow branch rising to a G_c above every point. They lie
    decades apart in G_c, and neither the DE move nor the redraws at fixed G_c cross between
    them, so each walker stays where it started: the share of walkers in each reading is the
    starts', not the evidence, and running longer does not change it. R-hat sees this only
    when the ensembles happen to hold unequal shares. Data coordinates only (log10 G_c is a
    coordinate); None when the walkers are not split.

    Parameters
    ----------
    obj : Objective
        The objective sampled.
    kept : numpy.ndarray
        Kept chain, shape (steps, n_ens * W, k).
    n_ens : int
        Number of ensembles.

    Returns
    -------
    str or None
        The reason, naming each reading's G_c and walkers and the crossings; None if not split.
    """
    if getattr(obj, "system", None) != "data" or "G_c" not in obj.names or kept.shape[0] < 2:
        return None
    g = kept[:, :, obj.names.index("G_c")]
    med = np.median(g[kept.shape[0] // 2 :], axis=0)
    s = np.sort(med)
    i = int(np.argmax(np.diff(s)))
    if not s[i + 1] - s[i] > SPLIT_DECADES:
        return None
    cut = 0.5 * (s[i] + s[i + 1])
    above = g > cut
    crossings = int(np.sum(above[1:] != above[:-1]))
    if crossings >= SPLIT_CROSSINGS * g.shape[1]:
        return None
    W = g.shape[1] // n_ens
    hi = med > cut
    per = ", ".join(str(int(np.sum(hi[e * W : (e + 1) * W]))) for e in range(n_ens))
    g_lo, g_hi = (float(10.0 ** np.median(g[m])) for m in (~above, above))
    return (
        f"{SPLIT_REASON}: G_c ~ {g_lo:.3g} "
        f"J/m^2 ({int(np.sum(~hi))} walkers) and G_c ~ {g_hi:.3g} J/m^2 ({int(np.sum(hi))} walkers; per "
        f"ensemble {per}), {crossings} crossings in {g.shape[0]} steps of {g.shape[1]} walkers; the shares "
        "are those of the starts, not the evidence, so the intervals describe neither reading. The data do "
        "not settle which side of the jump the points lie on: a point beyond the lowest or highest G "
        "measured, or a DMA value of lam, would"
    )


def evaluate_gate(
    obj: Objective,
    chain: Array,
    log_prob: Array,
    acceptance: Array,
    n_ens: int,
    criteria: GateCriteria,
    quick: bool = False,
) -> Gate:
    """The gate's verdict on a chain (steps, n_ens * W, k) (see the module docstring).

    ``quick``: when the kept chain is already too short for the tau rule (the gate fails
    whatever the rest says), stop there and return that verdict without R-hat, ESS and the
    walker check (the sampler then extends the chain; the final verdict is always complete).

    Parameters
    ----------
    obj : Objective
        The objective sampled (its coordinates name the parameters in the verdict).
    chain : numpy.ndarray
        Samples, shape (steps, n_ens * W, k), walkers ensemble-major.
    log_prob : numpy.ndarray
        ln posterior of each sample, shape (steps, n_ens * W).
    acceptance : numpy.ndarray
        Acceptance fraction of each walker, shape (n_ens * W,).
    n_ens : int
        Number of independent ensembles.
    criteria : GateCriteria
        The thresholds (burn-in and length in tau, R-hat, ESS, stuck walkers).
    quick : bool, optional
        Stop at a failing length rule without the other diagnostics.

    Returns
    -------
    Gate
        The verdict with burn-in, tau, R-hat, ESS and the reasons it failed.
    """
    n, nw, k = chain.shape
    W = nw // n_ens
    with np.errstate(invalid="ignore", divide="ignore"):
        tau0 = autocorr_time(chain[n // 2 :])
    discard = int(min(n // 2, np.ceil(criteria.burn_tau_multiple * np.nanmax(np.append(tau0, 1.0)))))
    kept, kept_lp = chain[discard:], log_prob[discard:]
    tau = autocorr_time(kept)
    # R-hat and ESS on the chain thinned by a quarter of the smallest tau (keeping >= 100
    # steps per walker: a chain shorter than 25 tau fails the length rule anyway), and to at
    # most ~1000 steps per walker: thinning by less than tau loses little the diagnostics
    # need (GATE_THIN_TAU) and bounds their cost
    tau_ok = tau[np.isfinite(tau)]
    by_tau = min(int(np.min(tau_ok) / GATE_THIN_TAU), kept.shape[0] // 100) if tau_ok.size else 1
    thin = max(1, kept.shape[0] // 1000, by_tau)
    kept_d = kept[::thin]
    reasons: list[str] = []
    need = criteria.min_tau_multiple * float(np.max(tau))
    if not np.all(np.isfinite(tau)):
        bad = [nm for nm, t in zip(obj.names, tau, strict=True) if not np.isfinite(t)]
        reasons.append(f"autocorrelation time not finite for {bad} (walkers not moving)")
    elif kept.shape[0] < need:
        reasons.append(f"kept chain {kept.shape[0]} steps < {criteria.min_tau_multiple:g} tau = {need:.0f}")
    if quick and reasons:
        return Gate(
            passed=False,
            reasons=tuple(reasons),
            tau={nm: float(t) for nm, t in zip(obj.names, tau, strict=True)},
            ess={},
            ess_tail={},
            rhat={},
            acceptance=float(np.mean(acceptance)),
            n_steps=n,
            discard=discard,
            n_walkers=W,
            n_ensembles=n_ens,
            stranded=(),
        )
    per = np.transpose(kept_d, (1, 0, 2))  # (walkers, steps, k)
    # rank R-hat over the ensembles (each ensemble's walkers pooled) and bulk ESS over walkers
    both = [rhat_and_ess_bulk(kept_d[:, :, j], n_ens) for j in range(k)]
    rhat = {nm: b[0] for nm, b in zip(obj.names, both, strict=True)}
    ess = {nm: b[1] for nm, b in zip(obj.names, both, strict=True)}
    tail = {nm: ess_tail(per[:, :, j]) for j, nm in enumerate(obj.names)}
    for nm in obj.names:
        if not rhat[nm] <= criteria.max_rhat:
            reasons.append(f"rank split-R-hat of {nm} over {n_ens} ensembles = {rhat[nm]:.4f} > {criteria.max_rhat}")
        if not ess[nm] >= criteria.min_ess:
            reasons.append(f"bulk ESS of {nm} = {ess[nm]:.0f} < {criteria.min_ess:g}")
        if not tail[nm] >= criteria.min_ess:
            reasons.append(f"tail ESS of {nm} = {tail[nm]:.0f} < {criteria.min_ess:g}")
    # stranded walkers: median ln p far below the bulk (chi-square level of the k-dim mass)
    med_w = np.median(kept_lp, axis=0)
    top = float(np.quantile(kept_lp, 0.99))
    floor = top - 0.5 * chi2_isf(criteria.stranded_p, k)  # chi-square upper quantile
    stranded = tuple(_walker_name(int(i), W) for i in np.nonzero(~(med_w >= floor))[0])
    if stranded:
        show = ", ".join(stranded[:4]) + (f" and {len(stranded) - 4} more" if len(stranded) > 4 else "")
        reasons.append(
            f"stranded walker(s) (median ln p below {floor:.1f}, the bulk's {criteria.stranded_p:g} level): {show}"
        )
    acc = float(np.mean(acceptance))
    if not criteria.min_acceptance <= acc <= criteria.max_acceptance:
        reasons.append(f"acceptance fraction {acc:.3f} outside [{criteria.min_acceptance}, {criteria.max_acceptance}]")
    parked = split_readings(obj, kept, n_ens)
    if parked is not None:
        reasons.append(parked)
    return Gate(
        passed=not reasons,
        reasons=tuple(reasons),
        tau={nm: float(t) for nm, t in zip(obj.names, tau, strict=True)},
        ess=ess,
        ess_tail=tail,
        rhat=rhat,
        acceptance=acc,
        n_steps=n,
        discard=discard,
        n_walkers=W,
        n_ensembles=n_ens,
        stranded=stranded,
    )


def sample(
    obj: Objective,
    start: Array,
    rng: np.random.Generator,
    n_ensembles: int = 4,
    min_steps: int = 600,
    max_steps: int = 20000,
    criteria: GateCriteria | None = None,
    slide: bool = False,
) -> Posterior:
    """Run the ensembles from ``start`` (n_ensembles * W, k) to the gate or ``max_steps``.

    Parameters
    ----------
    obj : Objective
        The objective whose log posterior is sampled.
    start : numpy.ndarray
        Start points inside the support, shape (n_ensembles * W, k) with W >= 2k + 2.
    rng : numpy.random.Generator
        Source of the random numbers.
    n_ensembles : int, optional
        Number of independent ensembles.
    min_steps : int, optional
        Steps run before the gate is first evaluated.
    max_steps : int, optional
        Most steps run; a chain that has not passed then is returned with a failed gate.
    criteria : GateCriteria or None, optional
        The gate's thresholds; None: the defaults.
    slide : bool, optional
        Add move 3 of the module docstring, the lam slide at fixed G0, V0 (data coordinates with
        G_c, V1 and lam sampled; the slide itself in numpy, :func:`_with_slides`). Used for the basins of rival readings
        (:mod:`gvfit.fitting.basins`); off by default, so other chains are unchanged.

    Returns
    -------
    Posterior
        The chain, log probabilities, gate verdict and cost.

    Raises
    ------
    FitError
        For a start of the wrong shape, a start point outside the support, or steps not
        satisfying 0 < min_steps <= max_steps.
    """
    criteria = criteria or GateCriteria()
    start = np.array(start, dtype=float)
    nw, k = start.shape
    if nw % n_ensembles or nw // n_ensembles < 2 * k + 2:
        raise FitError(f"{nw} start points for {n_ensembles} ensembles of >= 2k + 2 = {2 * k + 2} walkers", value=nw)
    if not 0 < min_steps <= max_steps:
        raise FitError(f"min_steps {min_steps} must be > 0 and <= max_steps {max_steps}")
    lp = obj.log_posterior(start)
    if not np.all(np.isfinite(lp)):
        raise FitError(f"{int(np.sum(~np.isfinite(lp)))} start point(s) outside the prior support")
    t0 = time.perf_counter()
    chains, lps = [], []
    acc_total = np.zeros(nw)
    n_eval = nw
    x, steps = start, min_steps
    stalls = 0  # successive checks that project the gate beyond the cap
    split = 0  # successive complete checks with ensembles in different modes
    parked = 0  # successive complete checks with walkers parked in rival readings (split_readings)
    while True:
        c, lp_c, a, e = _de_steps(obj, x, lp, steps, n_ensembles, rng, slide=slide)
        chains.append(c)
        lps.append(lp_c)
        acc_total += a
        n_eval += e
        x, lp = c[-1].copy(), lp_c[-1].copy()
        chain, log_prob = np.concatenate(chains), np.concatenate(lps)
        n = chain.shape[0]
        gate = evaluate_gate(obj, chain, log_prob, acc_total / n, n_ensembles, criteria, quick=n < max_steps)
        if gate.passed or n >= max_steps:
            break
        tau_max = max(gate.tau.values())
        if not np.isfinite(tau_max):
            tau_max = n / criteria.min_tau_multiple
        want = gate.discard + 1.2 * criteria.min_tau_multiple * tau_max
        beyond = n >= max(min_steps, STALL_MIN_FRACTION * max_steps) and want > STALL_FACTOR * max_steps
        stalls = stalls + 1 if beyond else 0
        if stalls >= 2:
            gate = evaluate_gate(obj, chain, log_prob, acc_total / n, n_ensembles, criteria, quick=False)
            if not gate.passed:
                worst = max(gate.tau, key=lambda nm: gate.tau[nm] if np.isfinite(gate.tau[nm]) else np.inf)
                gate = replace(
                    gate,
                    reasons=(
                        *gate.reasons,
                        f"stopped early after {n} steps: tau of {worst} = {gate.tau[worst]:.0f} steps, so the "
                        f"gate needs >= {want:.0f} steps, more than {STALL_FACTOR:g} x the cap of {max_steps}; "
                        "the gate cannot be met within the cap (typically ensembles in rival modes of the "
                        "posterior, i.e. readings the data do not settle)",
                    ),
                )
                break
        if n >= max(min_steps, STALL_RHAT_FRACTION * max_steps):
            full = evaluate_gate(obj, chain, log_prob, acc_total / n, n_ensembles, criteria, quick=False)
            if full.passed:
                gate = full
                break
            r = {nm: v for nm, v in full.rhat.items() if np.isfinite(v)}
            worst_r = max(r, key=r.__getitem__) if r else None
            split = split + 1 if worst_r is not None and r[worst_r] > STALL_RHAT else 0
            parked = parked + 1 if any(x.startswith(SPLIT_REASON) for x in full.reasons) else 0
            if parked >= 2:  # walkers in rival readings they never leave: more steps change nothing
                gate = replace(
                    full,
                    reasons=(
                        *full.reasons,
                        f"stopped early after {n} steps: the walkers stayed in their readings at two successive "
                        f"checks, so running on to the cap of {max_steps} would not change their shares",
                    ),
                )
                break
            if split >= 2 and worst_r is not None:
                gate = replace(
                    full,
                    reasons=(
                        *full.reasons,
                        f"stopped early after {n} steps: the ensembles disagree (rank split-R-hat of {worst_r} = "
                        f"{r[worst_r]:.2f} > {STALL_RHAT:g} at two successive checks): they sit in different modes "
                        "of the posterior that the moves do not connect (readings the data do not settle), so "
                        f"the gate cannot be met by running on to the cap of {max_steps}",
                    ),
                )
                break
        steps = int(min(max(want - n, 0.5 * n, 200), max_steps - n, max(n, 200)))
    return Posterior(
        names=obj.names,
        chain=chain,
        log_prob=log_prob,
        gate=gate,
        seconds=time.perf_counter() - t0,
        n_evaluations=n_eval,
    )
