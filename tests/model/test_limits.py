"""Asymptotes (Theorem 2, Lemma 2), the plateau (Theorem 3), scales and the jump criterion."""

from __future__ import annotations

import numpy as np
import pytest

import gvfit.model as m

CASES = [(1e3, 1e9), (10.0, 100.0), (2.0, 1e4), (1e3, 1e4), (1 + 1e-3, 1e6)]


@pytest.mark.parametrize(("lam", "Lam"), CASES)
def test_theorem2_low_velocity_is_first_order(lam, Lam):
    """Error of eps~ ~ 1/sqrt(Lam) + (sqrt(Lam)-1) nu/(2 Lam) is O(nu^2): relative to the
    linear term it must fall 100x when nu falls 100x. The O(nu^2) coefficient grows with
    s = 1/(lam-1), so nu is taken in units of 1/(1+s) (the first-order regime)."""
    nus = np.array([1e-3, 1e-5]) * (lam - 1) / lam
    e = m.eps_ratio(nus, lam, Lam)
    lin = e - 1 / np.sqrt(Lam)
    rel = np.abs(e - m.eps_ratio_low_velocity(nus, Lam)) / lin
    assert rel[0] < 0.05
    np.testing.assert_allclose(rel[1] / rel[0], 1e-2, rtol=0.05)


@pytest.mark.parametrize(("lam", "Lam"), [(1e3, 1e9), (10.0, 1e6), (2.0, 1e4)])
def test_theorem2_high_velocity_coefficient(lam, Lam):
    """eps~ ~ top - K/nu: the relative error of the 1/nu term is O(1/nu). Checked where
    top - eps~ is far above rounding (nu up to 1e4 sqrt(lam Lam))."""
    top = lam / (np.sqrt(Lam) + lam - 1)
    nus = np.sqrt(lam * Lam) * np.array([1e2, 1e4])
    e = m.eps_ratio(nus, lam, Lam)
    rel = np.abs(e - m.eps_ratio_high_velocity(nus, lam, Lam)) / (top - e)
    assert rel[0] < 0.05
    np.testing.assert_allclose(rel[1] / rel[0], 1e-2, rtol=0.1)
    w_hi = Lam * m.eps_ratio_high_velocity(nus, lam, Lam) ** 2
    np.testing.assert_allclose(m.w_ratio_high_velocity(nus, lam, Lam), w_hi, rtol=1e-15)


@pytest.mark.parametrize(("lam", "Lam"), CASES)
def test_lemma2_root_asymptotes(lam, Lam):
    rL = np.sqrt(Lam)
    lo = np.array([1e-3, 1e-5]) * rL * (lam - 1) / lam  # upsilon << 1/(1+s), as above
    err_lo = np.abs(m.xi(lo, lam, Lam) - m.xi_low_velocity(lo, Lam)) / rL
    np.testing.assert_allclose(err_lo[1] / err_lo[0], 1e-4, rtol=0.05)  # O(upsilon^2)
    hi = np.array([1e3, 1e4]) * rL * lam
    x = m.xi(hi, lam, Lam)
    err_hi = np.abs(x - m.xi_high_velocity(hi, lam, Lam)) / rL
    assert np.all(err_hi < 1e-4)
    if err_hi[1] > 1e-14:  # above rounding: O(1/upsilon^2)
        np.testing.assert_allclose(err_hi[1] / err_hi[0], 1e-2, rtol=0.05)


