"""The joint engine's ensemble sampler leaves the posterior invariant (a known Gaussian)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit.fitting.joint_engine import JointLeastSquares, sample


@dataclass(frozen=True)
class _Gaussian:
    """A duck-typed objective: independent normals with sds ``sd`` inside wide bounds."""

    sd: np.ndarray

    @property
    def nfree(self) -> int:
        return int(self.sd.size)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(f"x{i}" for i in range(self.nfree))

    @property
    def lower(self) -> np.ndarray:
        return -50 * self.sd

    @property
    def upper(self) -> np.ndarray:
        return 50 * self.sd

    def log_posterior(self, theta: np.ndarray) -> np.ndarray:
        theta = np.atleast_2d(theta)
        return -0.5 * np.sum((theta / self.sd) ** 2, axis=1)


def test_ensemble_sampler_recovers_the_sds_of_a_known_gaussian() -> None:
    """Regression: emcee 3.1's snooker move is not reversible and shrinks the sds (alone by ~35 %,
    at the 20 % share the engine used by ~4 % here and ~15 % on a temperature-series posterior).
    The sds are those of a joint posterior's coordinates (log10 units, 11 parameters)."""
    sd = np.geomspace(0.001, 0.03, 11)
    obj = _Gaussian(sd)
    ls = JointLeastSquares(
        theta=np.zeros(sd.size),
        cost=0.0,
        covariance=np.diag(sd**2),
        success=True,
        message="",
        n_starts=1,
        n_reached=1,
        at_bound=(),
    )
    post = sample(obj, ls, np.random.default_rng(3), min_steps=1500, max_steps=1500)  # type: ignore[arg-type]
    got = post.samples.std(axis=0) / sd
    # kept ~1300 steps x 44 walkers with tau ~ 20-40 steps: ESS >= 1000 per coordinate, so the
    # relative error of an sd estimate is <= 1/sqrt(2 ESS) ~ 2.2 %; 7 % is three of those
    np.testing.assert_allclose(got, 1.0, atol=0.07)
    assert abs(float(np.mean(got)) - 1.0) < 0.025  # mean over 11 coordinates: error ~0.7 %
