r"""Limits, asymptotes and characteristic scales of the exact relation.

The marked points of main-text Fig. 4a and Supplement Fig. S4, the low- and high-velocity
asymptotes (Supplement Theorem 2, Lemma 2), the jump plateau (Theorem 3) and the
jump-existence criterion, each as a plain function of (lam, Lam). Whether there *is* a
jump is judged on the curve itself, by its flattest log-slope (:mod:`gvfit.model.plateau`).

Checks (``tests/model/test_limits.py``): each asymptote against :func:`w_ratio` with the
error shrinking at the stated order; the plateau value against the exact relation inside
the plateau window; Kelvin-Voigt recognised as "no jump"; the jump verdict by the
flattest slope.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from gvfit.model._domain import Array, check_Lam, check_lam, check_nu
from gvfit.model.plateau import FlattestPoint, flattest_point
from gvfit.model.relation import w_inf_ratio


def _out(x: Array) -> Array:
    return x[()] if np.ndim(x) == 0 else x


# -- asymptotes ---------------------------------------------------------------------------


def xi_low_velocity(nu: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Lemma 2, nu << sqrt(Lam): xi_Lam ~ sqrt(Lam) - nu/2 (error O(nu^2/sqrt(Lam))).

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of xi_Lam (dimensionless), shape of the broadcast inputs.
    """
    nu_a, Lam_a = check_nu(nu), check_Lam(Lam)
    return _out(np.sqrt(Lam_a) - 0.5 * nu_a)


def xi_high_velocity(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Lemma 2, nu >> sqrt(lam Lam): xi_Lam ~ sqrt(Lam/lam) + Lam (lam-1)^2 / (2 nu lam^2).

    The expansion is in 1/upsilon with upsilon = nu/sqrt(Lam), and its terms are ordered
    only once upsilon >> sqrt(lam): it needs nu >> sqrt(lam Lam), not just nu >> sqrt(Lam)
    (at nu = 10 sqrt(Lam), lam = 1e3 it is 25 % low; at nu = 10 sqrt(lam Lam), 0.12 %).
    As printed in the proof of Lemma 2 (the Lemma's display has the scaled form); checked
    against the exact root in ``tests/model/test_limits.py``.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1; inf is the Kelvin-Voigt limit).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of xi_Lam (dimensionless); inf at nu = 0.
    """
    nu_a, lam_a, Lam_a = check_nu(nu), check_lam(lam), check_Lam(Lam)
    with np.errstate(divide="ignore"):
        return _out(np.sqrt(Lam_a / lam_a) + Lam_a * (1.0 - 1.0 / lam_a) ** 2 / (2.0 * nu_a))


def eps_ratio_low_velocity(nu: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Theorem 2, Eq. AsymptoticLowV: eps/eps_c ~ 1/sqrt(Lam) + (sqrt(Lam) - 1) nu / (2 Lam).

    Independent of lam: on the slow branch the material behaves as its soft spring E0.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of eps/eps_c (dimensionless).
    """
    nu_a, Lam_a = check_nu(nu), check_Lam(Lam)
    return _out(1.0 / np.sqrt(Lam_a) + (np.sqrt(Lam_a) - 1.0) * nu_a / (2.0 * Lam_a))


def eps_ratio_high_velocity(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Theorem 2, Eq. AsymptoticHighV: the high-velocity expansion of eps/eps_c.

    eps/eps_c ~ lam/(sqrt(Lam)+lam-1) - K/nu with

    K = (lam-1)^2 (sqrt(Lam)-1)(sqrt(Lam)+2) / (2 sqrt(lam) (sqrt(Lam)+lam-1)^2).

    Verified numerically against the exact relation (the O(1/nu) coefficient); at
    lam = inf the 1/nu term is infinite in this form, as the Supplement notes, so it is
    only offered for finite lam.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1, finite).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of eps/eps_c (dimensionless); -inf at nu = 0.
    """
    nu_a, lam_a, Lam_a = check_nu(nu), check_lam(lam), check_Lam(Lam)
    rL = np.sqrt(Lam_a)
    top = lam_a / (rL + lam_a - 1.0)
    K = (lam_a - 1.0) ** 2 * (rL - 1.0) * (rL + 2.0) / (2.0 * np.sqrt(lam_a) * (rL + lam_a - 1.0) ** 2)
    with np.errstate(divide="ignore"):
        return _out(top - K / nu_a)


def w_ratio_low_velocity(nu: ArrayLike, Lam: ArrayLike) -> Array:
    """w/w0 from :func:`eps_ratio_low_velocity`: Lam * eps~^2 (first-order accurate in nu).

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of w/w0 = G/G0 (dimensionless).
    """
    Lam_a = check_Lam(Lam)
    return _out(Lam_a * np.asarray(eps_ratio_low_velocity(nu, Lam_a)) ** 2)


def w_ratio_high_velocity(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike) -> Array:
    """w/w0 from :func:`eps_ratio_high_velocity`: Lam * eps~^2 (first-order accurate in 1/nu).

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1, finite).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The asymptote of w/w0 = G/G0 (dimensionless).
    """
    Lam_a = check_Lam(Lam)
    return _out(Lam_a * np.asarray(eps_ratio_high_velocity(nu, lam, Lam_a)) ** 2)


def w_ratio_plateau(lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Theorem 3: on the jump plateau (lam-1)/sqrt(lam) << nu << sqrt(Lam), w/w0 ~ lam.

    Returns the intermediate expression of the proof,
    Lam * ((sqrt(lam Lam) + lam) / (Lam + sqrt(lam Lam) + lam - 1))^2, which tends to lam
    when lam << Lam. It is *not* the level the curve reaches, nor closer to it than lam: it
    drops terms that are small only deep inside the plateau (999.8 at lam = 1e3, Lam = 1e7,
    where the exact flattest level of the curve is 980.5). The level a lab reads is
    :func:`gvfit.model.plateau.flattest_point` (``w_ratio``).

    Parameters
    ----------
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1; inf is the Kelvin-Voigt limit).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The plateau expression for w/w0 (dimensionless), close to lam for lam << Lam.
    """
    lam_a, Lam_a = check_lam(lam), check_Lam(Lam)
    q = np.sqrt(lam_a * Lam_a)
    return _out(Lam_a * ((q + lam_a) / (Lam_a + q + lam_a - 1.0)) ** 2)


