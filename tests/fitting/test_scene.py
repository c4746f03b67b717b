"""Scene choice (full model vs scaling limit) and fits of lab windows that end final."""

from __future__ import annotations

import json

import numpy as np
import pytest

import gvfit
from gvfit.data.schemas import validate_record
from gvfit.fitting.scene import bridge_log_ratio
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
    assert set(g["rhat"]) == {"G_c", "V1", "V2", "lam", "sigma"}  # every coordinate gated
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
