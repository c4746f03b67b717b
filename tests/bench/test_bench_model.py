"""Small, fast checks of the benchmark machinery (the studies themselves run in `gvfit bench`)."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.bench import stability
from gvfit.bench.charts import pareto_front
from gvfit.bench.model_speed import (
    METHODS,
    call_size_study,
    domain_sample,
    evaluate_methods,
    inverse_and_gradient_study,
    timing,
)
from gvfit.bench.sampler_baseline import chain_ess, compiled_log_posterior, numpy_log_posterior, truth_point


def test_pareto_front_keeps_only_undominated_points():
    cost = [1.0, 2.0, 3.0, 0.5, 2.5]
    err = [1e-3, 1e-10, 1e-12, 1.0, 1e-9]
    assert pareto_front(cost, err) == [3, 0, 1, 2]  # (2.5, 1e-9) is beaten by (2, 1e-10)


def test_domain_sample_covers_the_documented_domain():
    nu, lam, Lam = domain_sample(5000, seed=0)
    assert nu.min() >= 1e-10 and nu.max() <= 1e16
    finite = np.isfinite(lam)
    assert lam[finite].min() > 1 and lam[finite].max() <= 1e12 and (~finite).mean() > 0.05
    assert Lam.min() >= 1 and Lam.max() <= 1e14


def test_stability_map_marks_the_paper_cardano_form_and_spares_the_default():
    smap = stability.stability_map(n_nu=4, n_lam=3, Lam_values=(1e6,))
    assert np.all(smap.codes["stable"] == stability.OK)
    # nu = 1e16 at lam - 1 = 1e-6 is far past where the closed forms cancel
    assert smap.codes["cardano"][0, 0, -1] != stability.OK
    assert smap.codes["trig"][0, 0, -1] != stability.OK


def test_every_method_is_timed_the_same_way_and_the_plain_loop_is_as_accurate():
    rows, ratios = evaluate_methods(n_time=2000, n_acc=5, repeats=3, numpy_points=50)
    assert tuple(r.method for r in rows) == METHODS
    assert {r.repeats for r in rows} == {3}
    by = {r.method: r for r in rows}
    for name in ("compiled", "numpy", "plain_loop"):
        assert by[name].max_rel_error_w <= 1e-13 and by[name].nonfinite_fraction == 0, name
    assert all(r.seconds_per_point_min <= r.seconds_per_point <= r.seconds_per_point_max for r in rows)
    assert set(ratios) >= {"compiled_over_plain_loop", "numpy_roots_over_compiled"}


def test_timing_reports_median_and_spread():
    t = timing(lambda: None, repeats=5, inner=3)
    assert t.repeats == 5 and 0 <= t.minimum <= t.median <= t.maximum


def test_call_size_and_inverse_studies_report_their_figures():
    cs = call_size_study(repeats=1, inner=2)
    assert set(cs["seconds_per_call"]) == {
        "compiled_w_ratio",
        "compiled_log_w_ratio_rows",
        "numpy_w_ratio",
        "plain_loop",
        "plain_loop_dispatch_only",
        "compiled_driver_only",
    }
    parts = cs["breakdown_seconds"]
    assert parts["python_lane"] + parts["compiled_driver"] == pytest.approx(
        cs["seconds_per_call"]["compiled_w_ratio"]["median"]
    )
    inv = inverse_and_gradient_study(n=300, repeats=1)
    for b in ("compiled", "numpy", "compiled_ln_nu_newton"):
        assert inv[b]["max_round_trip_rel_error"] <= 1e-12


def test_baseline_posteriors_are_one_posterior():
    """(b) numpy and (c) compiled log-posteriors of the sampler benchmark agree (and reject
    points outside the bounds) at the truth and around it."""
    from gvfit.fitting.synthetic import synthetic_measurement

    data = synthetic_measurement(seed=0, n_points=30)
    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    rng = np.random.default_rng(0)
    theta = truth_point(data) + 0.05 * rng.standard_normal((20, 5))
    theta[0, 0] = 99.0  # outside the G0 bound
    a, b = numpy_log_posterior(V, lnG)(theta), compiled_log_posterior(V, lnG)(theta)
    assert a[0] == b[0] == -np.inf
    np.testing.assert_allclose(a[1:], b[1:], rtol=1e-12)


def test_chain_ess_counts_independent_draws():
    rng = np.random.default_rng(1)
    chain = rng.standard_normal((2000, 16, 2))  # iid: ESS about the number of draws
    ess = chain_ess(chain)
    assert 0.7 * 2000 * 16 / 2 < ess < 1.3 * 2000 * 16
