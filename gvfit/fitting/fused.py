r"""The sampler's log-posterior in one pass: support, model, noise and prior fused.

:meth:`gvfit.fitting.likelihood.Objective.log_posterior` is the reference definition: it maps
theta to every physical parameter (a dict of arrays), checks the support through
:meth:`gvfit.fitting.coords.Coordinates.in_support`, evaluates the residual components and
squares them. Each of those steps is a few dozen numpy dispatches on arrays of 48 walkers,
so at the sampler's call size the cost is the dispatch, not the arithmetic.

:class:`FusedLogPosterior` computes the same number with everything that does not depend
on theta precomputed (bounds as plain floats, ln G of the data, the variance floor) and
the support reduced to bound comparisons on the sampled coordinates:

* data coordinates, scene "full": theta = (log10 G_c, log10 V1, log10 V2, t[, log10 sigma]),
  t = log10(lam - 1). With f = log10 lam = log10(1 + 10^t): log10 G0 = log10 G_c - f,
  log10 V0 = log10 V1 - f/2, log10 Lam = f + 2 (log10 V2 - log10 V1); the support is the
  box of theta and these three within their bounds. The model is ln G0 + ln w/w0 through
  :func:`gvfit.model.log_w_ratio_rows` (the compiled kernel when available: division,
  model and logarithm fused, every walker of every ensemble in one call).
* data coordinates, scene "limit": the closed form of :mod:`gvfit.model.scaling` inline, the
  support the box plus a non-empty t interval, and the prior factor (length of that interval)
  of :meth:`Coordinates.log_prior_extra`.
* noise "lognormal" and "student-t"; per-point uncertainties of ln G from the file are kept.
* noise "errors-in-variables" with sigma and sigma_V both free, sampled as the noise pair
  (log10 hypot(sigma, sigma_V), log10(sigma_V/sigma)) of :mod:`gvfit.fitting.coords`; the
  support adds the bounds of sigma and sigma_V, and each point's variance is
  u_G^2 + sigma^2 + k^2 (u_V^2 + sigma_V^2) with k = d ln G / d ln V as in
  :meth:`gvfit.fitting.likelihood.Objective._variance` (analytic in both scenes).

With the compiled model kernel available (:func:`gvfit.model._kernel.get`), the whole pass
is one compiled loop over walkers and points (:mod:`gvfit.fitting._fused_numba`, same
arithmetic, cached on disk like the model kernels); otherwise the numpy version below runs,
a few dozen array operations per call.

It applies when every free parameter has the default log-uniform prior (no prior
components) and, with errors in variables, sigma and sigma_V are both free; :func:`fused_for`
returns None otherwise and the reference is used. Equality with the reference (to rounding, -inf outside
the support) is tested in ``tests/fitting/test_likelihood_fused.py``.
"""

from __future__ import annotations

import math
import threading
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.fitting.coords import LN10, NOISE_PAIR, noise_of_pair, t_of_log10_lam
from gvfit.fitting.priors import Array, LogUniform
from gvfit.model import dlogw_dlognu, log_w_ratio_rows
from gvfit.model.scaling import limit_unchecked, slope_limit_unchecked

if TYPE_CHECKING:
    from gvfit.fitting.likelihood import Objective


_lock = threading.Lock()
_state: dict[str, Any] = {"tried": False, "fn": None, "reason": "not loaded yet"}


def compiled() -> Any:
    """The compiled fused pass, or None (numba unavailable, not cacheable, or GVFIT_BACKEND=numpy)."""
    if _state["tried"]:
        return _state["fn"]
    with _lock:
        if not _state["tried"]:
            _state.update(_load(), tried=True)
    return _state["fn"]


def _load() -> dict[str, Any]:
    from gvfit.model import _kernel

    if _kernel.get() is None:
        return {"fn": None, "reason": _kernel.status()}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a cache that cannot be written: use numpy
            from gvfit.fitting._fused_numba import fused_log_posterior as fn

            _kernel.lean_cache(fn)

            one = np.ones(1)
            fn(
                np.zeros((1, 4)),
                np.zeros(4),
                np.ones(4),
                True,
                3,
                math.nan,
                math.nan,
                -1,
                0.1,
                np.zeros(8),
                1.0,
                one,
                one,
                one,
                False,
                one,
                0.0,
                np.zeros(6),
                one,
                np.empty(1),
            )
    except Exception as exc:  # noqa: BLE001 - any failure means: use the numpy version
        from gvfit.model._kernel import raise_interrupt

        raise_interrupt(exc)
        return {"fn": None, "reason": f"numpy ({type(exc).__name__}: {exc})"}
    return {"fn": fn, "reason": "compiled"}


