"""The outlier screen (gvfit.fitting.outliers): it names the rows that are far off, says what to do.

Least-squares-only fits (``mcmc=False``): the screen reads the least-squares optimum only, so
it is the same for a full fit (the sampler never moves the optimum), and each fit costs ~2 s.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import replace
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import gvfit
from gvfit.fitting.outliers import (
    MAD_TO_SD,
    MAX_LEVERAGE,
    MIN_POINTS,
    SD_FLOOR,
    THRESHOLD,
    leverage,
    robust_z,
    screen,
    slope_weight,
    with_lines,
)
from gvfit.fitting.synthetic import lab_window_measurement

SCHEMA = Path(__file__).resolve().parents[2] / "data_schemas" / "fit_result.schema.json"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"
ROWS = (5, 20)  # the rows made gross outliers: G x 3 and G / 3


def _write(path: Path, m, G) -> Path:
    with open(path, "w") as f:
        f.write(f"# synthetic: true\n# sample_height: {m.sample_height:g} m\nV (m/s),G (J/m^2)\n")
        for v, g in zip(m.V, G, strict=True):
            f.write(f"{v:.6g},{g:.6g}\n")
    return path


def _fit(path: Path, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # least squares only: not final
        return gvfit.fit(gvfit.load(path), mcmc=False, **kw)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The brief's file: a both-branch lab window (seed 8300) with rows 5 (x 3) and 20 (/ 3) gross."""
    d = tmp_path_factory.mktemp("outliers")
    m = lab_window_measurement(8300, "both")
    G = np.array(m.G, dtype=float)
    G[ROWS[0]] *= 3.0
    G[ROWS[1]] /= 3.0
    return {"clean": _write(d / "clean.csv", m, m.G), "outliers": _write(d / "outliers.csv", m, G)}


@pytest.fixture(scope="module")
def bad_fit(files):
    return _fit(files["outliers"])


def test_the_two_outlier_rows_and_only_they_are_flagged_by_their_file_lines(bad_fit):
    lines = bad_fit.data.points.lines
    flagged = bad_fit.diagnostics.flagged_points(lines)
    assert [p["index"] for p in flagged] == list(ROWS)
    # 3 header lines (two comments, the column header) before data row 0 at line 4
    assert [p["line"] for p in flagged] == [lines[i] for i in ROWS] == [9, 24]
    up, down = flagged
    assert up["z"] > THRESHOLD and down["z"] < -THRESHOLD
    assert up["G"] > up["G_fit"] and down["G"] < down["G_fit"]


def test_the_robust_scale_sees_through_the_inflated_sigma(bad_fit):
    o = bad_fit.diagnostics.outliers
    sigma = bad_fit.parameters["sigma"].median
    # the fitted sigma is inflated by the two rows (truth 0.091); the robust scatter is not
    assert sigma > 0.25
    assert o["robust_sd_lnG"] < 0.15
    assert o["scale"] < 0.5


def test_a_clean_file_flags_nothing(files):
    r = _fit(files["clean"])
    assert r.diagnostics.outliers["screened"] is True
    assert r.diagnostics.flagged_points(r.data.points.lines) == []
    assert "possible outliers" not in r.summary()


def test_the_summary_names_the_lines_and_what_to_do_with_no_flags(bad_fit):
    (line,) = [s for s in bad_fit.summary().splitlines() if s.startswith("possible outliers")]
    assert "line 9 " in line and "line 24 " in line
    assert "check those rows" in line
    assert "noise='student-t'" in line
    assert "nothing was dropped" in line
    assert "--" not in line  # a library string names the keyword, never a flag


def test_the_record_validates_against_the_schema_in_this_tree(bad_fit):
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    doc = json.loads(json.dumps(bad_fit.to_json()))
    jsonschema.validate(doc, schema)
    broken = json.loads(json.dumps(doc))
    del broken["diagnostics"]["outliers"]["flagged"][0]["z"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, schema)


def test_the_screen_survives_a_save_and_load(bad_fit, tmp_path):
    bad_fit.save(tmp_path / "fit")
    back = gvfit.FitResult.load(tmp_path / "fit")
    assert back.diagnostics.outliers == json.loads(json.dumps(bad_fit.diagnostics.outliers))
    assert [p["line"] for p in back.diagnostics.flagged_points(back.data.points.lines)] == [9, 24]


def test_with_lines_fills_each_flagged_line_from_its_index(bad_fit):
    o = with_lines(bad_fit.diagnostics.outliers, [100 + i for i in range(30)])
    assert [p["line"] for p in o["flagged"]] == [105, 120]
    assert with_lines(bad_fit.diagnostics.outliers, None) is bad_fit.diagnostics.outliers


