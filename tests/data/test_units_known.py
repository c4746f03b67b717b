"""The common units read without pint (gvfit.data.units.KNOWN_UNITS) agree with pint."""

from __future__ import annotations

import pytest

from gvfit.data import units
from gvfit.data.units import KNOWN_UNITS, dimensionality_text, factor_to, has_dimension, quantity_to_si

SI_OF = {
    "[length] / [time]": "m/s",
    "[mass] / [time] ** 2": "J/m^2",
    "[mass] / [length] / [time] ** 2": "Pa",
    "[length]": "m",
    "[mass] / [substance]": "kg/mol",
    "[temperature]": "K",
    "dimensionless": "1",
}


def _pint(text: str):
    reg = units._registry()
    return reg.dimensionless if text == "1" else reg.parse_expression(units._preprocess(text)).units


@pytest.mark.parametrize("text", sorted(KNOWN_UNITS))
def test_known_unit_has_pints_dimension_and_factor(text: str) -> None:
    known = KNOWN_UNITS[text]
    pu = _pint(text)
    for dim in SI_OF:
        assert has_dimension(known, dim) == has_dimension(pu, dim), dim
    assert dimensionality_text(known) == dimensionality_text(pu)
    (dim,) = [d for d in SI_OF if has_dimension(pu, d)]
    si = SI_OF[dim]
    reg = units._registry()
    target = reg.dimensionless if si == "1" else reg.parse_units(si)
    for value in (1.0, 23.0, 0.37):
        want = float(reg.Quantity(value, pu).to(target).magnitude)
        assert quantity_to_si(value, text, si) == pytest.approx(want, rel=2e-16, abs=0.0)
    if known.offset == 0.0:
        assert factor_to(1.0, known, si) == pytest.approx(factor_to(1.0, pu, si), rel=2e-16, abs=0.0)


def test_known_unit_of_the_wrong_dimension_is_rejected_as_before() -> None:
    with pytest.raises(units.UnitParseError, match="not"):
        quantity_to_si(1.0, "mm/s", "J/m^2")
