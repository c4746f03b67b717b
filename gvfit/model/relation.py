r"""The exact relation between applied energy density and crack velocity (Theorem 1).

.. math::

    \tilde\varepsilon = \frac{\varepsilon}{\varepsilon_c}
    = \frac{\nu\,(1 + s + s\Lambda/(\xi_1\xi_\Lambda)) + \xi_1 + \xi_\Lambda}
           {\nu\,(1 + s\Lambda + s\Lambda/(\xi_1\xi_\Lambda)) + \Lambda\xi_1 + \xi_\Lambda},
    \qquad \frac{w}{w_0} = \Lambda\,\tilde\varepsilon^2 .

Supplement Eq. thm:epsilonnu (first form) with Eq. w-epsilon; identical to main-text
Eq. Result-Zener after s = 1/(lam-1). Both forms were re-derived from the matching
conditions (Supplement Eq. three_previous) and agree; no typo found in them. Every term in
numerator and denominator is positive, so the ratio loses nothing to cancellation: its
accuracy is that of the roots. Written with s (not 1/(lam-1)) so that lam = inf (s = 0)
is the Kelvin-Voigt relation without a special case.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from gvfit.errors import ModelDomainError
from gvfit.model import _kernel
from gvfit.model._domain import Array, as_float, check_Lam, check_lam, check_nu, s_of_lam
from gvfit.model._kernel import Backend
from gvfit.model.roots import RootMethod, _check_method, _pos_pair, xi


def w_inf_ratio(lam: ArrayLike, Lam: ArrayLike) -> Array:
    r"""Top of steady propagation, w_inf/w0 = lam^2 Lam / (sqrt(Lam) + lam - 1)^2.

    The nu -> inf limit of :func:`w_ratio` (Supplement Eq. wHighVLimit); at lam = inf it is
    Lam (Kelvin-Voigt: eps -> eps_c). Computed as Lam / (1 + (sqrt(Lam) - 1)/lam)^2, which is
    the same number without overflow at large lam. Dimensionless.

    Parameters
    ----------
    lam : array_like
        E_inf/E0 > 1, dimensionless; ``np.inf`` is the Kelvin-Voigt limit.
    Lam : array_like
        L/l >= 1, dimensionless.

    Returns
    -------
    ndarray
        w_inf/w0 = G_inf/G0, dimensionless, broadcast shape of the inputs.
    """
    lam_a, Lam_a = check_lam(lam), check_Lam(Lam)
    out = Lam_a / (1.0 + (np.sqrt(Lam_a) - 1.0) / lam_a) ** 2
    return out[()] if np.ndim(out) == 0 else out


def _eps_ratio(nu: Array, s: Array, Lam: Array, rL: Array, x: Array, y: Array) -> Array:
    """Theorem 1 from the roots x = xi_1 and y = xi_Lam/sqrt(Lam) (rL = sqrt(Lam)).

    Numerator and denominator multiplied by x y <= 1: one division, and no term larger
    than in the printed form (s Lam / (xi_1 xi_Lam) times x y is s sqrt(Lam)).
    """
    with np.errstate(invalid="ignore", over="ignore"):
        xiL = rL * y
        P = x * y
        sr = s * rL
        num = nu * ((1.0 + s) * P + sr) + P * (x + xiL)
        den = nu * ((1.0 + s * Lam) * P + sr) + P * (Lam * x + xiL)
        return num / den


def _checked_eps_ratio(
    nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, method: RootMethod, backend: Backend = "auto"
) -> tuple[Array, Array, Array, Array]:
    """Checked, broadcast inputs and Theorem 1's eps/eps_c (nu = inf not yet special-cased)."""
    _check_method(method)
    nu_a, lam_a, Lam_a = np.broadcast_arrays(check_nu(nu), check_lam(lam), check_Lam(Lam))
    s = s_of_lam(lam_a)
    rL = np.sqrt(Lam_a)
    if method == "stable":
        # both roots in one merged polish, as the compiled kernel (roots._pos_pair)
        xi1, y = _pos_pair(nu_a, nu_a * (1.0 / rL), lam_a, s)
    else:
        xi1 = np.asarray(xi(nu_a, lam_a, 1.0, method=method, backend=backend))
        y = np.asarray(xi(nu_a, lam_a, Lam_a, method=method, backend=backend)) / rL
    return nu_a, lam_a, Lam_a, _eps_ratio(nu_a, s, Lam_a, rL, xi1, y)


def eps_ratio(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, method: RootMethod = "stable") -> Array:
    r"""Applied strain over critical strain, eps/eps_c, at crack velocity nu = V/V0.

    Supplement Theorem 1 (Eq. thm:epsilonnu). Rises from 1/sqrt(Lam) (nu = 0) to
    lam/(sqrt(Lam) + lam - 1) (nu = inf). Arguments as :func:`w_ratio`.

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

    Returns
    -------
    ndarray
        eps/eps_c, dimensionless, broadcast shape of the inputs.
    """
    nu_a, lam_a, Lam_a, out = _checked_eps_ratio(nu, lam, Lam, method)
    out = np.where(nu_a == 0.0, 1.0 / np.sqrt(Lam_a), out)
    inf = np.isposinf(nu_a)
    if inf.any():
        out = np.where(inf, np.sqrt(w_inf_ratio(lam_a, Lam_a) / Lam_a), out)
    return out[()] if out.ndim == 0 else out


