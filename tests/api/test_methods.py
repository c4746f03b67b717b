"""What a Python user does with a fit: draws, predict, plot, frames, ArviZ, warnings, units,
MeasurementSets and DataFrames."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import gvfit
from gvfit.fitting.errors import FitError, NotFinalWarning
from gvfit.model import w_ratio


def test_draws_are_aligned_physical_and_drop_the_burn_in(mcmc_fit):
    d = mcmc_fit.draws("G_c", "lam", "G0")
    assert list(d) == ["G_c", "lam", "G0"] and len({x.shape for x in d.values()}) == 1
    np.testing.assert_allclose(d["G_c"], d["lam"] * d["G0"], rtol=1e-12)  # same draw, same index
    g = mcmc_fit.diagnostics.gate
    assert d["G_c"].size == (g.n_steps - g.discard) * g.n_walkers
    u = mcmc_fit.draws("lam", physical=False)["lam"]
    np.testing.assert_allclose(1.0 + 10.0**u, d["lam"], rtol=1e-12)  # coordinate log10(lam - 1)
    assert mcmc_fit.draws("G_c", max_draws=500)["G_c"].size == 500
    with pytest.raises(FitError, match=r"no draws of \['nope'\]"):
        mcmc_fit.draws("nope")


def test_draws_without_a_chain_say_how_to_get_them(quick_fit):
    with pytest.raises(FitError, match="mcmc=True"):
        quick_fit.draws("G_c")


def test_predict_bands_bracket_the_median_and_take_units(mcmc_fit):
    p = mcmc_fit.predict(["1 um/s", "1 mm/s"])
    np.testing.assert_allclose(p.V, [1e-6, 1e-3], rtol=1e-15)
    lo95, hi95 = p.curve_ci95
    n_lo, n_hi = p.new_ci95
    assert np.all(n_lo < lo95) and np.all(lo95 < p.median) and np.all(p.median < hi95) and np.all(hi95 < n_hi)
    d = mcmc_fit.draws("G0", "V0", "lam", "Lam")
    G = d["G0"][:, None] * w_ratio(p.V[None, :] / d["V0"][:, None], d["lam"][:, None], d["Lam"][:, None])
    # the median curve of 400 draws against that of all draws: within 5 % (posterior sd ~ 2 %)
    np.testing.assert_allclose(p.median, np.median(G, axis=0), rtol=0.05)
    assert list(p.to_frame().columns[:2]) == ["V [m/s]", "G_median [J/m^2]"]


def test_plot_returns_the_axes_it_drew_on(quick_fit):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = quick_fit.plot()
    assert ax.figure in [plt.figure(n) for n in plt.get_fignums()] and ax.get_xscale() == "log"
    fig, ax2 = plt.subplots()
    assert quick_fit.plot(ax=ax2) is ax2
    plt.close("all")


def test_to_frame_lists_every_estimate_with_its_unit(quick_fit):
    f = quick_fit.to_frame()
    assert f.loc["G_c", "median"] == quick_fit.derived["G_c"].median
    assert f.loc["G_c", "ci95_high"] == quick_fit.derived["G_c"].ci95[1] and f.loc["V0", "unit"] == "m/s"
    assert set(f.index) == set(quick_fit.parameters) | set(quick_fit.derived)
    assert f.attrs["status"] == "least-squares-only"


def test_inference_data_has_walkers_as_chains(mcmc_fit):
    pytest.importorskip("arviz")
    idata = mcmc_fit.to_inference_data()
    kept, _ = mcmc_fit.kept_chain()
    G_c = idata.posterior["G_c"].values
    assert G_c.shape == (kept.shape[1], kept.shape[0])
    np.testing.assert_allclose(np.sort(G_c.ravel()), np.sort(mcmc_fit.draws("G_c")["G_c"]), rtol=1e-12)


def test_inference_data_without_arviz_names_the_extra(mcmc_fit, monkeypatch):
    monkeypatch.setitem(sys.modules, "arviz", None)  # import arviz -> ImportError
    with pytest.raises(ImportError, match=r"gvfit\[arviz\]"):
        mcmc_fit.to_inference_data()


def test_fit_warns_when_not_final(synthetic):
    with pytest.warns(NotFinalWarning, match="least-squares-only"):
        r = gvfit.fit(synthetic, mcmc=False)
    assert r.status == "least-squares-only"


def test_units_are_accepted_and_mean_the_same_as_SI(synthetic, quick_fit):
    pint = pytest.importorskip("pint")
    with pytest.warns(NotFinalWarning):
        r = gvfit.fit(synthetic, sample_height="10 mm", mcmc=False, seed=1, noise="lognormal")
    assert r.derived["w_c"] == quick_fit.derived["w_c"] and r.data.sample_height == 0.01
    G0 = quick_fit.parameters["G0"].median
    ureg = pint.UnitRegistry()
    with pytest.warns(NotFinalWarning):
        a = gvfit.fit(synthetic, mcmc=False, fix={"G0": f"{G0 / 1000!r} kJ/m^2"}, sample_height=ureg("1 cm"))
        b = gvfit.fit(synthetic, mcmc=False, fix={"G0": G0}, sample_height=0.01)
    assert a.settings["fix"]["G0"] == pytest.approx(G0, rel=1e-15)
    assert a.derived["G_c"] == b.derived["G_c"]
    with pytest.raises(FitError, match="sample height '10 s'.*not"):
        gvfit.fit(synthetic, sample_height="10 s", mcmc=False)
    with pytest.raises(FitError, match="needs a unit"):
        gvfit.fit(synthetic, fix={"V0": "3"}, mcmc=False)


def test_a_measurement_set_is_fitted_member_by_member():
    from tests.api.conftest import EXAMPLES

    series = gvfit.load(EXAMPLES / "sbr_crosslink_series.csv")
    with pytest.warns(NotFinalWarning):
        out = gvfit.fit(series, mcmc=False)
    assert list(out) == list(series.names) and len(out) == 3
    for name, r in out.items():
        assert r.data.formulation == name and r.data.points.n == series[name].n
    cmp = gvfit.compare(out)
    assert [x.name for x in cmp.ranking][0] == max(out, key=lambda k: out[k].derived["G_c"].median)
    assert cmp.scaling is not None and cmp.scaling.variable == "⟨M⟩"
    assert any("log-normal" in n for n in cmp.notes)  # no chains: said, not hidden


def test_load_takes_a_dataframe_with_unit_bearing_columns():
    import pandas as pd

    from tests.api.conftest import EXAMPLES

    m = gvfit.load(EXAMPLES / "sbr_unfilled.csv")
    frame = pd.DataFrame({"crack velocity (mm/s)": m.V * 1e3, "G [kJ/m^2]": m.G / 1e3})
    mf = gvfit.load(frame, sample_height="10 mm")
    np.testing.assert_allclose(mf.V, m.V, rtol=1e-14)
    np.testing.assert_allclose(mf.G, m.G, rtol=1e-14)
    assert mf.sample_height == 0.01 and mf.provenance.file == "<DataFrame>"
    bad = frame.copy()
    bad.iloc[3, 1] = -2.0
    with pytest.raises(gvfit.DataError, match=r"<DataFrame>:5: column 'G \[kJ/m\^2\]'.*must be > 0"):
        gvfit.load(bad)


def test_dir_shows_the_api():
    names = dir(gvfit)
    for n in ("fit", "load", "FitResult", "compare", "lmfit_model", "NotFinalWarning"):
        assert n in names
    assert gvfit.FitResult is __import__("gvfit.fitting.result", fromlist=["x"]).FitResult


def test_measure_next_line_never_says_more_than_zero_percent(mcmc_fit):
    """When no extra point narrows w_c by even half a per cent the summary says so, instead of
    'by more than 0%'."""
    from dataclasses import replace as _replace

    from gvfit.fitting.records import AdviceRecord
    from gvfit.fitting.report_text import summary_text

    r = mcmc_fit
    for shrink, expected in ((0.999, "by even 1%"), (0.97, "by more than 3%")):
        advice = [AdviceRecord(G=1e3, V_expected=1e-3, ci95_shrink=shrink)]
        text = summary_text(_replace(r, advice=advice, status="final"))
        assert expected in text and "more than 0%" not in text
