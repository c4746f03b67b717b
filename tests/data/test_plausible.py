"""Plausible ranges: values outside stop the loader naming column, range and flag; an
accepted range is recorded in the provenance; the G_c check for the fitting layer."""

from __future__ import annotations

import pytest

import gvfit
from gvfit.data import DataError
from gvfit.data.plausible import PLAUSIBLE, check_value
from gvfit.errors import GvfitError

ROWS = "".join(f"{10.0 ** (i - 3):g},{2 + i}\n" for i in range(6))  # V in mm/s, G rising


def _problems(path, **kw):
    with pytest.raises(DataError) as info:
        gvfit.load(path, **kw)
    return info.value.problems


def test_G_labelled_MJ_holding_kJ_is_refused_with_range_and_flag(write):
    (p,) = _problems(write("a.csv", "V [mm/s],G [MJ/m^2]\n" + ROWS))
    assert p.column == "G [MJ/m^2]" and p.line == 2
    assert "6 of 6 values of G" in p.rule and PLAUSIBLE["G"].text() in p.rule
    assert "accept_range={'G'}" in p.rule and [k.name for k in p.keywords] == ["accept_range"]


def test_accepted_range_is_recorded_in_the_provenance(write):
    m = gvfit.load(write("a.csv", "V [mm/s],G [MJ/m^2]\n" + ROWS), accept_range={"G"})
    (text,) = m.provenance.accepted_ranges
    assert text.startswith("G: 6 of 6 values") and "accepted" in text
    assert m.provenance.accept_range == {"G"}
    assert (
        gvfit.load(write("b.csv", "V [mm/s],G [kJ/m^2]\n" + ROWS), accept_range={"G"}).provenance.accepted_ranges == ()
    )  # not needed


def test_velocity_in_mm_per_s_labelled_m_per_s_is_refused(write):
    rows = "".join(f"{v},{g}\n" for v, g in [(0.01, 1), (0.1, 2), (1, 3), (10, 4), (50, 5), (174, 6)])
    (p,) = _problems(write("a.csv", "V [m/s],G [kJ/m^2]\n" + rows))
    assert p.column == "V [m/s]" and p.line == 7 and "1 of 6 values of V" in p.rule


def test_sample_height_of_10_km_names_where_it_was_given(write):
    (p,) = _problems(write("a.csv", "# sample_height: 10 km\nV [mm/s],G [kJ/m^2]\n" + ROWS))
    assert p.line == 1 and "sample_height = '10 km'" in p.rule
    assert "accept_range={'sample_height'}" in p.rule


def test_derived_G_out_of_range_names_its_source(write):
    (p,) = _problems(write("a.csv", "# sample_height: 10 mm\nV [mm/s],w [GJ/m^3]\n" + ROWS))
    assert p.column == "w [GJ/m^3]" and "derived G" in p.rule
    assert "check the units of w and the sample height" in p.rule


def test_unknown_accept_range_name_lists_the_valid_ones(write):
    with pytest.raises(GvfitError, match="valid: G, V, sample_height"):
        gvfit.load(write("a.csv", "V [mm/s],G [kJ/m^2]\n" + ROWS), accept_range={"g"})


def test_fitted_G_c_check_for_the_fitting_layer():
    assert check_value("G_c", 3e3) is None
    msg = check_value("G_c", 2.99e6)
    assert msg is not None and "accept_range={'G_c'}" in msg and "0.01 .. 1e+06" in msg
    assert check_value("G_c", 2.99e6, accept={"G_c"}) is None


def test_examples_lie_inside_every_range():
    from tests.data.conftest import EXAMPLES

    for f in ("sbr_unfilled.csv", "sbr_strain.csv", "sbr_energy_density.tsv"):
        assert gvfit.load(EXAMPLES / f).provenance.accepted_ranges == ()
