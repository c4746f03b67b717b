"""Toughness guidance: numbers from the chain, stated assumptions, what the model cannot say."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.report.draws import chain_draws
from gvfit.report.errors import ReportError
from gvfit.report.guidance import toughness_guidance


def test_probabilities_are_fractions_of_the_chain(final_fit):
    d = chain_draws(final_fit)
    G_c = d.get("G_c")
    service = float(np.quantile(G_c, 0.3))
    g = toughness_guidance(final_fit, service_G=service, target_G_c=2 * float(np.median(G_c)))
    assert g.draws_source == "mcmc"
    assert g.service[0].exceeds_G_c.value == pytest.approx(np.mean(G_c < service))
    assert 0.25 < g.service[0].exceeds_G_c.value < 0.35
    F = g.target.factor
    assert F.median == pytest.approx(np.median(2 * np.median(G_c) / G_c), rel=1e-9)
    assert "ε_c" in g.target.assumption and "G_c ∝ l·E∞" in g.target.assumption
    # G_c = E_inf eps_c^2 l / 2 does not depend on L: no "L stays the same" assumption
    assert "L does not enter" in g.target.assumption and "stay the same" not in g.target.assumption
    assert g.target.already_met.value == pytest.approx(np.mean(G_c >= 2 * np.median(G_c)))


def test_chain_draws_reproduce_the_recorded_G_c_interval(final_fit):
    G_c = chain_draws(final_fit, max_draws=None).get("G_c")
    s = final_fit.derived["G_c"]
    assert np.median(G_c) == pytest.approx(s.median, rel=1e-9)
    assert np.quantile(G_c, 0.025) == pytest.approx(s.ci95[0], rel=1e-9)


def test_strain_check_needs_E0_and_uses_w_equals_E0_eps2_over_2(final_fit):
    g = toughness_guidance(final_fit, service_strain=0.5)
    assert g.service[0].exceeds_G_c is None and "needs E0" in g.service[0].statement
    E0 = 1e6
    g = toughness_guidance(final_fit, service_strain=0.5, E0=E0)
    G_c = chain_draws(final_fit).get("G_c")
    Gs = 0.5 * E0 * 0.25 * final_fit.data["sample_height"]
    assert g.service[0].G_equivalent.median == pytest.approx(Gs)
    assert g.service[0].exceeds_G_c.value == pytest.approx(np.mean(G_c < Gs))
    assert g.critical_strain.median == pytest.approx(
        np.median(np.sqrt(2 * chain_draws(final_fit).get("w_c") / E0)), rel=1e-9
    )


def test_jump_margin_and_caveats(final_fit):
    g = toughness_guidance(final_fit)
    lam, Lam = final_fit.parameters["lam"].median, final_fit.parameters["Lam"].median
    assert g.jump.criterion.median == pytest.approx((lam - 1) / np.sqrt(lam * Lam), rel=0.3)
    # truth lam = 100, Lam = 1e6: (lam-1)/sqrt(lam Lam) = 0.0099, flattest slope 0.197, right at
    # the 0.2 criterion, so the posterior straddles it; P(jump) is the fraction of draws
    d = chain_draws(final_fit)
    from gvfit.model.plateau import flattest_point

    idx = np.unique(np.linspace(0, d.n - 1, min(d.n, 2000)).round().astype(int))
    frac = np.mean(flattest_point(d.get("lam")[idx], d.get("Lam")[idx]).has_jump)
    assert g.jump.has_jump.value == pytest.approx(frac, abs=1e-12)
    assert 0.5 < g.jump.has_jump.value < 1.0
    keys = {c.key for c in g.caveats}
    assert "overdamped" in keys  # always: the divergence at w_inf is an artefact
    assert "molecular-scale" not in keys  # synthetic truth l = L/Lam = 1e-8 m: structural scale
    assert "not-final" not in keys


def test_sub_molecular_l_is_flagged(example_copy):
    import gvfit

    # the SYNTHETIC SBR example was made with Lam = 2e9, L = 10 mm: l = 5e-12 m
    with pytest.warns(gvfit.NotFinalWarning):
        r = gvfit.fit(gvfit.load(example_copy("sbr_unfilled.csv")), mcmc=False)
    g = toughness_guidance(r, E0=1e6)
    c = next(c for c in g.caveats if c.key == "molecular-scale")
    assert "effective parameter" in c.message and r.derived["l"].median < 1e-10
    # no claim that such an l "still ranks formulations"
    assert "ranks formulations" not in c.message and "rank" in c.message
    # with E0 known the implied eps_c = sqrt(2 G0/(E0 l)) is shown, and flagged: in the hundreds
    from gvfit.report import validity

    assert g.eps_c.median > validity.EPS_C_UNPHYSICAL
    e = next(c for c in g.caveats if c.key == "critical-strain")
    assert e.severity == "warning" and "unphysical" in e.message


def test_not_final_and_no_chain_are_stated(ls_fit, failed_gate_fit):
    g = toughness_guidance(ls_fit, service_G=1000.0)
    keys = {c.key for c in g.caveats}
    assert {"not-final", "no-chain"} <= keys and g.draws_source == "laplace-lognormal"
    g = toughness_guidance(failed_gate_fit)
    assert any(c.key == "not-final" and "NOT FINAL" in c.message for c in g.caveats)


def test_kelvin_voigt_has_no_G_c_and_says_so(synthetic):
    import gvfit

    with pytest.warns(gvfit.NotFinalWarning):
        r = gvfit.fit(synthetic, model="kelvin-voigt", mcmc=False)
    g = toughness_guidance(r, service_G=100.0)
    assert g.G_c.median is None
    assert "no velocity jump" in g.jump.statement
    assert any(c.key == "kelvin-voigt" for c in g.caveats)
    assert g.service[0].exceeds_G_c is None


def test_bad_inputs_name_the_value(final_fit):
    with pytest.raises(ReportError, match="target G_c = -1"):
        toughness_guidance(final_fit, target_G_c=-1.0)
    with pytest.raises(ReportError, match="E0 = 0"):
        toughness_guidance(final_fit, service_strain=0.1, E0=0.0)