# -- scales and the jump ------------------------------------------------------------------


def high_velocity_onset(lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""The nu above which w ~ w_inf (Supplement Eq. high-vel-condition).

    (sqrt(Lam)+2)(sqrt(Lam)-1)(lam-1)^2 / ((sqrt(Lam)+lam-1) lam^{3/2}), ~ sqrt(lam Lam)
    for 1 << lam << Lam. NaN at lam = inf: the Supplement notes that this estimate does not
    apply to large lam (its 1/nu term vanishes in the Kelvin-Voigt limit).

    Parameters
    ----------
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1; inf is the Kelvin-Voigt limit).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        The onset nu = V/V0 (dimensionless); NaN at lam = inf.
    """
    lam_a, Lam_a = check_lam(lam), check_Lam(Lam)
    rL = np.sqrt(Lam_a)
    with np.errstate(invalid="ignore"):
        # (lam-1)^2 / lam^{3/2} written as (1-1/lam)^2 sqrt(lam) to avoid overflow
        out = (rL + 2.0) * (rL - 1.0) * (1.0 - 1.0 / lam_a) ** 2 * np.sqrt(lam_a) / (rL + lam_a - 1.0)
    out = np.where(np.isinf(lam_a), np.nan, out)
    return _out(out)


def jump_criterion(lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Theorem 3's existence number (lam - 1) / sqrt(lam Lam): a jump needs it << 1.

    ``-log10`` of it is the width, in decades of velocity, of the plateau
    (lam-1)/sqrt(lam) << nu << sqrt(Lam) on which w stays at w_c. Infinite for
    Kelvin-Voigt (lam = inf): never a jump (Theorem 3, remark (i)).

    Parameters
    ----------
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1; inf is the Kelvin-Voigt limit).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        (lam - 1)/sqrt(lam Lam) (dimensionless); inf at lam = inf.
    """
    lam_a, Lam_a = check_lam(lam), check_Lam(Lam)
    with np.errstate(invalid="ignore"):
        out = (1.0 - 1.0 / lam_a) * np.sqrt(lam_a / Lam_a)
    return _out(out)


@dataclass(frozen=True)
class Scales:
    """Characteristic scales of the w-V curve (main-text Fig. 4a, Supplement Fig. S4).

    Energies are in units of w0, velocities in units of V0 (multiply by the fitted w0 or
    G0 and V0 for physical units). All fields are dimensionless floats or arrays.

    Attributes
    ----------
    w0 : Array
        Propagation threshold (= 1).
    w_c : Array
        Transition energy density at the jump, lam (main-text Eq. TransitionEnergy).
    w_inf : Array
        Top of steady propagation, lam^2 Lam / (sqrt(Lam)+lam-1)^2.
    V0 : Array
        End of the slow branch's threshold region (= 1).
    V_jump_start : Array
        sqrt(lam): the velocity scale at which the jump starts (the point (lam w0, sqrt(lam) V0) of main-text Fig. 4a).
        A scale, not a point of the curve: the slow branch there is still well below w_c (w(sqrt(lam) V0) = 0.383 w_c at
        lam = 1e3, Lam = 1e9); it approaches the plateau only at several (lam-1)/sqrt(lam).
    V_jump_end : Array
        sqrt(Lam): where the fast branch leaves the w_c plateau.
    V_high_onset : Array
        :func:`high_velocity_onset`: above it w ~ w_inf.
    jump_criterion : Array
        (lam-1)/sqrt(lam Lam): << 1 for a jump.
    plateau_decades : Array
        log10(sqrt(Lam) / ((lam-1)/sqrt(lam))): the jump's width in decades of velocity.
    lam : Array
        E_inf/E0 (the input).
    Lam : Array
        L/l (the input).
    """

    w0: Array
    w_c: Array
    w_inf: Array
    V0: Array
    V_jump_start: Array
    V_jump_end: Array
    V_high_onset: Array
    jump_criterion: Array
    plateau_decades: Array
    lam: Array
    Lam: Array

    @cached_property
    def flattest(self) -> FlattestPoint:
        """The flattest point of the plateau (solved, :func:`gvfit.model.plateau.flattest_point`)."""
        return flattest_point(self.lam, self.Lam)

    @property
    def flattest_slope(self) -> Array:
        """Slope d ln w/d ln nu at the flattest point (NaN: no plateau)."""
        return self.flattest.slope

    @property
    def plateau_level(self) -> Array:
        """w/w0 at the flattest point: the level a lab reads (below w_c = lam; NaN: no plateau)."""
        return self.flattest.w_ratio

    @property
    def has_jump(self) -> Array:
        """Whether the plateau is flat enough to be a jump.

        flattest_slope <= :data:`gvfit.model.plateau.JUMP_MAX_SLOPE` (0.2); False for
        Kelvin-Voigt and Lam <~ lam. A 1-decade plateau (slope 0.57) is a bend, not a jump.
        """
        return self.flattest.has_jump