def w_ratio(
    nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike, method: RootMethod = "stable", backend: Backend = "auto"
) -> Array:
    r"""Applied energy density over its propagation threshold, w/w0, at crack velocity nu.

    Parameters
    ----------
    nu : array_like
        Dimensionless crack velocity V/V0, >= 0; ``inf`` gives w_inf/w0.
    lam : array_like
        E_inf/E0 > 1, dimensionless; ``np.inf`` is the Kelvin-Voigt limit.
    Lam : array_like
        L/l >= 1, dimensionless.
    method : {"stable", "cardano", "trig", "numpy"}
        How the cubic's roots are found (see :mod:`gvfit.model.roots`).
    backend : {"auto", "compiled", "numpy"}
        ``"auto"``: the compiled kernel (same arithmetic, :mod:`gvfit.model._kernel`) for
        ``method="stable"`` when available, else numpy; ``"numpy"``: the reference.

    Returns
    -------
    ndarray
        w/w0 = G/G0, dimensionless, broadcast shape of the inputs. 1 at nu = 0, rising
        monotonically to :func:`w_inf_ratio`. NaN in, NaN out.

    Notes
    -----
    Main-text Eq. Result-Zener (= Supplement Theorem 1 with w/w0 = Lam eps~^2). For a
    measurement, G(V) = G0 * w_ratio(V/V0, lam, Lam) with G0 = w0 L.

    Verified in ``tests/model/test_relation.py``: against mpmath (60 digits) to <= 1e-13
    relative over nu in [1e-10, 1e16], lam in [1+1e-6, 1e12] and inf, Lam in [1, 1e14];
    against the Kelvin-Voigt closed forms (Supplement Eqs. nuepsilon_for_KV and
    epsilonnu_for_KV) at lam = inf; against Theorems 2-3 and Lemma 2.
    """
    if method == "stable" and (backend == "auto" or backend == "compiled"):
        # the compiled lane first: validated arrays pay no Python-side checks (the kernel
        # checks the domain while it loops and hands any problem to the numpy path below)
        k = _kernel.kernels_for(backend)
        if k is not None:
            got = _kernel.call_one(k.w_ratio, nu, lam, Lam)
            if got is not None:
                return got[0]
    _check_method(method)
    _kernel.check_backend(backend, method)
    nu_a, lam_a, Lam_a, e = _checked_eps_ratio(nu, lam, Lam, method, "numpy")
    # nu = 0 is exactly the threshold w0 (the ratio above is 1 only to rounding there)
    out = np.where(nu_a == 0.0, 1.0, Lam_a * e * e)
    inf = np.isposinf(nu_a)
    if inf.any():
        out = np.where(inf, w_inf_ratio(lam_a, Lam_a), out)
    return out[()] if out.ndim == 0 else out


def log_w_ratio_rows(V: ArrayLike, V0: ArrayLike, lam: ArrayLike, Lam: ArrayLike, backend: Backend = "auto") -> Array:
    r"""ln(w/w0) at nu = V_j / V0_i for every row i: the sampler's model call in one pass.

    Parameters
    ----------
    V : array_like, shape (n,)
        Crack velocities, >= 0, in any unit (the unit of ``V0``).
    V0 : array_like, shape (k,)
        Velocity scale of each row (e.g. each walker), > 0, same unit as ``V``.
    lam, Lam : array_like, shape (k,)
        E_inf/E0 > 1 (inf: Kelvin-Voigt) and L/l >= 1 of each row, dimensionless.
    backend : {"auto", "compiled", "numpy"}
        As in :func:`w_ratio`.

    Returns
    -------
    ndarray, shape (k, n)
        ln(w/w0) = ln(G/G0), dimensionless: ``np.log(w_ratio(V[None, :] / V0[:, None],
        lam[:, None], Lam[:, None]))``, with the division fused into the compiled loop (the
        logarithm is numpy's, vectorised).
    """
    _kernel.check_backend(backend)
    k = _kernel.kernels_for(backend)
    if k is not None:
        args = (np.asarray(V), np.asarray(V0), np.asarray(lam), np.asarray(Lam))
        if all(a.ndim == 1 and a.dtype == np.float64 for a in args):
            out, code = k.w_rows(*args)
            if code == 0:
                return np.log(out, out=out)
    V_a, V0_a = as_float(V, "V"), as_float(V0, "V0")
    if V_a.ndim != 1 or V0_a.ndim != 1 or np.ndim(lam) != 1 or np.ndim(Lam) != 1:
        raise ValueError(
            "log_w_ratio_rows takes 1-d V (n,) and 1-d V0, lam, Lam (k,), got shapes "
            f"{np.shape(V)}, {np.shape(V0)}, {np.shape(lam)}, {np.shape(Lam)}"
        )
    bad = ~(V0_a > 0) & ~np.isnan(V0_a)
    if bad.any():
        raise ModelDomainError(f"V0 must be > 0, got {V0_a[bad][0]!r} at index {int(np.argmax(bad))}")
    nu = V_a[None, :] / V0_a[:, None]
    w = w_ratio(nu, np.asarray(lam)[:, None], np.asarray(Lam)[:, None], backend="numpy")
    return np.log(w)
