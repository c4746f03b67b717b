"""The lab-window generator's velocity-scatter switch (a calibration diagnostic)."""

from __future__ import annotations

import numpy as np

from gvfit.fitting.synthetic import lab_window_measurement
from gvfit.model import nu_of_w, w_inf_ratio


def test_without_velocity_scatter_v_lies_on_the_curve_and_nothing_else_changes():
    with_v = lab_window_measurement(8200, "both")
    without = lab_window_measurement(8200, "both", velocity_scatter=False)
    t = with_v.truth
    assert without.truth == t
    assert with_v.metadata["sigma_lnV"] > 0.0
    assert without.metadata["sigma_lnV"] == 0.0
    # the generator's G levels (docstring): half on each branch, log-spaced
    lam, top = t.lam, float(w_inf_ratio(t.lam, t.Lam))
    r = np.concatenate([np.geomspace(0.15 * lam, 0.9 * lam, 15), np.geomspace(1.1 * lam, min(30 * lam, 0.9 * top), 15)])
    on_curve = np.sort(t.V0 * np.asarray(nu_of_w(r, t.lam, t.Lam)))
    np.testing.assert_allclose(without.V, on_curve, rtol=1e-14, atol=0)
    ln_off = np.log(np.sort(with_v.V) / on_curve)
    assert np.max(np.abs(ln_off)) > 0.5 * with_v.metadata["sigma_lnV"]
    # the same G scatter: the ln V draws are still made, so the random stream is the same
    # (only the order by V can differ)
    np.testing.assert_array_equal(np.sort(with_v.G), np.sort(without.G))
