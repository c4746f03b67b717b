"""Starts that crawl (not converged within START_NFEV) are set aside only when they cannot matter."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting import leastsq
from gvfit.fitting.leastsq import _settle_crawls


@pytest.fixture
def reruns(monkeypatch):
    """Record the reruns _settle_crawls asks for; each reruns to a cost of 100 at theta = 0."""
    calls = []

    def run(obj, start, max_nfev=None, trace=None):
        calls.append((np.array(start), max_nfev))
        return np.zeros(2), True, "rerun", 50

    monkeypatch.setattr(leastsq, "_run", run)
    return calls


def _residuals(x):
    return np.array([10.0])  # a rerun's cost: 100


def _results(crawl_cost):
    start = np.array([1.0, 2.0])
    return [
        (crawl_cost, np.array([5.0, 5.0]), (False, "cap", 300, start)),
        (40.0, np.array([0.5, 0.5]), (True, "ftol", 20, np.array([0.0, 0.0]))),
    ]


def test_a_crawl_that_cannot_reach_the_best_is_set_aside(reruns):
    # its lowest cost fell by 0.3 over the second half of 300 evaluations: 0.002 per evaluation,
    # so at most ~23 over the rest of the cap of 12 000, from 200 to ~177 > 40 + RIVAL_COST
    trace = list(np.linspace(210.0, 200.3, 150)) + list(np.linspace(200.3, 200.0, 150))
    results = _results(200.0)
    _settle_crawls(None, _residuals, results, {0: trace})
    assert reruns == []
    cost, theta, (ok, message, nfev, _) = results[0]
    assert (cost, ok, nfev) == (200.0, False, 300)
    np.testing.assert_array_equal(theta, [5.0, 5.0])
    assert message.startswith("set aside after 300 evaluations")
    assert results[1][0] == 40.0  # the converged start is untouched


def test_a_crawl_that_could_reach_the_best_is_rerun_to_the_cap(reruns):
    # the same pace from a cost within reach of the best (40 + RIVAL_COST + 23 > 60): rerun
    trace = list(np.linspace(70.0, 60.3, 150)) + list(np.linspace(60.3, 60.0, 150))
    results = _results(60.0)
    _settle_crawls(None, _residuals, results, {0: trace})
    assert len(reruns) == 1
    np.testing.assert_array_equal(reruns[0][0], [1.0, 2.0])  # from its own start
    assert reruns[0][1] is None  # lmfit's cap
    cost, _, (ok, message, nfev, _) = results[0]
    assert (cost, ok, message, nfev) == (100.0, True, "rerun", 350)


def test_without_a_converged_start_every_crawl_is_rerun(reruns):
    results = _results(200.0)[:1]
    _settle_crawls(None, _residuals, results, {0: [300.0] * 150 + [200.0] * 150})
    assert len(reruns) == 1
    assert results[0][2][1] == "rerun"


def test_a_threshold_window_with_a_crawling_start_keeps_its_optimum(monkeypatch):
    """SYNTHETIC threshold window, seed 9200: the start at large lam from the scaling limit's
    optimum crawls at -2 ln p ~570 (lmfit's cap took it 10 000 evaluations further, to 569.5);
    it is set aside, and the best optimum, reached by the other five starts, stands."""
    from gvfit.fitting.api import _objective
    from gvfit.fitting.inputs import as_fit_data
    from gvfit.fitting.synthetic import lab_window_measurement

    settled = []
    real = leastsq._settle_crawls

    def spy(obj, residuals, results, crawling):
        real(obj, residuals, results, crawling)
        settled.extend(results[i][2][1] for i in crawling)

    monkeypatch.setattr(leastsq, "_settle_crawls", spy)
    data = as_fit_data(lab_window_measurement(9200, "threshold"), None)
    limit = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "limit")
    full = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
    lim = leastsq.least_squares(limit)
    j = full.names.index("lam")
    t_lo, t_hi = full.coords.lam_interval(lim.theta[None, :])
    extra = np.insert(lim.theta, j, float(t_lo[0] + 0.8 * (t_hi[0] - t_lo[0])))
    settled.clear()
    fit = leastsq.least_squares(full, extra_start=extra)
    assert len(settled) == 1 and settled[0].startswith("set aside after 600 evaluations")
    assert fit.success
    assert fit.n_starts == 6 and fit.n_reached == 5
    assert fit.cost < 450.0  # the best optimum (441.4), far below the crawl
