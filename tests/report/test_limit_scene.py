"""The report under the scaling-limit scene: guidance from G_c, V1, V2, never from lam, Lam draws.

Under the limit scene the chain's lam and Lam follow the prior along the ridge of fixed
(G_c, V1 = sqrt(lam) V0, V2 = sqrt(Lam) V0). Moving every draw along that ridge (another lam,
same G_c, V1, V2) leaves the data's verdict unchanged, so it must leave the guidance unchanged;
the full-scene guidance, which reads lam and Lam, changes (the regression these tests pin).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from gvfit.fitting.parameters import default_parameter
from gvfit.model.plateau import flattest_point
from gvfit.report import limit_scene
from gvfit.report.draws import chain_draws
from gvfit.report.guidance import toughness_guidance
from gvfit.report.tables import advice_table
from gvfit.report.writer import write_report

E0 = 1.5e6  # Pa: a rubbery modulus for the strain figures


def _along_ridge(result, lam_new: float):
    """The same record with every draw moved to lam = lam_new at fixed G_c, V1, V2."""
    names = list(result.chain_names)
    ch = np.array(result.chain, dtype=float)
    par = {n: default_parameter(n) for n in names}
    phys = {n: par[n].from_coord(ch[..., i]) for i, n in enumerate(names)}
    G_c, V1 = phys["lam"] * phys["G0"], np.sqrt(phys["lam"]) * phys["V0"]
    V2 = np.sqrt(phys["Lam"]) * phys["V0"]
    new = {"G0": G_c / lam_new, "V0": V1 / math.sqrt(lam_new), "lam": np.full_like(G_c, lam_new)}
    new["Lam"] = (V2 / new["V0"]) ** 2
    for i, n in enumerate(names):
        if n in new:
            ch[..., i] = par[n].to_coord(new[n])
    return replace(result, chain=ch)


def _scene(result, scene: str):
    sel = result.selection.to_json()
    return replace(result, selection={**sel, "scene": {**sel["scene"], "scene": scene}})


@pytest.fixture(scope="module")
def shifted(limit_fit):
    return _along_ridge(limit_fit, 30.0)


def test_ridge_shift_keeps_G_c_V1_V2_and_changes_lam(limit_fit, shifted):
    a, b = chain_draws(limit_fit, max_draws=None), chain_draws(shifted, max_draws=None)
    for k in ("G_c", "V_jump_start", "V_jump_end"):
        np.testing.assert_allclose(b.get(k), a.get(k), rtol=1e-10)
    assert np.all(b.get("lam") == pytest.approx(30.0)) and np.median(a.get("lam")) > 500


def test_limit_guidance_does_not_move_along_the_lam_ridge(limit_fit, shifted):
    kw = dict(target_G_c=6000.0, service_G=2900.0, E0=E0)
    g0, g1 = toughness_guidance(limit_fit, **kw), toughness_guidance(shifted, **kw)
    assert g0.scene == g1.scene == "limit"
    for g in (g0, g1):
        assert g.jump.criterion.median is not None
    assert g1.jump.criterion.median == pytest.approx(g0.jump.criterion.median, rel=1e-12)
    assert g1.jump.flattest_slope.median == pytest.approx(g0.jump.flattest_slope.median, rel=1e-12)
    assert g1.jump.plateau_G.median == pytest.approx(g0.jump.plateau_G.median, rel=1e-12)
    assert g1.eps_c.median == pytest.approx(g0.eps_c.median, rel=1e-12)
    assert [r.has_jump.value for r in g1.target.routes] == [r.has_jump.value for r in g0.target.routes]
    assert [c.message for c in g1.caveats] == [c.message for c in g0.caveats]
    assert all("V1/V2" in r.statement for r in g0.target.routes) and "V1/V2" in g0.target.statement
    # the full-scene guidance reads the chain's lam, Lam: the same shift moves it
    f0, f1 = (toughness_guidance(_scene(r, "full"), **kw) for r in (limit_fit, shifted))
    assert abs(f1.jump.criterion.median / f0.jump.criterion.median - 1) > 0.02  # (1 - 1/lam)
    cut = [next(c.message for c in f.caveats if c.key == "cutoff") for f in (f0, f1)]
    assert cut[0] != cut[1]  # the fast-branch healing length x0/sqrt(lam) of the median lam


def test_limit_jump_numbers_are_those_of_V1_over_V2(limit_fit):
    g = toughness_guidance(limit_fit)
    d = chain_draws(limit_fit)
    r = d.get("V_jump_end") / d.get("V_jump_start")
    # Theorem 3's number tends to V1/V2 as lam -> inf (here at lam = LIMIT_LAM: 1e-8 relative)
    assert g.jump.criterion.median == pytest.approx(float(np.median(1.0 / r)), rel=1e-7)
    assert g.jump.plateau_decades.median == pytest.approx(float(np.median(np.log10(r))), rel=1e-7)
    assert "V1/V2" in g.jump.statement
    # the limit's flattest point: converged in lam (1/lam: 1e6 and 1e8 agree to ~1e-6)
    rm = float(np.median(r))
    a, b = (flattest_point(np.array([x]), np.array([x * rm**2])) for x in (1e6, limit_scene.LIMIT_LAM))
    assert a.slope[0] == pytest.approx(b.slope[0], rel=1e-4)


def test_limit_caveats_say_lam_is_not_determined_and_what_would_determine_it(limit_fit):
    g = toughness_guidance(limit_fit, E0=E0)
    keys = [c.key for c in g.caveats]
    assert "lam-not-determined" in keys
    assert not any(k.startswith("identifiability-") for k in keys)
    assert "molecular-scale" not in keys  # l is not determined: no reading of it
    msg = next(c.message for c in g.caveats if c.key == "lam-not-determined")
    bound = limit_scene.lam_lower_bound(limit_fit, chain_draws(limit_fit))
    assert f"λ ≥ {bound:.3g}" in msg and f"lam >= {bound:.3g}" in limit_fit.parameters["lam"].note
    assert "G0 = G_c/λ ≤" in msg and "threshold" in msg and "DMA" in msg and "dma=" in msg
    no_l = next(c.message for c in g.caveats if c.key == "no-l")
    assert "not determined" in no_l
    cut = next(c.message for c in g.caveats if c.key == "cutoff")
    assert f"λ ≥ {bound:.3g}" in cut
    # eps_c = (V2/V1) sqrt(2 G_c/(E0 L)): lam cancels
    d = chain_draws(limit_fit)
    L = limit_fit.data["sample_height"]
    want = np.median(d.get("V_jump_end") / d.get("V_jump_start") * np.sqrt(2 * d.get("G_c") / (E0 * L)))
    assert g.eps_c.median == pytest.approx(float(want), rel=1e-12)


def test_limit_report_has_no_kelvin_voigt_picture_and_shows_what_advice_narrows(limit_fit, saved):
    html = write_report(saved(limit_fit)).read_text()
    physics = html.split("Physical picture")[1].split("Convergence diagnostics")[0]
    assert "Kelvin-Voigt" not in physics and "Scaling-limit scene" in physics
    assert "no threshold G0 is drawn" in html
    assert "Scene: limit" in html


def test_advice_table_leaves_out_rows_that_narrow_nothing():
    class R:
        selection = {"scene": {"scene": "limit"}}
        advice = [
            {"G": 4.0, "V_expected": 1e-6, "ci95_shrink": 1.0, "lam_ci95_shrink": 0.55},
            {"G": 9.0, "V_expected": 2e-6, "ci95_shrink": 0.99, "lam_ci95_shrink": 0.95},
            {"G": 20.0, "V_expected": 3e-6, "ci95_shrink": 0.7, "lam_ci95_shrink": None},
        ]

    header, rows, notes = advice_table(R())
    assert [r[0] for r in rows] == ["4", "20"]  # the 9 J/m^2 row narrows neither by 10 %
    assert header[-1].startswith("95 % interval of log10(λ−1)") and rows[0][-1] == "55%" and rows[1][-1] == "—"
    assert not any("already determines w_c" in n for n in notes)
    R.advice = R.advice[:2]
    header, rows, notes = advice_table(R())
    assert [r[0] for r in rows] == ["4"]
    assert any("already determines w_c" in n for n in notes) and any("narrow λ" in n for n in notes)
    R.advice = R.advice[1:]
    header, rows, notes = advice_table(R())
    assert rows == [] and any("DMA" in n for n in notes)


def test_trace_and_corner_use_the_sampled_coordinates_the_gate_reports(limit_fit):
    from gvfit.report.plots_mcmc import _sampled

    chain, labels, keys = _sampled(limit_fit, np.asarray(limit_fit.chain))
    tau = limit_fit.diagnostics["gate"]["tau"]
    assert set(keys) == set(tau) and labels[0] == "log10(G_c)" and labels[3] == "log10(lam-1)"
    d = chain_draws(limit_fit, max_draws=None)
    kept, _ = limit_fit.kept_chain()
    flat = _sampled(limit_fit, np.asarray(kept))[0].reshape(-1, len(keys))
    np.testing.assert_allclose(flat[:, 0], np.log10(d.get("G_c")), rtol=1e-12)
    np.testing.assert_allclose(flat[:, 2], np.log10(d.get("V_jump_end")), rtol=1e-12)
    np.testing.assert_allclose(10 ** flat[:, 3] + 1.0, d.get("lam"), rtol=1e-9)


def test_limit_record_gives_the_jump_width_as_log10_V2_over_V1(limit_fit):
    """Theorem 3's plateau width log10(sqrt(lam Lam)/(lam-1)) tends to log10(V2/V1): determined
    under the limit scene (it was reported as undetermined)."""
    jd, v1, v2 = (limit_fit.derived[k] for k in ("jump_decades", "V_jump_start", "V_jump_end"))
    assert jd.median is not None and "scaling limit" in jd.note
    # the same draws: the median of the log ratio sits near the log of the medians' ratio
    # (V1, V2 are known to a few %, i.e. ~0.02 decades; their medians' ratio is within that)
    assert jd.median == pytest.approx(math.log10(v2.median / v1.median), abs=0.02)
    assert math.log10(v2.ci95[0] / v1.ci95[1]) < jd.ci95[0] < jd.ci95[1] < math.log10(v2.ci95[1] / v1.ci95[0])


def test_lam_hint_names_the_threshold_when_the_fast_branch_is_measured(limit_fit):
    """The bundled example has points above the jump: what leaves lam open is the missing
    threshold end, not a missing fast branch."""
    assert max(limit_fit.data.points["G"]) > 2 * limit_fit.derived["G_c"].median
    lam = next(i for i in limit_fit.identifiability if i["name"] == "lam")
    assert lam["status"] == "bounded below only"
    assert "near the threshold G0" in lam["message"] and "no data above the jump" not in lam["message"]
