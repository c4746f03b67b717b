"""Small, fast checks of the benchmark machinery (the studies themselves run in `gvfit bench`)."""

from __future__ import annotations

import numpy as np

from gvfit.bench import stability
from gvfit.bench.charts import pareto_front
from gvfit.bench.model_speed import domain_sample, evaluate_methods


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


def test_evaluate_methods_reports_ratios():
    rows, ratios = evaluate_methods(n_time=2000, n_acc=5, repeats=1, numpy_points=50)
    assert {r.method for r in rows} == {"stable", "cardano", "trig", "numpy"}
    stable = next(r for r in rows if r.method == "stable")
    assert stable.max_rel_error_w <= 1e-13 and stable.nonfinite_fraction == 0
    assert ratios["numpy_roots_over_stable"] > 1


def test_asymptote_study_finds_the_slow_and_fast_regimes():
    figs, curves = stability.asymptote_study(target=1e-6, n=60, repeats=1)
    by = {f.name: f for f in figs}
    assert "nu in [1e-08," in by["low-velocity (Theorem 2)"].safe_rule
    assert by["high-velocity (Theorem 2)"].safe_rule.endswith("1e+14]")
    assert len(curves["nu"]) == 60
