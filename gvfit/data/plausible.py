r"""Plausible magnitudes for fixed-grip tearing of elastomers and gels, and the check.

A value outside these ranges is almost always a mislabelled unit (kJ/m^2 written as MJ/m^2,
mm/s as m/s, mm as m) rather than a measurement; loading such a file fits a wrong answer
without a word. So the loader refuses values outside the range of their quantity, naming
the column, the range and the option that accepts them (``accept_range={"NAME"}``; on the
command line ``--accept-range NAME``); an accepted range is recorded in the measurement's provenance
(``Provenance.accepted_ranges``) and from there in the fit record.

==================  ==============  ==============  ============================================
quantity            lowest          highest         why
==================  ==============  ==============  ============================================
``G`` (J/m^2)       1e-2            1e6             below: under the reversible surface energy
                                                    2*gamma ~ 0.05-0.1 J/m^2 of any polymer
                                                    (weakest gels tear at ~1 J/m^2); above:
                                                    ten times the largest tearing energies of
                                                    filled rubbers at high rate or low
                                                    temperature, ~1e5 J/m^2 (Greensmith &
                                                    Thomas 1955; Gent, Langmuir 12, 4492, 1996)
``V`` (m/s)         1e-12           1e2             below: 30 um per year, slower than any
                                                    test can follow; above: beyond the shear
                                                    wave speed sqrt(mu/rho) ~ 20-40 m/s of
                                                    rubber, where the model's overdamped limit
                                                    fails (it needs V << the shear wave speed,
                                                    Sakumichi & Okumura, Methods) and cracks are
                                                    intersonic (Petersan et al., PRL 93,
                                                    015504, 2004)
``sample_height``   1e-4            1               pure-shear specimens are ~5-50 mm high; 0.1
(m)                                                 mm to 1 m covers films to the largest sheet
                                                    a tensile machine grips
``strain`` (1)      0               20              elastomers break at stretches of 5-10, the
                                                    most stretchable gels near 20
``G_c`` (J/m^2)     1e-2            1e6             a fitted transition energy is a tearing
                                                    energy: the range of ``G``
==================  ==============  ==============  ============================================

The fitted ``G_c`` is checked by the fitting layer with :func:`check_value`.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from gvfit.errors import GvfitError, Keyword, keyword

if TYPE_CHECKING:  # the option parser reads this table: no numpy at import
    import numpy as np


@dataclass(frozen=True)
class PlausibleRange:
    """The plausible magnitudes of one quantity.

    Attributes
    ----------
    name : str
        Quantity (column role, metadata key or derived quantity) and the name of its
        ``--accept-range`` option value.
    lo, hi : float
        Lowest and highest plausible value, in ``unit``; ``lo = 0`` means "any positive".
    unit : str
        SI unit of ``lo`` and ``hi``.
    why : str
        Where the bounds come from (one line, for messages and docs).
    """

    name: str
    lo: float
    hi: float
    unit: str
    why: str

    def text(self) -> str:
        """The range as a message shows it, e.g. ``0.01 .. 1e+06 J/m^2``."""
        unit = "" if self.unit == "1" else f" {self.unit}"
        return f"{self.lo:.3g} .. {self.hi:.3g}{unit}"

    def outside(self, values: np.ndarray | list[float]) -> np.ndarray:
        """Boolean mask of values outside the range (``lo = 0``: only the top bound).

        Parameters
        ----------
        values : array_like of float
            Values in the SI unit of the range.

        Returns
        -------
        numpy.ndarray of bool
            True where a value lies outside ``[lo, hi]``, same shape as ``values``.
        """
        import numpy as np

        v = np.asarray(values, dtype=float)
        low = (v < self.lo) if self.lo > 0 else np.zeros(v.shape, dtype=bool)
        return np.asarray(low | (v > self.hi))


PLAUSIBLE: dict[str, PlausibleRange] = {
    r.name: r
    for r in (
        PlausibleRange(
            "G",
            1e-2,
            1e6,
            "J/m^2",
            "fracture energies of elastomers and gels: above the "
            "surface energy, below ten times the toughest filled rubbers",
        ),
        PlausibleRange(
            "V",
            1e-12,
            1e2,
            "m/s",
            "crack velocities of tearing tests: above 30 um per "
            "year, below the shear wave speed of rubber (tens of m/s)",
        ),
        PlausibleRange("sample_height", 1e-4, 1.0, "m", "heights of pure-shear specimens: 0.1 mm films to 1 m sheets"),
        PlausibleRange(
            "strain", 0.0, 20.0, "1", "applied strains: elastomers break at 5-10, the most stretchable gels near 20"
        ),
        PlausibleRange("G_c", 1e-2, 1e6, "J/m^2", "a transition energy is a tearing energy: the range of G"),
    )
}

ACCEPTABLE: tuple[str, ...] = tuple(PLAUSIBLE)


def check_names(names: Iterable[str]) -> frozenset[str]:
    """The names of ``accept_range``, checked against :data:`PLAUSIBLE`.

    Parameters
    ----------
    names : iterable of str
        The quantities given to ``accept_range``.

    Returns
    -------
    frozenset of str
        The names, each a key of :data:`PLAUSIBLE`.

    Raises
    ------
    GvfitError
        Naming an unknown quantity and the valid ones.
    """
    out = frozenset(names)
    bad = sorted(out - set(PLAUSIBLE))
    if bad:
        kw = keyword("accept_range")
        raise GvfitError(f"{kw} unknown quantity {', '.join(map(repr, bad))}; valid: {', '.join(ACCEPTABLE)}").naming(
            kw
        )
    return out


def accepting(name: str) -> Keyword:
    """The keyword that accepts values of ``name`` outside the range (``accept_range={'G'}``).

    Parameters
    ----------
    name : str
        A key of :data:`PLAUSIBLE`, e.g. ``"G"``.

    Returns
    -------
    Keyword
        ``accept_range={name}`` as a message names it.
    """
    return keyword("accept_range", {name})


def check_value(name: str, value: float, accept: Collection[str] = ()) -> str | None:
    """Why ``value`` (SI) of quantity ``name`` is implausible; None if plausible or accepted.

    For a single derived value such as the fitted ``G_c``.

    Parameters
    ----------
    name : str
        A key of :data:`PLAUSIBLE`, e.g. ``"G_c"``.
    value : float
        The value in the quantity's SI unit (J/m^2 for ``G_c``).
    accept : collection of str, optional
        Quantities accepted outside their range.

    Returns
    -------
    str or None
        The message saying so and how to accept it, None if the value is plausible or accepted.

    Examples
    --------
    >>> check_value("G_c", 2.99e6)[:40]
    'G_c = 2.99e+06 J/m^2 is outside the plau'
    """
    rng = PLAUSIBLE[name]
    if name in accept or not rng.outside([value])[0]:
        return None
    return (
        f"{name} = {value:.3g} {rng.unit} is outside the plausible range {rng.text()} "
        f"({rng.why}); check the units of the data, or pass {accepting(name)}"
    )