@dataclass(frozen=True)
class FusedLogPosterior:
    """Precomputed constants of one objective's log-posterior (see the module docstring).

    Attributes
    ----------
    scene : str
        The objective's scene: "full" or "limit".
    student_dof : float | None
        Degrees of freedom of the Student-t noise; None for lognormal.
    lower : Array
        Lower bound of each sampled coordinate.
    upper : Array
        Upper bound of each sampled coordinate.
    j_lam : int | None
        Column of t = log10(lam - 1); None when lam is fixed or absent (limit).
    lam_fixed : float
        lam when it is fixed (NaN otherwise).
    lg_lam_fixed : float
        log10 of the fixed lam; NaN when lam is free.
    j_sigma : int | None
        Column of the sigma coordinate in theta; None when sigma is fixed.
    sigma_fixed : float
        Fixed noise scale sigma (sd of ln G); NaN when it is sampled.
    bounds : tuple[tuple[float, float], ...]
        log10 bounds of (G0, V0, lam, Lam).
    max_lam_width : float
        Length of the lam coordinate's prior range (the widest possible t interval).
    V : Array
        Crack velocity of each point, m/s.
    lnG : Array
        ln G of each point (G in J/m^2).
    u2 : Array | None
        u_lnG^2 per point, None when the file gives no uncertainties (all zero).
    var_min : Array
        Variance floor of each point's ln G residual: u2 plus the smallest sigma squared.
    n : int
        Number of points.
    j_pair : int | None
        Errors in variables: column of log10 sigma_total (log10 V_share is the next); None
        for the other noise models.
    noise_bounds : tuple[float, float, float, float]
        Errors in variables: log10 bounds of sigma and of sigma_V (NaN otherwise).
    uV2 : Array
        Errors in variables: u_lnV^2 per point (the file's relative uncertainty of V; zeros
        when it gives none, and for the other noise models).
    """

    scene: str
    student_dof: float | None
    lower: Array
    upper: Array
    j_lam: int | None
    lam_fixed: float
    lg_lam_fixed: float
    j_sigma: int | None
    sigma_fixed: float
    bounds: tuple[tuple[float, float], ...]
    max_lam_width: float
    V: Array
    lnG: Array
    u2: Array | None
    var_min: Array
    n: int
    j_pair: int | None = None
    noise_bounds: tuple[float, float, float, float] = (math.nan, math.nan, math.nan, math.nan)
    uV2: Array | None = None

    def kernel_args(self, lower: Array | None = None, upper: Array | None = None) -> tuple[Any, ...]:
        """The compiled pass's constant arguments, in order (``lower``/``upper``: another box).

        Parameters
        ----------
        lower, upper : numpy.ndarray, optional
            A box inside the support's (a basin's slice); None: :attr:`lower` and :attr:`upper`.

        Returns
        -------
        tuple
            From the box to ``uV2``: the arguments of :func:`gvfit.fitting._fused_numba.fused_log_posterior`
            between ``theta`` and ``out`` (and of ``de_block`` after its random numbers).
        """
        return (
            np.ascontiguousarray(self.lower if lower is None else lower, dtype=float),
            np.ascontiguousarray(self.upper if upper is None else upper, dtype=float),
            self.scene == "full",
            -1 if self.j_lam is None else self.j_lam,
            self.lam_fixed,
            self.lg_lam_fixed,
            -1 if self.j_sigma is None else self.j_sigma,
            self.sigma_fixed,
            self._bounds8,
            self.max_lam_width,
            self.V,
            self.lnG,
            self.var_min if self.u2 is None else self.u2,
            self.u2 is not None,
            self.var_min,
            -1.0 if self.student_dof is None else self.student_dof,
            np.array(
                [0.0 if self.j_pair is None else 1.0, -1.0 if self.j_pair is None else self.j_pair, *self.noise_bounds]
            ),
            self.var_min if self.uV2 is None else self.uV2,
        )

    def __call__(self, theta: Array) -> Array:
        """Return the ln posterior (up to the reference's constant) of each row; -inf outside the support."""
        theta = np.asarray(theta, dtype=float)
        if theta.ndim == 1:
            theta = theta[None, :]
        fn = compiled()
        if fn is not None:
            out = np.empty(theta.shape[0])
            code = fn(np.ascontiguousarray(theta), *self.kernel_args(), out)
            if code == 0:
                return out
        return self.numpy(theta)

    @property
    def _bounds8(self) -> Array:
        return np.array([b for pair in self.bounds for b in pair], dtype=float)

    def inside(self, theta: Array) -> Array:
        """Rows inside the prior's support (as :meth:`Coordinates.in_support`), shape (batch,).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray of bool
            Shape (batch,).
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            return self._support(theta)[0]

    def _support(self, theta: Array) -> tuple[Array, Array | None, Array | None, Array | None, Array | None]:
        """(inside, log10 G0, log10 V0, log10 Lam, log prior factor) of each row (scene-dependent)."""
        ok = np.all((theta >= self.lower) & (theta <= self.upper), axis=1)  # False for NaN
        if self.j_pair is not None:
            lg_s, lg_sv = noise_of_pair(theta[:, self.j_pair], theta[:, self.j_pair + 1])
            slo, shi, svlo, svhi = self.noise_bounds
            ok &= (lg_s >= slo) & (lg_s <= shi) & (lg_sv >= svlo) & (lg_sv <= svhi)
        gc, v1, v2 = theta[:, 0], theta[:, 1], theta[:, 2]
        (g0lo, g0hi), (v0lo, v0hi), (lmlo, lmhi), (Llo, Lhi) = self.bounds
        if self.scene == "full":
            lg_lam = (
                np.logaddexp(0.0, theta[:, self.j_lam] * LN10) / LN10
                if self.j_lam is not None
                else np.full(theta.shape[0], self.lg_lam_fixed)
            )
            lg_g0 = gc - lg_lam
            lg_v0 = v1 - lg_lam / 2
            lg_L = lg_lam + 2.0 * (v2 - v1)
            ok &= (lg_g0 >= g0lo) & (lg_g0 <= g0hi) & (lg_v0 >= v0lo) & (lg_v0 <= v0hi) & (lg_L >= Llo) & (lg_L <= Lhi)
            return ok, lg_g0, lg_v0, lg_L, None
        d = 2.0 * (v2 - v1)
        lg_hi = np.minimum(np.minimum(np.minimum(lmhi, gc - g0lo), 2 * (v1 - v0lo)), Lhi - d)
        lg_lo = np.maximum(np.maximum(np.maximum(lmlo, gc - g0hi), 2 * (v1 - v0hi)), Llo - d)
        t_lo = t_of_log10_lam(np.maximum(lg_lo, 1e-300))
        t_hi = t_of_log10_lam(np.maximum(lg_hi, 1e-300))
        ok &= t_hi > t_lo
        return ok, None, None, None, np.log(np.clip((t_hi - t_lo) / self.max_lam_width, 0.0, 1.0))

    def numpy(self, theta: Array) -> Array:
        """The same pass in numpy (without the compiled kernel).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            ln posterior up to a constant, shape (batch,); -inf outside the support.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            ok, lg_g0, lg_v0, lg_L, extra = self._support(theta)
            gc, v1, v2 = theta[:, 0], theta[:, 1], theta[:, 2]
            out = np.full(theta.shape[0], -np.inf)
            if not ok.any():
                return out
            rows = np.nonzero(ok)[0] if not ok.all() else slice(None)
            sv2 = None
            if self.j_pair is not None:
                lg_s, lg_sv = noise_of_pair(theta[rows, self.j_pair], theta[rows, self.j_pair + 1])
                sig2, sv2 = (10.0**lg_s) ** 2, (10.0**lg_sv) ** 2
            elif self.j_sigma is not None:
                sig2 = (10.0 ** theta[rows, self.j_sigma]) ** 2
            else:
                sig2 = np.full(theta[rows].shape[0], self.sigma_fixed**2)
            if self.scene == "full":
                assert lg_g0 is not None and lg_v0 is not None and lg_L is not None  # full-scene support
                if self.j_lam is not None:
                    lam = 1.0 + 10.0 ** theta[rows, self.j_lam]
                else:
                    lam = np.full(sig2.shape[0], self.lam_fixed)
                V0, Lam = 10.0 ** lg_v0[rows], 10.0 ** lg_L[rows]
                lnw = log_w_ratio_rows(self.V, V0, lam, Lam)
                resid = self.lnG[None, :] - (np.log(10.0 ** lg_g0[rows])[:, None] + lnw)
                if sv2 is not None:
                    k = dlogw_dlognu(self.V[None, :] / V0[:, None], lam[:, None], Lam[:, None])
            else:
                V1, V2 = 10.0 ** v1[rows], 10.0 ** v2[rows]
                lg = np.log(limit_unchecked(self.V[None, :], V1[:, None], V2[:, None]))
                lnGc = np.log(10.0 ** gc[rows])[:, None]
                resid = self.lnG[None, :] - (lnGc + lg)
                if sv2 is not None:  # as Objective._variance: the analytic slope of the closed form
                    k = slope_limit_unchecked(self.V[None, :], V1[:, None], V2[:, None])
            if sv2 is not None:
                assert self.uV2 is not None  # set with j_pair
                var = (
                    (0.0 if self.u2 is None else self.u2[None, :])
                    + sig2[:, None]
                    + k * k * (self.uV2[None, :] + sv2[:, None])
                )
                z2 = resid * resid / var
                norm2 = np.maximum(np.sum(np.log(var / self.var_min), axis=1), 0.0)
            elif self.u2 is None:
                z2 = resid * resid / sig2[:, None]
                norm2 = np.maximum(self.n * np.log(sig2 / self.var_min[0]), 0.0)
            else:
                var = self.u2[None, :] + sig2[:, None]
                z2 = resid * resid / var
                norm2 = np.maximum(np.sum(np.log(var / self.var_min), axis=1), 0.0)
            if self.student_dof is not None:
                z2 = (self.student_dof + 1.0) * np.log1p(z2 / self.student_dof)
            lp = -0.5 * (np.sum(z2, axis=1) + norm2)
            if extra is not None:
                lp = lp + extra[rows]
            out[rows] = np.where(np.isfinite(lp), lp, -np.inf)
        return out


