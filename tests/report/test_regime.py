"""The Psi regime map: the glassy zone appears at the tip around w_c (paper Fig. 5b)."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.report.errors import ReportError
from gvfit.report.regime import glassy_statement, regime_map


def test_glassy_onset_brackets_w_c_for_the_papers_parameters():
    m = regime_map(1e3, 1e9)
    on3, on100 = m.glassy_onset[3.0], m.glassy_onset[100.0]
    # Psi_hard^short(0+) = 3 somewhat below w_c, = 100 just above it (Fig. 5b)
    assert 0.5 * m.lam < on3 < m.lam < on100 < 2 * m.lam
    # below the onset the short element at the tip is not glassy
    assert np.all(m.glassy_extent[m.w_ratio < 0.5 * m.lam] == 0)
    assert np.max(m.glassy_extent) < 2.0  # confined to the close vicinity of the tip
    assert "w_c" in glassy_statement(m)


def test_short_elements_do_not_exist_behind_the_tip():
    m = regime_map(1e3, 1e9, n_w=20)
    assert np.all(np.isnan(m.short_psi_hard[:, m.chi < 0]))
    assert np.all(np.isfinite(m.long_psi_hard[:, m.chi < 0]))


def test_kelvin_voigt_has_no_regime_map():
    with pytest.raises(ReportError, match="finite lam"):
        regime_map(np.inf, 1e9)


def _onset_cases():
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "cases" / "science_mpmath.json"
    return json.loads(path.read_text())["glassy_onset"]


@pytest.mark.parametrize("case", _onset_cases(), ids=lambda c: f"level={c['level']:g}")
def test_glassy_onset_is_solved_not_grid_quantised(case):
    """0.7515 / 1.0923 w_c at 60 digits (scripts/make_science_cases.py); the 160-point w grid
    is 0.03 in ln w apart, so a grid value would miss by up to ~3 %. Brent's method in ln nu
    to 1e-14 leaves the roots' and w_ratio's ~1e-13 error: 1e-10 relative."""
    m = regime_map(case["lam"], case["Lam"])
    np.testing.assert_allclose(m.glassy_onset[case["level"]] / m.lam, float(case["w_over_w_c"]), rtol=1e-10)


def test_glassy_zone_and_front_length_are_compared_with_the_cutoff():
    m = regime_map(1e3, 1e9, n_w=40)
    text = glassy_statement(m)
    # fast branch: xi_1 -> 1/sqrt(lam), so xi_1 x0 = l sqrt((1-1/Lam)/2)/sqrt(lam) ~ 0.022 l
    assert m.xi1_fast * m.x0_over_l < 0.03
    assert "below the cutoff l" in text and "assuming μ = E0" in text
    m2 = regime_map(1e3, 1e9, n_w=40, mu_over_E0=4.0)
    np.testing.assert_allclose(m2.x0_over_l, np.sqrt((1 - 1e-9) * 2.0), rtol=1e-14)
    assert "assuming" not in glassy_statement(m2)
