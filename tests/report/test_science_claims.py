"""What the reports say about the jump, the plateau level, targets and the model's limits."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import gvfit
from gvfit.fitting.selection import Criteria, jump_probability, jump_verdict
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement
from gvfit.model import physical_from_scaled
from gvfit.model.plateau import flattest_point
from gvfit.report import tables, validity
from gvfit.report.draws import chain_draws
from gvfit.report.guidance import toughness_guidance


@pytest.fixture(scope="module")
def bend_fit():
    """SYNTHETIC: lam = 300, Lam = 1e4 (plateau 0.76 decades, flattest slope 0.69: no jump)."""
    m = synthetic_measurement(SyntheticTruth(lam=300.0, Lam=1e4), seed=3)
    return gvfit.fit(m, mcmc=False, seed=1)


def test_selection_records_p_jump_and_does_not_call_a_bend_a_jump(bend_fit):
    sel = bend_fit.selection
    assert sel["preferred"] == "zener"  # BIC does prefer the Zener *shape* ...
    assert sel["p_jump"] == 0.0  # ... but no posterior draw has a plateau flat enough
    text = sel["statement"]
    assert "no velocity jump" in text and "P(jump) = 0.00" in text
    assert "(a velocity jump)" not in text and "support the Zener model" not in text
    from gvfit.data import validate_record

    validate_record("fit_result", bend_fit.to_json())


def test_jump_verdict_follows_p_jump():
    kv = Criteria("kelvin-voigt", 3, 30, -50.0, 106.0, 115.0)
    z = Criteria("zener", 5, 30, -10.0, 30.0, 45.0)
    assert "has a velocity jump" in jump_verdict(kv, z, "zener", 0.99)
    assert "no velocity jump" in jump_verdict(kv, z, "zener", 0.01)
    assert "do not settle" in jump_verdict(kv, z, "zener", 0.5)
    assert "has no velocity jump" in jump_verdict(kv, z, "kelvin-voigt", 0.0)
    # the paper's elastomer (criterion 1e-3, slope 0.06) jumps; lam = 300, Lam = 1e4 does not
    assert jump_probability(np.array([1e3, 1e3]), np.array([1e9, 1e9])) == 1.0
    assert jump_probability(np.array([300.0]), np.array([1e4])) == 0.0


def test_plateau_level_is_reported_beside_G_c(bend_fit):
    g = toughness_guidance(bend_fit, service_G=0.9 * bend_fit.derived["G_c"].median)
    # flattest level 229.65 w0 against lam w0 = 300 (mpmath, tests/cases/science_mpmath.json):
    # posterior lam, Lam scatter by a few %, so the ratio of medians within 0.01
    ratio = g.jump.plateau_G.median / g.G_c.median
    assert abs(ratio - 229.651 / 300) < 0.01
    c = next(c for c in g.caveats if c.key == "plateau-level")
    assert "λ·G0" in c.message and "guidance uses" in c.message
    assert "plateau level" in g.service[0].statement
    assert g.G_c_used == "G_c = λ·G0"


def test_no_target_advice_without_a_jump(bend_fit):
    g = toughness_guidance(bend_fit, target_G_c=3 * bend_fit.derived["G_c"].median)
    assert g.target is None
    c = next(c for c in g.caveats if c.key == "no-target-advice")
    assert "no G_c to move" in c.message


def test_target_routes_recompute_the_jump_criterion(final_fit):
    """E_inf x F or l x F raise (lam-1)/sqrt(lam Lam) by ~sqrt(F); eps_c x sqrt(F) leaves it."""
    d = chain_draws(final_fit)
    G_c = d.get("G_c")
    target = 2.0 * float(np.median(G_c))
    g = toughness_guidance(final_fit, target_G_c=target)
    routes = {r.name.split(" ")[0] + r.name.split(" ")[1]: r for r in g.target.routes}
    assert set(routes) == {"E∞×", "l×", "E∞and", "ε_c×"}
    idx = np.unique(np.linspace(0, d.n - 1, min(d.n, 2000)).round().astype(int))
    lam, Lam, F = d.get("lam")[idx], d.get("Lam")[idx], np.maximum(target / G_c[idx], 1.0)

    def crit(a, b):
        return (1 - 1 / a) * np.sqrt(a / b)

    np.testing.assert_allclose(routes["E∞×"].criterion.median, np.median(crit(F * lam, Lam)), rtol=1e-12)
    np.testing.assert_allclose(routes["l×"].criterion.median, np.median(crit(lam, Lam / F)), rtol=1e-12)
    now = np.median(crit(lam, Lam))
    for k in ("E∞×", "l×", "E∞and"):  # lam ~ 100: (1 - 1/(F lam))/(1 - 1/lam) within 1 %
        assert routes[k].criterion.median / now == pytest.approx(np.sqrt(2.0), rel=0.01)
        assert routes[k].has_jump.value < g.jump.has_jump.value  # narrower plateau
    assert routes["ε_c×"].criterion.median == pytest.approx(now, rel=1e-12)
    assert routes["ε_c×"].has_jump.value == pytest.approx(g.jump.has_jump.value, abs=1e-12)
    assert "ε_c² lever" in g.target.statement and "independent of the specimen height" in g.target.statement


def test_implied_critical_strain_formula():
    """eps_c = sqrt(2 G0/(E0 l)): from w0 = E0 eps_c^2/(2 Lam) and G0 = w0 L, l = L/Lam."""
    G0, V0, lam, Lam, L, E0 = 80.0, 1e-4, 500.0, 1e7, 0.01, 2e6
    p = physical_from_scaled(G0, V0, lam, Lam, L, E0=E0)
    np.testing.assert_allclose(p.eps_c, np.sqrt(2 * G0 / (E0 * L / Lam)), rtol=1e-14)
    np.testing.assert_allclose(validity.critical_strain(lam * G0, lam, E0, L / Lam), p.eps_c, rtol=1e-14)
    assert validity.critical_strain_message(0.5) is None
    assert validity.critical_strain_message(3.0)[0] == "info"
    assert validity.critical_strain_message(30.0)[0] == "warning"


def test_shear_wave_speed_and_inertia_warning(final_fit):
    c, how = validity.shear_wave_speed(E0=1e6)
    assert c == pytest.approx(np.sqrt(1e6 / 3000.0), rel=1e-14) and "assumed" in how
    c2, how2 = validity.shear_wave_speed(E0=1e6, density=1100.0)
    assert c2 == pytest.approx(np.sqrt(1e6 / 3300.0), rel=1e-14) and "given" in how2
    assert "ASSUMED" in validity.shear_wave_speed()[1]
    assert validity.inertia_message(20.0, "x", 1.0, {}) is None  # 0.05 c: fine
    sev, msg = validity.inertia_message(20.0, "x", 5.0, {})
    assert sev == "warning" and "0.25 c" in msg
    # the synthetic fit's cracks are slow (<1 m/s); a (fictitious) wave speed of 1 mm/s flags them
    g = toughness_guidance(final_fit, wave_speed=1e-3)
    inertia = next(c for c in g.caveats if c.key == "inertia")
    assert "(given)" in inertia.message and "end of the jump" in inertia.message
    assert not any(c.key == "inertia" for c in toughness_guidance(final_fit).caveats)
    with pytest.raises(gvfit.report.errors.ReportError, match="wave speed = -1"):
        toughness_guidance(final_fit, wave_speed=-1.0)


def test_front_healing_length_below_the_cutoff_is_flagged(final_fit):
    g = toughness_guidance(final_fit)
    c = next(c for c in g.caveats if c.key == "cutoff")
    lam = final_fit.parameters["lam"].median
    # fast branch: xi_1 -> 1/sqrt(lam), x0/l = sqrt((1 - 1/Lam)/2) with mu = E0
    assert f"{np.sqrt(0.5 / lam):.2g} l" in c.message and "assuming μ = E0" in c.message


def test_student_t_sigma_is_labelled_as_the_t_scale():
    fake = SimpleNamespace(parameters={}, derived={}, noise={"name": "student-t", "dof": 4})
    assert "scale of the Student-t" in tables.description("sigma", fake.noise)
    assert "ν = 4" in tables.description("sigma", fake.noise)
    assert tables.description("sigma", {"name": "lognormal"}) == "scatter of ln G about the model"
    assert "0.38 G_c" in tables.DESCRIPTIONS["V_jump_start"]


def test_flattest_point_vectorises_over_draws():
    lam = np.array([1e3, 300.0, np.inf, 1e3])
    Lam = np.array([1e9, 1e4, 1e6, 1e3])
    f = flattest_point(lam, Lam)
    assert list(f.has_jump) == [True, False, False, False]
    assert np.isnan(f.slope[2])


def test_report_headline_says_jump_only_when_likely(bend_fit):
    from gvfit.report.report_html import _key_numbers

    g = toughness_guidance(bend_fit)
    html = _key_numbers(bend_fit, g)
    assert "G_c (jump)" not in html and "P(jump) = 0.00" in html
