"""The committed example datasets load, say they are synthetic, and match their truth."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import gvfit
from gvfit.data import Measurement, MeasurementSet, validate
from gvfit.model import w_ratio

from .conftest import EXAMPLES

SINGLE = [
    "sbr_unfilled.csv",
    "sbr_unfilled.xlsx",
    "sbr_unfilled.txt",
    "sbr_unfilled_table.json",
    "sbr_energy_density.tsv",
    "sbr_strain.csv",
]


@pytest.mark.parametrize("name", SINGLE)
def test_single_examples_load_as_synthetic_sbr(name: str) -> None:
    m = gvfit.load(EXAMPLES / name)
    assert isinstance(m, Measurement)
    assert 20 <= m.n <= 40
    assert m.metadata_value("synthetic") in (True, "true")
    assert m.sample_height == pytest.approx(0.01)
    truth = m.metadata_value("true_parameters")
    assert isinstance(truth, dict)
    # the points scatter (7 % log-normal) around the exact model they were drawn from
    model = truth["G0"] * w_ratio(m.V / truth["V0"], truth["lam"], truth["Lam"])
    resid = np.log(m.G / model)
    assert np.median(np.abs(resid)) < 0.5
    # slow branch, jump and fast branch are all covered
    assert m.G.min() < 0.05 * truth["G_c"] < 2 * truth["G_c"] < m.G.max()


@pytest.mark.parametrize("path", sorted(p for p in EXAMPLES.iterdir() if p.is_file()), ids=lambda p: p.name)
def test_every_example_file_says_synthetic_and_names_generator(path) -> None:
    if path.suffix == ".xlsx":
        import openpyxl

        wb = openpyxl.load_workbook(path, read_only=True)
        text = " ".join(str(c) for row in wb.active.iter_rows(values_only=True) for c in row)
        wb.close()
    else:
        text = path.read_text(encoding="utf-8")
    assert "SYNTHETIC" in text
    assert re.search(r"scripts/make_\w+_data\.py", text), "names no generator script"
    assert re.search(r"\bseed\b\D{0,12}\d+", text), "names no seed"


@pytest.mark.parametrize("path", sorted(p for p in EXAMPLES.iterdir() if p.is_file()), ids=lambda p: p.name)
def test_every_example_file_validates(path) -> None:
    s = validate(path)
    assert s.lines[0].startswith(f"{path}: OK")


def test_long_format_gives_three_formulations_with_wc_proportional_to_l() -> None:
    ms = gvfit.load(EXAMPLES / "sbr_crosslink_series.csv")
    assert isinstance(ms, MeasurementSet)
    assert ms.names == ("SBR-M3", "SBR-M6", "SBR-M12")
    truth = ms[0].metadata_value("true_parameters")
    M = [m.metadata_value("crosslink_molar_mass") for m in ms]
    assert M == pytest.approx([3.0, 6.0, 12.0])
    wc = np.array([truth[n]["w_c"] for n in ms.names])
    l_cut = np.array([truth[n]["l"] for n in ms.names])
    np.testing.assert_allclose(wc / l_cut, wc[0] / l_cut[0], rtol=1e-9)
    assert np.all(np.diff(wc) > 0)
    for m in ms:
        t = truth[m.name]
        model = t["G0"] * w_ratio(m.V / t["V0"], t["lam"], t["Lam"])
        assert np.median(np.abs(np.log(m.G / model))) < 0.5


def test_excluded_row_is_listed_not_dropped() -> None:
    m = gvfit.load(EXAMPLES / "sbr_unfilled.csv")
    (ex,) = m.provenance.excluded
    text = (EXAMPLES / "sbr_unfilled.csv").read_text().splitlines()[ex.line - 1]
    assert text.endswith(",yes")
    assert ex.cells["exclude"] == "yes"
    assert ex.line not in m.provenance.lines


def test_strain_example_g_matches_neo_hookean_energy() -> None:
    m = gvfit.load(EXAMPLES / "sbr_strain.csv")
    s = 1 + m.strain
    exact = 0.01 * 0.5e6 / 2 * (s**2 + s**-2 - 2)
    # the curve file is tabulated at strain steps of 0.01 and integrated as a piecewise-linear
    # function; near strain 0.05 (the smallest) that trapezoid error is ~1.2e-3 relative
    np.testing.assert_allclose(m.G, exact, rtol=2e-3)
    assert "integral_0^strain" in m.provenance.G_formula
    assert m.provenance.G_source == "stress-strain curve"


def test_energy_density_example_g_is_w_times_L() -> None:
    m = gvfit.load(EXAMPLES / "sbr_energy_density.tsv")
    np.testing.assert_allclose(m.G, m.w * 0.01, rtol=1e-15)
    assert m.provenance.G_formula.startswith("G = w * L")
    assert m.provenance.sidecar is not None


def test_json_example_is_valid_against_table_schema() -> None:
    from gvfit.data.schemas import validator

    doc = json.loads((EXAMPLES / "sbr_unfilled_table.json").read_text())
    assert not list(validator("table").iter_errors(doc))
