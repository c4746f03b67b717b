r"""A specimen's nominal stress-strain curve and the energy density it stores.

For a fixed-grip test at applied strain :math:`\varepsilon` the energy density before the
crack runs is

.. math:: w(\varepsilon) = \int_0^{\varepsilon} \sigma(\varepsilon')\, d\varepsilon'

with :math:`\sigma` the nominal (engineering) stress of the pure-shear specimen, and
:math:`G = w L`. The curve's points are joined by straight lines and that interpolant is
integrated exactly (the trapezoidal rule, plus the partial segment up to
:math:`\varepsilon`); no point is extrapolated beyond the curve's last strain. Verified in
``tests/data/test_curve.py`` against the closed form for a linear material,
:math:`w = E\varepsilon^2/2`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit._types import Array


@dataclass(frozen=True, eq=False)
class StressStrainCurve:
    """Nominal stress-strain curve.

    Attributes
    ----------
    strain : ndarray
        Strain, dimensionless, starting at 0 and strictly increasing.
    stress : ndarray
        Nominal stress, Pa.
    file : str
        Where it was read from.
    sha256 : str
        Hash of that file's bytes.
    """

    strain: Array
    stress: Array
    file: str
    sha256: str

    def __post_init__(self) -> None:
        for a in (self.strain, self.stress):
            a.setflags(write=False)

    @property
    def max_strain(self) -> float:
        """Largest strain of the curve (dimensionless)."""
        return float(self.strain[-1])

    def energy_density(self, strain: Array) -> Array:
        """Energy density w = integral_0^strain sigma d(strain), J/m^3, within the curve.

        Parameters
        ----------
        strain : array_like
            Strains (dimensionless) between 0 and the curve's last strain.

        Returns
        -------
        ndarray
            w in J/m^3 (stress in Pa), integrating the stress linearly between the points.

        Raises
        ------
        ValueError
            For a strain outside the curve (callers check first).
        """
        e = np.asarray(strain, dtype=float)
        if np.any(e < 0) or np.any(e > self.strain[-1]):
            raise ValueError("strain outside the curve")  # callers check first
        seg = np.diff(self.strain) * (self.stress[1:] + self.stress[:-1]) / 2.0
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        j = np.clip(np.searchsorted(self.strain, e, side="right") - 1, 0, len(self.strain) - 2)
        e0, e1 = self.strain[j], self.strain[j + 1]
        s0, s1 = self.stress[j], self.stress[j + 1]
        s_at = s0 + (s1 - s0) * (e - e0) / (e1 - e0)
        return np.asarray(cum[j] + (e - e0) * (s0 + s_at) / 2.0, dtype=float)

    def describe(self) -> str:
        """One line for the provenance."""
        return (
            f"piecewise-linear nominal stress-strain curve {self.file!r} "
            f"({len(self.strain)} points, strain 0..{self.max_strain:.6g}, "
            f"sha256 {self.sha256[:12]}...), integrated exactly"
        )
