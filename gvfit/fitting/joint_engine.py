"""The engines of a joint fit: multi-start least squares, then emcee to a convergence gate.

* Least squares: scipy's trust-region-reflective ``least_squares`` on
  :meth:`JointObjective.residuals` with the batched central-difference Jacobian, from every
  grid start (:mod:`gvfit.fitting.joint_start`); the best optimum is kept and the Laplace
  covariance (J^T J)^-1 is the walkers' starting spread.
* emcee, vectorised over walkers (one model call per move), differential-evolution moves
  (:func:`ensemble_moves`: not emcee's snooker move, which does not sample the posterior);
  one seeded ``numpy.random.Generator`` seeds the walkers and
  emcee's ``RandomState``, so a seed reproduces the chain exactly.
* Gate: burn-in 5 tau; kept chain >= ``min_tau_multiple`` tau for every parameter (the chain
  is extended up to ``max_steps``); split-R-hat over pooled walker groups <= 1.01 and bulk
  ESS >= 400 per parameter (Vehtari et al. 2021), acceptance in [0.1, 0.9]. A chain that
  fails is reported with the reasons and the result is "not-converged".
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import emcee
import numpy as np
from scipy.optimize import least_squares

from gvfit.fitting.diagnostics import autocorr_time, ess_bulk, split_rhat
from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_objective import JointObjective
from gvfit.fitting.joint_start import grid_starts, to_coordinates
from gvfit.fitting.priors import Array


def ensemble_moves() -> list[tuple[emcee.moves.Move, float]]:
    """The ensemble moves: differential evolution only.

    Not emcee's ``DESnookerMove`` (emcee 3.1): its proposal scales the step by |x - z|^(1/2)
    instead of using the unit vector and it applies half the snooker's Jacobian, so it does
    not leave the posterior invariant; on the joint temperature-series posterior a 20 %
    share of it shrank every marginal sd by ~15 % (intervals too narrow, coverage short) and
    alone by ~35 % (``scripts/bench_joint.py moves``).
    """
    return [(emcee.moves.DEMove(), 1.0)]


@dataclass(frozen=True)
class JointLeastSquares:
    """Outcome of the multi-start least squares: best coordinates, -2 ln p, Laplace covariance.

    Attributes
    ----------
    theta : Array
        Best coordinates found, in the objective's parameter order.
    cost : float
        -2 ln p at ``theta`` (twice scipy's cost: the sum of squared residuals).
    covariance : Array | None
        Laplace covariance (J^T J)^-1 of the coordinates; None when singular or not positive.
    success : bool
        scipy's success flag of the best start.
    message : str
        scipy's message for the best start.
    n_starts : int
        Number of starts run.
    n_reached : int
        Number of starts that reached the best cost (within 1e-3 relative).
    at_bound : tuple[str, ...]
        Parameters (other than ``tau_*`` and ``sigma[...]``) whose best value lies within 1e-3 of the box width of a
        bound.
    """

    theta: Array
    cost: float
    covariance: Array | None
    success: bool
    message: str
    n_starts: int
    n_reached: int
    at_bound: tuple[str, ...]


def fit_least_squares(obj: JointObjective, extra_starts: list[dict[str, float]] | None = None) -> JointLeastSquares:
    """Best of the least-squares runs from the grid starts (and ``extra_starts``).

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    extra_starts : list of dict of str to float, optional
        Further starts as physical values (SI) by parameter name.

    Returns
    -------
    JointLeastSquares
        The best optimum, its Laplace covariance (None when singular) and how many starts
        reached it.
    """
    starts = [to_coordinates(obj, s) for s in (*grid_starts(obj), *(extra_starts or []))]
    runs = []
    for x0 in starts:
        r = least_squares(
            obj.residuals,
            x0,
            jac=lambda t: obj.jacobian(t),
            bounds=(obj.lower, obj.upper),
            method="trf",
            x_scale="jac",
            max_nfev=200 * (obj.nfree + 1),
        )
        runs.append(r)
    best = min(runs, key=lambda r: r.cost)
    cost = 2.0 * float(best.cost)
    n_reached = sum(abs(2.0 * r.cost - cost) < 1e-3 * max(1.0, abs(cost)) for r in runs)
    J = best.jac
    cov = None
    try:
        cov = np.linalg.inv(J.T @ J)
        if not np.all(np.isfinite(cov)) or np.any(np.diag(cov) <= 0):
            cov = None
    except np.linalg.LinAlgError:
        cov = None
    span = obj.upper - obj.lower
    at = tuple(
        n
        for n, t, lo, hi, s in zip(obj.names, best.x, obj.lower, obj.upper, span, strict=True)
        if min(t - lo, hi - t) < 1e-3 * s and not n.startswith(("tau_", "sigma["))
    )
    return JointLeastSquares(
        theta=np.asarray(best.x),
        cost=cost,
        covariance=cov,
        success=bool(best.success),
        message=str(best.message),
        n_starts=len(runs),
        n_reached=int(n_reached),
        at_bound=at,
    )


@dataclass(frozen=True)
class JointGate:
    """The convergence gate's verdict and the numbers it was made from.

    Attributes
    ----------
    passed : bool
        Whether every criterion of the gate holds.
    reasons : tuple[str, ...]
        One sentence per criterion that failed (empty when passed).
    tau : dict[str, float]
        Integrated autocorrelation time of each parameter, steps.
    ess : dict[str, float]
        Bulk effective sample size of each parameter.
    rhat : dict[str, float]
        Split-R-hat of each parameter (dimensionless).
    acceptance : float
        Mean acceptance fraction over the walkers.
    n_steps : int
        Steps run per walker.
    discard : int
        Burn-in steps discarded per walker.
    n_walkers : int
        Number of walkers.
    """

    passed: bool
    reasons: tuple[str, ...]
    tau: dict[str, float]
    ess: dict[str, float]
    rhat: dict[str, float]
    acceptance: float
    n_steps: int
    discard: int
    n_walkers: int


@dataclass(frozen=True)
class JointPosterior:
    """An emcee run: chain (steps, walkers, k), log-probabilities, gate, wall time.

    Attributes
    ----------
    names : tuple[str, ...]
        Names of the sampled parameters, in the chain's last axis order.
    chain : Array
        Coordinates per step and walker, shape (steps, walkers, k).
    log_prob : Array
        ln posterior per step and walker, shape (steps, walkers).
    gate : JointGate
        The convergence gate's verdict.
    seconds : float
        Wall time of the run, s.
    """

    names: tuple[str, ...]
    chain: Array
    log_prob: Array
    gate: JointGate
    seconds: float

    @property
    def samples(self) -> Array:
        """Kept draws (burn-in discarded), flattened, shape (n, k)."""
        return self.chain[self.gate.discard :].reshape(-1, self.chain.shape[-1])


def _groups_of_walkers(kept: Array, n_groups: int = 4) -> Array:
    steps, walkers, k = kept.shape
    g = max(1, min(n_groups, walkers // 2))
    per = walkers // g
    x = kept[:, : g * per].reshape(steps, g, per, k)
    return np.transpose(x, (1, 0, 2, 3)).reshape(g, steps * per, k)


def evaluate_gate(
    names: tuple[str, ...],
    chain: Array,
    acceptance: Array,
    min_tau_multiple: float = 50.0,
    min_ess: float = 400.0,
    max_rhat: float = 1.01,
) -> JointGate:
    """Gate of a chain (steps, walkers, k): tau, split-R-hat, bulk ESS, acceptance (module docs).

    Parameters
    ----------
    names : tuple of str
        Coordinate names, in the order of the chain's last axis.
    chain : numpy.ndarray
        Samples, shape (steps, walkers, k).
    acceptance : numpy.ndarray
        Acceptance fraction per walker, shape (walkers,).
    min_tau_multiple : float, optional
        Kept steps needed per autocorrelation time.
    min_ess : float, optional
        Least bulk ESS of every coordinate, in draws.
    max_rhat : float, optional
        Largest split-R-hat allowed.

    Returns
    -------
    JointGate
        The verdict with burn-in, tau, R-hat, ESS and the reasons it failed.
    """
    n = chain.shape[0]
    tau0 = autocorr_time(chain[n // 2 :])
    discard = int(min(n // 2, np.ceil(5.0 * np.nanmax(tau0)))) if np.all(np.isfinite(tau0)) else n // 2
    kept = chain[discard:]
    tau = autocorr_time(kept)
    reasons = []
    if not np.all(np.isfinite(tau)):
        bad = [m for m, t in zip(names, tau, strict=True) if not np.isfinite(t)]
        reasons.append(f"autocorrelation time not finite for {bad}")
    elif kept.shape[0] < min_tau_multiple * float(np.max(tau)):
        need = min_tau_multiple * float(np.max(tau))
        reasons.append(f"kept chain {kept.shape[0]} steps < {min_tau_multiple:g} tau = {need:.0f}")
    groups = _groups_of_walkers(kept)
    per = np.transpose(kept, (1, 0, 2))
    rhat = {m: split_rhat(groups[:, :, j]) for j, m in enumerate(names)}
    ess = {m: ess_bulk(per[:, :, j]) for j, m in enumerate(names)}
    for m in names:
        if not rhat[m] <= max_rhat:
            reasons.append(f"split-R-hat of {m} = {rhat[m]:.4f} > {max_rhat}")
        if not ess[m] >= min_ess:
            reasons.append(f"bulk ESS of {m} = {ess[m]:.0f} < {min_ess:g}")
    acc = float(np.mean(acceptance))
    if not 0.1 <= acc <= 0.9:
        reasons.append(f"acceptance fraction {acc:.3f} outside [0.1, 0.9]")
    stuck = int(np.sum(acceptance < 0.01))
    if stuck:
        reasons.append(f"{stuck} walker(s) with acceptance < 0.01")
    return JointGate(
        passed=not reasons,
        reasons=tuple(reasons),
        tau=dict(zip(names, map(float, tau), strict=True)),
        ess=ess,
        rhat=rhat,
        acceptance=acc,
        n_steps=n,
        discard=discard,
        n_walkers=chain.shape[1],
    )


def initial_walkers(obj: JointObjective, ls: JointLeastSquares, n_walkers: int, rng: np.random.Generator) -> Array:
    """Walkers around the optimum from its Laplace covariance; draws outside the support are redrawn.

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    ls : JointLeastSquares
        The optimum and its covariance (a small diagonal one is used when absent).
    n_walkers : int
        Number of walkers.
    rng : numpy.random.Generator
        Source of the random numbers.

    Returns
    -------
    numpy.ndarray
        Walker positions inside the support, shape (n_walkers, k).

    Raises
    ------
    FitError
        If 100 rounds of redrawing leave walkers outside the support.
    """
    k = obj.nfree
    cov = ls.covariance if ls.covariance is not None else np.diag((1e-3 * (obj.upper - obj.lower)) ** 2)
    try:
        chol = np.linalg.cholesky(0.5 * (cov + cov.T))
    except np.linalg.LinAlgError:
        chol = np.diag(np.sqrt(np.abs(np.diag(cov))))
    rows = np.maximum(np.sqrt(np.sum(chol**2, axis=1)), 1e-300)
    chol = chol * np.minimum(1.0, 0.1 * (obj.upper - obj.lower) / rows)[:, None]
    out = np.empty((n_walkers, k))
    todo = np.arange(n_walkers)
    for _ in range(100):
        draw = ls.theta + rng.standard_normal((todo.size, k)) @ chol.T
        ok = np.isfinite(obj.log_posterior(draw))
        out[todo[ok]] = draw[ok]
        todo = todo[~ok]
        if todo.size == 0:
            return out
    raise FitError(f"could not place {todo.size} of {n_walkers} walkers inside the support around the optimum")


def sample(
    obj: JointObjective,
    ls: JointLeastSquares,
    rng: np.random.Generator,
    *,
    n_walkers: int | None = None,
    min_steps: int = 1500,
    max_steps: int = 30000,
    min_tau_multiple: float = 50.0,
    progress: bool = False,
) -> JointPosterior:
    """Emcee from around the optimum until the gate passes or ``max_steps`` is reached.

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    ls : JointLeastSquares
        The optimum the walkers start around.
    rng : numpy.random.Generator
        Source of the random numbers.
    n_walkers : int or None, optional
        Number of walkers; None: max(32, 4k).
    min_steps : int, optional
        Steps run before the gate is first evaluated.
    max_steps : int, optional
        Most steps run.
    min_tau_multiple : float, optional
        Kept steps needed per autocorrelation time.
    progress : bool, optional
        Show emcee's progress bar.

    Returns
    -------
    JointPosterior
        The chain, log probabilities, gate verdict and cost.

    Raises
    ------
    FitError
        For fewer than 2k + 2 walkers or steps not satisfying 0 < min_steps <= max_steps.
    """
    k = obj.nfree
    n_walkers = n_walkers or max(32, 4 * k)
    if n_walkers < 2 * k + 2:
        raise FitError(f"n_walkers = {n_walkers} must be >= 2k + 2 = {2 * k + 2}", value=n_walkers)
    if not 0 < min_steps <= max_steps:
        raise FitError(f"min_steps {min_steps} must be > 0 and <= max_steps {max_steps}")
    p0 = initial_walkers(obj, ls, n_walkers, rng)
    sampler = emcee.EnsembleSampler(n_walkers, k, obj.log_posterior, vectorize=True, moves=ensemble_moves())
    sampler.random_state = np.random.RandomState(np.random.MT19937(int(rng.integers(2**63)))).get_state()
    t0 = time.perf_counter()
    state = sampler.run_mcmc(p0, min_steps, progress=progress)
    while True:
        chain = sampler.get_chain()
        gate = evaluate_gate(obj.names, chain, sampler.acceptance_fraction, min_tau_multiple)
        n = chain.shape[0]
        if gate.passed or n >= max_steps:
            break
        tau_max = max(gate.tau.values())
        if not np.isfinite(tau_max):
            tau_max = n / min_tau_multiple
        want = gate.discard + 1.2 * min_tau_multiple * tau_max
        extra = int(min(max(want - n, 0.25 * n, 200), max_steps - n))
        state = sampler.run_mcmc(state, extra, progress=progress)
    return JointPosterior(
        names=obj.names,
        chain=sampler.get_chain(),
        log_prob=sampler.get_log_prob(),
        gate=gate,
        seconds=time.perf_counter() - t0,
    )
