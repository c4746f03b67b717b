"""Hamiltonian Monte Carlo on the joint posterior with the analytic gradient (benchmark engine).

Static-length HMC (Neal 2011) with a dense metric, vectorised over chains (one gradient
call per leapfrog step for all chains):

* metric: the Laplace covariance of the least-squares optimum, replaced at mid-warmup by the
  (regularised) covariance of the warm-up draws;
* step size: dual averaging to a mean acceptance of 0.8 (Hoffman & Gelman 2014, Alg. 5),
  restarted when the metric changes; frozen after warm-up;
* path: integration time 1.5 in whitened units, jittered by U(0.6, 1.4) each iteration,
  capped at ``max_leapfrog`` steps;
* a leapfrog point outside the prior support ends in rejection (energy +inf).

Used by ``scripts/bench_joint.py ess`` to compare ESS per second with the ensemble sampler
as the number of pooled specimens grows; see :mod:`gvfit.fitting.joint_gradient` for what
the gradient covers.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from gvfit.fitting.joint_gradient import log_posterior_and_gradient
from gvfit.fitting.joint_objective import JointObjective
from gvfit.fitting.priors import Array


@dataclass(frozen=True)
class HMCRun:
    """An HMC run: kept draws, time, step size, acceptance, gradient count.

    Attributes
    ----------
    chain : Array
        Kept draws, shape (draws, chains, k).
    seconds : float
        Wall time including warm-up.
    step_size : float
        Leapfrog step size after adaptation (coordinate units).
    acceptance : float
        Mean acceptance probability of the kept transitions.
    n_gradients : int
        Gradient evaluations per chain, warm-up included.
    """

    chain: Array
    seconds: float
    step_size: float
    acceptance: float
    n_gradients: int


def _leapfrog(
    obj: JointObjective,
    th: Array,
    p: Array,
    g: Array,
    eps: float,
    n: int,
    cov: Array,
) -> tuple[Array, Array, Array, Array]:
    th, p = th.copy(), p + 0.5 * eps * g
    for i in range(n):
        th = th + eps * p @ cov
        lp, g = log_posterior_and_gradient(obj, th)
        if i < n - 1:
            p = p + eps * g
    p = p + 0.5 * eps * g
    return th, p, lp, g


def hmc(
    obj: JointObjective,
    theta0: Array,
    cov: Array,
    rng: np.random.Generator,
    *,
    n_chains: int = 4,
    n_warmup: int = 400,
    n_draws: int = 500,
    target: float = 0.8,
    path: float = 1.5,
    max_leapfrog: int = 256,
) -> HMCRun:
    """Run ``n_chains`` HMC chains from around ``theta0`` (see the module docs).

    Parameters
    ----------
    obj : JointObjective
        The joint objective (see :func:`gvfit.fitting.joint_gradient.check_supported`).
    theta0 : numpy.ndarray
        The least-squares optimum, shape (k,).
    cov : numpy.ndarray
        Its Laplace covariance, the initial metric, shape (k, k).
    rng : numpy.random.Generator
        Source of the random numbers.
    n_chains : int, optional
        Number of chains run side by side.
    n_warmup : int, optional
        Warm-up iterations (step size and metric adaptation), not kept.
    n_draws : int, optional
        Kept iterations per chain.
    target : float, optional
        Target mean acceptance of the dual averaging.
    path : float, optional
        Mean integration time in whitened units.
    max_leapfrog : int, optional
        Most leapfrog steps per iteration.

    Returns
    -------
    HMCRun
        Kept draws (draws, chains, k), wall time, step size, acceptance and gradient count.
    """
    k = theta0.size
    t0 = time.perf_counter()
    cov = 0.5 * (cov + cov.T)
    th = np.tile(theta0, (n_chains, 1)) + 0.1 * rng.standard_normal((n_chains, k)) @ np.linalg.cholesky(cov).T
    lp, g = log_posterior_and_gradient(obj, th)
    bad = ~np.isfinite(lp)
    th[bad] = theta0
    lp, g = log_posterior_and_gradient(obj, th)
    eps, n_grad = 0.1, 0
    mu, hbar, log_eps_bar, t_da = np.log(10 * eps), 0.0, 0.0, 0
    draws, accs = [], []
    for it in range(n_warmup + n_draws):
        chol_inv = np.linalg.inv(np.linalg.cholesky(cov))
        p = rng.standard_normal((n_chains, k)) @ chol_inv  # p ~ N(0, cov^-1)
        n = int(min(max_leapfrog, max(1, round(rng.uniform(0.6, 1.4) * path / eps))))
        h0 = -lp + 0.5 * np.einsum("ij,jk,ik->i", p, cov, p)
        th1, p1, lp1, g1 = _leapfrog(obj, th, p, g, eps, n, cov)
        n_grad += n
        h1 = -lp1 + 0.5 * np.einsum("ij,jk,ik->i", p1, cov, p1)
        with np.errstate(over="ignore", invalid="ignore"):
            acc = np.where(np.isfinite(h1), np.minimum(1.0, np.exp(h0 - h1)), 0.0)
        take = rng.uniform(size=n_chains) < acc
        th[take], lp[take], g[take] = th1[take], lp1[take], g1[take]
        if it < n_warmup:
            t_da += 1
            hbar = (1 - 1 / (t_da + 10)) * hbar + (target - float(np.mean(acc))) / (t_da + 10)
            log_eps = mu - np.sqrt(t_da) / 0.05 * hbar
            w = t_da**-0.75
            log_eps_bar = w * log_eps + (1 - w) * log_eps_bar
            eps = float(np.exp(log_eps))
            draws.append(th.copy())
            if it == n_warmup // 2:
                x = np.concatenate(draws[n_warmup // 4 :])
                c = np.cov(x.T)
                cov = (x.shape[0] * c + 1e-3 * np.diag(np.diag(c))) / (x.shape[0] + 1e-3) + 1e-10 * np.eye(k)
                mu, hbar, log_eps_bar, t_da = np.log(10 * eps), 0.0, 0.0, 0
            if it == n_warmup - 1:
                eps = float(np.exp(log_eps_bar))
                draws = []
        else:
            draws.append(th.copy())
            accs.append(float(np.mean(acc)))
    return HMCRun(
        chain=np.array(draws),
        seconds=time.perf_counter() - t0,
        step_size=eps,
        acceptance=float(np.mean(accs)),
        n_gradients=n_grad,
    )
