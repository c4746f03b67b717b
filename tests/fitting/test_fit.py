"""gvfit.fit end to end: recovery, determinism, the record, and the pinned failure modes."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import gvfit
from gvfit.data.schemas import validate_record
from gvfit.fitting import FitError, FitResult, GateCriteria, LogNormal
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.leastsq import least_squares
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.parameters import build_parameters
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement


def _z(summary, truth):
    """(ln median - ln truth) in units of the posterior sd of ln x (from the 68 % interval)."""
    lo, hi = summary.ci68
    return (np.log(summary.median) - np.log(truth)) / (0.5 * (np.log(hi) - np.log(lo)))


def test_recovers_parameters_and_transition_energy(zener_fit, synthetic):
    r, t = zener_fit, synthetic.truth
    assert r.status == "final" and r.final
    # A calibrated posterior misses by > 4 sd with probability 6e-5: a miss means a bias.
    for name, truth in (("G0", t.G0), ("V0", t.V0), ("lam", t.lam), ("Lam", t.Lam)):
        assert abs(_z(r.parameters[name], truth)) < 4.0, name
    assert abs(_z(r.derived["G_c"], t.G_c)) < 4.0
    assert abs(_z(r.derived["w_c"], t.w_c)) < 4.0
    # with 5 % scatter on 30 points, ln G_c is known to ~2 % (posterior sd); 4 sd -> 10 %
    assert r.derived["G_c"].median == pytest.approx(t.G_c, rel=0.10)
    assert r.derived["w_c"].unit == "J/m^3" and r.derived["G_c"].unit == "J/m^2"
    assert r.parameters["V0"].unit == "m/s"


def test_record_is_schema_valid_and_round_trips(zener_fit, tmp_path):
    record = zener_fit.to_json()
    validate_record("fit_result", record)
    json.dumps(record, allow_nan=False)  # strict JSON: no NaN/inf anywhere
    zener_fit.save(tmp_path)
    back = FitResult.load(tmp_path)
    assert back == zener_fit
    # the saved chain keeps every chain_thin-th step in single precision (gvfit.fitting.result_io)
    np.testing.assert_allclose(back.chain, zener_fit.chain[:: back.chain_thin], rtol=1e-6, atol=1e-6)
    assert back.lmfit_result is None  # in memory only
    assert zener_fit.lmfit_result.success  # the underlying lmfit result, for lmfit users


def test_same_seed_same_result(synthetic, zener_fit):
    again = gvfit.fit(synthetic, seed=1)
    np.testing.assert_array_equal(again.chain, zener_fit.chain)
    assert again.parameters == zener_fit.parameters


def test_record_reports_diagnostics_and_ladder(zener_fit):
    d = zener_fit.diagnostics
    assert d["converged"] and d["gate"]["passed"]
    assert d["least_squares"]["n_reached_optimum"] >= 2  # not one lucky start
    assert d["least_squares"]["at_bound"] == []
    assert np.isfinite(d["least_squares"]["covariance_condition"])
    assert zener_fit.selection["preferred"] == "zener"
    assert "Zener" in zener_fit.selection["statement"]
    ids = {i["name"]: i["status"] for i in zener_fit.identifiability}
    assert ids["lam"] == "constrained" and ids["G0"] == "constrained"
    # advice rows narrow something (>= 10 %); when none does, the record says so
    assert all(a["ci95_shrink"] <= 0.9 or (a["lam_ci95_shrink"] or 1) <= 0.9 for a in zener_fit.advice)
    assert zener_fit.advice or "less than 10%" in zener_fit.selection["advice_note"]


def test_predictive_band_brackets_the_data(zener_fit, synthetic):
    p = zener_fit.predictive
    lo = np.interp(np.log(synthetic.V), np.log(p["V"]), np.log(p["G_new_point_ci95"][0]))
    hi = np.interp(np.log(synthetic.V), np.log(p["V"]), np.log(p["G_new_point_ci95"][1]))
    inside = np.mean((np.log(synthetic.G) >= lo) & (np.log(synthetic.G) <= hi))
    assert inside >= 0.8  # 95 % band, 30 points: P(< 80 % inside) ~ 1e-4


def test_plain_arrays_and_missing_height(synthetic):
    r = gvfit.fit((synthetic.V, synthetic.G), mcmc=False, seed=0)
    assert r.status == "least-squares-only" and r.interval_method == "laplace"
    assert r.derived["w_c"].median is None and "sample height" in r.derived["w_c"].note
    assert r.derived["G_c"].median == pytest.approx(synthetic.truth.G_c, rel=0.1)
    assert "LEAST SQUARES ONLY" in r.summary()


def test_fixed_lam_and_known_physics(synthetic):
    t = synthetic.truth
    r = gvfit.fit(synthetic, fix={"lam": t.lam}, mcmc=False, known=gvfit.fitting.KnownPhysical(E0=1e6, mu=1e6))
    assert r.parameters["lam"].fixed and r.parameters["lam"].median == t.lam
    assert "lam" not in r.diagnostics["least_squares"]["optimum"]
    for name in ("E_inf", "eps_c", "eta", "l"):
        assert r.derived[name].median > 0
    assert r.derived["E_inf"].median == pytest.approx(t.lam * 1e6)


def test_prior_on_lam_pulls_towards_it(synthetic):
    free = gvfit.fit(synthetic, mcmc=False)
    tight = gvfit.fit(synthetic, mcmc=False, priors={"lam": LogNormal(200.0, 0.05)})
    assert tight.parameters["lam"].median > free.parameters["lam"].median * 1.3


# -- pinned failure modes -----------------------------------------------------------------


def test_too_few_points_is_an_error():
    m = synthetic_measurement(n_points=5)
    with pytest.raises(FitError, match="5 data points: a fit needs at least 6"):
        gvfit.fit(m)


def test_non_positive_G_names_the_row():
    m = synthetic_measurement()
    G = m.G.copy()
    G[4] = -1.0
    with pytest.raises(FitError, match=r"G \(fracture energy, J/m\^2\)\[4\] = -1.0 must be"):
        gvfit.fit((m.V, G))


def test_no_fast_branch_data_says_lam_is_only_bounded_below():
    # all points below G_c: nothing shows where the jump ends or how high it goes
    m = synthetic_measurement(SyntheticTruth(lam=100.0), seed=2, branches=("slow",), n_points=20)
    r = gvfit.fit(m, seed=3, max_steps=3000)
    ids = {i["name"]: i for i in r.identifiability}
    if r.derived["G_c"].note and r.derived["G_c"].note.startswith("not decided"):
        # the window also reads as the fast branch above its floor (lam -> inf): the readings are
        # weighed, and the pooled lam runs from the threshold reading's ~100 over decades
        assert ids["lam"]["status"] in ("bounded below only", "weakly constrained")
        lo, hi = r.derived["G_c"].ci95
        assert lo <= m.truth.G_c <= hi
    else:
        assert ids["lam"]["status"] == "bounded below only"
        assert "no data above the jump" in ids["lam"]["message"]
    # Lam: the posterior spans small Lam (no jump at all) to the bound; not "constrained"
    assert ids["Lam"]["status"] in ("bounded below only", "weakly constrained", "not constrained")


def test_all_points_on_one_plateau_says_lam_is_only_bounded_below():
    m = synthetic_measurement(seed=4, branches=("plateau",), n_points=20)
    r = gvfit.fit(m, seed=5, max_steps=2500)
    ids = {i["name"]: i for i in r.identifiability}
    assert ids["lam"]["status"] == "bounded below only"
    assert "no data above the jump" in ids["lam"]["message"]
    if r.status == "final":  # explored to the gate: then the plateau's G_c must hold the truth
        lo, hi = r.derived["G_c"].ci95
        assert lo <= m.truth.G_c <= hi
    else:
        assert "NOT FINAL" in r.summary()


def test_robust_noise_model_resists_an_outlier():
    m = synthetic_measurement(seed=6, outliers=1)
    t = m.truth
    normal = gvfit.fit(m, mcmc=False)
    robust = gvfit.fit(m, mcmc=False, noise="student-t")
    # one point x3 inflates the lognormal scatter; Student-t keeps it near the true 5 %
    assert normal.parameters["sigma"].median > 2 * t.sigma
    assert robust.parameters["sigma"].median < 1.6 * t.sigma
    err_n = abs(np.log(normal.derived["G_c"].median / t.G_c))
    err_t = abs(np.log(robust.derived["G_c"].median / t.G_c))
    assert err_t <= err_n + 0.01


def test_bad_start_alone_is_rescued_by_the_multistart():
    data = as_fit_data(synthetic_measurement(seed=0))
    obj = Objective(data, "zener", "lognormal", build_parameters(("G0", "V0", "lam", "Lam", "sigma")))
    bad = np.array([5.0, 2.0, 7.0, 13.0, 0.4])  # G0 = 1e5, V0 = 100 m/s, lam = 1e7 ...
    default = least_squares(obj)
    multi = least_squares(obj, extra_start=bad)
    # the optimum does not depend on the start: same cost to 1e-6, most starts agree
    assert multi.cost == pytest.approx(default.cost, abs=1e-6)
    assert multi.n_reached >= multi.n_starts // 2


def test_chain_that_fails_the_gate_is_marked_everywhere(synthetic, tmp_path):
    strict = GateCriteria(min_tau_multiple=50.0)
    r = gvfit.fit(synthetic, seed=2, min_steps=200, max_steps=200, gate=strict)
    assert r.status == "not-converged" and not r.final
    assert not r.diagnostics["gate"]["passed"] and not r.diagnostics["converged"]
    assert any("50 tau" in s for s in r.diagnostics["reasons"])
    assert r.summary().startswith("!!!")
    r.save(tmp_path)
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "not-converged"


def test_kelvin_voigt_record_has_no_lam_and_no_jump(synthetic):
    r = gvfit.fit(synthetic, model="kelvin-voigt", mcmc=False)
    assert r.model == "kelvin-voigt"
    assert r.parameters["lam"].median is None and "Kelvin-Voigt" in r.parameters["lam"].note
    assert r.derived["G_c"].median is None
    json.dumps(r.to_json(), allow_nan=False)


def test_auto_picks_kelvin_voigt_for_kelvin_voigt_like_data():
    # truth lam = inf (Kelvin-Voigt): the Zener model nests it, so its extra parameter buys
    # only noise, ~chi2(1)/2 in ln L, less than the BIC price ln(30)/2 in ~93 % of datasets
    m = synthetic_measurement(SyntheticTruth(lam=np.inf, Lam=1e4), seed=2, branches=("slow",))
    r = gvfit.fit(m, model="auto", mcmc=False)
    assert r.selection["preferred"] == "kelvin-voigt" and r.model == "kelvin-voigt"


def test_import_gvfit_stays_light():
    code = "import sys, gvfit; bad = [m for m in ('lmfit', 'emcee', 'matplotlib') if m in sys.modules]; print(bad)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    # lmfit imports matplotlib when installed, so gvfit.fitting imports lmfit only on use
    code = "import sys, gvfit.fitting; print('matplotlib' in sys.modules or 'lmfit' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_fitted_G_c_outside_the_plausible_range_stops_the_fit(synthetic):
    # plain arrays pass no loader range check: G in kJ/m^2 given as MJ/m^2 must still stop
    with pytest.raises(gvfit.FitError) as info:
        gvfit.fit((synthetic.V, synthetic.G * 1e3), mcmc=False, seed=0)
    assert "G_c" in str(info.value) and "accept_range={'G_c'}" in str(info.value)
    assert info.value.option == "accept_range"  # the CLI says it as --accept-range G_c
