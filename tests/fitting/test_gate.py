"""The sampling gate: independent ensembles, bulk and tail ESS, a stranded walker by name."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from gvfit.fitting.diagnostics import ess_tail, rank_rhat
from gvfit.fitting.sampling import GateCriteria, evaluate_gate

OBJ = SimpleNamespace(names=("a", "b"))
STEPS, ENS, W, K = 2000, 4, 12, 2


def _ar1(rng, shape, rho=0.5):
    """Stationary AR(1) draws of N(0, 1): tau = (1 + rho)/(1 - rho) = 3."""
    x = np.empty(shape)
    x[0] = rng.standard_normal(shape[1:])
    e = np.sqrt(1 - rho * rho)
    for t in range(1, shape[0]):
        x[t] = rho * x[t - 1] + e * rng.standard_normal(shape[1:])
    return x


def _chain(seed=0):
    rng = np.random.default_rng(seed)
    chain = _ar1(rng, (STEPS, ENS * W, K))
    lp = -0.5 * np.sum(chain**2, axis=2)
    return chain, lp, np.full(ENS * W, 0.3)


def test_a_mixed_run_passes():
    chain, lp, acc = _chain()
    g = evaluate_gate(OBJ, chain, lp, acc, ENS, GateCriteria())
    assert g.passed, g.reasons
    assert all(v < 1.01 for v in g.rhat.values()) and all(v > 400 for v in g.ess_tail.values())


def test_a_stranded_walker_fails_the_gate_by_name():
    """One walker of ensemble 2 sits in a far-off corner (ln p ~ -200) for the whole run: the
    pooled R-hat barely notices (1 of 48 walkers) but the gate names it."""
    chain, lp, acc = _chain()
    i = 2 * W + 5
    chain[:, i, :] = 20.0 + 0.01 * chain[:, i, :]
    lp[:, i] = -0.5 * np.sum(chain[:, i, :] ** 2, axis=1)
    g = evaluate_gate(OBJ, chain, lp, acc, ENS, GateCriteria())
    assert not g.passed
    assert g.stranded == ("walker 5 of ensemble 2",)
    assert any("walker 5 of ensemble 2" in r for r in g.reasons)


def test_ensembles_that_disagree_fail_rank_rhat():
    """Each ensemble internally mixed but centred elsewhere (shifted by 0.3 sd per ensemble):
    R-hat over ensembles sees it, whatever the within-ensemble mixing."""
    chain, lp, acc = _chain()
    shift = np.repeat(0.3 * np.arange(ENS), W)[None, :, None]
    g = evaluate_gate(OBJ, chain + shift, lp, acc, ENS, GateCriteria())
    assert not g.passed and any("R-hat of a" in r for r in g.reasons)


def test_rank_rhat_folded_part_sees_a_scale_difference():
    """Same centre, different spread: the bulk R-hat cannot see it, the folded one can."""
    rng = np.random.default_rng(3)
    x = rng.standard_normal((4, 4000)) * np.array([1.0, 1.0, 1.0, 2.0])[:, None]
    assert rank_rhat(x) > 1.01
    assert rank_rhat(rng.standard_normal((4, 4000))) < 1.01


def test_tail_ess_of_independent_draws_is_about_their_number():
    rng = np.random.default_rng(4)
    x = rng.standard_normal((4, 2000))
    # sd of an ESS estimate from 8000 iid draws is ~ a few %: 0.8 .. 1.2 of n leaves > 5 sd
    assert 0.8 * x.size < ess_tail(x) < 1.2 * x.size


def test_walkers_parked_in_two_readings_fail_the_gate_by_name():
    """Half the walkers of every ensemble sit 3 decades up in G_c (a rival reading, equally
    good) and never cross. Each ensemble holds the same mixture, so rank R-hat over ensembles
    passes; bulk ESS over walkers sees the split only as a number. The gate must say what it
    is: two readings the walkers do not move between, with the G_c of each."""
    from gvfit.fitting.sampling import SPLIT_REASON

    obj = SimpleNamespace(names=("G_c", "sigma"), system="data")
    chain, lp, acc = _chain()
    chain = 0.05 * chain
    up = np.tile(np.arange(W) < W // 2, ENS)
    chain[:, up, 0] += 3.0
    g = evaluate_gate(obj, chain, lp, acc, ENS, GateCriteria())
    assert not g.passed
    hit = [r for r in g.reasons if r.startswith(SPLIT_REASON)]
    assert len(hit) == 1 and "G_c ~ 1 J/m^2" in hit[0] and "G_c ~ 1e+03 J/m^2" in hit[0], g.reasons
    assert all(v < 1.01 for v in g.rhat.values()), g.rhat
    # one set of walkers moving between the readings is not parked
    chain[1::2, up, 0] -= 3.0
    chain[1::2, ~up, 0] += 3.0
    g2 = evaluate_gate(obj, chain, lp, acc, ENS, GateCriteria())
    assert not any(r.startswith(SPLIT_REASON) for r in g2.reasons)
