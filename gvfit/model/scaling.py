r"""The scaling limit of Theorem 1 and its one-branch ends (closed forms, pure numpy).

At fixed transition energy G_c = lam G0 and jump velocities V1 = sqrt(lam) V0 (start) and
V2 = sqrt(Lam) V0 (end), the exact relation G(V) = G0 w_ratio(V/V0; lam, Lam) converges as
lam, Lam -> inf with Lam/lam = (V2/V1)^2 held fixed (so G0 -> 0 and V0 -> 0). With
a = V/V1, b = V/V2 and r = V2/V1:

* the scaled roots converge: sqrt(lam) xi_1 -> 1/p with p = 2a / (1 + sqrt(1 + 4 a^2))
  (positive root of a x^2 - x - a = 0), and xi_Lam / sqrt(Lam) -> X = 2 / (b + sqrt(b^2 + 4))
  (positive root of X^2 + b X - 1 = 0);
* Theorem 1 (first form), divided through by sqrt(lam), gives

  .. math::

     \frac{G}{G_c} = r^2 \left(\frac{N}{D}\right)^2,\quad
     N = p\,(a + a r p / X + r X),\quad
     D = p\,(a + a r^2 + a r p / X + r X) + r^2 .

  Every term is positive: no cancellation. The limit rises from 0 (V -> 0: G ~ G_c a^2)
  through the plateau G_c to G_inf = G_c r^2 (the limit of w_inf/w0 times G0).

Three one-branch curves are limits of this one (each a 2-parameter curve, a scale G* and
a velocity V*):

* **slow branch only** (V2 -> inf at fixed a): G/G_c = p^2 (G* = G_c, V* = V1), rising as
  (V/V1)^2 and flattening onto G_c from below (G/G_c -> 1 - V1/V);
* **fast branch only** (V1 -> 0 at fixed b): G/G_c = 1/X^2 (G* = G_c, V* = V2), rising
  from the floor G_c (G/G_c -> 1 + V/V2) to (V/V2)^2;
* **top of the fast branch** (r -> inf at fixed c = V V1 / V2^2): G/G_inf = (c/(1+c))^2
  (G* = G_inf = G_c r^2, V* = V2^2/V1), flattening onto G_inf from below like the slow
  branch onto G_c (G/G_inf -> 1 - 2 V*/V, against 1 - V1/V: the two shapes differ by up
  to ~9 % in ln G over 0.15-0.9 of their plateau, so a window on one such flank is read
  by evidence, see :mod:`gvfit.fitting.branches`).

The fast-branch curve 1/X^2 is also the exact threshold end of the slow branch of the
full model in the Kelvin-Voigt-like limit (lam, Lam -> inf at fixed G0, V0; G* = G0,
V* = V0 up to a constant; checked to 5e-7 in ``tests/fitting/test_branches.py``): a window
on a curve rising from a floor cannot tell G_c (fast branch) from G0 (threshold) by shape.
Each one-branch limit is approached like the distance of the unseen end: O(V1/V2) for the
slow and fast curves, O((V1/V2)^2) for the top (checked in the same tests).

Derivation from the cubic g(xi) = xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam with
s = 1/(lam - 1): for xi_1 (Lam = 1) put nu = a sqrt(lam), xi = x / sqrt(lam) and keep the
O(1) terms (s nu sqrt(lam) -> a); for xi_Lam put xi = sqrt(Lam) X, nu / sqrt(Lam) = b,
s -> 0. Checked against the exact relation in ``tests/fitting/test_scaling.py``: the
distance falls as 1/lam (the ratio of the distances at lam = 1e7 and 1e8 is 10 to within
1 %; non-uniformly: the correction is O(1/(lam a^2)), so the limit needs lam a^2 >> 1), and
Richardson-extrapolated to lam = inf it matches the closed form to 1e-9 relative for
3 V1 <= V <= 3 V2; against an 80-digit mpmath evaluation of Theorem 1 at lam = 1e40 to 1e-13
relative (where the O(1/lam) correction is far below double precision).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from gvfit.model._domain import Array, as_float


def _positive(x: ArrayLike, name: str) -> Array:
    arr = as_float(x, name)
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0, got {arr[arr <= 0].ravel()[0]!r}")
    return arr


def _p(a: Array) -> Array:
    return 2.0 * a / (1.0 + np.sqrt(1.0 + 4.0 * a * a))


def _X(b: Array) -> Array:  # noqa: N802
    return 2.0 / (b + np.sqrt(b * b + 4.0))


def g_ratio_limit(V: ArrayLike, V1: ArrayLike, V2: ArrayLike) -> Array:
    """G/G_c in the scaling limit lam, Lam -> inf at fixed G_c, V1, V2 (dimensionless).

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s (any unit, the same as V1 and V2), >= 0.
    V1, V2 : array_like
        Jump start sqrt(lam) V0 and end sqrt(Lam) V0, > 0 (same unit as V).

    Returns
    -------
    ndarray
        G/G_c, broadcast shape; 0 at V = 0, (V2/V1)^2 as V -> inf.

    Raises
    ------
    ValueError
        If V < 0, or V1 or V2 is not > 0.
    """
    V = as_float(V, "V")
    V1, V2 = _positive(V1, "V1"), _positive(V2, "V2")
    if np.any(V < 0):
        raise ValueError("V must be >= 0")
    out = limit_unchecked(*np.broadcast_arrays(V, V1, V2))
    return out[()] if out.ndim == 0 else out


def limit_unchecked(V: Array, V1: Array, V2: Array) -> Array:
    """The arithmetic of :func:`g_ratio_limit` on float arrays that broadcast, without its checks.

    For callers that evaluate one row many times on inputs known to be valid (the one-branch
    screen's polish): the same operations, so the same bits.

    Parameters
    ----------
    V, V1, V2 : numpy.ndarray
        As in :func:`g_ratio_limit` (float64, V >= 0, V1 and V2 > 0), broadcastable.

    Returns
    -------
    numpy.ndarray
        G/G_c, the broadcast shape.
    """
    a, b, r = V / V1, V / V2, V2 / V1
    p, X = _p(a), _X(b)
    q = a * r * p / X
    N = p * (a + q + r * X)
    D = p * (a + a * r * r + q + r * X) + r * r
    return r * r * (N / D) ** 2


def slope_limit_unchecked(V: Array, V1: Array, V2: Array) -> Array:
    r"""Return d ln(G/G_c) / d ln V of the scaling limit (:func:`limit_unchecked`), analytic, unchecked.

    With a = V/V1, b = V/V2, S = sqrt(1 + 4a^2), T = sqrt(b^2 + 4): d ln p / d ln V = 1/S
    (p = (S - 1)/(2a)), d ln X / d ln V = -b/T, d ln q / d ln V = 1 + 1/S + b/T, and
    d ln(G/G_c) / d ln V = 2 (N'/N - D'/D) with N, D those of :func:`limit_unchecked` and
    N', D' their derivatives in ln V. The slope k of errors in variables in scene "limit";
    checked against a 40-digit derivative of the closed form in ``tests/model/test_scaling.py``.

    Parameters
    ----------
    V, V1, V2 : numpy.ndarray
        As in :func:`limit_unchecked` (float64, V > 0, V1 and V2 > 0), broadcastable.

    Returns
    -------
    numpy.ndarray
        The logarithmic slope, the broadcast shape; > 0.
    """
    a, b, r = V / V1, V / V2, V2 / V1
    S = np.sqrt(1.0 + 4.0 * a * a)
    T = np.sqrt(b * b + 4.0)
    p, X = 2.0 * a / (1.0 + S), 2.0 / (b + T)
    q = a * r * p / X
    dp, dX, dq = p / S, -X * b / T, q * (1.0 + 1.0 / S + b / T)
    inner = a + q + r * X
    N = p * inner
    dN = dp * inner + p * (a + dq + r * dX)
    inner_d = a + a * r * r + q + r * X
    D = p * inner_d + r * r
    dD = dp * inner_d + p * (a + a * r * r + dq + r * dX)
    return 2.0 * (dN / N - dD / D)


def g_ratio_slow(V: ArrayLike, V1: ArrayLike) -> Array:
    """G/G_c on the slow branch alone (V2 -> inf): p(V/V1)^2, rising from 0 to 1.

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s (any unit, the same as ``V1``), >= 0.
    V1 : array_like
        Slow-branch velocity scale, same unit as ``V``, > 0.

    Returns
    -------
    numpy.ndarray or float
        G/G_c, dimensionless, in [0, 1); broadcast shape of the inputs (a float for scalars).

    Raises
    ------
    ValueError
        If ``V1`` is not > 0.
    TypeError
        If an input is complex or not numeric.
    """
    V, V1 = as_float(V, "V"), _positive(V1, "V1")
    out = _p(V / V1) ** 2
    return out[()] if np.ndim(out) == 0 else out


def g_ratio_fast(V: ArrayLike, V2: ArrayLike) -> Array:
    """G/G_c on the fast branch alone (V1 -> 0): 1/X(V/V2)^2, rising from 1 to inf.

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s (any unit, the same as ``V2``), >= 0.
    V2 : array_like
        Fast-branch velocity scale, same unit as ``V``, > 0.

    Returns
    -------
    numpy.ndarray or float
        G/G_c, dimensionless, >= 1; broadcast shape of the inputs (a float for scalars).

    Raises
    ------
    ValueError
        If ``V2`` is not > 0.
    TypeError
        If an input is complex or not numeric.
    """
    V, V2 = as_float(V, "V"), _positive(V2, "V2")
    out = 1.0 / _X(V / V2) ** 2
    return out[()] if np.ndim(out) == 0 else out


def g_ratio_top(V: ArrayLike, Vt: ArrayLike) -> Array:
    """G/G_inf at the top of the fast branch (V2/V1 -> inf at fixed V V1/V2^2): (c/(1+c))^2.

    ``Vt`` = V2^2/V1 (same unit as V); c = V/Vt. Rises from 0 to 1 (G -> G_inf).

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s (any unit, the same as ``Vt``), >= 0.
    Vt : array_like
        V2^2/V1, same unit as ``V``, > 0.

    Returns
    -------
    numpy.ndarray or float
        G/G_inf, dimensionless, in [0, 1); broadcast shape of the inputs (a float for scalars).

    Raises
    ------
    ValueError
        If ``Vt`` is not > 0.
    TypeError
        If an input is complex or not numeric.
    """
    V, Vt = as_float(V, "V"), _positive(Vt, "Vt")
    c = V / Vt
    out = (c / (1.0 + c)) ** 2
    return out[()] if np.ndim(out) == 0 else out
