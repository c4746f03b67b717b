"""Unit parsing and conversion: lab spellings, SI factors, dimension checks."""

from __future__ import annotations

import pytest

from gvfit.data.units import (
    UnitParseError,
    dimensionality_text,
    factor_to,
    has_dimension,
    parse_unit,
    quantity_to_si,
)

VELOCITY = "[length] / [time]"
ENERGY_PER_AREA = "[mass] / [time] ** 2"


@pytest.mark.parametrize(
    ("text", "si", "factor"),
    [
        ("m/s", "m/s", 1.0),
        ("mm/s", "m/s", 1e-3),
        ("um/s", "m/s", 1e-6),
        ("µm/s", "m/s", 1e-6),
        ("μm/s", "m/s", 1e-6),
        ("mm s^-1", "m/s", 1e-3),
        ("mm s-1", "m/s", 1e-3),
        ("mm/min", "m/s", 1e-3 / 60),
        ("1e-3 m/s", "m/s", 1e-3),
        ("J/m^2", "J/m^2", 1.0),
        ("J m^-2", "J/m^2", 1.0),
        ("J m⁻²", "J/m^2", 1.0),
        ("kJ/m^2", "J/m^2", 1e3),
        ("kJ m-2", "J/m^2", 1e3),
        ("N/m", "J/m^2", 1.0),
        ("N/mm", "J/m^2", 1e3),
        ("J/m^3", "J/m^3", 1.0),
        ("kJ/m^3", "J/m^3", 1e3),
        ("MPa", "Pa", 1e6),
        ("%", "1", 0.01),
        ("-", "1", 1.0),
        ("1", "1", 1.0),
        ("phr", "1", 0.01),
        ("kg/mol", "kg/mol", 1.0),
        ("g/mol", "kg/mol", 1e-3),
    ],
)
def test_factor_to_si(text: str, si: str, factor: float) -> None:
    scale, unit = parse_unit(text)
    assert factor_to(scale, unit, si) == pytest.approx(factor, rel=1e-12)


@pytest.mark.parametrize("text", ["mm/s", "um/s", "mm s^-1", "m/min"])
def test_velocity_units_have_velocity_dimension(text: str) -> None:
    assert has_dimension(parse_unit(text)[1], VELOCITY)
    assert not has_dimension(parse_unit(text)[1], ENERGY_PER_AREA)


def test_energy_per_area_is_not_a_velocity() -> None:
    unit = parse_unit("kJ/m^2")[1]
    assert not has_dimension(unit, VELOCITY)
    assert dimensionality_text(unit) == "[mass] / [time] ** 2"


@pytest.mark.parametrize("text", ["mmm/s", "kJ/m^2)", "m/s/", "(", "furlongs per", "0 m"])
def test_unknown_units_raise_unit_parse_error(text: str) -> None:
    with pytest.raises(UnitParseError):
        parse_unit(text)


def test_phr_is_not_picohour() -> None:
    # pint alone reads "phr" as pico-hour; the rubber industry means parts per hundred rubber
    assert has_dimension(parse_unit("phr")[1], "dimensionless")


def test_offset_temperature() -> None:
    assert quantity_to_si(23.0, "degC", "K") == pytest.approx(296.15)
    assert quantity_to_si(23.0, "°C", "K") == pytest.approx(296.15)


def test_quantity_with_wrong_dimension_raises() -> None:
    with pytest.raises(UnitParseError, match="not"):
        quantity_to_si(10.0, "kg", "m")
