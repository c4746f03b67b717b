r"""One likelihood for both engines: :class:`Objective`.

The objective is written as a matrix of residual components ``R(theta)`` of shape
(batch, m) with

.. math::  -2 \ln p(\theta \mid \text{data}) = \sum_k R_k(\theta)^2 + \text{const}

inside the prior bounds (and ``-inf`` log-posterior outside). Least squares minimises
``sum R^2`` for one row (:meth:`Objective.residuals`); the sampler evaluates ``-sum R^2 / 2`` for
all walkers in one model call (:meth:`Objective.log_posterior`). There is no second
definition: the sampler's fused pass (:mod:`gvfit.fitting.fused`) computes the same number
with the constants precomputed and is tested equal to this one.

Noise models (all in log-log space; ``m_i = ln G_model(V_i)``):

(:func:`gvfit.fit`'s default, ``noise="auto"``, is errors in variables where the model is
sampled in the data coordinates, else the log-normal model: :func:`gvfit.fitting.api.resolve_noise`.)

``"lognormal"``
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

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from gvfit.fitting.choices import MODEL_NAMES, NOISE_MODELS, ModelName, NoiseModel  # noqa: F401 (re-exported)
from gvfit.fitting.coords import Coordinates, CoordinateSystem, Scene
from gvfit.fitting.errors import FitError
from gvfit.fitting.inputs import FitData
from gvfit.fitting.parameters import Parameter
from gvfit.fitting.priors import Array
from gvfit.model import dlogw_dlognu, log_gradient, w_ratio, w_ratio_and_slope
from gvfit.model.scaling import g_ratio_limit, slope_limit_unchecked

# residual weight (per decade) of a point outside the prior support, least squares only
SUPPORT_PENALTY = 1e3


def check_choice(value: str, valid: tuple[str, ...], what: str) -> str:
    """Check that a string option is one of the allowed values.

    Parameters
    ----------
    value : str
        The option given.
    valid : tuple of str
        The allowed values.
    what : str
        What the option is, for the error message (e.g. ``"noise model"``).

    Returns
    -------
    str
        ``value`` unchanged.

    Raises
    ------
    FitError
        When ``value`` is not in ``valid``; the message lists the allowed values.
    """
    if value not in valid:
        raise FitError(f"{what} {value!r} must be one of {list(valid)}", value=value)
    return value


def log_velocity_sensitivity(nu: Array, lam: float, Lam: float) -> Array:  # noqa: N803
    """Sensitivity d ln V / d ln G along the model curve, 1 / (d ln w / d ln nu).

    The condition number of a residual taken in ln V at fixed G: a 1 % error in G moves the
    predicted V by this many percent. On the jump plateau it is >> 1 (infinite in the limit),
    which is why :class:`Objective` never uses such a residual.

    Parameters
    ----------
    nu : array_like
        Reduced velocity V/V0, dimensionless, > 0.
    lam : float
        E_inf/E0, dimensionless, > 1.
    Lam : float
        L/l, dimensionless, > 1.

    Returns
    -------
    numpy.ndarray
        d ln V / d ln G, dimensionless, shape of ``nu`` (inf where the curve is flat).
    """
    with np.errstate(divide="ignore"):
        return 1.0 / np.asarray(dlogw_dlognu(nu, lam, Lam))


@dataclass(frozen=True)
class Objective:
    """Log-posterior / residuals of the scaled Zener (or Kelvin-Voigt) model for one dataset.

    ``parameters`` lists every parameter (model ones then noise ones). The coordinate
    vector ``theta`` is that of :class:`gvfit.fitting.coords.Coordinates` in ``system``
    (native: one per free parameter; data: log10 G_c, log10 V1, log10 V2, log10(lam-1),
    noise); ``scene="limit"`` is the scaling limit lam, Lam -> inf at fixed G_c, V1, V2.

    Attributes
    ----------
    data : FitData
        The measured points (SI units) with their provenance.
    model : ModelName
        "zener" or "kelvin-voigt" (lam = inf).
    noise : NoiseModel
        Noise model: "lognormal", "errors-in-variables" or "student-t".
    parameters : tuple[Parameter, ...]
        Every parameter, model ones then noise ones.
    dof : float
        Degrees of freedom of Student-t noise (unused otherwise).
    system : CoordinateSystem
        Coordinate system of ``theta``: "native" or "data".
    scene : Scene
        "full" (the exact relation) or "limit" (the scaling limit).
    """

    data: FitData
    model: ModelName
    noise: NoiseModel
    parameters: tuple[Parameter, ...]
    dof: float = 4.0
    system: CoordinateSystem = "native"
    scene: Scene = "full"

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
    @cached_property
    def coords(self) -> Coordinates:
        """The coordinate map of theta (its ``system`` and ``scene``) for these parameters."""
        return Coordinates(self.parameters, self.system, self.scene, self.model == "kelvin-voigt")

    @property
    def free(self) -> tuple[Parameter, ...]:
        """The free parameters (in the native sense; the coordinates are :attr:`names`)."""
        return tuple(p for p in self.parameters if p.fixed is None)

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the coordinates of theta, e.g. ("G_c", "V1", "V2", "lam", "sigma")."""
        return self.coords.names

    @property
    def labels(self) -> tuple[str, ...]:
        """The coordinates of theta as formulas, e.g. ``log10(G_c)``, ``log10(lam-1)``."""
        return self.coords.labels

    @property
    def nfree(self) -> int:
        """Number of free coordinates (the length of theta, noise ones included)."""
        return len(self.names)

    @property
    def ndata(self) -> int:
        """Number of data points."""
        return self.data.n

    @property
    def lower(self) -> Array:
        """Lower corner of the box in theta that holds the prior's support."""
        return self.coords.lower

    @property
    def upper(self) -> Array:
        """Upper corner of the box in theta that holds the prior's support."""
        return self.coords.upper

    def param(self, name: str) -> Parameter:
        """The parameter called ``name``.

        Parameters
        ----------
        name : str
            A parameter name, e.g. ``"G0"`` or ``"sigma"``.

        Returns
        -------
        Parameter

        Raises
        ------
        KeyError
            When no parameter has that name.
        """
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def physical(self, theta: Array) -> dict[str, Array]:
        """Physical values of every parameter (fixed ones broadcast), each shape (batch,).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k), in the order of :attr:`names`.

        Returns
        -------
        dict of str to numpy.ndarray
            Physical values in SI units by name, each shape (batch,).
        """
        return self.coords.physical(theta)

    def in_bounds(self, theta: Array) -> Array:
        """Rows inside the prior's support (see :meth:`Coordinates.in_support`).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (batch, k).

        Returns
        -------
        numpy.ndarray of bool
            Shape (batch,).
        """
        fused = self._fused
        if fused is not None:  # the same comparisons, constants precomputed
            return fused.inside(theta)
        return self.coords.in_support(theta)

    # -- the model --------------------------------------------------------------------------
    def log_model(self, phys: dict[str, Array], V: Array | None = None) -> Array:
        """Model log fracture energy ln G_model at velocities V (default: the data).

        The shape is (batch, n); G is in J/m^2, V in m/s.

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them, each shape (batch,).
        V : numpy.ndarray or None, optional
            Crack velocities, m/s, shape (n,); None: the data's.

        Returns
        -------
        numpy.ndarray
            ln(G_model / (1 J/m^2)), shape (batch, n).
        """
        V = self.data.V if V is None else V
        if self.scene == "limit":
            g = g_ratio_limit(V[None, :], phys["V1"][:, None], phys["V2"][:, None])
            return np.log(phys["G_c"])[:, None] + np.log(g)
        nu = V[None, :] / phys["V0"][:, None]
        w = w_ratio(nu, phys["lam"][:, None], phys["Lam"][:, None])
        return np.log(phys["G0"])[:, None] + np.log(w)

    def log_slope(self, phys: dict[str, Array], V: Array | None = None) -> Array:
        """The model's log-slope k = d ln G / d ln V at velocities V (default: the data).

        Analytic: :func:`gvfit.model.dlogw_dlognu` in scene "full", the closed form's
        :func:`gvfit.model.scaling.slope_limit_unchecked` in scene "limit".

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them, each shape (batch,).
        V : numpy.ndarray or None, optional
            Crack velocities, m/s, shape (n,); None: the data's.

        Returns
        -------
        numpy.ndarray
            k, dimensionless, shape (batch, n).
        """
        V = self.data.V if V is None else V
        if self.scene == "limit":
            return slope_limit_unchecked(V[None, :], phys["V1"][:, None], phys["V2"][:, None])
        return dlogw_dlognu(V[None, :] / phys["V0"][:, None], phys["lam"][:, None], phys["Lam"][:, None])

    def _variance(self, phys: dict[str, Array], k: Array | None = None) -> tuple[Array, Array]:
        """(s_i^2, s_min,i^2), shape (batch, n) and (n,); ``k``: the log-slopes when known."""
        sig = phys["sigma"][:, None]
        var = self.data.u_lnG**2 + sig**2
        var_min = self.data.u_lnG**2 + self.param("sigma").lower ** 2
        if self.noise == "errors-in-variables":
            k = self.log_slope(phys) if k is None else k
            var = var + k**2 * (self.data.u_lnV**2 + phys["sigma_V"][:, None] ** 2)
        return var, var_min

    def _model_and_slope(self, phys: dict[str, Array]) -> tuple[Array, Array | None]:
        """Ln G_model at the data, and the log-slopes there under errors in variables (else None).

        In scene "full" both come from one root solve per point (:func:`gvfit.model.w_ratio_and_slope`).
        """
        if self.noise != "errors-in-variables":
            return self.log_model(phys), None
        if self.scene == "limit":
            return self.log_model(phys), self.log_slope(phys)
        nu = self.data.V[None, :] / phys["V0"][:, None]
        w, k = w_ratio_and_slope(nu, phys["lam"][:, None], phys["Lam"][:, None])
        return np.log(phys["G0"])[:, None] + np.log(w), k

    # -- the one definition -----------------------------------------------------------------
    def _parts(self, theta: Array) -> tuple[Array, Array, list[Array]]:
        """Residual parts: z (batch, n), norm^2 (batch,), prior components (each (batch,)).

        z are the standardised residuals, norm^2 the variance normalisation.
        """
        phys = self.physical(theta)
        lnm, k = self._model_and_slope(phys)
        var, var_min = self._variance(phys, k)
        z = (self.data.lnG[None, :] - lnm) / np.sqrt(var)
        if self.noise == "student-t":
            z = np.sign(z) * np.sqrt((self.dof + 1.0) * np.log1p(z * z / self.dof))
        norm2 = np.maximum(np.sum(np.log(var / var_min), axis=1), 0.0)
        prior: list[Array] = []
        for p in self.free:
            if p.name in phys and not (self.scene == "limit" and p.name in ("G0", "V0", "lam", "Lam")):
                prior.extend(p.prior.components(phys[p.name], p.transform))
        if self.scene == "limit":
            with np.errstate(invalid="ignore"):
                prior.append(np.sqrt(-2.0 * self.coords.log_prior_extra(theta)))
        return z, norm2, prior

    def residual_matrix(self, theta: Array) -> Array:
        """Residual components, shape (batch, n + 1 + n_prior); rows must be in the support.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors inside the support, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Per row: the n standardised residuals of ln G, the noise-normalisation component and
            one component per prior term, dimensionless; shape (batch, n + 1 + n_prior).
        """
        theta = np.atleast_2d(theta)
        z, norm2, prior = self._parts(theta)
        cols = [z, np.sqrt(norm2)[:, None], *(c[:, None] for c in prior)]
        return np.concatenate(cols, axis=1)

    def residuals(self, theta: Array) -> Array:
        """Residual vector for least squares: sum of squares = -2 ln posterior + const.

        Outside the prior's support (the data coordinates' box is wider than it) the point is
        moved to the nearest box point in t and a penalty component SUPPORT_PENALTY x the
        violation in decades is added, so the optimiser is steered back smoothly.

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            Shape (n + 2 + n_prior,): :meth:`residual_matrix`'s row and the support penalty
            (0 inside the support).
        """
        theta = np.asarray(theta, dtype=float)
        if bool(self.in_bounds(theta[None, :])[0]):  # inside the support: no violation
            return np.append(self.residual_matrix(theta[None, :])[0], 0.0)
        v = float(self.coords.violation(theta[None, :])[0])
        inside = self._pull_inside(theta)
        r = self.residual_matrix(inside[None, :])[0]
        return np.append(r, SUPPORT_PENALTY * max(v, 1e-12))

    def _residual_rows(self, pts: Array) -> Array:
        """:meth:`residuals` of many points, the in-support ones in one batched call."""
        ok = self.in_bounds(pts) & (self.coords.violation(pts) == 0.0)
        m = self.residuals(pts[0]).size
        R = np.zeros((pts.shape[0], m))
        if ok.any():
            R[ok, :-1] = self.residual_matrix(pts[ok])
        for i in np.nonzero(~ok)[0]:
            R[i] = self.residuals(pts[i])
        return R

    def _pull_inside(self, theta: Array) -> Array:
        """A point of the support near theta (for the residual outside the support only)."""
        x = self.coords.pull_inside(theta)
        if not bool(self.in_bounds(x)[0]):
            raise FitError("least squares left the prior support and no nearby point inside it was found")
        return x

    @cached_property
    def _fused(self) -> Any:
        from gvfit.fitting.fused import fused_for

        return fused_for(self)

    def log_posterior(self, theta: Array) -> Array:
        """Log posterior (up to a constant) for a batch of coordinate vectors, shape (batch,).

        Vectorised: one model call for the whole batch (every walker of every ensemble).
        ``-inf`` outside the prior's support or where the model is not finite. Where it
        applies, the fused pass of :mod:`gvfit.fitting.fused` (support, residuals, noise
        model and prior with the constants precomputed); else
        :meth:`log_posterior_reference`, which it equals to rounding.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            ln posterior, shape (batch,).
        """
        fused = self._fused
        if fused is not None:
            return fused(theta)
        return self.log_posterior_reference(theta)

    def log_posterior_reference(self, theta: Array) -> Array:
        """Return the reference ln posterior: :meth:`_parts` summed (the one definition), -inf outside.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            ln posterior up to a constant, shape (batch,); -inf outside the support or where it is
            not finite.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        out = np.full(theta.shape[0], -np.inf)
        ok = self.in_bounds(theta)
        if ok.any():
            with np.errstate(invalid="ignore", over="ignore"):
                z, norm2, prior = self._parts(theta[ok])
                lp = -0.5 * (np.einsum("ij,ij->i", z, z) + norm2 + sum(c * c for c in prior))
            out[ok] = np.where(np.isfinite(lp), lp, -np.inf)
        return out

    def log_likelihood(self, theta: Array) -> Array:
        """Normalised ln likelihood of ln G (for AIC/BIC), shape (batch,).

        Built from the same components: -(sum z^2 + norm^2)/2 - sum ln s_min - n c.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors inside the support, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Normalised ln likelihood, shape (batch,).
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        R = self.residual_matrix(theta)[:, : self.ndata + 1]
        _, var_min = self._variance(self.physical(theta))
        n = self.ndata
        if self.noise == "student-t":
            nu = self.dof
            c = -(math.lgamma((nu + 1) / 2) - math.lgamma(nu / 2) - 0.5 * np.log(nu * np.pi))
        else:
            c = 0.5 * np.log(2 * np.pi)
        return -0.5 * np.sum(R * R, axis=1) - 0.5 * np.sum(np.log(var_min)) - n * c

    @cached_property
    def _analytic_applies(self) -> bool:
        return (
            self.noise == "lognormal"
            and self.scene == "full"
            and all(not p.prior.components(np.ones(1) * 2.0, p.transform) for p in self.free)
        )

    def _analytic_ok(self, theta: Array) -> bool:
        # inside the support means no violation (Coordinates.in_support)
        return self._analytic_applies and bool(self.in_bounds(np.atleast_2d(theta))[0])

    def analytic_jacobian(self, theta: Array) -> Array:
        """Analytic d residuals / d theta, shape (m, k).

        From the analytic log-gradient of the model (:func:`gvfit.model.log_gradient`):
        lognormal noise, scene "full", no prior components,
        theta inside the support. The production least-squares Jacobian; checked against
        :meth:`jacobian` (central differences) in ``tests/fitting/test_likelihood.py``.

        Parameters
        ----------
        theta : array_like
            One coordinate vector inside the support, shape (k,).

        Returns
        -------
        numpy.ndarray
            d residual_i / d theta_j, shape (m, k) with m the length of :meth:`residuals`.
        """
        theta = np.asarray(theta, dtype=float)
        phys = {k: v[0] for k, v in self.physical(theta).items()}
        d = self.data
        nu = d.V / phys["V0"]
        g = log_gradient(nu, phys["lam"], phys["Lam"])
        lam = phys["lam"]
        dl = 0.0 if np.isinf(lam) else (lam - 1.0) / lam  # d ln lam / d ln(lam - 1)
        sig = phys["sigma"]
        var = d.u_lnG**2 + sig**2
        s_i = np.sqrt(var)
        m = np.log(phys["G0"]) + np.log(np.asarray(w_ratio(nu, lam, phys["Lam"])))
        z = (d.lnG - m) / s_i
        cols = []
        for name in self.names:  # d m / d (ln coordinate); theta is in log10 units
            if self.system == "data":
                dm = {
                    "G_c": np.ones_like(nu),
                    "V1": -g.d_ln_nu - 2.0 * g.d_ln_Lam,
                    "V2": 2.0 * g.d_ln_Lam,
                    "lam": -dl + 0.5 * dl * g.d_ln_nu + g.d_ln_lam_minus_1 + dl * g.d_ln_Lam,
                }.get(name)
            else:
                dm = {"G0": np.ones_like(nu), "V0": -g.d_ln_nu, "lam": g.d_ln_lam_minus_1, "Lam": g.d_ln_Lam}.get(name)
            if dm is not None:
                cols.append(np.append(-np.log(10.0) * dm / s_i, 0.0))
            elif name == "sigma":
                dz = -z * sig**2 / var
                c = np.sqrt(max(float(np.sum(np.log(var / (d.u_lnG**2 + self.param("sigma").lower ** 2)))), 0.0))
                dc = float(np.sum(2.0 * sig**2 / var)) / (2.0 * c) if c > 0 else 0.0
                cols.append(np.log(10.0) * np.append(dz, dc))
            else:
                raise FitError(f"no analytic derivative for coordinate {name!r}")
        J = np.stack(cols, axis=1)
        return np.vstack([J, np.zeros((1, J.shape[1]))])  # the support-penalty row (0 inside)

    def production_jacobian(self, theta: Array) -> Array:
        """The analytic Jacobian where it applies, else central differences.

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            d residuals / d theta, shape (m, k).
        """
        return self.analytic_jacobian(theta) if self._analytic_ok(theta) else self.jacobian(theta)

    def jacobian(self, theta: Array, step: float = 1e-5) -> Array:
        """Jacobian d residuals / d theta, shape (m, k), by central differences in one call.

        All 2k displaced points go through the model together. The model is smooth to
        ~1e-13, so with a step of 1e-5 (in log10 units) the truncation error (~step^2) and
        the round-off (~1e-13/step) are both ~1e-8 relative; checked against the analytic
        d ln G / d ln V0 = -dlogw_dlognu in ``tests/fitting/test_likelihood.py``.

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).
        step : float, optional
            Central-difference step in each coordinate, log10 units (shortened inwards at a bound).

        Returns
        -------
        numpy.ndarray
            d residuals / d theta, shape (m, k).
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
        R = self._residual_rows(pts)
        return ((R[:k] - R[k:]) / (pts[:k] - pts[k:]).diagonal()[:, None]).T
