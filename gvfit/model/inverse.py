r"""Inverse of the exact relation: the crack velocity nu at a given w/w0.

A fixed-grip lab sets the strain (hence w) and measures V, so the data are naturally
nu(w). No closed form exists for lam < inf; this module solves w_ratio(nu) = r for nu by a
safeguarded Newton iteration in t = ln(nu) on the logit of w,
H(t) = ln(w - 1) - ln(w_inf - w) - (ln(r - 1) - ln(w_inf - r)), with the analytic slope
:func:`gvfit.model.gradient.dlogw_dlognu`. The logit is nearly linear in t in both tails
(w - 1 ~ nu at small nu, w_inf - w ~ 1/nu at large nu), where Newton on ln w would creep
one unit of t per step. H is monotone increasing, so a bracket [t_lo, t_hi] with
w(t_lo) < r < w(t_hi) is kept and any Newton step that leaves it, or after which |H|
grew (Newton bouncing across a plateau), is replaced by bisection. That matters on the
jump plateau (w ~ w_c = lam w0), where H' is tiny, nu is ill-conditioned, and plain Newton
jumps far away. Converged when w is within 4 ulp of r
(or the bracket has closed).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gvfit.errors import ModelDomainError
from gvfit.model import _kernel
from gvfit.model._domain import Array, as_float, check_Lam, check_lam
from gvfit.model._kernel import Backend
from gvfit.model.gradient import dlogw_dlognu
from gvfit.model.relation import w_inf_ratio, w_ratio

# Bracket in ln(nu). 1e-300 gives w_ratio == 1 to the last bit; at nu = 1e60 the relation
# is within 1e-40 of w_inf/w0 for every lam, Lam in the model's domain, and all
# intermediate products stay far from overflow.
_T_LO = np.log(1e-300)
_T_HI = np.log(1e60)
_MAX_ITER = 200
_W_TOL = 4.0 * np.finfo(float).eps  # |w - r| <= 4 ulp of r: converged


def nu_of_w(w_ratio_value: ArrayLike, lam: ArrayLike, Lam: ArrayLike, backend: Backend = "auto") -> Array:
    r"""Crack velocity nu = V/V0 at which the exact relation gives w/w0 = ``w_ratio_value``.

    Parameters
    ----------
    w_ratio_value : array_like
        w/w0 = G/G0, dimensionless.
    lam, Lam : array_like
        As in :func:`gvfit.model.w_ratio`.
    backend : {"auto", "compiled", "numpy"}
        As in :func:`gvfit.model.w_ratio`; the compiled kernel runs the same iteration per
        point with w and its slope from one root solve.

    Returns
    -------
    ndarray
        nu >= 0, broadcast shape. Outside the range of steady propagation:

        * ``w/w0 <= 1`` -> ``0.0``: below the threshold w0 the crack does not propagate
          (V = 0, Supplement Eq. result_of_stationary_solution);
        * ``w/w0 >= w_inf/w0`` -> ``inf``: no constant-velocity solution exists; the
          velocity diverges (an artefact of the overdamped limit, main text);
        * NaN -> NaN. A negative or zero ``w/w0`` is not an energy: ``ModelDomainError``.

    Notes
    -----
    On the plateaus (w ~ w0, w ~ w_c = lam w0, w ~ w_inf) nu is ill-determined by w: a
    relative error eps in w/w0 (rounding, or the scatter of a measured G) moves nu by a
    relative error of about eps / (d ln w / d ln nu) (:func:`gvfit.model.dlogw_dlognu`),
    which is >> eps where the curve is flat; the result is then exact for *some* nu in a
    wide range, not a sharp velocity.

    Round trip ``w_ratio(nu_of_w(r)) == r`` to <= 1e-12 relative (tested, including on the
    plateaus where nu itself is only loosely determined by r). At lam = inf the result
    agrees with the Kelvin-Voigt closed form, Supplement Eq. nuepsilon_for_KV (tested).
    """
    _kernel.check_backend(backend)
    k = _kernel.kernels_for(backend)
    if k is not None:
        fast = _root_variable_kernel()
        got = _kernel.call(k.nu_of_w if fast is None else fast, w_ratio_value, lam, Lam)
        if got is not None:
            return got[0]
    r = as_float(w_ratio_value, "w_ratio_value")
    bad = r <= 0
    if bad.any():
        raise ModelDomainError(f"w/w0 must be > 0, got {r[bad].ravel()[0]!r}")
    r, lam_a, Lam_a = np.broadcast_arrays(r, check_lam(lam), check_Lam(Lam))
    out = np.full(r.shape, np.nan)
    top = w_inf_ratio(lam_a, Lam_a)
    out[r <= 1.0] = 0.0
    out[r >= top] = np.inf
    todo = (r > 1.0) & (r < top)
    if todo.any():
        out[todo] = _solve(r[todo], lam_a[todo], Lam_a[todo])
    return out[()] if out.ndim == 0 else out


_FAST: dict[str, Any] = {}


def _root_variable_kernel() -> Any:
    """The compiled inverse in the root variable (:mod:`gvfit.model._numba_inverse`), or None.

    Loaded on first use under the same rule as :mod:`gvfit.model._kernel`: a warning while
    loading (e.g. a cache that cannot be written) or any error means it is not used, and the
    compiled kernel's safeguarded Newton iteration in ln(nu) runs instead.
    """
    if "fn" not in _FAST:
        try:
            with warnings.catch_warnings(), _kernel.lean_cache_loads():
                warnings.simplefilter("error")
                from gvfit.model import _numba_inverse

                fn: Any = _numba_inverse.nu_of_w_2d
        except Exception as exc:  # noqa: BLE001 - any failure: the other compiled inverse is used
            _kernel.raise_interrupt(exc)
            fn = None
        _FAST["fn"] = fn
    return _FAST["fn"]


def _initial_t(r: Array, lam: Array, Lam: Array) -> Array:
    """Start from the low-velocity asymptote (Theorem 2): w/w0 ~ (1 + (sqrt(Lam)-1) nu/(2 sqrt(Lam)))^2."""
    rL = np.sqrt(Lam)
    nu0 = 2.0 * rL * (np.sqrt(r) - 1.0) / (rL - 1.0)
    return np.clip(np.log(nu0), _T_LO, _T_HI)


def _solve(r: Array, lam: Array, Lam: Array) -> Array:
    top = w_inf_ratio(lam, Lam)
    phi_r = np.log(r - 1.0) - np.log(top - r)
    lo = np.full(r.shape, _T_LO)
    hi = np.full(r.shape, _T_HI)
    t = _initial_t(r, lam, Lam)
    done = np.zeros(r.shape, dtype=bool)
    H_prev = np.full(r.shape, np.inf)
    for _ in range(_MAX_ITER):
        act = ~done
        if not act.any():
            break
        ta, la, La, ra, top_a = t[act], lam[act], Lam[act], r[act], top[act]
        nu = np.exp(ta)
        w = np.asarray(w_ratio(nu, la, La, backend="numpy"))
        slope = np.asarray(dlogw_dlognu(nu, la, La, backend="numpy"))
        lo_a = np.where(w < ra, ta, lo[act])
        hi_a = np.where(w > ra, ta, hi[act])
        # converged: w within 4 ulp of the target, or the bracket has closed in ln(nu)
        conv = (np.abs(w - ra) <= _W_TOL * ra) | (hi_a - lo_a <= 1e-15 * np.maximum(1.0, np.abs(ta)))
        inside = (w > 1.0) & (w < top_a)
        with np.errstate(divide="ignore", invalid="ignore"):
            H = np.where(inside, np.log(w - 1.0) - np.log(top_a - w) - phi_r[act], np.inf)
            dH = (1.0 / (w - 1.0) + 1.0 / (top_a - w)) * w * slope
            t_new = np.where(inside, ta - H / dH, np.inf)
            # bisect when Newton leaves the bracket or |H| grew (Newton bouncing across a plateau)
            bisect = ~np.isfinite(t_new) | (t_new <= lo_a) | (t_new >= hi_a) | ~(np.abs(H) < H_prev[act])
        t_new = np.where(bisect, 0.5 * (lo_a + hi_a), t_new)
        t_out = np.where(conv, ta, t_new)
        lo[act], hi[act], t[act], H_prev[act] = lo_a, hi_a, t_out, np.abs(H)
        done[act] = conv
    if not done.all():  # pragma: no cover - 200 steps include >= 60 bisections of a 800-wide bracket
        raise RuntimeError("nu_of_w did not converge; please report this input")
    return np.exp(t)
