"""Scene choice (full model vs scaling limit) and fits of lab windows that end final."""

from __future__ import annotations

import json

import numpy as np
import pytest

import gvfit
from gvfit.data.schemas import validate_record
from gvfit.fitting.scene import bridge_fixed_point, bridge_log_ratio, bridge_relative_error
from gvfit.fitting.synthetic import lab_window_measurement


def test_bridge_sampling_recovers_a_known_evidence_ratio():
    """q1 = 3 N(0, 1), q0 = N(0.5, 1.5^2) unnormalised by 1: ln Z1/Z0 = ln 3. With 4000 iid
    draws each the estimator's sd is ~0.02; 0.1 is > 4 sd."""
    rng = np.random.default_rng(0)
    x1 = rng.standard_normal(4000)
    x0 = 0.5 + 1.5 * rng.standard_normal(4000)

    def ln_q1(x):
        return np.log(3.0) - 0.5 * x**2 - 0.5 * np.log(2 * np.pi)

    def ln_q0(x):
        return -0.5 * ((x - 0.5) / 1.5) ** 2 - np.log(1.5) - 0.5 * np.log(2 * np.pi)

    est = bridge_log_ratio(ln_q1(x1) - ln_q0(x1), ln_q1(x0) - ln_q0(x0))
    assert est == pytest.approx(np.log(3.0), abs=0.1)


def test_threshold_data_choose_the_full_model(zener_fit):
    """The default synthetic set reaches down to the threshold G0, where the curve depends on
    lam: the scaling limit would misplace the jump's end V2; the choice must see that."""
    sc = zener_fit.selection["scene"]
    assert sc["scene"] == "full", sc
    assert sc["ln_bayes_factor_full_vs_limit"] is None or sc["ln_bayes_factor_full_vs_limit"] > np.log(3.0)


LAB_SEED = 4


@pytest.fixture(scope="module")
def lab_fit():
    m = lab_window_measurement(LAB_SEED, "both")
    return m, gvfit.fit(m, seed=LAB_SEED)


def test_a_lab_window_ends_final_with_g_c_and_the_jump_velocities(lab_fit):
    """No point within 3x of G0: the fit still ends final, and its G_c, V1, V2 intervals hold
    the truth (a calibrated 95 % interval misses with probability 5 %; the seed is fixed, so
    this pins one set; the rate is measured in scripts/bench_fit.py lab-calibration)."""
    m, r = lab_fit
    t = m.truth
    assert r.status == "final", r.diagnostics["reasons"]
    for key, truth in (("G_c", t.G_c), ("V_jump_start", np.sqrt(t.lam) * t.V0), ("V_jump_end", np.sqrt(t.Lam) * t.V0)):
        lo, hi = r.derived[key].ci95
        assert lo <= truth <= hi, key
    g = r.diagnostics["gate"]
    assert g["n_ensembles"] == 4 and g["stranded_walkers"] == []
    # the default noise ("auto") fits the scatter of V too: every coordinate gated, the noise pair included
    assert r.noise["name"] == "errors-in-variables" and r.noise["requested"] == "auto"
    assert set(g["rhat"]) == {"G_c", "V1", "V2", "lam", "sigma_total", "V_share"}
    validate_record("fit_result", r.to_json())
    json.dumps(r.to_json(), allow_nan=False)


def test_a_lab_window_reports_lam_as_what_the_data_say(lab_fit):
    """lam: an interval when the scene is the full model, else null with its lower bound."""
    _, r = lab_fit
    lam = r.parameters["lam"]
    if r.selection["scene"]["scene"] == "limit":
        assert lam.median is None and "lam >=" in lam.note
        assert r.parameters["G0"].median is None and r.parameters["G0"].note
    else:
        assert lam.median is not None


def test_a_limit_scene_reports_the_full_models_g_c_and_jump_velocities(lab_fit):
    """In the limit scene G_c, V1, V2 are the full model's posterior summaries (marginalised over
    the lam the data allow), not the limit's (which sets 1/lam = 0 and moves V2 by ~20/lam)."""
    _, r = lab_fit
    if r.selection["scene"]["scene"] != "limit":
        pytest.skip("this seed's scene is the full model: nothing to compare")
    d = r.draws("G_c", "V_jump_start", "V_jump_end")  # the full model's chain
    for key in ("G_c", "V_jump_start", "V_jump_end"):
        e = r.derived[key]
        assert e.median == pytest.approx(float(np.median(d[key])), rel=1e-12), key
        assert "full model" in e.note and "1/lam" in e.note


