"""Units as labs write them, parsed with one module-level pint registry (built on first use).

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
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

# the pint registry costs ~1.4 s to import and build: it is made on first use only. The
# spellings of :data:`KNOWN_UNITS` (the units of nearly every lab file) are read without it.


@lru_cache(maxsize=1)
def _registry() -> Any:
    import pint

    reg: Any = pint.UnitRegistry()
    # pint would read "phr" as picohour; the rubber industry's phr is a mass ratio in percent.
    reg.define("phr = 0.01 = parts_per_hundred_rubber")
    return reg


def __getattr__(name: str) -> Any:
    if name == "ureg":  # the module-level registry, built when first asked for
        return _registry()
    raise AttributeError(name)


@dataclass(frozen=True)
class KnownUnit:
    """A common unit read without pint: its text, factor to SI and dimension exponents.

    ``dims`` are the exponents of (mass, length, time, temperature, substance); ``offset``
    is added after the factor (degC -> K). ``str()`` gives the text back, which pint reads
    to the same unit (checked for every entry in ``tests/data/test_units.py``).

    Attributes
    ----------
    text : str
        The unit as written (also read by pint).
    factor : float
        Factor from the unit to SI (value_SI = factor value + offset).
    dims : tuple[int, int, int, int, int]
        Dimension exponents of (mass, length, time, temperature, substance).
    offset : float
        Added after the factor (degC -> K: 273.15 K); 0 otherwise.
    """

    text: str
    factor: float
    dims: tuple[int, int, int, int, int]
    offset: float = 0.0

    def __str__(self) -> str:
        return self.text


_V, _E, _P, _L = (0, 1, -1, 0, 0), (1, 0, -2, 0, 0), (1, -1, -2, 0, 0), (0, 1, 0, 0, 0)
_ONE = (0, 0, 0, 0, 0)
KNOWN_UNITS: dict[str, KnownUnit] = {
    u.text: u
    for u in (
        KnownUnit("m/s", 1.0, _V),
        KnownUnit("mm/s", 1e-3, _V),
        KnownUnit("um/s", 1e-6, _V),
        KnownUnit("µm/s", 1e-6, _V),
        KnownUnit("cm/s", 1e-2, _V),
        KnownUnit("nm/s", 1e-9, _V),
        KnownUnit("J/m^2", 1.0, _E),
        KnownUnit("kJ/m^2", 1e3, _E),
        KnownUnit("N/m", 1.0, _E),
        KnownUnit("N/mm", 1e3, _E),
        KnownUnit("kN/m", 1e3, _E),
        KnownUnit("J/m^3", 1.0, _P),
        KnownUnit("kJ/m^3", 1e3, _P),
        KnownUnit("MJ/m^3", 1e6, _P),
        KnownUnit("Pa", 1.0, _P),
        KnownUnit("kPa", 1e3, _P),
        KnownUnit("MPa", 1e6, _P),
        KnownUnit("m", 1.0, _L),
        KnownUnit("mm", 1e-3, _L),
        KnownUnit("cm", 1e-2, _L),
        KnownUnit("um", 1e-6, _L),
        KnownUnit("µm", 1e-6, _L),
        KnownUnit("kg/mol", 1.0, (1, 0, 0, 0, -1)),
        KnownUnit("g/mol", 1e-3, (1, 0, 0, 0, -1)),
        KnownUnit("K", 1.0, (0, 0, 0, 1, 0)),
        KnownUnit("degC", 1.0, (0, 0, 0, 1, 0), 273.15),
        KnownUnit("°C", 1.0, (0, 0, 0, 1, 0), 273.15),
        KnownUnit("1", 1.0, _ONE),
    )
}
_KNOWN_DIMENSIONS: dict[str, tuple[int, int, int, int, int]] = {
    "[length] / [time]": _V,
    "[mass] / [time] ** 2": _E,
    "[mass] / [length] / [time] ** 2": _P,
    "[length]": _L,
    "[mass] / [substance]": (1, 0, 0, 0, -1),
    "[temperature]": (0, 0, 0, 1, 0),
    "dimensionless": _ONE,
}


def _pint_unit(unit: Any) -> Any:
    """The pint unit of ``unit`` (a pint unit, or a :class:`KnownUnit` read again by pint)."""
    if isinstance(unit, KnownUnit):
        reg = _registry()
        return reg.dimensionless if unit.dims == _ONE else reg.parse_expression(_preprocess(unit.text)).units
    return unit


_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")
# a unit word (not the "e" of "1e-3") directly followed by an integer exponent: "m-2", "s2"
_BARE_EXPONENT = re.compile(r"(?<![0-9.A-Za-z])([A-Za-z]+)(-?\d+)(?![\d.])")
_CARET_EXPONENT = re.compile(r"(?<=[A-Za-z])([⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)")
_NUMBER_THEN_UNIT = re.compile(r"^\s*(?P<num>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(?P<unit>.*?)\s*$")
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


def parse_unit(text: str) -> tuple[float, Any]:
    """Read a unit text; return ``(scale, unit)`` with the text meaning ``scale * unit``.

    ``unit`` is a pint unit, or a :class:`KnownUnit` for the spellings of
    :data:`KNOWN_UNITS` (and the dimensionless ones), which the functions of this module
    treat alike.

    Parameters
    ----------
    text : str
        A unit expression, e.g. ``"mm/s"``, ``"kJ/m^2"`` or ``"1"``.

    Returns
    -------
    scale : float
        Positive number multiplying the unit (``"10 mm"`` as a unit gives 10).
    unit : pint.Unit or KnownUnit
        The unit.

    Raises
    ------
    UnitParseError
        If pint does not know the unit or the text is not a unit expression.
    """
    if text.strip() in _DIMENSIONLESS_SPELLINGS:
        return 1.0, KNOWN_UNITS["1"]
    known = KNOWN_UNITS.get(text.strip())
    if known is not None:
        return 1.0, known
    import pint

    ureg = _registry()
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
    return float(mag), q.units


def dimensionality_text(unit: Any) -> str:
    """The dimensionality as pint writes it, e.g. ``[length] / [time]`` or ``dimensionless``.

    Parameters
    ----------
    unit : pint.Unit or KnownUnit
        A unit from :func:`parse_unit`.

    Returns
    -------
    str
        Its dimensionality.
    """
    if isinstance(unit, KnownUnit) and unit.dims == _ONE:
        return "dimensionless"
    dim = _pint_unit(unit).dimensionality
    return str(dim) if dim else "dimensionless"


def has_dimension(unit: Any, dimension: str) -> bool:
    """Whether ``unit`` has the pint dimensionality ``dimension`` (e.g. ``"[length] / [time]"``).

    Parameters
    ----------
    unit : pint.Unit or KnownUnit
        A unit from :func:`parse_unit`.
    dimension : str
        A pint dimensionality, or ``"dimensionless"``.

    Returns
    -------
    bool
        Whether the dimensions agree.
    """
    if isinstance(unit, KnownUnit) and dimension in _KNOWN_DIMENSIONS:
        return unit.dims == _KNOWN_DIMENSIONS[dimension]
    ureg = _registry()
    want = ureg.get_dimensionality(dimension) if dimension != "dimensionless" else {}
    return dict(_pint_unit(unit).dimensionality) == dict(want)


def factor_to(scale: float, unit: Any, si_unit: str) -> float:
    """Multiplicative factor from ``scale * unit`` to ``si_unit`` (not for offset units).

    Parameters
    ----------
    scale : float
        Number multiplying ``unit``.
    unit : pint.Unit or KnownUnit
        A unit from :func:`parse_unit` without offset.
    si_unit : str
        The target unit, e.g. ``"m/s"``; ``"1"`` for dimensionless.

    Returns
    -------
    float
        The factor that converts values in ``scale * unit`` to ``si_unit``.

    Raises
    ------
    pint.DimensionalityError
        If the dimensions differ.
    """
    target_known = KNOWN_UNITS.get(si_unit)
    if (
        isinstance(unit, KnownUnit)
        and target_known is not None
        and unit.dims == target_known.dims
        and unit.offset == 0.0 == target_known.offset
    ):
        return float(scale * (1.0 * unit.factor / target_known.factor))
    ureg = _registry()
    target = ureg.dimensionless if si_unit == "1" else ureg.parse_units(si_unit)
    return float(scale * ureg.Quantity(1.0, _pint_unit(unit)).to(target).magnitude)


def quantity_to_si(value: float, unit_text: str, si_unit: str) -> float:
    """Convert one value with a unit to ``si_unit``; offset units (``degC``) are handled.

    Parameters
    ----------
    value : float
        The number, in the unit ``unit_text``.
    unit_text : str
        Its unit, e.g. ``"mm"`` or ``"degC"``.
    si_unit : str
        The target unit, e.g. ``"m"`` or ``"K"``; ``"1"`` for dimensionless.

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    UnitParseError
        If the unit is unknown or has the wrong dimension.
    """
    scale, unit = parse_unit(unit_text)
    target_known = KNOWN_UNITS.get(si_unit)
    if (
        isinstance(unit, KnownUnit)
        and target_known is not None
        and unit.dims == target_known.dims
        and target_known.offset == 0.0
        and target_known.factor == 1.0
    ):
        v = value if scale == 1.0 else value * scale
        return float(v * unit.factor + unit.offset) if unit.offset else float(v * unit.factor)
    import pint

    ureg = _registry()
    target = ureg.dimensionless if si_unit == "1" else ureg.parse_units(si_unit)
    unit = _pint_unit(unit)
    try:
        if scale == 1.0:
            return float(ureg.Quantity(value, unit).to(target).magnitude)
        return float(ureg.Quantity(value * scale, unit).to(target).magnitude)
    except pint.DimensionalityError:
        raise UnitParseError(
            f"unit {unit_text!r} is {dimensionality_text(unit)}, not {dimensionality_text(target)}"
        ) from None
    except Exception as exc:  # e.g. offset-unit arithmetic
        raise UnitParseError(f"cannot convert {value} {unit_text} to {si_unit}: {exc}") from None


def split_quantity(text: str) -> tuple[float, str] | None:
    """Split ``"10 mm"``/``"10mm"``/``"23 degC"`` into number and unit text; None if no number.

    Parameters
    ----------
    text : str
        A quantity as written.

    Returns
    -------
    tuple of (float, str) or None
        The number and the (possibly empty) unit text; None if the text does not start with a
        number.
    """
    m = _NUMBER_THEN_UNIT.match(text)
    if m is None:
        return None
    return float(m.group("num")), m.group("unit")