def test_file_uncertainties_weigh_as_the_fit_weighs_them(files, tmp_path):
    """Row 5 given an error bar of 200 % of G is within it (z ~ 1); row 20 (5 %) stays flagged."""
    m = lab_window_measurement(8300, "both")
    G = np.array(m.G, dtype=float)
    G[ROWS[0]] *= 3.0
    G[ROWS[1]] /= 3.0
    dG = 0.05 * G
    dG[ROWS[0]] = 2.0 * G[ROWS[0]]
    path = tmp_path / "with_dG.csv"
    with open(path, "w") as f:
        f.write(f"# synthetic: true\n# sample_height: {m.sample_height:g} m\nV (m/s),G (J/m^2),dG (J/m^2)\n")
        for v, g, e in zip(m.V, G, dG, strict=True):
            f.write(f"{v:.6g},{g:.6g},{e:.6g}\n")
    r = _fit(path)
    assert r.noise["uses_file_uncertainties"] is True
    assert [p["index"] for p in r.diagnostics.flagged_points()] == [ROWS[1]]


def test_student_t_is_screened_too_and_told_it_already_downweights(files):
    r = _fit(files["outliers"], noise="student-t")
    assert [p["index"] for p in r.diagnostics.flagged_points()] == list(ROWS)
    (line,) = [s for s in r.summary().splitlines() if s.startswith("possible outliers")]
    assert "already downweights" in line and "refit" not in line


def test_robust_z_closed_form():
    r = np.array([0.1, -0.2, 0.3, -0.4, 2.0])
    sd = np.full(5, 0.5)
    z, c = robust_z(r, sd, np.zeros(5))
    c_exact = MAD_TO_SD * 0.3 / 0.5  # median |r/sd| = 0.6
    assert c == pytest.approx(c_exact, rel=1e-15)
    np.testing.assert_allclose(z, r / (c_exact * 0.5), rtol=1e-15)
    # a leverage h divides by sqrt(1 - h), capped; the floor holds near noise-free data
    z_h, _ = robust_z(r, sd, np.array([0.0, 0.0, 0.0, 0.0, 0.75]))
    assert z_h[4] == pytest.approx(2.0 * z[4], rel=1e-12)  # sqrt(1 - 0.75) = 1/2, same median
    z_cap, _ = robust_z(r, sd, np.array([0.0, 0.0, 0.0, 0.0, 0.999]))
    assert z_cap[4] == pytest.approx(z[4] / np.sqrt(1.0 - MAX_LEVERAGE), rel=1e-12)
    z0, _ = robust_z(np.array([1e-7, -1e-7, 2e-7, 0.05]), np.full(4, 1e-4), np.zeros(4))
    assert z0[3] == pytest.approx(0.05 / SD_FLOOR, rel=1e-12)


def test_leverage_sums_to_the_number_of_curve_coordinates(bad_fit, files):
    from gvfit.fitting.api import _least_squares_stage, _setup

    s = _setup(gvfit.load(files["outliers"]), None, "zener", "lognormal", None, None, None, None, 4.0, 0)
    lf = _least_squares_stage(s)
    h = leverage(lf.obj, lf.ls.theta)
    k = sum(name not in ("sigma", "sigma_V") for name in lf.obj.names)
    assert np.all((h >= 0) & (h <= 1))
    assert h.sum() == pytest.approx(k, rel=1e-8)  # the trace of a projection is its rank
    o = screen(lf.obj, lf.ls.theta, list(range(4, 34)))
    assert [p["line"] for p in o["flagged"]] == [9, 24]
    d, cut = lf.obj.data, slice(0, MIN_POINTS - 1)
    few = replace(lf.obj, data=replace(d, V=d.V[cut], G=d.G[cut], u_lnG=d.u_lnG[cut], u_lnV=d.u_lnV[cut]))
    o_few = screen(few, lf.ls.theta)
    assert o_few["screened"] is False and o_few["flagged"] == [] and "fewer than" in o_few["note"]


def test_the_command_line_names_the_flag_and_the_saved_record_the_lines(files, tmp_path, capsys):
    import json

    from gvfit.cli import main

    main(["fit", str(files["outliers"]), "--out", str(tmp_path / "o"), "--no-mcmc"])
    (line,) = [s for s in capsys.readouterr().out.splitlines() if s.startswith("possible outliers")]
    assert "--noise student-t" in line and "noise='student-t'" not in line
    record = json.loads((tmp_path / "o" / "result.json").read_text())
    assert [p["line"] for p in record["diagnostics"]["outliers"]["flagged"]] == [9, 24]


def test_scatter_in_V_on_a_steep_branch_is_not_an_outlier():
    """The bundled example (SYNTHETIC, 7 % log-normal scatter in G and in V, no outlier) reaches
    down near its threshold, where the curve is steep and the V scatter widens the residuals in
    ln G: measured against the plateau's spread alone two of its points came out at |z| ~ 6.5-7."""
    r = _fit(EXAMPLES / "sbr_unfilled.csv")
    o = r.diagnostics.outliers
    assert o["slope_weight"] > 0  # the residuals grow with the slope
    assert r.diagnostics.flagged_points(r.data.points.lines) == []


def test_the_slope_weight_finds_V_scatter_and_ignores_none():
    rng = np.random.default_rng(11)
    slope = np.linspace(0.0, 3.0, 400)
    flat = rng.standard_normal(400)  # the same scatter everywhere: no V scatter
    assert slope_weight(flat, slope) <= 0.05
    steep = flat * np.sqrt(1.0 + 1.0 * slope**2)  # V scatter as large as the G scatter
    assert 0.5 <= slope_weight(steep, slope) <= 2.0
