"""The sampler benchmark's stopping rule and the hand-written script's least-squares start."""

from __future__ import annotations

import numpy as np

from gvfit.bench import sampler_baseline as sb


def test_run_to_target_stops_at_the_first_check_that_reaches_the_target():
    """iid draws: ESS ~ draws; the rule extends by predicted lengths and stops once ESS >= target."""
    rng = np.random.default_rng(2)
    parts: list[np.ndarray] = []

    def advance(steps: int) -> None:
        parts.append(rng.standard_normal((steps, 8, 2)))

    target = 6000.0  # about 750 iid steps of 8 walkers
    ess, n = sb._run_to_target(advance, lambda: np.concatenate(parts), target)
    assert ess >= target
    assert n == sum(p.shape[0] for p in parts)
    # the check before the last one was still short of the target (no needless extension)
    prev = np.concatenate(parts)[: n - parts[-1].shape[0]]
    assert sb.chain_ess(prev) < target
    assert parts[0].shape[0] == sb.FIRST_CHUNK


def test_least_squares_start_finds_the_optimum_near_the_truth():
    """The baselines' own least squares (from the offset guess) lands within a few sd of the truth."""
    from gvfit.fitting.synthetic import synthetic_measurement

    data = synthetic_measurement(seed=0, n_points=30)
    opt, cov = sb.least_squares_start(data)
    sd = np.sqrt(np.diag(cov))
    truth = sb.truth_point(data)
    assert np.all(np.isfinite(sd)) and np.all(sd > 0)
    assert np.all(np.abs(opt - truth) < 5 * sd), (opt, truth, sd)
    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    assert np.isfinite(sb.numpy_log_posterior(V, lnG)(opt[None, :])[0])
