"""Pinned failures of weak fitting methods, each next to the default succeeding (issue 6.2).

All data are SYNTHETIC (gvfit.fitting.synthetic, fixed seeds). Each test shows the weak
method failing in the data situation named, and gvfit's default getting it right.
"""

from __future__ import annotations

import numpy as np
import pytest

import gvfit
import gvfit.model as m
from gvfit.bench.fit_strategies import Problem, _lmfit_run, _log_v_residual, problem_for
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement

SBR = SyntheticTruth(G0=3.0, V0=3e-6, lam=1e3, Lam=1e9, sigma=0.07)  # the examples' material


def test_finite_difference_jacobian_of_the_cardano_form_is_noise_far_up_the_fast_branch():
    """FD Jacobians amplify model round-off by 1/step. At nu = 1e6..1e11 the paper's Cardano
    form is accurate only to ~1e-8 (lam = 1e3, Lam = 1e9), so its FD derivative of ln G with
    respect to log10 V0 is wrong by O(1e4) with a 1e-8 step; the stable default's is right
    to 1e-6. (On lab-range data, nu <~ 1e6, the Cardano round-off is ~1e-11 and harmless.)"""
    nu = np.geomspace(1e6, 1e11, 30)
    V = 1e-12 * nu
    u = np.array([np.log10(50.0), -12.0, np.log10(999.0), 9.0])
    lnG = np.log(50.0 * m.w_ratio(nu, 1e3, 1e9))
    h = 1e-8
    e = np.array([0.0, h, 0.0, 0.0])
    errs = {}
    for method in ("stable", "cardano"):
        p = Problem(V, lnG, u, u - 5, u + 5, method=method)
        fd = (p.log_model(u + e) - p.log_model(u - e)) / (2 * h)
        errs[method] = np.max(np.abs(fd + p.jacobian(u)[:, 1]))  # jacobian is of r = lnG - model
    assert errs["cardano"] > 100.0
    assert errs["stable"] < 1e-6


def test_log_velocity_residual_fails_near_the_jump_while_the_default_does_not():
    """Errors in V only (residual in ln V at fixed G): with points on the w_c plateau, where
    d ln V/d ln G is large, least squares 'converges' to a G_c far off with a useless
    interval; the default log-normal-in-G fit recovers G_c within its interval."""
    for seed in (1, 2):
        d = synthetic_measurement(SBR, n_points=30, seed=seed, branches=("slow", "plateau", "fast"))
        weak = _log_v_residual(problem_for(d))
        assert weak.final  # the optimiser reports success ...
        assert abs(weak.G_c / SBR.G_c - 1) > 0.5  # ... at a G_c more than 50 % off
        lo, hi = weak.ci95
        assert not (np.isfinite(lo) and np.isfinite(hi) and hi / lo < 10)  # and no usable interval
        res = gvfit.fit(d, mcmc=False)
        g = res.derived["G_c"]
        assert g.ci95[0] <= SBR.G_c <= g.ci95[1]
        assert abs(g.median / SBR.G_c - 1) < 0.05  # 7 % scatter on 30 points: G_c to a few %


def test_plain_levenberg_marquardt_from_a_bad_start_stops_at_a_wrong_optimum():
    """A user guess far from the truth: plain lmfit leastsq reports success at a G_c 200x
    off; gvfit's data-read starts + grid find the right optimum."""
    d = synthetic_measurement(SBR, n_points=30, seed=1, branches=("slow", "plateau", "fast"))
    p = problem_for(d)
    weak = _lmfit_run(p, "leastsq", "fd", start=np.array([0.0, -2.0, 0.0, 1.0]))
    assert weak.final and weak.G_c / SBR.G_c > 100
    assert abs(gvfit.fit(d, mcmc=False).derived["G_c"].median / SBR.G_c - 1) < 0.05


@pytest.mark.parametrize("seed", [0, 2])
def test_outliers_inflate_the_lognormal_scatter_and_student_t_resists(seed):
    """Three gross outliers (G x 3) in 30 points: the log-normal model absorbs them into a
    scatter ~6x the true 5 %; the Student-t model keeps sigma near the truth and G_c within
    5 %."""
    t = SyntheticTruth()
    d = synthetic_measurement(t, n_points=30, seed=seed, outliers=3)
    normal = gvfit.fit(d, mcmc=False, noise="lognormal")
    robust = gvfit.fit(d, mcmc=False, noise="student-t")
    assert normal.parameters["sigma"].median > 3 * t.sigma
    assert abs(robust.parameters["sigma"].median / t.sigma - 1) < 0.3
    assert abs(robust.derived["G_c"].median / t.G_c - 1) < 0.05