@pytest.mark.parametrize(("lam", "Lam"), [(1e3, 1e9), (1e2, 1e10), (2.0, 1e8), (1e3, 1e14)])
def test_theorem3_plateau(lam, Lam):
    """Inside the window (lam-1)/sqrt(lam) << nu << sqrt(Lam), w ~ lam w0 = w_c.

    At the window's geometric middle both neglected terms of the proof are of order
    sqrt(c), c the jump criterion, so the deviation and the log-slope are O(sqrt(c))
    (measured: slope 2.5 sqrt(c), deviation ~ c since the two terms partly cancel).
    """
    crit = m.jump_criterion(lam, Lam)
    mid = np.sqrt((lam - 1) / np.sqrt(lam) * np.sqrt(Lam))
    w = m.w_ratio(mid, lam, Lam)
    assert abs(w / m.w_ratio_plateau(lam, Lam) - 1) <= np.sqrt(crit)
    assert abs(w / lam - 1) <= np.sqrt(crit)
    assert m.dlogw_dlognu(mid, lam, Lam) <= 3 * np.sqrt(crit)
    # and the plateau flattens as the window widens: Lam 100x larger, c 10x smaller,
    # slope ~ sqrt(c) about 3.2x smaller (mid moves as Lam^(1/4))
    mid_wide = np.sqrt((lam - 1) / np.sqrt(lam) * np.sqrt(100 * Lam))
    ratio = m.dlogw_dlognu(mid_wide, lam, 100 * Lam) / m.dlogw_dlognu(mid, lam, Lam)
    np.testing.assert_allclose(ratio, 10**-0.5, rtol=0.1)


def test_w_inf_and_scales_of_figure_4a():
    sc = m.scales(1e3, 1e9)
    assert sc.w0 == 1.0 and sc.w_c == 1e3 and sc.V0 == 1.0
    np.testing.assert_allclose(sc.w_inf, 1e6 * 1e9 / (np.sqrt(1e9) + 999) ** 2, rtol=1e-15)
    np.testing.assert_allclose(sc.V_jump_start, np.sqrt(1e3), rtol=1e-15)
    np.testing.assert_allclose(sc.V_jump_end, np.sqrt(1e9), rtol=1e-15)
    # simplified form sqrt(lam) Lam/(sqrt(Lam)+lam) of the onset holds within 1 % here
    np.testing.assert_allclose(sc.V_high_onset, np.sqrt(1e3) * 1e9 / (np.sqrt(1e9) + 1e3), rtol=1e-2)
    np.testing.assert_allclose(sc.jump_criterion, 999 / np.sqrt(1e12), rtol=1e-15)
    np.testing.assert_allclose(sc.plateau_decades, -np.log10(999 / 1e6), rtol=1e-15)
    assert sc.has_jump
    # above the onset, w is within a few % of w_inf; well below the jump start, near w0..w_c
    assert m.w_ratio(10 * sc.V_high_onset, 1e3, 1e9) / sc.w_inf > 0.9


@pytest.mark.parametrize(
    ("lam", "Lam", "jump"),
    [(1e3, 1e9, True), (1e3, 1e3, False), (1e3, 1e4, False), (np.inf, 1e9, False), (10.0, 1e6, True)],
)
def test_jump_existence_recognised(lam, Lam, jump):
    sc = m.scales(lam, Lam)
    assert bool(sc.has_jump) is jump
    if np.isinf(lam):
        assert np.isinf(sc.jump_criterion) and np.isnan(sc.V_high_onset)


def test_scales_broadcast():
    sc = m.scales(np.array([10.0, 1e3]), 1e9)
    assert sc.w_c.shape == (2,) and sc.has_jump.dtype == bool


def _plateau_cases():
    import json
    from pathlib import Path

    return json.loads((Path(__file__).resolve().parents[1] / "cases" / "science_mpmath.json").read_text())["plateau"]


@pytest.mark.parametrize("case", _plateau_cases(), ids=lambda c: f"lam={c['lam']:g},Lam={c['Lam']:.4g}")
def test_flattest_level_is_exact(case):
    """The flattest point solves d^2 ln w/d(ln nu)^2 = 0 (mpmath, 60 digits). A grid of 16 points
    per decade would place nu within 7 %; solved, nu and the level agree to ~1e-14 (the roots'
    few ulp, amplified by the flat curvature of S at its minimum: 1e-12 relative)."""
    from gvfit.model.plateau import flattest_point

    f = flattest_point(case["lam"], case["Lam"])
    np.testing.assert_allclose(f.w_ratio, float(case["w_ratio"]), rtol=1e-12)
    np.testing.assert_allclose(f.slope, float(case["slope"]), rtol=1e-10)
    np.testing.assert_allclose(f.nu, float(case["nu"]), rtol=1e-10)


