r"""The flattest point of the w-V curve: where a lab reads the jump, and whether it is one.

Theorem 3 says w/w0 ~ lam on the plateau (lam-1)/sqrt(lam) << nu << sqrt(Lam), but on a
plateau of a few decades the curve never flattens out: its log-slope
S(nu) = d ln w / d ln nu keeps a minimum S* > 0, and the level there lies below lam w0.
This module finds that point exactly, as the root of

.. math::  \frac{d^2 \ln w}{d (\ln \nu)^2} = 0

between the two maxima of S (the rise of the slow branch and the rise to w_inf), and judges a
velocity jump by S* (:data:`JUMP_MAX_SLOPE`) instead of by the plateau width.

Numerics. S and dS/d ln nu come from second-order forward-mode (jet) arithmetic in
t = ln nu through Theorem 1: the roots xi_1, xi_Lam are the float roots of
:func:`gvfit.model.roots.xi`, their first and second t-derivatives follow from three chord
steps on the cubic in jet arithmetic (each step gains one order; the chord slope is the
Vieta form 2 xi^2 + A xi + B/xi of g', a sum of positive terms). The root of dS/dt is
bracketed on a log grid (8 points per decade; the grid only brackets) and refined by
Illinois regula falsi to ~1e-15 in t, vectorised over (lam, Lam).

Verified in ``tests/model/test_plateau.py``: S against :func:`gvfit.model.dlogw_dlognu`,
dS/dt against central differences of S, the flattest level against the 60-digit mpmath
values in ``tests/cases/plateau_mpmath.json`` (``scripts/make_plateau_cases.py``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gvfit.model import _kernel
from gvfit.model._domain import Array, check_Lam, check_lam, check_nu, s_of_lam
from gvfit.model.relation import w_ratio
from gvfit.model.roots import xi

JUMP_MAX_SLOPE = 0.2
"""A velocity jump needs the flattest log-slope d ln w/d ln nu of the plateau <= 0.2: there
a 1 % rise of G multiplies V by at least 1.01^(1/0.2) = 1.05, i.e. G rises by at most a
factor 10^0.2 = 1.6 per decade of velocity. It is reached near a plateau of 2 decades
((lam-1)/sqrt(lam Lam) ~ 1e-2), where the flattest level is within 2 % of lam w0; a
1-decade plateau (flattest slope 0.57, level 0.84 lam w0) is a smooth bend, not a jump."""

POINTS_PER_DECADE = 8

Jet = tuple[Array, Array, Array]
"""(f, df/dt, d2f/dt2) with t = ln nu."""


def _mul(a: Jet, b: Jet) -> Jet:
    return a[0] * b[0], a[0] * b[1] + a[1] * b[0], a[0] * b[2] + 2.0 * a[1] * b[1] + a[2] * b[0]


def _div(a: Jet, b: Jet) -> Jet:
    q = a[0] / b[0]
    q1 = (a[1] - q * b[1]) / b[0]
    q2 = (a[2] - 2.0 * q1 * b[1] - q * b[2]) / b[0]
    return q, q1, q2


def _add(*xs: Jet) -> Jet:
    return sum(x[0] for x in xs), sum(x[1] for x in xs), sum(x[2] for x in xs)  # type: ignore[return-value]


def _scale(c: Array, a: Jet) -> Jet:
    return c * a[0], c * a[1], c * a[2]


def _const(c: Array) -> Jet:
    z = np.zeros_like(c)
    return c, z, z


def _root_jet(x0: Array, nu: Jet, s: Array, Lam: Array) -> Jet:
    """Positive root of xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam as a jet in t = ln nu."""
    A = _scale(1.0 + s, nu)
    B = _scale(s * Lam, nu)
    with np.errstate(divide="ignore", invalid="ignore"):
        chord = 2.0 * x0 * x0 + A[0] * x0 + np.where(B[0] == 0.0, 0.0, B[0] / x0)
    x: Jet = _const(x0)
    for _ in range(3):
        x2 = _mul(x, x)
        g = _add(_mul(x2, x), _mul(A, x2), _scale(-Lam, x), _scale(np.asarray(-1.0), B))
        # the value stays the float root; only the derivative parts are corrected
        x = (x[0], x[1] - g[1] / chord, x[2] - g[2] / chord)
    return x


def log_slope_curvature(nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike) -> tuple[Array, Array]:
    """S = d ln w/d ln nu and dS/d ln nu of the exact relation (dimensionless).

    Parameters
    ----------
    nu : array_like
        V/V0 > 0 (finite).
    lam : array_like
        E_inf/E0 > 1 (inf: Kelvin-Voigt).
    Lam : array_like
        L/l >= 1.

    Returns
    -------
    (ndarray, ndarray)
        The log-slope and its derivative in ln nu, broadcast shape of the inputs.
    """
    nu_a, lam_a, Lam_a = np.broadcast_arrays(check_nu(nu), check_lam(lam), check_Lam(Lam))
    s = s_of_lam(lam_a)
    with np.errstate(all="ignore"):
        x1 = np.asarray(xi(nu_a, lam_a, 1.0), dtype=float)
        xL = np.asarray(xi(nu_a, lam_a, Lam_a), dtype=float)
    fn = _compiled_jets()
    if fn is not None:
        flat = [
            np.ascontiguousarray(np.broadcast_to(a, nu_a.shape), dtype=float).ravel() for a in (nu_a, s, Lam_a, x1, xL)
        ]
        for a in flat:
            a.flags.writeable = False
        slope, curv = np.empty(nu_a.size), np.empty(nu_a.size)
        fn(*flat, slope, curv)
        return _out(slope.reshape(nu_a.shape)), _out(curv.reshape(nu_a.shape))
    return _jets_numpy(nu_a, s, Lam_a, x1, xL)


def _jets_numpy(nu_a: Array, s: Array, Lam_a: Array, x1: Array, xL: Array) -> tuple[Array, Array]:
    """(slope, curvature) from the float roots: the numpy reference of the compiled loop."""
    one = np.ones(nu_a.shape)
    with np.errstate(all="ignore"):
        nuJ: Jet = (nu_a, nu_a, nu_a)
        j1 = _root_jet(x1, nuJ, s, one)
        jL = _root_jet(xL, nuJ, s, Lam_a)
        q = _div(_scale(s * Lam_a, nuJ), _mul(j1, jL))
        N = _add(_scale(1.0 + s, nuJ), q, j1, jL)
        D = _add(_scale(1.0 + s * Lam_a, nuJ), q, _scale(Lam_a, j1), jL)
        n1, d1 = N[1] / N[0], D[1] / D[0]
        slope = 2.0 * (n1 - d1)
        curv = 2.0 * ((N[2] / N[0] - n1 * n1) - (D[2] / D[0] - d1 * d1))
    return _out(slope), _out(curv)


_COMPILED: dict[str, Any] = {}


def _compiled_jets() -> Any:
    """The compiled loop of the jet arithmetic (:mod:`gvfit.model._numba_plateau`), or None.

    None when the model's compiled kernels are not in use (:func:`gvfit.model._kernel.get`:
    numba missing, no writable cache, ``GVFIT_BACKEND=numpy``) or this one fails to load; the
    numpy version (:func:`_jets_numpy`, the same operations in the same order) is used then.
    """
    if "fn" not in _COMPILED:
        fn = None
        if _kernel.get() is not None:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("error")  # a cache that cannot be written: use numpy
                    from gvfit.model import _numba_plateau as src

                    fn = _kernel.lean_cache(src.slope_curvature)
                    fn.compile(src.SIGNATURE)
                    fn.disable_compile()
            except Exception as exc:  # noqa: BLE001 - any failure: the numpy version
                _kernel.raise_interrupt(exc)
                fn = None
        _COMPILED["fn"] = fn
    return _COMPILED["fn"]


def _out(x: Array) -> Array:
    return x[()] if np.ndim(x) == 0 else x


@dataclass(frozen=True)
class FlattestPoint:
    """The flattest point of the plateau of w(nu) (arrays of the (lam, Lam) shape).

    NaN in ``nu``, ``w_ratio`` and ``slope`` where the log-slope has no interior minimum
    (one maximum only: no plateau at all, e.g. Kelvin-Voigt or Lam <~ lam).

    Attributes
    ----------
    nu : Array
        V/V0 at the flattest point.
    w_ratio : Array
        w/w0 there: the level a lab reads as the plateau (compare lam = w_c/w0).
    slope : Array
        d ln w/d ln nu there (the flattest log-slope).
    has_jump : Array
        slope <= :data:`JUMP_MAX_SLOPE` (False where there is no plateau).
    """

    nu: Array
    w_ratio: Array
    slope: Array
    has_jump: Array


def flattest_point(lam: ArrayLike, Lam: ArrayLike, max_slope: float = JUMP_MAX_SLOPE) -> FlattestPoint:
    """Solve d^2 ln w/d(ln nu)^2 = 0 at the plateau's minimum of the log-slope.

    Parameters
    ----------
    lam : array_like
        E_inf/E0 > 1 (inf: Kelvin-Voigt, no plateau).
    Lam : array_like
        L/l >= 1.
    max_slope : float
        Jump criterion on the flattest slope (default :data:`JUMP_MAX_SLOPE`).

    Returns
    -------
    FlattestPoint
    """
    lam_a, Lam_a = np.broadcast_arrays(check_lam(lam), check_Lam(Lam))
    shape = lam_a.shape
    lam_f, Lam_f = lam_a.ravel().astype(float), Lam_a.ravel().astype(float)
    n = lam_f.size
    nu_out, w_out, s_out = (np.full(n, np.nan) for _ in range(3))
    finite = np.isfinite(lam_f)
    if finite.any():
        la, La = lam_f[finite], Lam_f[finite]
        # the plateau lies between the slow branch (nu ~ 1 .. sqrt(lam)) and the fast rise
        # (nu ~ sqrt(lam Lam)); the grid spans both with two decades to spare
        lo = np.full(la.shape, np.log(1e-2))
        hi = np.log(1e2 * np.sqrt(la * La))
        m = int(np.ceil(np.max(hi - lo) / np.log(10.0) * POINTS_PER_DECADE)) + 2
        u = np.linspace(0.0, 1.0, m)
        t = lo[:, None] + (hi - lo)[:, None] * u[None, :]
        S, dS = log_slope_curvature(np.exp(t), la[:, None], La[:, None])
        S, dS = np.asarray(S), np.asarray(dS)
        t_root, ok = _bracket_minimum(t, S, dS)
        idx = np.nonzero(ok)[0]
        if idx.size:
            tm = _illinois(t_root[idx, 0], t_root[idx, 1], la[idx], La[idx])
            lk, Lk = la[idx], La[idx]
            nu_star = np.exp(tm)
            slope_star = np.asarray(log_slope_curvature(nu_star, lk, Lk)[0])
            sub_nu, sub_w, sub_s = (np.full(la.shape, np.nan) for _ in range(3))
            sub_nu[idx], sub_s[idx] = nu_star, slope_star
            sub_w[idx] = np.asarray(w_ratio(nu_star, lk, Lk))
            nu_out[finite], w_out[finite], s_out[finite] = sub_nu, sub_w, sub_s
    has = np.where(np.isfinite(s_out), s_out <= max_slope, False)
    return FlattestPoint(
        nu=_out(nu_out.reshape(shape)),
        w_ratio=_out(w_out.reshape(shape)),
        slope=_out(s_out.reshape(shape)),
        has_jump=_out(has.reshape(shape)),
    )


def _illinois(a: Array, b: Array, lam: Array, Lam: Array, iters: int = 40) -> Array:
    """Root of dS/dt in [a, b] (dS(a) < 0 < dS(b)) by the Illinois regula falsi, vectorised."""
    fa = np.asarray(log_slope_curvature(np.exp(a), lam, Lam)[1])
    fb = np.asarray(log_slope_curvature(np.exp(b), lam, Lam)[1])
    side = np.zeros(a.shape)
    for _ in range(iters):
        c = np.where(fb != fa, (a * fb - b * fa) / (fb - fa), 0.5 * (a + b))
        c = np.clip(c, np.minimum(a, b), np.maximum(a, b))
        fc = np.asarray(log_slope_curvature(np.exp(c), lam, Lam)[1])
        left = np.sign(fc) == np.sign(fa)  # root in [c, b]
        # Illinois: halve the stale end's value when the same end is kept twice
        fb = np.where(left & (side == 1), 0.5 * fb, fb)
        fa = np.where(~left & (side == -1), 0.5 * fa, fa)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        b, fb = np.where(left, b, c), np.where(left, fb, fc)
        side = np.where(left, 1, -1)
        if np.all((np.abs(b - a) <= 1e-15 * np.maximum(1.0, np.abs(c))) | (fc == 0)):
            break
    return np.where(np.abs(fa) < np.abs(fb), a, b)


def _bracket_minimum(t: Array, S: Array, dS: Array) -> tuple[Array, Array]:
    """Bracket the plateau's minimum of S, row by row.

    Per row: [t_a, t_b] with dS(t_a) < 0 < dS(t_b) around the lowest local minimum of S
    that has a local maximum of S on each side (the plateau); ok=False where there is none.
    """
    n, m = S.shape
    good = np.isfinite(S) & np.isfinite(dS)
    pair = good[:, :-1] & good[:, 1:]
    up = pair & (dS[:, :-1] < 0) & (dS[:, 1:] > 0)  # a minimum of S in [t_i, t_i+1]
    down = pair & (dS[:, :-1] > 0) & (dS[:, 1:] < 0)  # a maximum
    idx = np.arange(m - 1)[None, :]
    first_max = np.where(down.any(axis=1), np.argmax(down, axis=1), m)
    last_max = np.where(down.any(axis=1), m - 2 - np.argmax(down[:, ::-1], axis=1), -1)
    inside = up & (idx > first_max[:, None]) & (idx < last_max[:, None])
    level = np.where(inside, np.minimum(S[:, :-1], S[:, 1:]), np.inf)
    best = np.argmin(level, axis=1)
    ok = np.isfinite(level[np.arange(n), best])
    out = np.stack([t[np.arange(n), best], t[np.arange(n), best + 1]], axis=1)
    return out, ok
