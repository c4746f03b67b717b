"""MCMC convergence diagnostics: integrated autocorrelation time, split-R-hat, bulk ESS.

Arrays are ``(n_chains, n_draws)`` per parameter (walkers as chains).

* :func:`autocorr_time` is emcee's integrated time, computed here (Goodman & Weare; Sokal's automatic
  window, c = 5), averaged over walkers before the window is chosen.
* :func:`split_rhat` is the split potential scale reduction of Gelman et al. (BDA3, 11.4):
  each chain halved, between/within variance.
* :func:`ess_bulk` is the rank-normalised bulk effective sample size of Vehtari et al.
  (2021) with Geyer's initial monotone sequence, as Stan and ArviZ compute it;
  :func:`ess_tail` the tail ESS (the smaller ESS of the 5 % and 95 % quantile indicators).
* :func:`rank_rhat` is the rank-normalised split-R-hat of Vehtari et al. (2021): the larger
  of the bulk (rank-normalised draws) and the folded (rank-normalised |x - median|) values.

The last two are cross-checked against ArviZ in ``tests/fitting/test_diagnostics.py``.
"""

from __future__ import annotations

import numpy as np
from numpy.fft import irfft, rfft

from gvfit.fitting.priors import Array
from gvfit.fitting.special import ndtri, next_fast_len


def autocorr_time(chain: Array, c: float = 5.0) -> Array:
    """Integrated autocorrelation time per parameter, in steps; chain (steps, walkers, k).

    emcee's ``integrated_time(chain, c=5, tol=0)`` (each walker's normalised FFT
    autocorrelation, averaged over walkers; Sokal's window: the first lag M with
    M >= c tau(M)), computed for every walker and parameter in one FFT, the walkers'
    normalised autocorrelations averaged in frequency (one inverse FFT per parameter; the
    average is linear, each walker's lag-0 term from Parseval) (emcee loops over
    them, and importing emcee costs ~2 s through scipy.stats); checked against emcee in
    ``tests/fitting/test_diagnostics.py``. Never raises: whether the chain is long enough
    for the estimate to be trusted is the gate's decision, made explicitly in
    :mod:`sampling`. A walker that never moved has zero variance: its autocorrelation is
    0/0, and tau is NaN (the gate then fails on "tau not finite").

    Parameters
    ----------
    chain : array_like
        Samples, shape (steps, walkers, k).
    c : float, optional
        Sokal's window constant.

    Returns
    -------
    numpy.ndarray
        tau per parameter, steps, shape (k,); NaN where a walker never moved.
    """
    x = np.asarray(chain, dtype=float)
    n_t = x.shape[0]
    # time axis last and contiguous; zero-padding to any length >= 2 n_t - 1 gives the same
    # (linear, not circular) autocovariance as emcee's power of two, to rounding
    y = np.ascontiguousarray(np.moveaxis(x - x.mean(axis=0), 0, -1))  # (walkers, k, steps)
    m = next_fast_len(2 * n_t)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = rfft(y, n=m, axis=-1)
        power = f.real * f.real + f.imag * f.imag  # (walkers, k, m // 2 + 1), m even
        # each walker's autocovariance at lag 0 (Parseval), so that the walkers' normalised
        # autocorrelations are averaged in frequency: one inverse transform per parameter
        lag0 = (power[..., 0] + 2.0 * power[..., 1:-1].sum(axis=-1) + power[..., -1]) / m
        acf = irfft((power / lag0[..., None]).mean(axis=0), n=m, axis=-1)[..., :n_t]  # (k, n_t)
        taus = 2.0 * np.cumsum(acf, axis=-1) - 1.0
        below = np.arange(n_t)[None, :] < c * taus
    window = np.where(below.any(axis=1), np.argmin(below, axis=1), n_t - 1)
    return taus[np.arange(taus.shape[0]), window]


def _split(x: Array) -> Array:
    half = x.shape[1] // 2
    return np.concatenate([x[:, :half], x[:, -half:]], axis=0)


def split_rhat(x: Array) -> float:
    """Split-R-hat of one parameter, x (chains, draws).

    Parameters
    ----------
    x : array_like
        Draws, shape (chains, draws).

    Returns
    -------
    float
        Split-R-hat, dimensionless (1 at convergence); NaN when every chain is constant.
    """
    y = _split(np.asarray(x, dtype=float))
    n = y.shape[1]
    between = n * np.var(y.mean(axis=1), ddof=1)
    within = np.mean(np.var(y, axis=1, ddof=1))
    if within == 0:
        return float("nan")
    return float(np.sqrt((between / within + n - 1) / n))


def _autocov(y: Array) -> Array:
    n = y.shape[1]
    m = next_fast_len(2 * n)
    z = y - y.mean(axis=1, keepdims=True)
    f = rfft(z, n=m, axis=1)
    return irfft(f.real * f.real + f.imag * f.imag, n=m, axis=1)[:, :n] / n


