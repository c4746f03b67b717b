r"""Roots of the characteristic cubic of the Zener crack model.

The cubic (Supplement Eq. def:gLambda) is

.. math:: g_\Lambda(\xi) = \xi^3 + (1+s)\nu\xi^2 - \Lambda\xi - s\nu\Lambda, \qquad s = 1/(\lambda-1).

Lemma 1 of the Supplement: for s, nu, Lam > 0 it has one positive root xi_Lam and two
negative roots xi_{Lam,1} < xi_{Lam,2} < 0. At lam = inf (Kelvin-Voigt, s = 0) the cubic is
xi (xi^2 + nu xi - Lam), so xi_{Lam,2} = 0 and xi_Lam = (sqrt(nu^2 + 4 Lam) - nu)/2.

Scaling (Supplement Eq. def:gLambdaOverLambda): with Xi = xi/sqrt(Lam), upsilon = nu/sqrt(Lam)
the roots depend on (upsilon, lam) only, xi_Lam(nu) = sqrt(Lam) * xi_1(nu/sqrt(Lam)). Every
method here solves that scaled cubic ``x^3 + a x^2 - x - b = 0`` with ``a = (1+s) upsilon``,
``b = s upsilon`` except ``"cardano"``, which is the paper's formula exactly as printed.

Methods (``method=``, matched exactly):

``"stable"`` (default)
    A start from the root's exact fixed-point form (one division, no square root, see
    :func:`_start`), then two Chebyshev steps (cubic convergence, one division each) and one
    Newton step on ``x^2 (x + a) - (x + b)``. The start is within 7.3 % of the root, the
    Chebyshev steps bring that below 2e-10 and the Newton step below rounding. The root's
    relative condition number is below 2 everywhere (the other roots are negative, so
    g' > x^2 at the root), so the polish ends within a few ulp of the exact root over the
    whole domain; verified against mpmath at 60 digits in ``tests/model/test_roots.py`` on
    nu in [1e-10, 1e16], lam in [1+1e-6, 1e12] and inf, Lam in [1, 1e14]. :func:`w_ratio
    <gvfit.model.w_ratio>` solves its two roots together (:func:`_pos_pair`): the same steps
    with the two roots' divisions merged into one, 1/(d1 d2) times d2 or d1 (same accuracy,
    a few ulp apart from :func:`xi`'s single-root values).
``"cardano"``
    Supplement Eq. thm:xiLambda as printed, in complex arithmetic (the square root's argument
    is negative: three real roots), principal branches. Correct, but it cancels
    catastrophically when nu >> sqrt(Lam) (the real part is a difference of two large
    numbers) and when lam -> 1; its error is pinned in ``tests/model/test_roots.py``.
``"trig"``
    The textbook trigonometric (Viete) form for three real roots of the depressed cubic,
    applied to the scaled cubic. Accurate for a = (1+s) upsilon <~ 1; the shift -a/3 cancels
    for larger a (error ~ eps a^2), so it fails for fast cracks.
``"numpy"``
    ``numpy.roots`` point by point (companion-matrix eigenvalues): a slow reference baseline.

Backends (``backend=``): ``"stable"`` runs in a compiled kernel (:mod:`gvfit.model._kernel`,
numba) by default, with the same arithmetic as the numpy code here, which stays the
reference (``backend="numpy"``); both are checked against the same 60-digit cases.

The negative roots (needed by the fields, Methods Eq. solutions-long-rear) come from the
quadratic left after deflating the positive root: by Vieta their sum is -(a + x) and their
product b/x, both sums of positive terms, so the stable quadratic formula loses nothing.
"""

from __future__ import annotations

from typing import Literal, NamedTuple, get_args

import numpy as np
from numpy.typing import ArrayLike

from gvfit.model import _kernel
from gvfit.model._domain import Array, check_Lam, check_lam, check_nu, s_of_lam
from gvfit.model._kernel import Backend

RootMethod = Literal["stable", "cardano", "trig", "numpy"]
ROOT_METHODS: tuple[str, ...] = get_args(RootMethod)


class CubicRoots(NamedTuple):
    """The three real roots of g_Lam, ordered ``neg1 < neg2 < 0 < pos`` (dimensionless).

    Attributes
    ----------
    neg1 : Array
        The more negative root of g_Lam (units of x0).
    neg2 : Array
        The negative root closer to zero (units of x0).
    pos : Array
        The positive root (units of x0).
    """

    neg1: Array
    neg2: Array
    pos: Array


def _check_method(method: str) -> None:
    if method not in ROOT_METHODS:
        raise ValueError(f"method must be one of {ROOT_METHODS}, got {method!r}")


# -- the scaled cubic x^3 + a x^2 - x - b ------------------------------------------------


