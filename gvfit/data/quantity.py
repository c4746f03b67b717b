"""The one parser of quantities users give in Python or on the command line.

``to_si("10 mm", "m", "sample height")`` -> 0.01. Accepted: a string with a number and a unit
(the spellings of :mod:`gvfit.data.units`), a pint Quantity (of any registry), or a plain
number, which is taken to be in the SI unit already. A string without a unit is accepted
only for dimensionless quantities; everything else says which quantity, which value and
which rule.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from gvfit.errors import GvfitError


class QuantityError(GvfitError, ValueError):
    """A quantity that cannot be read or has the wrong dimension.

    ``rule`` says which rule it broke: ``"not a quantity"`` (no number, or not a number /
    string / pint Quantity), ``"no unit"`` (text without the unit it needs), ``"unit"`` (a
    unit unknown or of the wrong dimension) or ``"shape"`` (an array where one value is
    wanted); ``value`` is what was given; ``reason`` is the message without the quantity's
    name and value in front (for a caller that names them its own way).

    Parameters
    ----------
    message : str
        The whole message, naming the quantity and the value.
    rule : {"not a quantity", "no unit", "unit", "shape"}
        Which rule the value broke.
    value : object, optional
        The value given.
    reason : str or None, optional
        The message without the quantity's name and value; None: ``message``.
    """

    def __init__(self, message: str, rule: str, value: object = None, reason: str | None = None) -> None:
        super().__init__(message)
        self.rule = rule
        self.value = value
        self.reason = message if reason is None else reason


def is_bare_number(text: str) -> bool:
    """Whether ``text`` is a number without a unit (``"1e3"``, ``" 12.5 "``).

    Parameters
    ----------
    text : str
        A value as written.

    Returns
    -------
    bool
        Whether ``float(text)`` reads it.
    """
    try:
        float(text)
    except (TypeError, ValueError):
        return False
    return True


def _is_pint(value: Any) -> bool:
    return hasattr(value, "magnitude") and hasattr(value, "units")


def _convert(number: float, unit_text: str, si_unit: str, what: str, given: Any) -> float:
    from gvfit.data.units import UnitParseError, quantity_to_si

    try:
        return float(quantity_to_si(number, unit_text, si_unit))
    except UnitParseError as exc:
        raise QuantityError(
            f"{what} {given!r}: {exc} (expected a quantity in {si_unit})", "unit", given, str(exc)
        ) from None


def to_si(value: Any, si_unit: str, what: str) -> float:
    """One quantity in ``si_unit`` (see the module notes).

    Parameters
    ----------
    value : str, pint.Quantity or number
        E.g. ``"10 mm"``; a plain number is taken to be in ``si_unit`` already, a string
        without a unit is accepted only for dimensionless quantities.
    si_unit : str
        The SI unit wanted, e.g. ``"m"``, ``"J/m^2"``, ``"Pa"``, or ``"1"`` (dimensionless).
    what : str
        Names the quantity in errors, e.g. ``"sample height"``.

    Returns
    -------
    float

    Raises
    ------
    QuantityError
    """
    from gvfit.data.units import split_quantity

    if isinstance(value, bool):
        raise QuantityError(f"{what} {value!r} must be a number or a quantity, not a bool", "not a quantity", value)
    if _is_pint(value):
        mag = np.asarray(value.magnitude, dtype=float)
        if mag.shape != ():
            raise QuantityError(f"{what} {value!r} must be one value, not an array", "shape", value)
        return _convert(float(mag), str(value.units), si_unit, what, value)
    if isinstance(value, str):
        parts = split_quantity(value.strip())
        if parts is None:
            rule = (
                "must be a number (dimensionless)"
                if si_unit == "1"
                else f"must be a number with a unit, e.g. '10 mm' (in {si_unit})"
            )
            raise QuantityError(f"{what} {value!r} {rule}", "not a quantity", value, rule)
        number, unit = parts
        if not unit.strip():
            if si_unit == "1":
                return float(number)
            reason = (
                f"needs a unit (in {si_unit}); a bare number is read as {si_unit} only "
                "when given as a number, not as text"
            )
            raise QuantityError(f"{what} {value!r} {reason}", "no unit", value, reason)
        return _convert(number, unit, si_unit, what, value)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise QuantityError(
            f"{what} {value!r} must be a number (in {si_unit}), a string with a unit or a pint Quantity",
            "not a quantity",
            value,
        ) from None


def si_array(values: Any, si_unit: str, what: str) -> np.ndarray:
    """Many values in ``si_unit``.

    Accepted: an array of numbers (SI), a pint array Quantity, a string, or an iterable of
    strings / quantities (each converted).

    Parameters
    ----------
    values : array_like, str, pint.Quantity or iterable
        The values: numbers already in ``si_unit``, a pint array quantity, one string with a
        unit, or an iterable of strings/quantities.
    si_unit : str
        The SI unit to convert to, e.g. ``"m/s"``.
    what : str
        How messages name the values (each item as ``what[i]``).

    Returns
    -------
    numpy.ndarray of float
        The values in ``si_unit``, at least 1-D.

    Raises
    ------
    QuantityError
        If a value has no number, an unknown unit, the wrong dimension, or (for an array) an
        offset unit such as degC.
    """
    if _is_pint(values):
        mag = np.atleast_1d(np.asarray(values.magnitude, dtype=float))
        factor = to_si(1.0 * values.units, si_unit, what) if si_unit != "degC" else None
        if factor is None:
            raise QuantityError(f"{what}: offset units are not supported for arrays", "unit", values)
        return mag * factor
    if isinstance(values, str):
        return np.array([to_si(values, si_unit, what)])
    arr = np.asarray(values, dtype=object) if not isinstance(values, np.ndarray) else values
    if arr.dtype != object:
        return np.atleast_1d(np.asarray(arr, dtype=float))
    items = list(values) if isinstance(values, Iterable) else [values]
    return np.array([to_si(v, si_unit, f"{what}[{i}]") for i, v in enumerate(items)], dtype=float)