def _ess(y: Array) -> float:
    """ESS of (chains, draws) with Geyer's initial positive and monotone sequences."""
    n_chain, n = y.shape
    acov = np.mean(_autocov(y), axis=0)  # mean over chains, per lag
    mean_var = acov[0] * n / (n - 1.0)
    var_plus = mean_var * (n - 1.0) / n
    if n_chain > 1:
        var_plus += np.var(y.mean(axis=1), ddof=1)
    rho = np.zeros(n)
    rho[0] = rho_even = 1.0
    rho[1] = rho_odd = 1.0 - (mean_var - acov[1]) / var_plus
    t = 1
    while t < n - 3 and rho_even + rho_odd > 0.0:
        rho_even = 1.0 - (mean_var - acov[t + 1]) / var_plus
        rho_odd = 1.0 - (mean_var - acov[t + 2]) / var_plus
        if rho_even + rho_odd >= 0:
            rho[t + 1], rho[t + 2] = rho_even, rho_odd
        t += 2
    max_t = t - 2
    if rho_even > 0:
        rho[max_t + 1] = rho_even
    t = 1
    while t <= max_t - 2:
        if rho[t + 1] + rho[t + 2] > rho[t - 1] + rho[t]:
            rho[t + 1] = rho[t + 2] = (rho[t - 1] + rho[t]) / 2.0
        t += 2
    total = n_chain * n
    tau = -1.0 + 2.0 * np.sum(rho[: max_t + 1]) + np.sum(rho[max_t + 1 : max_t + 2])
    tau = max(tau, 1.0 / np.log10(total))
    return float(total / tau)


def rankdata(y: Array) -> Array:
    """Ranks 1..n of the entries of ``y``, ties given their average rank, shape of ``y``.

    As ``scipy.stats.rankdata(y, method="average")`` (checked in the tests), without
    importing scipy.stats (~1 s).

    Parameters
    ----------
    y : array_like
        Values of any shape.

    Returns
    -------
    numpy.ndarray
        Float ranks, shape of ``y``.
    """
    flat = np.ravel(y)
    order = np.argsort(flat)  # ties get their average rank below: stability is not needed
    s = flat[order]
    n = s.size
    # start of each run of equal values, in sorted order
    new = np.empty(n, dtype=bool)
    new[:1] = True
    np.not_equal(s[1:], s[:-1], out=new[1:])
    starts = np.flatnonzero(new)
    ends = np.append(starts[1:], n)
    avg = 0.5 * (starts + ends + 1)  # mean of ranks start+1 .. end
    ranks = np.empty(n)
    ranks[order] = np.repeat(avg, ends - starts)
    return ranks.reshape(np.shape(y))


def ess_bulk(x: Array) -> float:
    """Rank-normalised bulk effective sample size of one parameter, x (chains, draws).

    Parameters
    ----------
    x : array_like
        Draws, shape (chains, draws).

    Returns
    -------
    float
        Bulk ESS, in draws (the number of draws when they are all equal).
    """
    y = _split(np.asarray(x, dtype=float))
    if np.ptp(y) < np.finfo(float).resolution:
        return float(y.size)
    return _ess(_z_ranks(y))


def _z_ranks(y: Array) -> Array:
    r = rankdata(y)
    return ndtri((r - 0.375) / (y.size + 0.25))


def rank_rhat(x: Array) -> float:
    """Rank-normalised split-R-hat (max of bulk and folded) of one parameter, x (chains, draws).

    Parameters
    ----------
    x : array_like
        Draws, shape (chains, draws).

    Returns
    -------
    float
        Rank-normalised R-hat, dimensionless; NaN when every draw is equal.
    """
    x = np.asarray(x, dtype=float)
    if np.ptp(x) < np.finfo(float).resolution:
        return float("nan")
    bulk = split_rhat(_z_ranks(x))
    folded = split_rhat(_z_ranks(np.abs(x - np.median(x))))
    return float(max(bulk, folded))


def ess_tail(x: Array) -> float:
    """Tail effective sample size of one parameter, x (chains, draws) (Vehtari et al. 2021).

    Parameters
    ----------
    x : array_like
        Draws, shape (chains, draws).

    Returns
    -------
    float
        The smaller ESS of the 5 % and 95 % quantile indicators, in draws.
    """
    y = _split(np.asarray(x, dtype=float))
    q05, q95 = np.quantile(y, [0.05, 0.95])
    out = []
    for ind in (y <= q05, y <= q95):
        z = ind.astype(float)
        if np.ptp(z) == 0:
            return float(y.size)
        out.append(_ess(z))
    return float(min(out))


def rhat_and_ess_bulk(x: Array, n_ens: int) -> tuple[float, float]:
    """:func:`rank_rhat` over ensembles and :func:`ess_bulk` over walkers of one coordinate.

    ``x`` is (steps, n_ens * W), walkers ensemble-major. The ensembles' chains are each
    ensemble's walkers pooled, time-major; the walkers' chains are the columns. With an even
    number of steps both rank the same draws, so the ranks are computed once (the results
    are those of the two functions, to the bit); otherwise the two functions are called.

    Parameters
    ----------
    x : array_like
        One coordinate's draws, shape (steps, n_ens * W), walkers ensemble-major.
    n_ens : int
        Number of independent ensembles.

    Returns
    -------
    rhat : float
        :func:`rank_rhat` over the ensembles.
    ess : float
        :func:`ess_bulk` over the walkers, in draws.
    """
    x = np.asarray(x, dtype=float)
    steps, nw = x.shape
    W = nw // n_ens

    def by_ensemble(a: Array) -> Array:
        return a.reshape(steps, n_ens, W).transpose(1, 0, 2).reshape(n_ens, steps * W)

    ens = by_ensemble(x)
    if steps % 2 or np.ptp(x) < np.finfo(float).resolution:
        return rank_rhat(ens), ess_bulk(x.T)
    z = _z_ranks(x)
    bulk = split_rhat(by_ensemble(z))
    folded = split_rhat(_z_ranks(np.abs(ens - np.median(ens))))
    return float(max(bulk, folded)), _ess(_split(z.T))