def _coefficients(upsilon: Array, s: Array) -> tuple[Array, Array]:
    """Cubic coefficients a = (1+s) upsilon and b = s upsilon.

    At upsilon = inf both are inf (handled by callers).
    """
    with np.errstate(invalid="ignore"):
        return (1.0 + s) * upsilon, s * upsilon


_KV_BIG = 1e20  # a above which the start takes the Kelvin-Voigt root as 1/a (to 1e-40)


def _start(a: Array, lb: Array) -> tuple[Array, Array]:
    r"""(num, den) of the start ``x0 = lb + (1 - lb^2) num/den``, lb = 1/sqrt(lam).

    The positive root satisfies x - lb = (1 - lb^2) x / ((a + x)(x + lb)) exactly (the
    cubic is x (1 - x^2) = a (x^2 - lb^2)). One step of that fixed point from
    m = max(k, lb), with k = (2 + a)/(a^2 + 2a + 2) a rational stand-in for the Kelvin-Voigt
    root 2/(a + sqrt(a^2 + 4)) (same limits 1 - a/2 and 1/a), is right in every limit
    (1 at a = 0; 1/(a + k), a fixed-point step of the Kelvin-Voigt root, at lam = inf;
    lb + (1 - lb^2)/(2a) as a -> inf) and within 7.3 % of the root in between (measured on
    4e5 points of the domain), written over one division: m/((a + m)(m + lb)) =
    N D / ((a D + N)(N + lb D)) with k = N/D. Above a = 1e20 (reached only near lam = inf,
    where k ~ 1/a) k is taken as 1/a, which keeps num and den far from overflow.
    """
    N = 2.0 + a
    D = 2.0 + a * N
    kv = N >= lb * D
    big = a > _KV_BIG
    num = np.where(kv & ~big, N * D, 1.0)
    den = np.where(kv, np.where(big, a * (1.0 + a * lb), (a * D + N) * (N + lb * D)), 2.0 * (a + lb))
    return num, den


def _polish(x: Array, a: Array, b: Array) -> Array:
    """Two Chebyshev steps, then one Newton step, on f(x) = x^2 (x + a) - (x + b).

    f is written as a difference of two positive terms so that its rounding error is
    eps * (x + b): the root's own conditioning, no worse. A Chebyshev step
    x - r (1 + r f''/(2 f')), r = f/f', converges cubically as Halley's does but needs only
    1/f' (f''/2 = 3x + a = h, f' = x (h + a) - 1).
    """
    for _ in range(2):
        h = 3.0 * x + a
        f = x * x * (x + a) - (x + b)
        q = 1.0 / (x * (h + a) - 1.0)
        r = f * q
        x = x - r * (1.0 + r * h * q)
    f = x * x * (x + a) - (x + b)
    return x - f / (x * (3.0 * x + 2.0 * a) - 1.0)


def _pos_stable(upsilon: Array, lam: Array, s: Array) -> Array:
    a, b = _coefficients(upsilon, s)
    lb = 1.0 / np.sqrt(lam)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        num, den = _start(a, lb)
        x = _polish(lb + (1.0 - lb * lb) * (num / den), a, b)
    x = np.where(upsilon == 0.0, 1.0, x)
    return _fix_infinite_velocity(x, upsilon, lam)


def _pos_pair(u: Array, v: Array, lam: Array, s: Array) -> tuple[Array, Array]:
    """The scaled positive roots at upsilon = u and v (broadcast arrays) by one merged polish.

    The start and steps of :func:`_pos_stable` with each step's two divisions as one,
    1/(d1 d2) times d2 (for the root at u) or d1 (at v); d1 d2 stays far from overflow
    wherever d1 and d2 do not overflow themselves (|f'| >= 1 at the root: f' = x^2 + 1 + 2b/x
    there). No special cases (as the kernel's ``pos_pair``): at upsilon = 0 the roots are 1
    to an ulp, at inf NaN; the callers set w/w0 and eps/eps_c at nu = 0 and inf.
    """
    a, b = _coefficients(u, s)
    c, d = _coefficients(v, s)
    lb = 1.0 / np.sqrt(lam)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        n1, d1 = _start(a, lb)
        n2, d2 = _start(c, lb)
        t = (1.0 - lb * lb) / (d1 * d2)
        x = lb + n1 * d2 * t
        y = lb + n2 * d1 * t
        for _ in range(2):
            h = 3.0 * x + a
            f = x * x * (x + a) - (x + b)
            f1 = x * (h + a) - 1.0
            k = 3.0 * y + c
            g = y * y * (y + c) - (y + d)
            g1 = y * (k + c) - 1.0
            t = 1.0 / (f1 * g1)
            q = g1 * t
            r = f * q
            x = x - r * (1.0 + r * h * q)
            p = f1 * t
            z = g * p
            y = y - z * (1.0 + z * k * p)
        f = x * x * (x + a) - (x + b)
        f1 = x * (3.0 * x + 2.0 * a) - 1.0
        g = y * y * (y + c) - (y + d)
        g1 = y * (3.0 * y + 2.0 * c) - 1.0
        t = 1.0 / (f1 * g1)
        return x - f * g1 * t, y - g * f1 * t