def test_flattest_level_lies_below_w_c_on_narrow_plateaus():
    """0.998, 0.980, 0.944, 0.841 x lam w0 for criteria 1e-3, 1e-2, 0.03, 0.1 (lam = 1e3)."""
    lam = 1e3
    crit = np.array([1e-3, 1e-2, 0.03, 0.1])
    sc = m.scales(lam, ((lam - 1) / crit) ** 2 / lam)
    np.testing.assert_allclose(sc.plateau_level / lam, [0.998005, 0.980490, 0.944234, 0.841474], rtol=1e-6)


def test_w_ratio_plateau_is_not_the_flattest_level():
    """The proof's intermediate expression (999.8) is farther from the curve's level (980.5)
    than lam itself; the docstring must not call it sharper."""
    assert abs(float(m.w_ratio_plateau(1e3, 1e7)) - 999.802) < 1e-3
    assert abs(float(m.scales(1e3, 1e7).plateau_level) - 980.509) < 1e-3
    assert "sharper" not in (m.w_ratio_plateau.__doc__ or "")


@pytest.mark.parametrize(("crit", "slope"), [(0.1, 0.567), (1e-2, 0.198), (1e-3, 0.063)])
def test_jump_verdict_uses_the_flattest_slope(crit, slope):
    """A 1-decade plateau still rises with log-slope 0.57 at its flattest: not a jump."""
    lam = 1e3
    sc = m.scales(lam, ((lam - 1) / crit) ** 2 / lam)
    np.testing.assert_allclose(sc.flattest_slope, slope, atol=1e-3)
    assert bool(sc.has_jump) is (slope <= 0.2)


def test_log_slope_and_curvature_are_consistent():
    from gvfit.model.plateau import log_slope_curvature

    nu = np.geomspace(1e-2, 1e7, 12)
    S, C = log_slope_curvature(nu, 1e3, 1e9)
    np.testing.assert_allclose(S, m.dlogw_dlognu(nu, 1e3, 1e9), rtol=1e-12, atol=1e-15)
    h = 1e-4  # central difference: truncation ~ h^2 S''' / 6 ~ 1e-9 relative
    Sp = log_slope_curvature(nu * np.exp(h), 1e3, 1e9)[0]
    Sm = log_slope_curvature(nu * np.exp(-h), 1e3, 1e9)[0]
    np.testing.assert_allclose(C, (Sp - Sm) / (2 * h), rtol=1e-6, atol=1e-10)


def test_no_flattest_point_without_a_plateau():
    sc = m.scales(np.array([np.inf, 1e3]), np.array([1e9, 1e3]))
    assert np.all(np.isnan(sc.flattest_slope)) and not np.any(sc.has_jump)


def test_xi_high_velocity_needs_nu_beyond_sqrt_lam_Lam():
    """At nu = 10 sqrt(Lam) the expansion is 25 % off for lam = 1e3; at 10 sqrt(lam Lam) 0.12 %."""
    lam, Lam = 1e3, 1e9
    for nu, err in ((10 * np.sqrt(Lam), 0.245), (10 * np.sqrt(lam * Lam), 1.18e-3)):
        np.testing.assert_allclose(abs(m.xi_high_velocity(nu, lam, Lam) / m.xi(nu, lam, Lam) - 1), err, rtol=0.01)
    assert "sqrt(lam Lam)" in (m.xi_high_velocity.__doc__ or "").splitlines()[0]


def test_v_jump_start_is_a_scale_not_where_w_reaches_w_c():
    lam, Lam = 1e3, 1e9
    np.testing.assert_allclose(m.w_ratio(np.sqrt(lam), lam, Lam) / lam, 0.3831, atol=1e-4)
    import inspect

    src = inspect.getsource(m.Scales)
    assert "where the slow branch reaches w_c" not in src and "0.383 w_c" in src
