"""A basin's slice runs in the compiled block: the same chain as the numpy loop, inside the slice."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting import fused, sampling
from gvfit.fitting.api import _objective
from gvfit.fitting.basins import Basin, _Slice
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.synthetic import synthetic_measurement


def test_a_slice_with_the_lam_slide_runs_compiled_and_equals_the_numpy_loop():
    """The slice (log10 G_c and log10 V1 both cut through the bulk of the posterior, so the
    restriction binds) is the compiled block's support and the lam slide runs in numpy
    between its steps: same seed, same chain as the numpy loop (to rounding, as in
    tests/fitting/test_sampling_block.py), every accept the same, and every draw inside the
    slice."""
    if fused.compiled() is None:
        pytest.skip("no compiled kernel")
    data = as_fit_data(synthetic_measurement(seed=0, n_points=30), None)
    obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
    rng = np.random.default_rng(3)
    pts = obj.lower + (obj.upper - obj.lower) * rng.random((100_000, obj.nfree))
    best = pts[np.argsort(obj.log_posterior(pts))[-4000:]]
    g, v = np.median(best[:, 0]), np.median(best[:, 1])
    basin = Basin((10.0**g,), float(g - 0.3), float(g + 0.02), False, cut="V1", cut_lo=float(v - 0.02), cut_hi=np.inf)
    sl = _Slice(obj, basin)
    assert sl._support is not None
    inside = best[sl.inside(best)]
    assert inside.shape[0] >= 48
    x0 = inside[-48:].copy()
    lp0 = sl.log_posterior(x0)
    n = sampling.BLOCK + 44
    ca, la, aa, ea = sampling._de_steps(sl, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(7), slide=True)  # type: ignore[arg-type]
    cn, ln, an, en = sampling._de_steps(
        sl,  # type: ignore[arg-type]
        x0.copy(),
        lp0.copy(),
        n,
        4,
        np.random.default_rng(7),
        backend="numpy",
        slide=True,
    )
    assert np.max(np.abs(ca - cn)) < 1e-12
    assert np.max(np.abs(la - ln)) < 1e-9
    assert np.array_equal(aa, an) and ea == en
    assert aa.mean() > 5
    assert np.all(sl.inside(ca.reshape(-1, obj.nfree)))
    assert np.array_equal(la[-1], sl.log_posterior(ca[-1]))