def _limit_optimum_error(lam: float, r: float = 100.0) -> np.ndarray:
    """ln(est/true) of (G_c, V1, V2): the limit's least-squares optimum on noise-free exact points
    of a lab window (slow branch 0.15-0.9 G_c, fast branch 1.1-30 G_c, 15 points each)."""
    from scipy.optimize import least_squares

    from gvfit.model import nu_of_w, w_ratio
    from gvfit.model.scaling import g_ratio_limit

    G_c, V1, V2 = 1.0, 1.0, r  # G0 = 1/lam, V0 = 1/sqrt(lam), Lam = r^2 lam
    levels = np.r_[np.geomspace(0.15, 0.9, 15), np.geomspace(1.1, 30.0, 15)] * lam
    V = np.asarray(nu_of_w(levels, lam, r * r * lam)) / np.sqrt(lam)
    lnG = np.log(np.asarray(w_ratio(V * np.sqrt(lam), lam, r * r * lam)) / lam)

    def res(x: np.ndarray) -> np.ndarray:
        return lnG - x[0] - np.log(g_ratio_limit(V, np.exp(x[1]), np.exp(x[2])))

    fit = least_squares(res, np.log([G_c, V1, V2]), xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return fit.x - np.log([G_c, V1, V2])


def test_the_limits_v2_on_a_finite_lam_window_is_off_by_order_one_over_lam():
    """Why the limit scene reports the full model's V2 (see gvfit.fitting.scene): fitted to
    exact points of a lab window (V2/V1 = 100) the limit's V2 is biased high by c/lam with
    c = 19.6 (6.5 for G_c), and the bias falls like 1/lam: the ratio of the biases at lam = 1e3
    and 1e4 is 10 up to the O(1/lam^2) term (measured 10.2; a 10 % tolerance)."""
    e3, e4 = _limit_optimum_error(1e3), _limit_optimum_error(1e4)
    assert 15.0 < 1e3 * e3[2] < 25.0 and 4.0 < 1e3 * e3[0] < 10.0
    assert e3[2] / e4[2] == pytest.approx(10.0, rel=0.1)


def test_bridge_without_overlap_finds_the_fixed_point_and_says_so():
    """No draw of either posterior in the other's mass: the Meng-Wong map is r -> C/r in r, so
    the plain iteration alternates for ever (the earlier code returned its last value, ~0: "the
    data do not see lam"). The fixed point is ln r = (ln mean_0 e^l0 - ln mean_1 e^-l1)/2 (equal
    draw counts; exact in the limit of no overlap, here to e^-100)."""
    rng = np.random.default_rng(1)
    l1 = rng.uniform(200.0, 3000.0, 500)
    l0 = rng.uniform(-5e4, -50.0, 500)
    expect = 0.5 * (np.logaddexp.reduce(l0) - np.logaddexp.reduce(-l1))
    est, converged = bridge_fixed_point(l1, l0)
    assert not converged
    assert est == pytest.approx(expect, abs=1e-8)
    assert bridge_relative_error(l1, l0, est) > 1.0  # one draw carries each side: sqrt(2 - 2/n)


class _Box:
    """Coordinates of the stub objectives: t uniform on (0, 8) at every (G_c, V1, V2)."""

    def lam_interval(self, phi):
        return np.zeros(len(phi)), np.full(len(phi), 8.0)

    def log_prior_extra(self, phi):
        return np.zeros(len(phi))


class _Gauss:
    """A narrow normal posterior (sd 0.05 per coordinate) at ``mu``."""

    def __init__(self, names, mu):
        self.names, self.mu, self.coords = names, np.asarray(mu, float), _Box()

    def log_posterior(self, x):
        return -0.5 * np.sum(((np.atleast_2d(x) - self.mu) / 0.05) ** 2, axis=1)


def test_disjoint_readings_are_not_called_the_scaling_limit():
    """The full model's posterior (G_c = 10^3, lam = 10^3) and the limit's (G_c = 1: another
    reading of the window) share no draws. The bridge cannot weigh them; the earlier code read
    its non-converged iteration as ln B = 0 and chose "limit" ("the data do not see lam")."""
    from gvfit.fitting.scene import choose_scene

    full = _Gauss(("G_c", "V1", "V2", "lam", "sigma"), [3.0, -5.0, -3.0, 3.0, -1.0])
    limit = _Gauss(("G_c", "V1", "V2", "sigma"), [0.0, -5.0, -3.0, -1.0])
    rng = np.random.default_rng(2)
    xs = full.mu + 0.05 * rng.standard_normal((1000, 5))
    ps = limit.mu + 0.05 * rng.standard_normal((1000, 4))
    sc = choose_scene(full, limit, xs, ps, rng)  # type: ignore[arg-type]
    assert sc.scene == "full"
    assert sc.ln_bayes_factor is None
    assert "do not overlap" in sc.reason and "1e+03" in sc.reason
