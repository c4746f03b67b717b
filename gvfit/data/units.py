"""Units as labs write them, parsed with one module-level pint registry.

Accepted spellings include ``mm/s``, ``um/s``, ``µm/s``, ``mm s^-1``, ``mm s-1``, ``mm/min``,
``J/m^2``, ``J m^-2``, ``kJ m-2``, ``N/m``, ``N/mm`` (= kJ/m^2), ``J/m^3``, ``MPa``, ``kg/mol``,
``degC``/``°C``, and for dimensionless quantities ``-``, ``1``, ``%`` and ``phr`` (parts per
hundred rubber, 1 phr = 0.01). An exponent may be written ``m^-2``, ``m**-2``, ``m-2`` or
``m⁻²``. A unit may carry a scale factor (``1e-3 m/s``). Strain: no unit or ``-``/``1`` means
a plain ratio (0.5 = 50 %); ``%`` means percent.
"""

from __future__ import annotations

import math
import re
from typing import cast

import pint

ureg: pint.UnitRegistry = pint.UnitRegistry()
# pint would read "phr" as picohour; the rubber industry's phr is a mass ratio in percent.
ureg.define("phr = 0.01 = parts_per_hundred_rubber")

_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")
# a unit word (not the "e" of "1e-3") directly followed by an integer exponent: "m-2", "s2"
_BARE_EXPONENT = re.compile(r"(?<![0-9.A-Za-z])([A-Za-z]+)(-?\d+)(?![\d.])")
_CARET_EXPONENT = re.compile(r"(?<=[A-Za-z])([⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)")
_NUMBER_THEN_UNIT = re.compile(
    r"^\s*(?P<num>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(?P<unit>.*?)\s*$"
)
_DIMENSIONLESS_SPELLINGS = {"", "-", "1", "–", "dimensionless", "ratio"}


class UnitParseError(ValueError):
    """A unit text pint cannot read (internal: loaders turn it into a Problem)."""


def _preprocess(text: str) -> str:
    t = text.strip()
    t = t.replace("µ", "u").replace("μ", "u").replace("°C", "degC").replace("°F", "degF")
    t = t.replace("·", " ").replace("⋅", " ").replace("−", "-").replace("%", " percent ")
    t = _CARET_EXPONENT.sub(lambda m: "^" + m.group(1).translate(_SUPERSCRIPTS), t)
    t = _BARE_EXPONENT.sub(r"\1^\2", t)
    return t.strip()


def parse_unit(text: str) -> tuple[float, pint.Unit]:
    """Read a unit text; return ``(scale, unit)`` with the text meaning ``scale * unit``.

    Raises
    ------
    UnitParseError
        If pint does not know the unit or the text is not a unit expression.
    """
    if text.strip() in _DIMENSIONLESS_SPELLINGS:
        return 1.0, ureg.dimensionless
    pre = _preprocess(text)
    try:
        q = ureg.parse_expression(pre)
    except Exception as exc:  # pint raises many types (tokenizer, undefined, syntax errors)
        raise UnitParseError(f"unknown unit {text!r} ({type(exc).__name__}: {exc})") from None
    if not isinstance(q, pint.Quantity):
        if isinstance(q, (int, float)) and math.isfinite(q) and q > 0:
            return float(q), ureg.dimensionless
        raise UnitParseError(f"{text!r} is not a unit")
    mag = q.magnitude
    if not isinstance(mag, (int, float)) or not math.isfinite(mag) or mag <= 0:
        raise UnitParseError(f"{text!r} is not a unit (scale factor {mag!r})")
    return float(mag), cast(pint.Unit, q.units)


def dimensionality_text(unit: pint.Unit) -> str:
    """The dimensionality as pint writes it, e.g. ``[length] / [time]`` or ``dimensionless``."""
    dim = unit.dimensionality
    return str(dim) if dim else "dimensionless"


def has_dimension(unit: pint.Unit, dimension: str) -> bool:
    """Whether ``unit`` has the pint dimensionality ``dimension`` (e.g. ``"[length] / [time]"``)."""
    want = ureg.get_dimensionality(dimension) if dimension != "dimensionless" else {}
    return dict(unit.dimensionality) == dict(want)


def factor_to(scale: float, unit: pint.Unit, si_unit: str) -> float:
    """Multiplicative factor from ``scale * unit`` to ``si_unit`` (not for offset units)."""
    target = ureg.dimensionless if si_unit == "1" else ureg.parse_units(si_unit)
    return float(scale * ureg.Quantity(1.0, unit).to(target).magnitude)


def quantity_to_si(value: float, unit_text: str, si_unit: str) -> float:
    """Convert one value with a unit to ``si_unit``; offset units (``degC``) are handled.

    Raises
    ------
    UnitParseError
        If the unit is unknown or has the wrong dimension.
    """
    scale, unit = parse_unit(unit_text)
    target = ureg.dimensionless if si_unit == "1" else ureg.parse_units(si_unit)
    try:
        if scale == 1.0:
            return float(ureg.Quantity(value, unit).to(target).magnitude)
        return float(ureg.Quantity(value * scale, unit).to(target).magnitude)
    except pint.DimensionalityError:
        raise UnitParseError(
            f"unit {unit_text!r} is {dimensionality_text(unit)}, not "
            f"{dimensionality_text(target)}"
        ) from None
    except Exception as exc:  # e.g. offset-unit arithmetic
        raise UnitParseError(f"cannot convert {value} {unit_text} to {si_unit}: {exc}") from None


def split_quantity(text: str) -> tuple[float, str] | None:
    """Split ``"10 mm"``/``"10mm"``/``"23 degC"`` into number and unit text; None if no number."""
    m = _NUMBER_THEN_UNIT.match(text)
    if m is None:
        return None
    return float(m.group("num")), m.group("unit")
