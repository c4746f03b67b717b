"""The analytic joint gradient against central differences of the objective's log-posterior."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_gradient import log_posterior_and_gradient
from gvfit.fitting.joint_groups import make_groups
from gvfit.fitting.joint_objective import build_objective
from gvfit.fitting.joint_synthetic import SeriesTruth, replicate_set, temperature_series

T = SeriesTruth()


def _point(obj, rng: np.random.Generator) -> np.ndarray:
    v = {"G0": T.G0, "V0": T.V0, "lam": T.lam, "Lam": T.Lam, "tau": 0.15, "sigma": 0.09, "offset": 0.0}
    th = []
    for p in obj.free:
        q = p.name.split("[", 1)[0] if p.quantity not in ("tau", "offset") else p.quantity
        th.append(float(p.to_coord(v[q if q in v else p.quantity])))
    th = np.array(th)
    return th + 0.05 * rng.standard_normal(th.size)  # off the optimum: every component non-zero


@pytest.mark.parametrize(("pooled", "noncentred"), [(True, False), (True, True), (False, False)])
def test_gradient_matches_central_differences(pooled: bool, noncentred: bool) -> None:
    reps, _ = replicate_set(T, n_specimens=3, seed=7)
    obj = build_objective(make_groups(reps), share=("lam",) if not pooled else (), pooled=pooled, noncentred=noncentred)
    assert any(n.startswith("zGc[") for n in obj.names) == noncentred
    rng = np.random.default_rng(1)
    th = _point(obj, rng)
    lp, g = log_posterior_and_gradient(obj, th)
    h = 1e-6
    pts = np.concatenate([th + h * np.eye(th.size), th - h * np.eye(th.size)])
    ref = obj.log_posterior(pts)
    fd = (ref[: th.size] - ref[th.size :]) / (2 * h)
    # central differences: truncation ~h^2 |f'''| and round-off ~1e-16 |lp| / h ~ 1e-7 here
    np.testing.assert_allclose(g[0], fd, rtol=1e-5, atol=1e-4 * np.max(np.abs(fd)))
    th2 = th + 0.02 * rng.standard_normal(th.size)
    lp2, _ = log_posterior_and_gradient(obj, th2)
    assert lp2[0] - lp[0] == pytest.approx(float(obj.log_posterior(th2)[0] - obj.log_posterior(th)[0]), rel=1e-9)


def test_gradient_refuses_what_it_does_not_cover() -> None:
    obj = build_objective(
        make_groups(temperature_series(T, seed=1)), share=("G0", "V0", "lam", "Lam"), shift="wlf", Tref=T.Tref
    )
    with pytest.raises(FitError, match="without a shift"):
        log_posterior_and_gradient(obj, np.zeros(obj.nfree))
