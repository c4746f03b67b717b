r"""One likelihood for both engines: :class:`Objective`.

The objective is written as a matrix of residual components ``R(theta)`` of shape
(batch, m) with

.. math::  -2 \ln p(\theta \mid \text{data}) = \sum_k R_k(\theta)^2 + \text{const}

inside the prior bounds (and ``-inf`` log-posterior outside). Least squares minimises
``sum R^2`` for one row (:meth:`Objective.residuals`); emcee evaluates ``-sum R^2 / 2`` for
all walkers in one model call (:meth:`Objective.log_posterior`). There is no second
definition anywhere.

Noise models (all in log-log space; ``m_i = ln G_model(V_i)``):

``"lognormal"`` (default)
    ln G_i ~ Normal(m_i, s_i), s_i^2 = u_i^2 + sigma^2: multiplicative scatter in G at the
    measured V; u_i is the file's relative uncertainty dG/G (0 when absent) and sigma the
    fitted excess scatter.
``"errors-in-variables"``
    Both ln V and ln G are noisy. Effective variance (linearised at the measured V):
    s_i^2 = u_G,i^2 + sigma^2 + k_i^2 (u_V,i^2 + sigma_V^2), k_i = d ln G / d ln V
    (:func:`gvfit.model.dlogw_dlognu`). Near the jump k -> 0, so an error in V costs
    nothing there; this is why the residual is taken in ln G at the measured V and *not*
    in ln V at the measured G: d ln V / d ln G = 1/k is huge on the plateau and ln V(G) is
    undefined above G_inf (see :func:`log_velocity_sensitivity`).
``"student-t"``
    (ln G_i - m_i)/s_i ~ Student-t with ``dof`` degrees of freedom (default 4): heavy tails
    so a single outlier does not drag the curve.

The normalisation ``2 sum ln s_i`` enters as one extra component
``sqrt(sum ln(s_i^2 / s_min,i^2))`` (>= 0 because s_i >= s_min,i at the lower bound of
sigma), so that the fitted scatter is a maximum-likelihood scatter in both engines.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.special import gammaln

from gvfit.fitting.choices import MODEL_NAMES, NOISE_MODELS, ModelName, NoiseModel  # noqa: F401 (re-exported)
from gvfit.fitting.errors import FitError
from gvfit.fitting.inputs import FitData
from gvfit.fitting.parameters import Parameter
from gvfit.fitting.priors import Array
from gvfit.model import dlogw_dlognu, w_ratio


def check_choice(value: str, valid: tuple[str, ...], what: str) -> str:
    if value not in valid:
        raise FitError(f"{what} {value!r} must be one of {list(valid)}", value=value)
    return value


def log_velocity_sensitivity(nu: Array, lam: float, Lam: float) -> Array:  # noqa: N803
    """d ln V / d ln G along the model curve, 1 / (d ln w / d ln nu).

    The condition number of a residual taken in ln V at fixed G: a 1 % error in G moves the
    predicted V by this many percent. On the jump plateau it is >> 1 (infinite in the limit),
    which is why :class:`Objective` never uses such a residual.
    """
    with np.errstate(divide="ignore"):
        return 1.0 / np.asarray(dlogw_dlognu(nu, lam, Lam))


@dataclass(frozen=True)
class Objective:
    """Log-posterior / residuals of the scaled Zener (or Kelvin-Voigt) model for one dataset.

    ``parameters`` lists every parameter (model ones then noise ones); the free ones, in
    that order, make up the coordinate vector ``theta`` (see :mod:`gvfit.fitting.parameters`).
    """

    data: FitData
    model: ModelName
    noise: NoiseModel
    parameters: tuple[Parameter, ...]
    dof: float = 4.0

    def __post_init__(self) -> None:
        check_choice(self.model, MODEL_NAMES, "model")
        check_choice(self.noise, NOISE_MODELS, "noise model")
        if not (self.dof > 0):
            raise FitError(f"Student-t degrees of freedom {self.dof!r} must be > 0")
        if self.nfree >= self.ndata:
            raise FitError(
                f"{self.ndata} data points for {self.nfree} free parameters: fix parameters "
                "(e.g. lam or Lam) or measure more points",
                value=self.ndata,
            )

    # -- bookkeeping ------------------------------------------------------------------------
    @property
    def free(self) -> tuple[Parameter, ...]:
        return tuple(p for p in self.parameters if p.fixed is None)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.free)

    @property
    def nfree(self) -> int:
        return len(self.free)

    @property
    def ndata(self) -> int:
        return self.data.n

    @cached_property
    def lower(self) -> Array:
        return np.array([p.coord_bounds[0] for p in self.free])

    @cached_property
    def upper(self) -> Array:
        return np.array([p.coord_bounds[1] for p in self.free])

    def param(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def physical(self, theta: Array) -> dict[str, Array]:
        """Physical values of every parameter (fixed ones broadcast), each shape (batch,)."""
        theta = np.atleast_2d(theta)
        out: dict[str, Array] = {}
        j = 0
        for p in self.parameters:
            if p.fixed is None:
                out[p.name] = p.from_coord(theta[:, j])
                j += 1
            else:
                out[p.name] = np.full(theta.shape[0], p.fixed)
        if self.model == "kelvin-voigt":
            out["lam"] = np.full(theta.shape[0], np.inf)
        return out

    def in_bounds(self, theta: Array) -> Array:
        theta = np.atleast_2d(theta)
        return np.all((theta >= self.lower) & (theta <= self.upper), axis=1) & np.all(
            np.isfinite(theta), axis=1
        )

    # -- the model --------------------------------------------------------------------------
    def log_model(self, phys: dict[str, Array], V: Array | None = None) -> Array:
        """ln G_model at velocities V (default: the data), shape (batch, n)."""
        V = self.data.V if V is None else V
        nu = V[None, :] / phys["V0"][:, None]
        w = w_ratio(nu, phys["lam"][:, None], phys["Lam"][:, None])
        return np.log(phys["G0"])[:, None] + np.log(w)

    def _variance(self, phys: dict[str, Array]) -> tuple[Array, Array]:
        """(s_i^2, s_min,i^2), shape (batch, n) and (n,)."""
        sig = phys["sigma"][:, None]
        var = self.data.u_lnG**2 + sig**2
        var_min = self.data.u_lnG**2 + self.param("sigma").lower ** 2
        if self.noise == "errors-in-variables":
            nu = self.data.V[None, :] / phys["V0"][:, None]
            k = dlogw_dlognu(nu, phys["lam"][:, None], phys["Lam"][:, None])
            var = var + k**2 * (self.data.u_lnV**2 + phys["sigma_V"][:, None] ** 2)
        return var, var_min

    # -- the one definition -----------------------------------------------------------------
    def residual_matrix(self, theta: Array) -> Array:
        """Residual components, shape (batch, n + 1 + n_prior); rows must be in bounds."""
        theta = np.atleast_2d(theta)
        phys = self.physical(theta)
        var, var_min = self._variance(phys)
        z = (self.data.lnG[None, :] - self.log_model(phys)) / np.sqrt(var)
        if self.noise == "student-t":
            z = np.sign(z) * np.sqrt((self.dof + 1.0) * np.log1p(z * z / self.dof))
        norm = np.sqrt(np.maximum(np.sum(np.log(var / var_min), axis=1), 0.0))
        cols = [z, norm[:, None]]
        for p in self.free:
            x = phys[p.name]
            for c in p.prior.components(x, p.transform):
                cols.append(c[:, None])
        return np.concatenate(cols, axis=1)

    def residuals(self, theta: Array) -> Array:
        """Residual vector for least squares: sum of squares = -2 ln posterior + const."""
        return self.residual_matrix(np.asarray(theta, dtype=float)[None, :])[0]

    def log_posterior(self, theta: Array) -> Array:
        """ln posterior (up to a constant) for a batch of coordinate vectors, shape (batch,).

        Vectorised over walkers: one model call for the whole batch. ``-inf`` outside the
        prior bounds or where the model is not finite.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        out = np.full(theta.shape[0], -np.inf)
        ok = self.in_bounds(theta)
        if ok.any():
            R = self.residual_matrix(theta[ok])
            lp = -0.5 * np.sum(R * R, axis=1)
            out[ok] = np.where(np.isfinite(lp), lp, -np.inf)
        return out

    def log_likelihood(self, theta: Array) -> Array:
        """Normalised ln likelihood of ln G (for AIC/BIC), shape (batch,).

        Built from the same components: -(sum z^2 + norm^2)/2 - sum ln s_min - n c.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        R = self.residual_matrix(theta)[:, : self.ndata + 1]
        _, var_min = self._variance(self.physical(theta))
        n = self.ndata
        if self.noise == "student-t":
            nu = self.dof
            c = -(gammaln((nu + 1) / 2) - gammaln(nu / 2) - 0.5 * np.log(nu * np.pi))
        else:
            c = 0.5 * np.log(2 * np.pi)
        return -0.5 * np.sum(R * R, axis=1) - 0.5 * np.sum(np.log(var_min)) - n * c

    def jacobian(self, theta: Array, step: float = 1e-5) -> Array:
        """d residuals / d theta, shape (m, k), by central differences in one batched call.

        All 2k displaced points go through the model together. The model is smooth to
        ~1e-13, so with a step of 1e-5 (in log10 units) the truncation error (~step^2) and
        the round-off (~1e-13/step) are both ~1e-8 relative; checked against the analytic
        d ln G / d ln V0 = -dlogw_dlognu in ``tests/fitting/test_likelihood.py``.
        """
        theta = np.asarray(theta, dtype=float)
        k = theta.size
        # step inwards at a bound, so no displaced point leaves the prior support
        h = np.full(k, step)
        lo_room = theta - self.lower
        hi_room = self.upper - theta
        h = np.minimum(h, np.maximum(np.minimum(lo_room, hi_room), 1e-9))
        pts = np.concatenate([theta + np.diag(h), theta - np.diag(h)])
        pts = np.clip(pts, self.lower, self.upper)
        R = self.residual_matrix(pts)
        return ((R[:k] - R[k:]) / (pts[:k] - pts[k:]).diagonal()[:, None]).T