def fused_for(obj: Objective) -> FusedLogPosterior | None:
    """The fused log-posterior of ``obj``, or None where only the reference applies.

    Parameters
    ----------
    obj : Objective
        An objective.

    Returns
    -------
    FusedLogPosterior or None
        The fused pass for the Zener model in the data coordinates with log-uniform priors and
        lognormal, Student-t or errors-in-variables noise (the latter with sigma and sigma_V
        free); None otherwise.
    """
    c = obj.coords
    if obj.system != "data" or obj.model != "zener":
        return None
    if not all(isinstance(p.prior, LogUniform) for p in obj.free):
        return None
    names = c.names
    eiv = obj.noise == "errors-in-variables"
    if eiv and not c.noise_pair:  # sigma or sigma_V fixed: the reference
        return None
    noise = NOISE_PAIR if eiv else ("sigma",)
    if names[:3] != ("G_c", "V1", "V2") or any(n not in ("lam", *noise) for n in names[3:]):
        return None
    sigma = obj.param("sigma")
    u2 = obj.data.u_lnG**2
    lam = obj.param("lam")
    lam_fixed = math.nan if lam.fixed is None else float(lam.fixed)
    return FusedLogPosterior(
        scene=obj.scene,
        student_dof=float(obj.dof) if obj.noise == "student-t" else None,
        lower=np.array(c.lower, dtype=float),
        upper=np.array(c.upper, dtype=float),
        j_lam=names.index("lam") if "lam" in names else None,
        lam_fixed=lam_fixed,
        lg_lam_fixed=float(np.log10(lam_fixed)) if lam.fixed is not None else math.nan,
        j_sigma=names.index("sigma") if "sigma" in names else None,
        sigma_fixed=float(sigma.fixed) if sigma.fixed is not None else math.nan,
        bounds=tuple(c._lg_bounds(n) for n in ("G0", "V0", "lam", "Lam")),
        max_lam_width=c.max_lam_width,
        V=np.ascontiguousarray(obj.data.V, dtype=float),
        lnG=np.ascontiguousarray(obj.data.lnG, dtype=float),
        u2=None if not np.any(u2) else np.asarray(u2, dtype=float),
        var_min=np.asarray(u2 + sigma.lower**2, dtype=float) * np.ones(obj.data.n),
        n=obj.data.n,
        j_pair=names.index(NOISE_PAIR[0]) if eiv else None,
        noise_bounds=(*sigma.coord_bounds, *obj.param("sigma_V").coord_bounds) if eiv else (math.nan,) * 4,
        uV2=np.ascontiguousarray(obj.data.u_lnV**2 * np.ones(obj.data.n), dtype=float) if eiv else None,
    )