def _fix_infinite_velocity(x: Array, upsilon: Array, lam: Array) -> Array:
    """Set the positive root at nu = inf to its limit 1/sqrt(lam) (Lemma 2)."""
    inf = np.isposinf(upsilon)
    if inf.any():
        x = np.where(inf, 1.0 / np.sqrt(lam), x)
    return x


def _pos_trig(upsilon: Array, lam: Array, s: Array) -> Array:
    a, b = _coefficients(upsilon, s)
    with np.errstate(invalid="ignore", over="ignore"):
        p = -1.0 - a * a / 3.0
        q = 2.0 * a**3 / 27.0 + a / 3.0 - b
        m = np.sqrt(-p / 3.0)
        # rounding can push the argument a hair past +-1; clip to arccos's domain
        c = np.clip(1.5 * q / (p * m), -1.0, 1.0)
        x = 2.0 * m * np.cos(np.arccos(c) / 3.0) - a / 3.0
    return _fix_infinite_velocity(x, upsilon, lam)


def _pos_cardano(nu: Array, s: Array, Lam: Array) -> Array:
    """Supplement Eq. thm:xiLambda, term by term as printed (unscaled nu and Lam)."""
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        inner = -Lam * (
            4.0 * Lam**2 + Lam * (4.0 * (5.0 - 2.0 * s) * s + 1.0) * nu**2 + 4.0 * s * (s + 1.0) ** 3 * nu**4
        )
        cube = (
            3.0 * np.sqrt(3.0) * np.sqrt(inner + 0j) + 9.0 * Lam * (2.0 * s - 1.0) * nu - 2.0 * (s + 1.0) ** 3 * nu**3
        ) ** (1.0 / 3.0)
        xi = (
            2.0 ** (2.0 / 3.0) * cube
            + 2.0 * 2.0 ** (1.0 / 3.0) * (3.0 * Lam + (s + 1.0) ** 2 * nu**2) / cube
            - 2.0 * (s + 1.0) * nu
        ) / 6.0
    return np.asarray(xi.real)


def _pos_numpy(upsilon: Array, s: Array) -> Array:
    a, b = _coefficients(upsilon, s)
    out = np.empty(np.broadcast(a, b).shape)
    for idx, (ai, bi) in enumerate(
        zip(np.broadcast_to(a, out.shape).ravel(), np.broadcast_to(b, out.shape).ravel(), strict=True)
    ):
        if not (np.isfinite(ai) and np.isfinite(bi)):
            out.flat[idx] = np.nan
            continue
        r = np.roots([1.0, ai, -1.0, -bi])
        out.flat[idx] = r.real.max()
    return out


def _scaled_positive(upsilon: Array, lam: Array, s: Array, method: str) -> Array:
    if method == "stable":
        return _pos_stable(upsilon, lam, s)
    if method == "trig":
        return _pos_trig(upsilon, lam, s)
    if method == "numpy":
        return _fix_infinite_velocity(_pos_numpy(upsilon, s), upsilon, lam)
    raise AssertionError(method)  # pragma: no cover - guarded by _check_method


# -- public API ---------------------------------------------------------------------------


