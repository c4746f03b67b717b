"""Data that cover only part of the curve can be read with the jump at different plateaus."""

from __future__ import annotations

import pytest

import gvfit
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement

SBR = SyntheticTruth(G0=3.0, V0=3e-6, lam=1e3, Lam=1e9, sigma=0.07)


@pytest.mark.parametrize("seed", [700, 701])
def test_no_slow_branch_is_ambiguous_and_not_final(seed):
    """Plateau + fast branch only: the w_c plateau can pass for the threshold w0 (G_c then
    ~1000x higher, near the top of the data) and fits about as well. Before the reading
    starts were added, least squares found only the wrong reading for seed 701 and the
    chain reported it as final. Now both optima are found and the result is not final."""
    d = synthetic_measurement(SBR, n_points=30, seed=seed, branches=("plateau", "fast"))
    r = gvfit.fit(d, mcmc=False)
    assert r.status == "not-converged"
    why = [x for x in r.diagnostics["reasons"] if "do not decide where the jump is" in x]
    assert why, r.diagnostics["reasons"]
    # one of the readings (the reported optimum or a rival) is the true one, within 10 %
    readings = [r.derived["G_c"].median] + [x["G_c"] for x in r.diagnostics["rival_optima"]]
    assert len(readings) >= 2
    assert min(abs(g / SBR.G_c - 1) for g in readings) < 0.1


def test_both_branches_are_unambiguous():
    d = synthetic_measurement(SBR, n_points=30, seed=700, branches=("slow", "plateau", "fast"))
    r = gvfit.fit(d, mcmc=False)
    assert r.status == "least-squares-only"
    assert not any("do not decide" in x for x in r.diagnostics["reasons"])
    assert r.diagnostics["rival_optima"] == []
    assert r.derived["G_c"].ci95[0] <= SBR.G_c <= r.derived["G_c"].ci95[1]
