"""Fixed values that contradict the data; where to measure next; the synthetic label."""

from __future__ import annotations

from pathlib import Path

import gvfit
from gvfit.fitting.advice import MAX_ADVISED_V

EXAMPLE = Path(__file__).parents[2] / "examples" / "data" / "sbr_unfilled.csv"


def test_a_fixed_value_the_data_reject_makes_the_result_not_final():
    """The example's true lam is 1e3: fixing lam = 100 is rejected by the likelihood ratio
    (measured 2 Delta ln L ~ 58) and the record says so; lam = 1000 is accepted."""
    m = gvfit.load(EXAMPLE)
    bad = gvfit.fit(m, mcmc=False, fix={"lam": 100.0})
    assert bad.status == "not-converged"
    assert any("contradict the fixed values/priors for ['lam']" in r for r in bad.diagnostics["reasons"])
    good = gvfit.fit(m, mcmc=False, fix={"lam": 1000.0})
    assert good.status == "least-squares-only"
    assert not any("contradict" in r for r in good.diagnostics["reasons"])


def test_advice_stays_within_what_a_test_can_deliver():
    m = gvfit.load(EXAMPLE)
    r = gvfit.fit(m, mcmc=False, fix={"lam": 1000.0})
    for a in r.advice:
        assert a["V_expected"] <= min(MAX_ADVISED_V, 10 * m.V.max())
        assert a["G"] <= 10 * m.G.max()


def test_files_labelled_synthetic_stay_labelled():
    r = gvfit.fit(gvfit.load(EXAMPLE), mcmc=False)
    assert r.data["synthetic"] is True
