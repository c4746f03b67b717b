r"""Analytic derivatives of the exact relation, for Jacobians and the inverse.

The logarithmic gradient of w/w0 with respect to the well-scaled coordinates a fit uses:
ln nu (so ln V0 enters as -ln nu), ln(lam - 1) and ln Lam.

Derivation. The scaled positive root x(upsilon; s) solves
h = x^3 + (1+s) upsilon x^2 - x - s upsilon = 0, so by implicit differentiation
dx/dupsilon = -h_u/h_x and dx/ds = -h_s/h_x with h_u = s (lam x^2 - 1), h_s = -upsilon (1 - x^2)
and, at the root, h_x = 2 x^2 + a x + b/x (Vieta; a sum of positive terms, so no
cancellation). xi_1 = x(nu), xi_Lam = sqrt(Lam) x(nu/sqrt(Lam)). Theorem 1 then gives
ln(w/w0) = ln Lam + 2 ln N - 2 ln D, differentiated term by term.

Verified against central differences of :func:`gvfit.model.w_ratio` in
``tests/model/test_gradient.py`` (agreement to the difference's own error, ~1e-9).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from gvfit.model import _kernel
from gvfit.model._domain import Array, check_Lam, check_lam, check_nu, s_of_lam
from gvfit.model._kernel import Backend
from gvfit.model.roots import xi


class LogGradient(NamedTuple):
    """d ln(w/w0) with respect to ln nu, ln(lam - 1) and ln Lam (dimensionless).

    Attributes
    ----------
    d_ln_nu : Array
        d ln(w/w0) / d ln nu at fixed lam and Lam (dimensionless).
    d_ln_lam_minus_1 : Array
        d ln(w/w0) / d ln(lam - 1) at fixed nu and Lam (dimensionless).
    d_ln_Lam : Array
        d ln(w/w0) / d ln Lam at fixed nu and lam (dimensionless).
    """

    d_ln_nu: Array
    d_ln_lam_minus_1: Array
    d_ln_Lam: Array


def _root_derivatives(x: Array, upsilon: Array, s: Array) -> tuple[Array, Array]:
    """(dx/dupsilon, dx/ds) of the scaled positive root.

    h_u = (1+s) x^2 - s cancels at high velocity where lam x^2 -> 1; there the root equation
    gives the same number as x (1 - x^2)/upsilon without cancellation. The direct form is
    used where it cancels less, lam x^4 >= 1.
    """
    a = (1.0 + s) * upsilon
    b = s * upsilon
    with np.errstate(invalid="ignore", divide="ignore"):
        one_minus_x2 = (1.0 - x) * (1.0 + x)
        direct = (1.0 + s) * x * x - s
        via_root = x * one_minus_x2 / upsilon
        h_u = np.where(((1.0 + s) * x**4 >= s) | (upsilon == 0.0), direct, via_root)
        h_x = 2.0 * x * x + a * x + np.where(b == 0.0, 0.0, b / x)
        h_s = -upsilon * one_minus_x2
    return -h_u / h_x, -h_s / h_x


def log_gradient(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, backend: Backend = "auto") -> LogGradient:
    """Gradient of ln(w/w0) in (ln nu, ln(lam-1), ln Lam), analytic.

    Parameters
    ----------
    nu, lam, Lam : array_like
        As in :func:`gvfit.model.w_ratio`. At lam = inf the lam component is 0 (the
        Kelvin-Voigt limit does not depend on lam); at nu = 0 every component is 0 but
        the Lam one, which is 0 as well (w/w0 = 1 for all Lam).
    backend : {"auto", "compiled", "numpy"}
        As in :func:`gvfit.model.w_ratio`. The compiled kernel solves each point's two
        roots once for all three components.

    Returns
    -------
    LogGradient
        Three arrays of the broadcast shape. For a fit of G = G0 w_ratio(V/V0; lam, Lam):
        d ln G/d ln G0 = 1, d ln G/d ln V0 = -d_ln_nu, d ln G/d ln(lam-1) = d_ln_lam_minus_1,
        d ln G/d ln Lam = d_ln_Lam.
    """
    _kernel.check_backend(backend)
    if backend != "numpy":
        k = _kernel.kernels_for(backend)
        if k is not None:
            got = _kernel.call_one(k.log_gradient, nu, lam, Lam)
            if got is not None:
                return LogGradient(*got)
    nu_a, lam_a, Lam_a = np.broadcast_arrays(check_nu(nu), check_lam(lam), check_Lam(Lam))
    s = s_of_lam(lam_a)
    rL = np.sqrt(Lam_a)
    xi1 = np.asarray(xi(nu_a, lam_a, 1.0, backend="numpy"))
    xL = np.asarray(xi(nu_a, lam_a, Lam_a, backend="numpy")) / rL
    uL = nu_a / rL
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        d1_nu, d1_s = _root_derivatives(xi1, nu_a, s)
        dxL_u, dxL_s = _root_derivatives(xL, uL, s)
        xiL = rL * xL
        # derivatives of xi_Lam = sqrt(Lam) x(nu / sqrt(Lam))
        dL_nu = dxL_u
        dL_s = rL * dxL_s
        dL_Lam = (xL - uL * dxL_u) / (2.0 * rL)
        P = xi1 * xiL
        sL = s * Lam_a
        q = nu_a * sL / P  # the shared term nu s Lam / (xi1 xi_Lam)
        N = nu_a * (1.0 + s) + q + xi1 + xiL
        D = nu_a * (1.0 + sL) + q + Lam_a * xi1 + xiL

        def dq(dP: Array, extra: Array) -> Array:  # d q = extra - q dP / P
            return extra - q * dP / P

        # d/dnu
        q_nu = dq(d1_nu * xiL + xi1 * dL_nu, sL / P)
        N_nu = (1.0 + s) + q_nu + d1_nu + dL_nu
        D_nu = (1.0 + sL) + q_nu + Lam_a * d1_nu + dL_nu
        # d/ds
        q_s = dq(d1_s * xiL + xi1 * dL_s, nu_a * Lam_a / P)
        N_s = nu_a + q_s + d1_s + dL_s
        D_s = nu_a * Lam_a + q_s + Lam_a * d1_s + dL_s
        # d/dLam
        q_L = dq(xi1 * dL_Lam, nu_a * s / P)
        N_L = q_L + dL_Lam
        D_L = nu_a * s + q_L + xi1 + dL_Lam

        g_nu = 2.0 * nu_a * (N_nu / N - D_nu / D)
        g_lam = -2.0 * s * (N_s / N - D_s / D)  # d/d ln(lam-1) = -s d/ds
        g_Lam = 1.0 + 2.0 * Lam_a * (N_L / N - D_L / D)
    zero = nu_a == 0.0
    inf = np.isposinf(nu_a)
    g_nu = np.where(zero | inf, 0.0, g_nu)
    g_lam = np.where(zero | (s == 0.0), 0.0, g_lam)
    g_Lam = np.where(zero, 0.0, g_Lam)
    if inf.any():  # the limit w_inf/w0 = Lam / (1 + (sqrt(Lam)-1)/lam)^2
        t = (rL - 1.0) / lam_a
        lim_lam = np.where(np.isinf(lam_a), 0.0, 2.0 * t / (1.0 + t) * (1.0 - 1.0 / lam_a))
        lim_Lam = 1.0 - rL / lam_a / (1.0 + t)
        g_lam = np.where(inf, lim_lam, g_lam)
        g_Lam = np.where(inf, lim_Lam, g_Lam)
    return LogGradient(*(v[()] if v.ndim == 0 else v for v in (g_nu, g_lam, g_Lam)))


def dlogw_dlognu(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, backend: Backend = "auto") -> Array:
    r"""Logarithmic slope d ln(w/w0) / d ln(nu) of the exact relation (analytic).

    The ``d_ln_nu`` component of :func:`log_gradient`; >= 0 everywhere (monotone relation),
    0 at nu = 0 and nu = inf. Used for analytic Jacobians and by :func:`gvfit.model.nu_of_w`.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity V/V0, >= 0; ``inf`` gives the nu -> inf limit.
    lam : array_like
        E_inf/E0 > 1, dimensionless; ``np.inf`` is the Kelvin-Voigt limit.
    Lam : array_like
        L/l >= 1, dimensionless.
    backend : {"auto", "compiled", "numpy"}
        ``"auto"``: the compiled kernel for ``method="stable"`` when available, else numpy;
        ``"numpy"``: the reference.

    Returns
    -------
    ndarray
        d ln(w/w0) / d ln(nu), dimensionless, broadcast shape of the inputs.
    """
    return log_gradient(nu, lam, Lam, backend=backend).d_ln_nu


def w_ratio_and_slope(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, backend: Backend = "auto") -> tuple[Array, Array]:
    """w/w0 and its log-slope d ln(w/w0)/d ln(nu) together (one root solve per point, compiled).

    The pair :func:`gvfit.model.w_ratio` and :func:`dlogw_dlognu` (``method="stable"``),
    which the numpy reference computes separately; what a likelihood with errors in
    variables needs at every point.

    Parameters
    ----------
    nu, lam, Lam : array_like
        As in :func:`gvfit.model.w_ratio`.
    backend : {"auto", "compiled", "numpy"}
        As in :func:`gvfit.model.w_ratio`.

    Returns
    -------
    w : numpy.ndarray
        w/w0, dimensionless, the broadcast shape of the inputs.
    k : numpy.ndarray
        d ln(w/w0)/d ln(nu), dimensionless, the same shape.
    """
    from gvfit.model.relation import w_ratio

    _kernel.check_backend(backend)
    if backend != "numpy":
        k = _kernel.kernels_for(backend)
        if k is not None:
            got = _kernel.call_one(k.w_slope, nu, lam, Lam)
            if got is not None:
                return got[0], got[1]
    return np.asarray(w_ratio(nu, lam, Lam, backend="numpy")), np.asarray(dlogw_dlognu(nu, lam, Lam, backend="numpy"))
