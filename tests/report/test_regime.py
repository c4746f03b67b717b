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
