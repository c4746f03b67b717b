"""Redundant columns must agree (G and w L, w and the curve's w(strain)); G must be able to
rise with V; numbers beyond a double and text encodings."""

from __future__ import annotations

import pytest

import gvfit
from gvfit.data import DataError
from gvfit.data.redundant import rounding
from gvfit.data.trend import spearman

HEAD = "# sample_height: 10 mm\nV [mm/s],G [J/m^2],w [kJ/m^3]\n"


def _problems(path, **kw):
    with pytest.raises(DataError) as info:
        gvfit.load(path, **kw)
    return info.value.problems


def test_rounding_is_half_the_last_written_digit():
    assert rounding("1.23") == pytest.approx(0.005 / 1.23, rel=1e-12)
    assert rounding("1.5e3") == pytest.approx(0.05 / 1.5, rel=1e-12)
    assert rounding("120") == pytest.approx(0.5 / 120, rel=1e-12)


def test_G_and_w_that_agree_to_their_digits_load(write):
    rows = "".join(
        f"{10.0 ** (i - 3):g},{g:.3g},{g / 10:.3g}\n"  # w [kJ/m^3] = G / L
        for i, g in enumerate([101, 204, 333, 455, 512, 689])
    )
    m = gvfit.load(write("a.csv", HEAD + rows))
    assert m.w is not None and m.n == 6


def test_w_L_five_times_G_is_an_error_naming_the_rows(write):
    rows = "".join(f"{10.0 ** (i - 3):g},{g},{g / 2}\n" for i, g in enumerate([100, 200, 300]))
    (p,) = _problems(write("a.csv", HEAD + rows))
    assert p.column == "w [kJ/m^3]" and p.line == 3
    assert "redundant columns disagree" in p.rule and "G / (w L)" in p.rule
    assert "is 0.2 on 3 of 3 rows (lines 3, 4, 5)" in p.rule
    assert "columns={'w [kJ/m^3]': 'ignore'}" in p.rule


def test_G_and_w_without_height_must_imply_one_height(write):
    rows = "1,100,10\n2,200,20\n3,300,60\n"
    (p,) = _problems(write("a.csv", "V [mm/s],G [J/m^2],w [kJ/m^3]\n" + rows))
    assert p.line == 4 and "G / w (which is the sample height L" in p.rule


def test_w_against_the_stress_strain_curve(write):
    write("curve.csv", "strain,stress [MPa]\n0,0\n1,1\n2,2\n")  # w(strain) = strain^2/2 MPa
    ok = (
        "# stress_strain_curve: curve.csv\n# sample_height: 10 mm\nV [mm/s],strain,w [MJ/m^3]\n"
        "1,0.5,0.125\n2,1,0.5\n3,1.5,1.125\n"
    )
    assert gvfit.load(write("ok.csv", ok)).n == 3
    (p,) = _problems(write("bad.csv", ok.replace("1,0.5,0.125", "1,0.7,0.125")))
    assert p.line == 4 and p.column == "strain" and "w / w(strain)" in p.rule


def test_G_falling_with_V_on_every_row_cannot_be_fitted(write):
    (p,) = _problems(write("a.csv", "V [mm/s],G [J/m^2]\n1,500\n2,400\n3,300\n4,200\n"))
    assert p.column == "G [J/m^2]" and "G falls as V rises on every row" in p.rule
    assert "swapped" in p.rule


def test_constant_G_and_constant_V_are_errors(write):
    (p,) = _problems(write("a.csv", "V [mm/s],G [J/m^2]\n1,5\n2,5\n3,5\n"))
    assert "G is the same (5 J/m^2) on every row" in p.rule
    (p,) = _problems(write("b.csv", "V [mm/s],G [J/m^2]\n1,5\n1,6\n1,7\n"))
    assert "V is the same (0.001 m/s) on every row" in p.rule


def test_spearman_matches_a_hand_count():
    assert spearman([1, 2, 3, 4], [1, 3, 2, 4]) == pytest.approx(0.8, abs=1e-12)
    assert spearman([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0, abs=1e-12)


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le", "utf-8-sig", "cp1252", "latin-1"])
def test_text_encodings_are_read(tmp_path, encoding):
    p = tmp_path / "a.csv"
    p.write_bytes("# notes: 23 °C\nV [µm/s],G [J/m^2]\n1,5\n2,6\n3,7\n".encode(encoding))
    m = gvfit.load(p)
    assert m.V[0] == pytest.approx(1e-6) and m.provenance.encoding is not None


def test_number_beyond_a_double_names_file_line_column(write):
    (p,) = _problems(write("a.csv", "V [mm/s],G [J/m^2]\n1,5\n2,1e400\n3,7\n"))
    assert (p.line, p.column) == (3, "G [J/m^2]") and "'1e400' is not a finite number" in p.rule
