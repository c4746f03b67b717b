"""One-branch scenes: the closed forms against the exact relation, the grid, and the fit's record."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import gvfit
from gvfit.fitting import branches
from gvfit.fitting.synthetic import SyntheticMeasurement, SyntheticTruth, lab_window_measurement
from gvfit.model import nu_of_w
from gvfit.model.scaling import g_ratio_fast, g_ratio_limit, g_ratio_slow, g_ratio_top

SCHEMA = Path(__file__).resolve().parents[2] / "data_schemas" / "fit_result.schema.json"


# -- closed forms ------------------------------------------------------------------------------
def _dist(f, g) -> float:
    return float(np.max(np.abs(f / g - 1.0)))


def test_slow_and_fast_curves_are_the_limits_one_over_r():
    """g_ratio_slow / g_ratio_fast are g_ratio_limit at V2 -> inf / V1 -> 0; distance ~ V1/V2."""
    V = np.geomspace(0.05, 50.0, 25)
    d_slow = [_dist(g_ratio_limit(V, 1.0, r), g_ratio_slow(V, 1.0)) for r in (1e5, 1e6)]
    d_fast = [_dist(g_ratio_limit(V, 1.0 / r, 1.0), g_ratio_fast(V, 1.0)) for r in (1e5, 1e6)]
    for d in (d_slow, d_fast):
        assert d[1] < 3e-4  # C/r with C ~ 50-100 over this window (V/V1 up to 50, V/V2 down to 0.05)
        assert d[0] / d[1] == pytest.approx(10.0, rel=0.05)  # first order in 1/r


def test_top_curve_is_the_limit_one_over_r_squared():
    """G/G_inf -> (c/(1+c))^2 at fixed c = V V1/V2^2 as r = V2/V1 -> inf, distance ~ 1/r^2."""
    c = np.geomspace(1e-2, 1e2, 25)
    d = []
    for r in (1e3, 1e4):
        d.append(_dist(g_ratio_limit(c * r**2, 1.0, r) / r**2, g_ratio_top(c * r**2, r**2)))
    assert d[1] < 3e-4
    assert d[0] / d[1] == pytest.approx(100.0, rel=0.05)


def test_fast_curve_is_the_threshold_end_of_the_slow_branch():
    """The full model near G0 at lam, Lam -> inf is the fast-branch curve with G* = G0: the
    reason a window rising from a floor cannot tell G_c from G0 by shape."""
    from scipy.optimize import least_squares

    lam, Lam = 1e8, 1e14
    w = np.geomspace(1.1, 30.0, 30)
    nu = np.asarray(nu_of_w(w, lam, Lam))
    res = least_squares(lambda p: np.log(w) - p[1] - np.log(g_ratio_fast(nu, 10 ** p[0])), [0.3, 0.1])
    assert np.max(np.abs(res.fun)) < 2e-6
    assert abs(res.x[1]) < 2e-6  # G* = G0


def test_slow_reading_at_finite_r_is_the_scaling_limit():
    """log_shape("slow", t) is g_ratio_limit with V2 = V1 10^t, and p^2 as t -> inf."""
    V = np.geomspace(1e-2, 1e2, 15)
    got = branches.log_shape("slow", V, np.array([0.0]), np.array([1.5]))[0]
    assert np.max(np.abs(got - np.log(g_ratio_limit(V, 1.0, 10**1.5)))) < 1e-14
    big = branches.log_shape("slow", V, np.array([0.0]), np.array([8.0]))[0]
    assert np.max(np.abs(big - np.log(g_ratio_slow(V, 1.0)))) < 1e-5  # O(V/V2) = 1e-6 x C


# -- the grid --------------------------------------------------------------------------------
def _slow_data(seed: int = 0, n: int = 30, sigma: float = 0.05):
    rng = np.random.default_rng(seed)
    V = np.geomspace(0.3, 10.0, n) * 1e-4
    G = 500.0 * g_ratio_slow(V, 1e-4) * np.exp(sigma * rng.standard_normal(n))
    return V, G


BOX = ((-3.0, 14.0), (-13.0, 7.0), (-4.0, np.log10(3.0)))


def test_grid_evidence_is_converged_in_the_grid_size(monkeypatch):
    """ln Z and the posterior of the slow reading do not move when the grid is refined."""
    V, G = _slow_data()
    a = branches.branch_posterior("slow", V, G, np.zeros(V.size), *BOX, np.random.default_rng(0))
    monkeypatch.setattr(branches, "N_V", 2 * branches.N_V)
    monkeypatch.setattr(branches, "N_S", 2 * branches.N_S)
    b = branches.branch_posterior("slow", V, G, np.zeros(V.size), *BOX, np.random.default_rng(0))
    assert a.resolved and b.resolved
    assert a.ln_evidence == pytest.approx(b.ln_evidence, abs=0.01)
    # medians agree to the Monte-Carlo error of 4000 draws (sd / sqrt(4000) ~ 0.016 sd)
    sd = np.std(a.samples[:, 0])
    assert abs(np.median(a.samples[:, 0]) - np.median(b.samples[:, 0])) < 0.1 * sd


def test_slow_data_are_read_as_the_slow_branch_not_the_fast_one():
    V, G = _slow_data(sigma=0.03)
    boxes = {"slow": BOX, "fast": BOX, "top": ((-3.0, 30.0), (-30.0, 30.0), BOX[2])}
    br = branches.read_branches(V, G, np.zeros(V.size), boxes, np.random.default_rng(1))
    assert br.weights["fast"] < 1e-6
    assert br.weights["slow"] > br.weights["top"]
    q = 10 ** np.quantile(br.posteriors["slow"].samples[:, 0], [0.025, 0.975])
    assert q[0] < 500.0 < q[1]


# -- the fit -----------------------------------------------------------------------------------
def _validate(record: dict) -> None:
    import jsonschema

    jsonschema.validate(json.loads(json.dumps(record, default=float)), json.loads(SCHEMA.read_text()))


@pytest.fixture(scope="module")
def slow_fit():
    m = lab_window_measurement(5009, "slow-only")  # SYNTHETIC, points at 0.15-0.9 G_c only
    return m, gvfit.fit(m, seed=1)


@pytest.fixture(scope="module")
def undecided_fit():
    m = lab_window_measurement(5001, "slow-only")  # SYNTHETIC; slow and fast-branch readings rival
    return m, gvfit.fit(m, seed=1)


def test_slow_only_window_ends_final_with_a_G_c_lower_bound_holding_the_truth(slow_fit):
    m, r = slow_fit
    t = m.truth
    assert r.selection["scene"]["scene"] == "slow-branch"
    assert r.status == "final"
    g = r.derived["G_c"]
    assert g.ci95[0] <= t.G_c <= g.ci95[1]
    bound = float(g.note.split("G_c >= ")[1].split(" J/m^2")[0])
    assert bound <= t.G_c  # the reported lower bound holds the truth
    assert r.derived["V_jump_end"].median is None and "V_jump_end >" in r.derived["V_jump_end"].note
    v1 = np.sqrt(t.lam) * t.V0
    assert r.derived["V_jump_start"].ci95[0] <= v1 <= r.derived["V_jump_start"].ci95[1]
    for name in ("G0", "V0", "lam", "Lam"):
        assert r.parameters[name].median is None and r.parameters[name].note
    weights = {x["reading"]: x["weight"] for x in r.selection["scene"]["readings"]}
    assert weights["slow"] >= 0.95  # decided: one reading carries 95 % of the evidence
    assert r.diagnostics["mode_weights"] == []
    assert "one-branch window" in r.selection["statement"]
    _validate(r.to_json())


def test_undecided_one_branch_window_is_final_with_G_c_per_reading_and_mode_weights(undecided_fit):
    """Rival readings (G_c above every point, or below) are each sampled on their own grid:
    the fit is final on what it determines, G_c is null with each reading's interval or
    bound, and the weights are in the record."""
    m, r = undecided_fit
    t = m.truth
    readings = {x["reading"]: x for x in r.selection["scene"]["readings"]}
    w = {k: x["weight"] for k, x in readings.items()}
    assert max(w.values()) < 0.95 and w["slow"] > 0.05  # the data do not decide
    assert r.status == "final" and r.diagnostics["converged"]
    assert all(readings[k]["resolved"] for k in readings if readings[k]["sampled"])
    assert r.derived["G_c"].median is None and r.derived["G_c"].ci95 is None
    assert "not determined" in r.derived["G_c"].note and "slow reading" in r.derived["G_c"].note
    slow = readings["slow"]["determines"]
    ci = slow["intervals"]["G_c"]["ci95"]
    assert ci[0] <= t.G_c <= ci[1]  # the true reading's interval holds the truth
    assert slow["bounds"]["G_c"]["lower"] <= t.G_c
    assert readings["top"]["determines"]["bounds"]["G_c"]["upper"] == pytest.approx(float(np.min(m.G)))
    modes = r.diagnostics["mode_weights"]
    assert {x["reading"] for x in modes} == {k for k in readings if readings[k]["sampled"]}
    assert sum(x["weight"] for x in modes) == pytest.approx(1.0)
    assert r.derived["V_jump_start"].median is None and r.derived["V_jump_end"].median is None
    _validate(r.to_json())


def test_grid_refinement_reaches_a_peak_inside_a_wide_coarse_cell():
    """Regression: the top reading of this window peaked in the coarse cell next to the fine
    grid; the fine grid stayed short of it, the grid was never resolved and its evidence
    came out 2.3 nats low. The fine grid now reaches the grid points beyond the end cells."""
    from gvfit.fitting import api, branch_scene

    m = lab_window_measurement(5000, "slow-only")  # SYNTHETIC
    s = api._setup(m, None, "zener", "lognormal", None, None, None, None, 4.0, 0)
    obj = api._objective(s.data, "zener", "lognormal", {}, {}, {}, 4.0, "data")
    boxes, _ = branch_scene._boxes(obj)
    d = obj.data
    b = boxes["top"]
    p = branches.branch_posterior("top", d.V, d.G, d.u_lnG * np.ones(d.n), *b, np.random.default_rng(0))
    assert p.resolved
    # brute force: a dense uniform grid over the bulk, same sigma treatment
    v = np.linspace(-4.3, -3.3, 4001)
    q = np.quantile(p.samples[:, 1], [0.16, 0.5, 0.84])
    lm, _, _, _ = branches._marginal(
        np.log(d.G)[None, :] - branches.log_shape("top", d.V, v),
        d.u_lnG**2 * np.ones(d.n),
        np.linspace(-2.5, -0.5, 400),
    )
    from scipy.special import logsumexp

    pv = np.exp(logsumexp(lm, axis=1) - logsumexp(lm))
    med = float(np.interp(0.5, np.cumsum(pv), v))
    assert abs(q[1] - med) < 0.25 * (q[2] - q[0])  # the grid's median within a quarter of the 68 % width


def test_slow_only_window_advice_says_measure_above_the_jump(slow_fit):
    _, r = slow_fit
    assert all(a.ci95_shrink <= 0.9 for a in r.advice)  # rows that narrow nothing are left out
    assert "points above the jump" in r.selection["advice_note"]


def _fast_only(seed: int) -> SyntheticMeasurement:
    """SYNTHETIC: 30 points on the fast branch (1.1-30 G_c), V1 far below (V2/V1 = 1e4)."""
    rng = np.random.default_rng(seed)
    t = SyntheticTruth(G0=20.0, V0=1e-7, lam=1e3, Lam=1e11, sigma=0.05)
    r = np.geomspace(1.1, 30.0, 30) * t.lam
    V = t.V0 * np.asarray(nu_of_w(r, t.lam, t.Lam))
    G = t.G0 * r * np.exp(t.sigma * rng.standard_normal(r.size))
    return SyntheticMeasurement(
        V=V,
        G=G,
        sample_height=t.sample_height,
        truth=t,
        seed=seed,
        metadata={"synthetic": True, "sample_height": t.sample_height},
    )


def test_fast_only_window_weighs_the_floor_against_the_threshold_reading_in_the_full_model():
    """A window on the fast branch only is, at finite lam, weighed by the data against the
    threshold end of the slow branch (the same curve in the scaling limit): with that rival
    found by least squares, both are basins of the full model weighed by bridge sampling
    (gvfit.fitting.branch_scene.threshold_rival), and G_c is decided only by 95 % of the
    evidence. The floor reading's own interval holds the truth."""
    m = _fast_only(3)
    r = gvfit.fit(m, seed=1)
    t = m.truth
    assert r.selection["scene"]["scene"] != "fast-branch"
    assert "threshold reading" in r.selection["scene"]["reason"]
    modes = r.diagnostics["mode_weights"]
    (thr,) = [x for x in modes if x["threshold_reading"]]
    (floor,) = [x for x in modes if not x["threshold_reading"]]
    assert abs(thr["weight"] + floor["weight"] - 1.0) < 1e-12 and 0.0 < floor["weight_se"] < 0.1
    g = floor["summaries"]["G_c"]["ci95"]
    assert g[0] <= t.G_c <= g[1]
    v2 = np.sqrt(t.Lam) * t.V0
    v = floor["summaries"]["V_jump_end"]["ci95"]
    assert v[0] <= v2 <= v[1]
    pooled = r.derived["G_c"]
    assert pooled.ci95[0] <= t.G_c <= pooled.ci95[1]
    if floor["weight"] < 0.95:
        assert pooled.note.startswith("not decided") and f"weight {floor['weight']:.2f}" in pooled.note
    assert r.status != "final" or all(x["gate_passed"] for x in modes if x["pooled_fraction"] > 0)
    _validate(r.to_json())
