r"""Least squares' residuals and Jacobian in few array operations (data coordinates).

:meth:`gvfit.fitting.likelihood.Objective.residuals` is the reference definition of the
residual vector (support check, the map to every physical parameter as a dict of arrays,
the residual components, the support penalty), and
:meth:`~gvfit.fitting.likelihood.Objective.production_jacobian` its Jacobian. At the size of
one least-squares call (one point, ~30 data) each is a few hundred numpy dispatches, so the
model ladder spent its time in the dispatch, not the arithmetic.

:class:`LeanResiduals` computes the same numbers, operation for operation, with the
constants precomputed (data, bounds as floats, the variance floor), for the two objectives
the ladder spends its time on: the Zener model in the data coordinates theta = (log10 G_c,
log10 V1, log10 V2, t, log10 sigma), t = log10(lam - 1), its scaling limit (no t) and the
Kelvin-Voigt rung (log10 G0, log10 V0, log10 Lam, log10 sigma), all with lognormal noise and
log-uniform priors:

* scene "full" and Kelvin-Voigt: the residuals and :meth:`Objective.analytic_jacobian`'s formulas (from
  :func:`gvfit.model.log_gradient`) on one point, without the dict of arrays;
* scene "limit": the closed form of :func:`gvfit.model.scaling.g_ratio_limit` inline and
  :meth:`Objective.jacobian`'s central differences, the 2k displaced points in one batched
  pass as the reference does.

Outside the support (the optimiser probes the box beyond it) both defer to the reference,
which adds the support penalty. The same operations in the same order give the same bits:
the optimiser's path, and so the fit record, are unchanged (an analytic Jacobian of the
limit, which agrees with the central differences to ~1e-10, moves the optimum by ~1e-11,
and the sampler started there then draws a different chain). Tested equal to the reference
in ``tests/fitting/test_leastsq_lean.py``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.fitting.coords import LN10
from gvfit.fitting.priors import Array, LogUniform
from gvfit.model import log_gradient, w_ratio
from gvfit.model.scaling import limit_unchecked

if TYPE_CHECKING:
    from gvfit.fitting.likelihood import Objective

FULL_NAMES = ("G_c", "V1", "V2", "lam", "sigma")
LIMIT_NAMES = ("G_c", "V1", "V2", "sigma")
KV_NAMES = ("G0", "V0", "Lam", "sigma")


@dataclass(frozen=True)
class LeanResiduals:
    """Precomputed constants of one objective's least-squares residuals (see the module docstring).

    Attributes
    ----------
    obj : Any
        The objective (:class:`gvfit.fitting.likelihood.Objective`): the reference outside the support.
    full : bool
        Scene "full" (theta has t = log10(lam - 1), or is Kelvin-Voigt's); False: the scaling limit.
    kelvin_voigt : bool
        The Kelvin-Voigt rung in its native coordinates (log10 G0, log10 V0, log10 Lam, log10 sigma).
    lower : tuple[float, ...]
        Lower corner of the coordinate box.
    upper : tuple[float, ...]
        Upper corner of the coordinate box.
    bounds : tuple[tuple[float, float], ...]
        log10 bounds of (G0, V0, lam, Lam) (empty for Kelvin-Voigt).
    max_lam_width : float
        Length of the lam coordinate's prior range (the widest allowed t interval; 0 for Kelvin-Voigt).
    V : Array
        Crack velocity of each point, m/s.
    lnG : Array
        ln G of each point (G in J/m^2).
    u2 : Array
        u_lnG^2 per point (zeros when the file gives no uncertainties).
    var_min : Array
        Variance floor of each point's ln G residual: u2 plus the smallest sigma squared.
    """

    obj: Any
    full: bool
    kelvin_voigt: bool
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    bounds: tuple[tuple[float, float], ...]
    max_lam_width: float
    V: Array
    lnG: Array
    u2: Array
    var_min: Array

    def _inside(self, x: Array) -> bool:
        """Whether x lies in the support (scene "full" or Kelvin-Voigt; the comparisons of the reference)."""
        if not all(lo <= u <= hi for u, lo, hi in zip(x.tolist(), self.lower, self.upper, strict=True)):
            return False  # also False for NaN
        if self.kelvin_voigt:  # the native box is the support
            return True
        gc, v1, v2 = float(x[0]), float(x[1]), float(x[2])
        (g0lo, g0hi), (v0lo, v0hi), _, (Llo, Lhi) = self.bounds
        f = float(np.logaddexp(0.0, x[3] * LN10)) / LN10
        lg_g0, lg_v0, lg_L = gc - f, v1 - f / 2, f + 2.0 * (v2 - v1)
        return g0lo <= lg_g0 <= g0hi and v0lo <= lg_v0 <= v0hi and Llo <= lg_L <= Lhi

    def _model(self, x: Array) -> tuple[Array, float, tuple[Array, float, float]]:
        """(ln G_model at the data, sigma, (nu, lam, Lam)) at an inside point of scene "full"."""
        if self.kelvin_voigt:
            G0, V0, Lam = 10.0 ** float(x[0]), 10.0 ** float(x[1]), 10.0 ** float(x[2])
            nu = self.V / V0
            m = np.log(G0) + np.log(np.asarray(w_ratio(nu, np.inf, Lam)))
            return m, 10.0 ** float(x[3]), (nu, np.inf, Lam)
        gc, v1, v2, t = (float(u) for u in x[:4])
        f = float(np.logaddexp(0.0, t * LN10)) / LN10
        lam, G0, V0, Lam = 1.0 + 10.0**t, 10.0 ** (gc - f), 10.0 ** (v1 - f / 2), 10.0 ** (f + 2.0 * (v2 - v1))
        nu = self.V / V0
        m = np.log(G0) + np.log(np.asarray(w_ratio(nu, lam, Lam)))
        return m, 10.0 ** float(x[4]), (nu, lam, Lam)

    def _limit_inside(self, X: Array) -> tuple[Any, Array, Array]:
        """Rows of X (b, k) in the support of scene "limit", and each row's allowed t interval."""
        ok = np.all((X >= self.obj.lower) & (X <= self.obj.upper), axis=1)  # False for NaN
        t_lo, t_hi = self.obj.coords.lam_interval(X)
        return ok & (t_hi > t_lo), t_lo, t_hi

    def _limit_rows(self, X: Array, t_lo: Array, t_hi: Array) -> Array:
        """Residual rows (without the penalty) of scene "limit" at inside points X (b, k)."""
        V1, V2 = 10.0 ** X[:, 1:2], 10.0 ** X[:, 2:3]
        m = np.log(10.0 ** X[:, 0])[:, None] + np.log(limit_unchecked(self.V[None, :], V1, V2))
        var = self.u2 + (10.0 ** X[:, 3])[:, None] ** 2
        z = (self.lnG[None, :] - m) / np.sqrt(var)
        norm2 = np.maximum(np.sum(np.log(var / self.var_min), axis=1), 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.log(np.clip((t_hi - t_lo) / self.max_lam_width, 0.0, 1.0))
            return np.concatenate([z, np.sqrt(norm2)[:, None], np.sqrt(-2.0 * e)[:, None]], axis=1)

    def residuals(self, x: Array) -> Array:
        """:meth:`Objective.residuals` at one point.

        Parameters
        ----------
        x : numpy.ndarray
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            Shape (n + 2 + n_prior,): the standardised residuals, the noise-normalisation and
            prior components, and the support penalty (0 inside).
        """
        x = np.asarray(x, dtype=float)
        if not self.full:
            ok, t_lo, t_hi = self._limit_inside(x[None, :])
            if not ok[0]:
                return np.asarray(self.obj.residuals(x), dtype=float)
            return np.append(self._limit_rows(x[None, :], t_lo, t_hi)[0], 0.0)
        if not self._inside(x):
            return np.asarray(self.obj.residuals(x), dtype=float)
        m, sigma, _ = self._model(x)
        var = self.u2 + sigma**2
        z = (self.lnG - m) / np.sqrt(var)
        norm = np.sqrt(max(float(np.sum(np.log(var / self.var_min))), 0.0))
        return np.concatenate([z, [norm, 0.0]])

    def jacobian(self, x: Array) -> Array:
        """Return d residuals / d theta at one point, as :meth:`Objective.production_jacobian`.

        Scene "full": analytic inside the support (the reference's outside); "limit": central
        differences of the lean residuals at the reference's displaced points.

        Parameters
        ----------
        x : numpy.ndarray
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            Shape (m, k), m the length of :meth:`residuals`.
        """
        x = np.asarray(x, dtype=float)
        if not self.full:
            return self._central_differences(x)
        if not self._inside(x):
            return np.asarray(self.obj.production_jacobian(x), dtype=float)
        m, sigma, aux = self._model(x)
        var = self.u2 + sigma**2
        s_i = np.sqrt(var)
        z = (self.lnG - m) / s_i
        n, k = self.V.size, x.size
        J = np.zeros((n + 2, k))
        nu, lam, Lam = aux  # d m / d(ln coordinate), as Objective.analytic_jacobian
        g = log_gradient(nu, lam, Lam)
        dl = (lam - 1.0) / lam
        dms = (
            (np.ones_like(nu), -g.d_ln_nu, g.d_ln_Lam)
            if self.kelvin_voigt
            else (
                np.ones_like(nu),
                -g.d_ln_nu - 2.0 * g.d_ln_Lam,
                2.0 * g.d_ln_Lam,
                -dl + 0.5 * dl * g.d_ln_nu + g.d_ln_lam_minus_1 + dl * g.d_ln_Lam,
            )
        )
        for j, dm in enumerate(dms):
            J[:n, j] = -LN10 * dm / s_i
        # sigma: the last coordinate
        c = np.sqrt(max(float(np.sum(np.log(var / self.var_min))), 0.0))
        J[:n, k - 1] = LN10 * (-z * sigma**2 / var)
        J[n, k - 1] = LN10 * (float(np.sum(2.0 * sigma**2 / var)) / (2.0 * c) if c > 0 else 0.0)
        return J

    def _central_differences(self, x: Array, step: float = 1e-5) -> Array:
        """:meth:`Objective.jacobian` (the same displaced points and quotient) of the lean residuals."""
        k = x.size
        lo, hi = self.obj.lower, self.obj.upper
        h = np.minimum(np.full(k, step), np.maximum(np.minimum(x - lo, hi - x), 1e-9))
        pts = np.clip(np.concatenate([x + np.diag(h), x - np.diag(h)]), lo, hi)
        ok, t_lo, t_hi = self._limit_inside(pts)
        R = np.zeros((2 * k, self.V.size + 3))
        if ok.any():  # the inside rows in one batched pass, as the reference's _residual_rows
            R[ok, :-1] = self._limit_rows(pts[ok], t_lo[ok], t_hi[ok])
        for i in np.nonzero(~ok)[0]:
            R[i] = self.obj.residuals(pts[i])
        return ((R[:k] - R[k:]) / (pts[:k] - pts[k:]).diagonal()[:, None]).T


def lean_for(obj: Objective) -> LeanResiduals | None:
    """The lean residuals of ``obj``, or None where only the reference applies.

    Parameters
    ----------
    obj : Objective
        An objective.

    Returns
    -------
    LeanResiduals or None
        For the Zener model in the data coordinates (scene "full" with lam free, or "limit")
        and the Kelvin-Voigt model in its native ones, with lognormal noise, log-uniform
        priors and every parameter free; None otherwise.
    """
    c = obj.coords
    kv = obj.model == "kelvin-voigt"
    names = KV_NAMES if kv else FULL_NAMES if obj.scene == "full" else LIMIT_NAMES
    if obj.system != ("native" if kv else "data") or obj.noise != "lognormal" or tuple(obj.names) != names:
        return None
    if not all(isinstance(p.prior, LogUniform) for p in obj.free):
        return None
    u2 = np.asarray(obj.data.u_lnG, dtype=float) ** 2 * np.ones(obj.data.n)
    return LeanResiduals(
        obj=obj,
        full=obj.scene == "full",
        kelvin_voigt=kv,
        lower=tuple(float(v) for v in c.lower),
        upper=tuple(float(v) for v in c.upper),
        bounds=() if kv else tuple(c._lg_bounds(n) for n in ("G0", "V0", "lam", "Lam")),
        max_lam_width=0.0 if kv else c.max_lam_width,
        V=np.ascontiguousarray(obj.data.V, dtype=float),
        lnG=np.ascontiguousarray(obj.data.lnG, dtype=float),
        u2=u2,
        var_min=u2 + obj.param("sigma").lower ** 2,
    )