def xi(
    nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, method: RootMethod = "stable", backend: Backend = "auto"
) -> Array:
    r"""Positive root xi_Lam of the characteristic cubic.

    xi_Lam enters Theorem 1 together with xi_1 (the positive root at Lam = 1); it is not the
    decay length of a field. The healing lengths of the travelling wave
    (:mod:`gvfit.model.fields`) are xi_1 x0 ahead of the tip (front side) and
    |xi_{Lam,1}| x0, |xi_{Lam,2}| x0 behind it (rear side, the negative roots of
    :func:`roots`).

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity V/V0, >= 0 (inf gives the limit sqrt(Lam/lam)).
    lam : array_like
        Modulus ratio E_inf/E0, > 1; ``np.inf`` is the Kelvin-Voigt limit. Dimensionless.
    Lam : array_like
        Length ratio L/l, finite and >= 1. ``Lam=1`` gives xi_1. Dimensionless.
    method : {"stable", "cardano", "trig", "numpy"}
        Root algorithm; see the module docstring for where each one is accurate.
    backend : {"auto", "compiled", "numpy"}
        ``"auto"``: the compiled kernel for ``method="stable"`` when available
        (:func:`gvfit.model.kernel_status`), else numpy; ``"numpy"``: the reference.

    Returns
    -------
    ndarray
        xi_Lam, dimensionless (in units of x0), in (sqrt(Lam/lam), sqrt(Lam)] ; broadcast shape
        of the inputs, float64. NaN inputs give NaN.

    Notes
    -----
    Main-text Eq. CharacteristicEq = Supplement Eq. def:gLambda,
    g(xi) = xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam with s = 1/(lam-1). Verified against
    mpmath (60 digits) in ``tests/model/test_roots.py``; ``xi(0, lam, Lam) = sqrt(Lam)``
    exactly.
    """
    _check_method(method)
    _kernel.check_backend(backend, method)
    if method == "stable":
        k = _kernel.kernels_for(backend)
        if k is not None:
            got = _kernel.call_one(k.xi, nu, lam, Lam)
            if got is not None:
                return got[0]
    nu_a, lam_a, Lam_a = check_nu(nu), check_lam(lam), check_Lam(Lam)
    nu_a, lam_a, Lam_a = np.broadcast_arrays(nu_a, lam_a, Lam_a)
    s = s_of_lam(lam_a)
    if method == "cardano":
        out = _pos_cardano(nu_a, s, Lam_a)
    else:
        root_Lam = np.sqrt(Lam_a)
        with np.errstate(invalid="ignore"):
            out = root_Lam * _scaled_positive(nu_a / root_Lam, lam_a, s, method)
    return out[()] if out.ndim == 0 else out


def roots(
    nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, method: RootMethod = "stable", backend: Backend = "auto"
) -> CubicRoots:
    r"""All three roots of the characteristic cubic, ``neg1 < neg2 < 0 < pos``.

    Same arguments as :func:`xi`. The positive root comes from ``method``; the negative
    roots from deflation (module docstring), for every method, followed by one Newton step
    on the full cubic. At lam = inf, ``neg2`` is exactly 0 and
    ``neg1 = -(sqrt(nu^2 + 4 Lam) + nu)/2``.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity V/V0, >= 0; ``inf`` gives the nu -> inf limit.
    lam : array_like
        E_inf/E0 > 1, dimensionless; ``np.inf`` is the Kelvin-Voigt limit.
    Lam : array_like
        L/l >= 1, dimensionless.
    method : {"stable", "cardano", "trig", "numpy"}
        How the cubic's roots are found (see :mod:`gvfit.model.roots`).
    backend : {"auto", "compiled", "numpy"}
        ``"auto"``: the compiled kernel for ``method="stable"`` when available, else numpy;
        ``"numpy"``: the reference.

    Returns
    -------
    CubicRoots
        ``neg1``, ``neg2``, ``pos`` (dimensionless), each of the inputs' broadcast shape.

    Notes
    -----
    Lemma 1 of the Supplement guarantees three real roots, so the deflated quadratic's
    discriminant is >= 0 in exact arithmetic; where rounding makes it slightly negative
    (two negative roots nearly equal) it is taken as 0. Verified: each root satisfies the
    cubic, and the three satisfy Vieta's relations, in ``tests/model/test_roots.py``.
    """
    _check_method(method)
    _kernel.check_backend(backend, method)
    if method == "stable":
        k = _kernel.kernels_for(backend)
        if k is not None:
            got = _kernel.call_one(k.roots, nu, lam, Lam)
            if got is not None:
                return CubicRoots(*got)
    pos = np.asarray(xi(nu, lam, Lam, method=method, backend="numpy"))
    nu_a, lam_a, Lam_a = np.broadcast_arrays(check_nu(nu), check_lam(lam), check_Lam(Lam))
    s = s_of_lam(lam_a)
    root_Lam = np.sqrt(Lam_a)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        upsilon = nu_a / root_Lam
        a, b = _coefficients(upsilon, s)
        x = pos / root_Lam
        big_b = a + x
        c = b / x
        disc = np.maximum(big_b * big_b - 4.0 * c, 0.0)
        r1 = -0.5 * (big_b + np.sqrt(disc))
        r2 = c / r1
        r1 = _newton_any(r1, a, b)
        r2 = np.where(b == 0.0, 0.0, _newton_any(r2, a, b))
    out = CubicRoots(root_Lam * r1, root_Lam * r2, pos)
    if out.pos.ndim == 0:
        return CubicRoots(*(v[()] for v in out))
    return out


def _newton_any(r: Array, a: Array, b: Array) -> Array:
    """One Newton step on x^3 + a x^2 - x - b at a negative root estimate.

    The step is skipped where the derivative vanishes (a double root, where Newton cannot
    improve the estimate).
    """
    f = r * r * (r + a) - (r + b)
    f1 = r * (3.0 * r + 2.0 * a) - 1.0
    step = np.where(f1 != 0.0, f / np.where(f1 != 0.0, f1, 1.0), 0.0)
    return r - step
