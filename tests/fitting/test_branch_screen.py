"""The one-branch pre-screen: readings' best ln likelihoods without the grids (SYNTHETIC data)."""

import numpy as np
import pytest

from gvfit.fitting import api
from gvfit.fitting import branch_scene as bs
from gvfit.fitting.branches import READINGS, branch_posterior, ln_like_bound
from gvfit.fitting.synthetic import lab_window_measurement


def _stage(scene, seed):
    s = api._setup(lab_window_measurement(seed, scene), None, "zener", "lognormal", None, None, None, None, 4.0, seed)
    lf = api._least_squares_stage(s)
    lnl_both = max(lf.crit["zener"].log_likelihood, float(lf.limit.log_likelihood(lf.limit_ls.theta[None, :])[0]))
    return lf.obj, lnl_both


@pytest.mark.parametrize(("scene", "seed"), [("both", 5002), ("slow-only", 5002), ("no-slow", 5000)])
def test_the_bound_is_at_least_the_grid_best_of_every_reading(scene, seed):
    """The screen may skip the grids only if its figure is not below what the grid finds:
    sigma profiled in closed form and (V*, t) polished can only reach higher."""
    obj, _ = _stage(scene, seed)
    d = obj.data
    boxes, _ = bs._boxes(obj)
    bounds, grids = [], []
    for r in READINGS:
        box_t = bs.SLOW_LOG_R if r != "top" else None
        grid = branch_posterior(r, d.V, d.G, np.zeros(d.n), *boxes[r], np.random.default_rng(0), box_t=box_t)
        bound = ln_like_bound(r, d.V, d.G, boxes[r][1], box_t)
        assert bound >= grid.ln_like_max - 1e-9, (r, bound, grid.ln_like_max)
        bounds.append(bound)
        grids.append(grid.ln_like_max)
    # the best reading's figure is the grid's optimum up to the grid's resolution (the screen's
    # margin), not a loose bound that would never let the grids be skipped
    assert max(bounds) - max(grids) < bs.SCREEN_MARGIN / 2


def test_a_window_on_both_branches_skips_the_grids_and_a_one_branch_window_does_not(monkeypatch):
    calls = []
    real = bs.read_branches
    monkeypatch.setattr(bs, "read_branches", lambda *a, **k: calls.append(1) or real(*a, **k))
    obj, lnl = _stage("both", 5000)
    assert bs.one_branch_scene(obj, lnl, np.random.default_rng(1)) is None
    assert not calls
    obj, lnl = _stage("slow-only", 5000)
    assert bs.one_branch_scene(obj, lnl, np.random.default_rng(1)) is not None
    assert calls