def scales(lam: ArrayLike, Lam: ArrayLike) -> Scales:
    """The marked scales of Fig. 4a for given lam, Lam (see :class:`Scales`).

    The closed-form scales are computed at once; the flattest point (and so ``has_jump``)
    on first use, as it solves an equation per (lam, Lam).

    Parameters
    ----------
    lam : array_like
        Modulus ratio lam = E_inf/E0 (> 1; inf is the Kelvin-Voigt limit).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    Scales
        The energy scales in units of w0 and the velocity scales in units of V0.
    """
    lam_a, Lam_a = np.broadcast_arrays(check_lam(lam), check_Lam(Lam))
    crit = np.asarray(jump_criterion(lam_a, Lam_a))
    with np.errstate(divide="ignore"):
        decades = -np.log10(crit)
    one = np.ones(lam_a.shape)
    return Scales(
        w0=_out(one),
        w_c=_out(lam_a.copy()),
        w_inf=_out(np.asarray(w_inf_ratio(lam_a, Lam_a))),
        V0=_out(one.copy()),
        V_jump_start=_out(np.sqrt(lam_a)),
        V_jump_end=_out(np.sqrt(Lam_a)),
        V_high_onset=_out(np.asarray(high_velocity_onset(lam_a, Lam_a))),
        jump_criterion=_out(crit),
        plateau_decades=_out(decades),
        lam=_out(lam_a.copy()),
        Lam=_out(Lam_a.copy()),
    )


# -- the Kelvin-Voigt limit in closed form -------------------------------------------------


def kelvin_voigt_eps_ratio(nu: ArrayLike, Lam: ArrayLike) -> Array:
    r"""eps/eps_c at lam = inf in closed form (Supplement Eq. epsilonnu_for_KV).

    (A + B) / (A + Lam B - (Lam - 1) nu) with A = sqrt(nu^2 + 4 Lam), B = sqrt(nu^2 + 4).
    The denominator's Lam (B - nu) cancels for fast cracks; it is evaluated as
    4 Lam / (B + nu), the same number. Agrees with :func:`gvfit.model.eps_ratio` at
    lam = inf to 1e-15 (tested) at a fraction of its cost.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity nu = V/V0 (>= 0).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        eps/eps_c at lam = inf (dimensionless); 1 at nu = inf.
    """
    nu_a, Lam_a = check_nu(nu), check_Lam(Lam)
    with np.errstate(invalid="ignore", over="ignore"):
        A = np.hypot(nu_a, 2.0 * np.sqrt(Lam_a))
        B = np.hypot(nu_a, 2.0)
        out = (A + B) / (A + 4.0 * Lam_a / (B + nu_a) + nu_a)
    out = np.where(np.isposinf(nu_a), 1.0, out)
    return _out(out)


def kelvin_voigt_nu(eps_ratio: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Crack velocity nu at lam = inf for a given eps/eps_c in (1/sqrt(Lam), 1).

    nu = (Lam eps~^2 - 1) / sqrt(eps~ (1 - eps~) (Lam eps~ - 1)): Supplement Eq.
    nuepsilon_for_KV. The main text's Eq. Result-Voigt prints an extra factor Lam under the
    square root; that is a typo (it is off by sqrt(Lam), shown in
    ``tests/model/test_relation.py``). Outside the interval there is no steady propagation:
    the result is NaN for eps~ > 1 or eps~ < 1/Lam (the square root of a negative number)
    and negative for 1/Lam < eps~ < 1/sqrt(Lam).

    Parameters
    ----------
    eps_ratio : array_like
        Strain ratio eps/eps_c (dimensionless).
    Lam : array_like
        Length ratio Lam = L/l, sample height over cutoff length (>= 1).

    Returns
    -------
    ndarray
        nu = V/V0 (dimensionless); not a velocity (NaN or < 0) outside (1/sqrt(Lam), 1).
    """
    e, Lam_a = np.asarray(eps_ratio, dtype=float), check_Lam(Lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = (Lam_a * e * e - 1.0) / np.sqrt(e * (1.0 - e) * (Lam_a * e - 1.0))
    return _out(out)
