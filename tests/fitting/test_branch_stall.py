"""Fits whose gate cannot be met within the step cap stop early and say why (no run to the cap)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gvfit.fitting import sampling


@dataclass(frozen=True)
class _Gauss:
    """A 2-D standard normal in a box: the least a sampler must get right."""

    names: tuple[str, ...] = ("a", "b")
    system: str = "native"
    lower: np.ndarray = field(default_factory=lambda: np.array([-50.0, -50.0]))
    upper: np.ndarray = field(default_factory=lambda: np.array([50.0, 50.0]))
    _fused: None = None  # no compiled kernel: the sampler's numpy path

    def log_posterior(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        inside = np.all((x > self.lower) & (x < self.upper), axis=1)
        return np.where(inside, -0.5 * np.sum(x * x, axis=1), -np.inf)


def _start(rng: np.random.Generator) -> np.ndarray:
    return rng.standard_normal((4 * 8, 2))


def test_a_chain_whose_tau_needs_more_than_the_cap_stops_early_with_the_reason(monkeypatch):
    """With tau (as estimated) so long that 30 tau exceeds twice the cap, the run stops after
    STALL_MIN_FRACTION of the cap with a complete, failed gate naming the stop -- not at the cap."""
    real = sampling.autocorr_time
    monkeypatch.setattr(sampling, "autocorr_time", lambda c, *a, **k: np.full_like(real(c, *a, **k), 5000.0))
    rng = np.random.default_rng(0)
    post = sampling.sample(_Gauss(), _start(rng), rng, n_ensembles=4, min_steps=200, max_steps=4000)
    assert not post.gate.passed
    assert post.chain.shape[0] < 4000
    assert any(r.startswith("stopped early after") and "cannot be met within the cap" in r for r in post.gate.reasons)


def test_a_chain_that_meets_the_gate_is_not_stopped_early():
    rng = np.random.default_rng(1)
    post = sampling.sample(_Gauss(), _start(rng), rng, n_ensembles=4, min_steps=200, max_steps=20000)
    assert post.gate.passed, post.gate.reasons
    assert not any("stopped early" in r for r in post.gate.reasons)


@dataclass(frozen=True)
class _TwoModes(_Gauss):
    """Two unit normals 40 apart: DE moves within one mode never reach the other."""

    def log_posterior(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        inside = np.all((x > self.lower) & (x < self.upper), axis=1)
        a = -0.5 * np.sum((x - 20.0) ** 2, axis=1)
        b = -0.5 * np.sum((x + 20.0) ** 2, axis=1)
        return np.where(inside, np.logaddexp(a, b), -np.inf)


def test_ensembles_parked_in_rival_modes_stop_early_by_rhat():
    """Two ensembles in each mode: the gate cannot be met (R-hat stays far above 1.01), and the
    run stops after two complete checks past 20 % of the cap instead of running to it."""
    rng = np.random.default_rng(2)
    start = rng.standard_normal((4 * 8, 2))
    start[:16] += 20.0  # ensembles 0 and 1
    start[16:] -= 20.0  # ensembles 2 and 3
    post = sampling.sample(_TwoModes(), start, rng, n_ensembles=4, min_steps=200, max_steps=4000)
    assert not post.gate.passed
    assert post.chain.shape[0] < 4000
    assert any("the ensembles disagree" in r for r in post.gate.reasons)
