"""tau, split-R-hat and bulk ESS; the last two cross-checked against ArviZ."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from gvfit.fitting.diagnostics import autocorr_time, ess_bulk, split_rhat


def _arviz():
    with warnings.catch_warnings():
        # ArviZ announces its refactor with a FutureWarning at import; not our concern here
        warnings.simplefilter("ignore", FutureWarning)
        import arviz

    return arviz


def _ar1(rng, chains, draws, phi, drift=0.0):
    x = np.zeros((chains, draws))
    e = rng.standard_normal((chains, draws))
    for t in range(1, draws):
        x[:, t] = phi * x[:, t - 1] + e[:, t]
    return x + drift * np.arange(chains)[:, None]


@pytest.mark.parametrize(("phi", "drift"), [(0.0, 0.0), (0.9, 0.0), (0.5, 0.5)])
def test_split_rhat_and_bulk_ess_match_arviz(phi, drift):
    az = _arviz()
    x = _ar1(np.random.default_rng(7), 8, 1000, phi, drift)
    # same algorithm, same arithmetic: agreement to round-off
    assert split_rhat(x) == pytest.approx(float(az.rhat(x, method="split")), rel=1e-10)
    assert ess_bulk(x) == pytest.approx(float(az.ess(x, method="bulk")), rel=1e-10)


def test_autocorr_time_of_ar1_is_near_theory():
    # AR(1): tau = (1 + phi)/(1 - phi) = 19 for phi = 0.9; with 32 walkers x 4000 steps the
    # estimator's relative error is ~ sqrt(2 * 5 tau / N_total) ~ 5 %; allow 15 %
    rng = np.random.default_rng(11)
    x = _ar1(rng, 32, 4000, 0.9).T[:, :, None]  # (steps, walkers, 1)
    assert autocorr_time(x)[0] == pytest.approx(19.0, rel=0.15)


def test_frozen_walker_gives_nan_tau_not_a_warning():
    x = np.zeros((500, 4, 1))
    assert np.isnan(autocorr_time(x)[0])


def test_rankdata_gives_ties_their_average_rank_as_scipy_does():
    from scipy import stats

    from gvfit.fitting.diagnostics import rankdata

    rng = np.random.default_rng(3)
    # chains of a sampler repeat values (rejected moves): ties are the normal case
    for y in (
        rng.random((4, 50)),
        np.round(rng.random((8, 300)), 2),
        np.ones((2, 3)),
        rng.integers(0, 3, (5, 7)).astype(float),
    ):
        np.testing.assert_array_equal(rankdata(y), stats.rankdata(y, method="average").reshape(y.shape))


def test_autocorr_time_equals_emceees_integrated_time():
    from emcee.autocorr import integrated_time

    from gvfit.fitting.diagnostics import autocorr_time

    rng = np.random.default_rng(5)
    for n in (200, 257, 1000):  # a power of two and not
        e = rng.standard_normal((n, 12, 3))
        x = np.empty_like(e)
        x[0] = e[0]
        for t in range(1, n):  # AR(1) with rho 0.0, 0.8, 0.95 per parameter
            x[t] = np.array([0.0, 0.8, 0.95]) * x[t - 1] + e[t]
        np.testing.assert_allclose(autocorr_time(x), integrated_time(x, c=5, tol=0, quiet=True), rtol=1e-10)
    stuck = rng.standard_normal((300, 6, 2))
    stuck[:, 2, 1] = 0.5  # a walker that never moved (0/0): as emcee, tau not finite
    with np.errstate(invalid="ignore"):
        want = integrated_time(stuck, c=5, tol=0, quiet=True)
    assert np.isnan(autocorr_time(stuck)[1]) and np.isnan(want[1])
    assert np.isfinite(autocorr_time(stuck)[0])


def test_rhat_and_ess_bulk_sharing_ranks_equals_the_two_functions_to_the_bit():
    from gvfit.fitting.diagnostics import ess_bulk, rank_rhat, rhat_and_ess_bulk

    rng = np.random.default_rng(11)
    n_ens, W = 4, 6
    for steps in (200, 201):  # ranks shared (even) and not (odd)
        x = np.round(np.cumsum(rng.standard_normal((steps, n_ens * W)), axis=0), 1)  # ties, as rejections make
        ens = np.transpose(x.reshape(steps, n_ens, W), (1, 0, 2)).reshape(n_ens, steps * W)
        assert rhat_and_ess_bulk(x, n_ens) == (rank_rhat(ens), ess_bulk(x.T))
