r"""The coordinates a fit samples in: what the data determine, with the priors kept exact.

Two systems (both in log10 units, all O(1)):

``"native"``
    One coordinate per free parameter, as :mod:`gvfit.fitting.parameters` defines it:
    log10 G0, log10 V0, log10(lam - 1), log10 Lam, log10 sigma (, log10 sigma_V). Used for
    the Kelvin-Voigt model and whenever G0, V0 or Lam is fixed.
``"data"``
    log10 G_c, log10 V1, log10 V2, log10(lam - 1), noise: with G_c = lam G0 (the transition
    energy), V1 = sqrt(lam) V0 and V2 = sqrt(Lam) V0 (start and end of the jump). A lab
    window with no point near the threshold determines G_c, V1, V2 and the scatter; lam
    (at fixed G_c, V1, V2) is the one direction left mostly to the prior. In the native
    coordinates the same posterior is four curved ridges running to the prior bounds.

The Jacobian is exact and constant. With u = (log10 G0, log10 V0, log10 Lam, t), t =
log10(lam - 1) and y = (log10 G_c, log10 V1, log10 V2, t): log10 G_c = u1 + f(t),
log10 V1 = u2 + f(t)/2, log10 V2 = u2 + u3/2 with f(t) = log10(1 + 10^t) = log10 lam. The
matrix dy/du is triangular up to the order of its rows with determinant 1/2, so
p_y(y) = 2 p_u(u(y)): every prior stated in the user's parameters (log-uniform within the
bounds, log-normal, ...) is the same prior here up to a constant, and the bounds become the
curved support "every physical parameter within its bounds" (:meth:`Coordinates.in_support`),
not a box. Checked by drawing from the prior in both systems
(``tests/fitting/test_coords.py``).

Noise: one coordinate log10 sigma, or in the data coordinates with errors in variables (sigma
and sigma_V both free) the pair log10 sigma_total = log10 sqrt(sigma^2 + sigma_V^2) and log10 V_share =
log10(sigma_V / sigma). The data fix roughly sigma^2 + k^2 sigma_V^2 (k = d ln G / d ln V,
O(1) over a window) and leave the share to the prior: in (log10 sigma, log10 sigma_V) that is an
L, one arm along each axis down to its lower bound, which the differential-evolution move
crosses badly (acceptance below 0.1); in the pair it is one band along V_share. The map has
Jacobian determinant 1 in log units, so the priors stay those of sigma and sigma_V; their
bounds make the support curved there too.

Scene ``"limit"`` (lam, Lam -> inf at fixed G_c, V1, V2; :mod:`gvfit.model.scaling`) has
coordinates log10 G_c, log10 V1, log10 V2 and the noise. Its prior is the marginal of the
full model's over t: proportional to the length of the t interval that keeps G0, V0, lam,
Lam within their bounds (:meth:`Coordinates.lam_interval`), so that the full model and its
limit share one prior on (G_c, V1, V2) and their evidences compare the lam direction alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal, cast, get_args

import numpy as np

from gvfit.fitting.derived import UNITS as DERIVED_UNITS
from gvfit.fitting.errors import FitError
from gvfit.fitting.parameters import Parameter
from gvfit.fitting.priors import Array

CoordinateSystem = Literal["native", "data"]
COORDINATE_SYSTEMS: tuple[str, ...] = get_args(CoordinateSystem)
Scene = Literal["full", "limit"]
SCENES: tuple[str, ...] = get_args(Scene)
LN10 = float(np.log(10.0))
DATA_NAMES = ("G_c", "V1", "V2")
NOISE_PAIR = ("sigma_total", "V_share")
"""Coordinate names of the noise pair (errors in variables with sigma and sigma_V free)."""
NOISE_COORDS = ("sigma", "sigma_V", *NOISE_PAIR)
"""Every name a noise coordinate can have."""
UNITS = {"G_c": DERIVED_UNITS["G_c"], "V1": DERIVED_UNITS["V_jump_start"], "V2": DERIVED_UNITS["V_jump_end"]}


def log10_lam(t: Array) -> Array:
    """Return log10 lam from t = log10(lam - 1), without overflow or cancellation.

    Parameters
    ----------
    t : array_like
        log10(lam - 1), dimensionless.

    Returns
    -------
    numpy.ndarray
        log10 lam, same shape.
    """
    return np.logaddexp(0.0, t * LN10) / LN10


def t_of_log10_lam(lg: Array) -> Array:
    """Return t = log10(lam - 1) from log10 lam (inverse of :func:`log10_lam`); -inf at lam = 1.

    Parameters
    ----------
    lg : array_like
        log10 lam, >= 0.

    Returns
    -------
    numpy.ndarray
        log10(lam - 1), same shape (-inf at 0, NaN below).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return lg + np.log10(-np.expm1(-lg * LN10))


def pair_of(lg_sigma: Array | float, lg_sigma_V: Array | float) -> tuple[Array, Array]:
    """The noise pair (log10 sigma_total, log10 V_share) from log10 sigma and log10 sigma_V.

    Parameters
    ----------
    lg_sigma, lg_sigma_V : array_like
        log10 of the scatter of ln G and of ln V.

    Returns
    -------
    tuple of numpy.ndarray
        log10 sqrt(sigma^2 + sigma_V^2) and log10(sigma_V / sigma).
    """
    a, b = np.asarray(lg_sigma, dtype=float), np.asarray(lg_sigma_V, dtype=float)
    return np.logaddexp(2.0 * a * LN10, 2.0 * b * LN10) / (2.0 * LN10), b - a


def noise_of_pair(lg_total: Array, lg_share: Array) -> tuple[Array, Array]:
    """log10 sigma and log10 sigma_V from the noise pair (inverse of :func:`pair_of`).

    Parameters
    ----------
    lg_total, lg_share : array_like
        log10 sqrt(sigma^2 + sigma_V^2) and log10(sigma_V / sigma).

    Returns
    -------
    tuple of numpy.ndarray
        log10 sigma and log10 sigma_V.
    """
    y1, y2 = np.asarray(lg_total, dtype=float), np.asarray(lg_share, dtype=float)
    a = y1 - np.logaddexp(0.0, 2.0 * y2 * LN10) / (2.0 * LN10)
    return a, a + y2


@dataclass(frozen=True)
class Coordinates:
    """The sampled coordinate vector theta of one model: names, support, map to physics.

    Attributes
    ----------
    parameters : tuple[Parameter, ...]
        The model's parameters (bounds, fixed values, priors), in the model's order.
    system : CoordinateSystem
        "native": one coordinate per free parameter (log10 G0, log10 V0, log10(lam - 1), log10 Lam, then noise);
        "data": log10 G_c, log10 V1, log10 V2, t = log10(lam - 1), then noise.
    scene : Scene
        "full" (the exact relation) or "limit" (lam, Lam -> inf at fixed G_c, V1, V2: no t coordinate; the prior is
        the full model's marginal over t).
    kelvin_voigt : bool
        Whether the model is the Kelvin-Voigt limit lam = inf (no lam coordinate).
    """

    parameters: tuple[Parameter, ...]
    system: CoordinateSystem = "native"
    scene: Scene = "full"
    kelvin_voigt: bool = False

    def __post_init__(self) -> None:
        if self.system not in COORDINATE_SYSTEMS:
            raise FitError(f"coordinate system {self.system!r} must be one of {list(COORDINATE_SYSTEMS)}")
        if self.scene not in SCENES:
            raise FitError(f"scene {self.scene!r} must be one of {list(SCENES)}")
        if self.system == "data":
            fixed = [p.name for p in self.parameters if p.name in ("G0", "V0", "Lam") and p.fixed is not None]
            if fixed or self.kelvin_voigt:
                raise FitError(
                    "the data coordinates need G0, V0 and Lam free and the Zener model "
                    f"(fixed: {fixed}); use the native coordinates"
                )
        elif self.scene != "full":
            raise FitError(f"scene {self.scene!r} is defined in the data coordinates only")

    # -- bookkeeping ------------------------------------------------------------------------
    def param(self, name: str) -> Parameter:
        """The parameter called ``name``.

        Parameters
        ----------
        name : str
            A parameter name, e.g. ``"lam"``.

        Returns
        -------
        Parameter
            The parameter.

        Raises
        ------
        KeyError
            If the coordinates have no such parameter.
        """
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    @cached_property
    def noise(self) -> tuple[Parameter, ...]:
        """The free noise parameters (sigma, sigma_V)."""
        return tuple(p for p in self.parameters if p.name in ("sigma", "sigma_V") and p.fixed is None)

    @cached_property
    def noise_pair(self) -> bool:
        """Whether the noise is sampled as the pair (sigma_total, V_share).

        In the data coordinates with sigma and sigma_V both free; the native coordinates keep
        one coordinate per free parameter.
        """
        return self.system == "data" and tuple(p.name for p in self.noise) == ("sigma", "sigma_V")

    def _coord_name(self, name: str) -> str:
        if self.noise_pair and name in ("sigma", "sigma_V"):
            return NOISE_PAIR[0] if name == "sigma" else NOISE_PAIR[1]
        return name

    @cached_property
    def lam_free(self) -> bool:
        """Whether lam is a sampled coordinate."""
        return self.scene == "full" and not self.kelvin_voigt and self.param("lam").fixed is None

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Names of the coordinates, in theta's order."""
        if self.system == "native":
            return tuple(p.name for p in self.parameters if p.fixed is None)
        lam = ("lam",) if self.lam_free else ()
        return (*DATA_NAMES, *lam, *(self._coord_name(p.name) for p in self.noise))

    @cached_property
    def labels(self) -> tuple[str, ...]:
        """The coordinates as formulas, e.g. ``log10(G_c)``, ``log10(lam-1)``."""
        special = {
            "lam": "log10(lam-1)",
            "sigma_total": "log10(hypot(sigma,sigma_V))",
            "V_share": "log10(sigma_V/sigma)",
        }
        return tuple(special.get(n, f"log10({n})") for n in self.names)

    def _lg_bounds(self, name: str) -> tuple[float, float]:
        return self._lg_bounds_all[name]

    @cached_property
    def _lg_bounds_all(self) -> dict[str, tuple[float, float]]:
        """log10 bounds of each model parameter (both the fixed value when it is fixed)."""
        out = {}
        for p in self.parameters:
            if p.fixed is not None:
                v = float(np.log10(p.fixed))
                out[p.name] = (v, v)
            else:
                out[p.name] = (float(np.log10(p.lower)), float(np.log10(p.upper)))
        return out

    @cached_property
    def _box(self) -> tuple[Array, Array]:
        if self.system == "native":
            free = [p for p in self.parameters if p.fixed is None]
            return (np.array([p.coord_bounds[0] for p in free]), np.array([p.coord_bounds[1] for p in free]))
        g0, v0, lm, L = (self._lg_bounds(n) for n in ("G0", "V0", "lam", "Lam"))
        lo = [g0[0] + lm[0], v0[0] + lm[0] / 2, v0[0] + L[0] / 2]
        hi = [g0[1] + lm[1], v0[1] + lm[1] / 2, v0[1] + L[1] / 2]
        if self.lam_free:
            b = self.param("lam").coord_bounds
            lo.append(b[0])
            hi.append(b[1])
        if self.noise_pair:
            lo.extend(self._pair_box[0])
            hi.extend(self._pair_box[1])
        else:
            for p in self.noise:
                lo.append(p.coord_bounds[0])
                hi.append(p.coord_bounds[1])
        return np.array(lo), np.array(hi)

    @cached_property
    def _pair_box(self) -> tuple[list[float], list[float]]:
        """Box of (log10 sigma_total, log10 V_share) that holds the bounds of sigma and sigma_V."""
        (a0, a1), (b0, b1) = self.param("sigma").coord_bounds, self.param("sigma_V").coord_bounds
        return [float(pair_of(a0, b0)[0]), b0 - a1], [float(pair_of(a1, b1)[0]), b1 - a0]

    @property
    def lower(self) -> Array:
        """Lower corner of the box that holds the support (equal to it in "native")."""
        return self._box[0]

    @property
    def upper(self) -> Array:
        """Upper corner of the box that holds the support."""
        return self._box[1]

    # -- the map ----------------------------------------------------------------------------
    def _lg(self, theta: Array) -> dict[str, Array]:
        """log10 of every model quantity, columns of theta (batch, k)."""
        col = {n: theta[:, j] for j, n in enumerate(self.names)}
        out: dict[str, Array] = {}
        if self.system == "native":
            for p in self.parameters:
                if p.name in ("sigma", "sigma_V"):
                    continue
                if p.fixed is not None:
                    out[p.name] = np.full(theta.shape[0], np.log10(p.fixed))
                elif p.transform == "log10m1":
                    out[p.name] = log10_lam(col[p.name])
                else:
                    out[p.name] = col[p.name]
            if self.kelvin_voigt:
                out["lam"] = np.full(theta.shape[0], np.inf)
            return out
        out.update({n: col[n] for n in DATA_NAMES})
        if self.scene == "limit":
            return out
        p = self.param("lam")
        lg_lam = log10_lam(col["lam"]) if self.lam_free else np.full(theta.shape[0], np.log10(cast(float, p.fixed)))
        out["lam"] = lg_lam
        out["G0"] = out["G_c"] - lg_lam
        out["V0"] = out["V1"] - lg_lam / 2
        out["Lam"] = lg_lam + 2.0 * (out["V2"] - out["V1"])
        return out

    def physical(self, theta: Array) -> dict[str, Array]:
        """Physical values (SI), each shape (batch,).

        The model and noise parameters, and in the data coordinates also G_c, V1, V2.
        In scene "limit" G0, V0, lam, Lam are absent.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k), in the order of :attr:`names`.

        Returns
        -------
        dict of str to numpy.ndarray
            Physical values in SI units (G0 and G_c J/m^2; V0, V1, V2 m/s; lam, Lam dimensionless;
            noise scales in their units), each shape (batch,); fixed parameters repeated.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        lg = self._lg(theta)
        out = {}
        fixed = {p.name: p.fixed for p in self.parameters if p.fixed is not None}
        for n, v in lg.items():
            if n in fixed and not (n == "lam" and self.kelvin_voigt):
                out[n] = np.full(theta.shape[0], float(fixed[n]))
            elif n == "lam" and "lam" in self.names:
                out[n] = 1.0 + 10.0 ** theta[:, self.names.index("lam")]
            else:
                out[n] = 10.0**v
        pair = self.noise_log10(theta) if self.noise_pair else {}
        for p in self.parameters:
            if p.name not in ("sigma", "sigma_V"):
                continue
            if p.fixed is not None:
                out[p.name] = np.full(theta.shape[0], p.fixed)
            else:
                out[p.name] = 10.0 ** (pair[p.name] if pair else theta[:, self.names.index(p.name)])
        return out

    def noise_log10(self, theta: Array) -> dict[str, Array]:
        """log10 of each noise parameter (sigma, and sigma_V when present), per row of theta.

        Parameters
        ----------
        theta : numpy.ndarray
            Coordinate vectors, shape (batch, k).

        Returns
        -------
        dict of str to numpy.ndarray
            log10 sigma and log10 sigma_V (fixed ones repeated), each shape (batch,).
        """
        out: dict[str, Array] = {}
        if self.noise_pair:
            j = self.names.index(NOISE_PAIR[0])
            out["sigma"], out["sigma_V"] = noise_of_pair(theta[:, j], theta[:, j + 1])
        for p in self.parameters:
            if p.name in ("sigma", "sigma_V") and p.name not in out:
                out[p.name] = (
                    np.full(theta.shape[0], np.log10(p.fixed))
                    if p.fixed is not None
                    else theta[:, self.names.index(p.name)]
                )
        return out

    def from_physical(self, phys: dict[str, float]) -> Array:
        """Coordinate vector theta (k,) from physical values (G0, V0, lam, Lam, sigma, ...), not clipped.

        Parameters
        ----------
        phys : dict of str to float
            Physical values in SI units: G0, V0, lam, Lam (or G_c, V1, V2 directly) and the noise
            parameters.

        Returns
        -------
        numpy.ndarray
            theta, shape (k,), in the order of :attr:`names`.
        """
        out = []
        lg_lam = np.log10(phys["lam"]) if "lam" in phys else None
        for n in self.names:
            if n == "G_c":
                out.append(np.log10(phys["G_c"]) if "G_c" in phys else np.log10(phys["G0"]) + cast(float, lg_lam))
            elif n == "V1":
                out.append(np.log10(phys["V1"]) if "V1" in phys else np.log10(phys["V0"]) + cast(float, lg_lam) / 2)
            elif n == "V2":
                out.append(np.log10(phys["V2"]) if "V2" in phys else np.log10(phys["V0"]) + np.log10(phys["Lam"]) / 2)
            elif n in NOISE_PAIR:
                pair = pair_of(np.log10(phys["sigma"]), np.log10(phys["sigma_V"]))
                out.append(pair[NOISE_PAIR.index(n)])
            else:
                out.append(float(self.param(n).to_coord(phys[n])))
        return np.array(out, dtype=float)

    def native(self, theta: Array, phys: dict[str, Array] | None = None) -> Array:
        """The same points in the native coordinates of the free parameters.

        Shape (batch, k_native), names :attr:`native_names`. Scene "full" only (the limit has no finite lam).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).
        phys : dict of str to numpy.ndarray, optional
            :meth:`physical` of ``theta`` when the caller has it already (not computed twice).

        Returns
        -------
        numpy.ndarray
            Shape (batch, k_native).

        Raises
        ------
        FitError
            In scene "limit".
        """
        if self.scene != "full":
            raise FitError("the scaling limit has no finite lam: no native coordinates")
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        if self.system == "native":
            return theta
        phys = self.physical(theta) if phys is None else phys
        cols = []
        for n in self.native_names:
            if n == "lam":
                cols.append(theta[:, self.names.index("lam")])
            else:
                cols.append(np.asarray(self.param(n).to_coord(phys[n])))
        return np.stack(cols, axis=1)

    @cached_property
    def native_names(self) -> tuple[str, ...]:
        """Names of the native coordinates (the free parameters)."""
        return tuple(p.name for p in self.parameters if p.fixed is None)

    @cached_property
    def native_labels(self) -> tuple[str, ...]:
        """The native coordinates as formulas (each free parameter's own, e.g. ``log10(sigma)``)."""
        return tuple(self.param(n).coordinate for n in self.native_names)

    def pull_inside(self, theta: Array) -> Array:
        """A point of the support near theta (k,).

        ``theta`` clipped into the coordinate box when that point is in the support (always
        in the native coordinates); otherwise, in the data coordinates, G0, V0, lam and Lam
        clipped into their bounds (with a 1e-6 pad) and mapped back -- in scene "limit" at
        the largest allowed lam.

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            A vector of the support, shape (k,); ``theta`` clipped to the box when that is inside.
        """
        theta = np.asarray(theta, dtype=float)
        x = np.clip(theta, self.lower, self.upper)
        if self.system == "native" or bool(self.in_support(x)[0]):
            return x
        noise = {}  # each noise scale clipped into its bounds, with the pad used below (rounding)
        for n, v in self.noise_log10(x[None, :]).items():
            lo, hi = self.param(n).coord_bounds
            pad = 1e-6 * (hi - lo)
            noise[n] = float(10.0 ** np.clip(v[0], lo + pad, hi - pad))
        full = Coordinates(self.parameters, "data", "full") if self.scene == "limit" else self
        if self.scene == "limit":
            t_hi = full.param("lam").coord_bounds[1]
            x = np.insert(x, 3, t_hi)
        lg = full._lg(x[None, :])
        phys: dict[str, float] = {}
        for n in ("G0", "V0", "lam", "Lam"):
            p = self.param(n)
            if p.fixed is not None:
                phys[n] = float(p.fixed)
                continue
            lo, hi = p.coord_bounds if n != "lam" else (np.log10(p.lower), np.log10(p.upper))
            if n == "lam":
                pad = 1e-6 * (hi - lo)
                phys[n] = float(10.0 ** np.clip(lg[n][0], lo + pad, hi - pad))
            else:
                pad = 1e-6 * (hi - lo)
                phys[n] = float(10.0 ** np.clip(lg[n][0], lo + pad, hi - pad))
        phys.update(noise)
        return self.from_physical(phys)

    # -- the support ------------------------------------------------------------------------
    def lam_interval(self, theta: Array) -> tuple[Array, Array]:
        """Interval (t_lo, t_hi) of t = log10(lam - 1) that the bounds allow, per row.

        The interval keeps G0, V0, lam, Lam within their bounds at the G_c, V1, V2 of each
        row (data coordinates); it is empty where t_lo >= t_hi.

        Parameters
        ----------
        theta : array_like
            Data-coordinate vectors (log10 G_c, log10 V1, log10 V2 first), shape (k,) or (batch, k).

        Returns
        -------
        t_lo, t_hi : numpy.ndarray
            Bounds of the allowed t, each shape (batch,).
        """
        theta = np.atleast_2d(theta)
        gc, v1, v2 = theta[:, 0], theta[:, 1], theta[:, 2]
        g0, v0, lm, L = (self._lg_bounds(n) for n in ("G0", "V0", "lam", "Lam"))
        d = 2 * (v2 - v1)
        lg_hi = np.minimum(np.minimum(np.minimum(lm[1], gc - g0[0]), 2 * (v1 - v0[0])), L[1] - d)
        lg_lo = np.maximum(np.maximum(np.maximum(lm[0], gc - g0[1]), 2 * (v1 - v0[1])), L[0] - d)
        lg_lo = np.maximum(lg_lo, 1e-300)
        return t_of_log10_lam(lg_lo), t_of_log10_lam(np.maximum(lg_hi, 1e-300))

    def lam_upper_limiter(self, theta: Array) -> Array:
        """Which bound sets the upper end of each row's allowed t (:meth:`lam_interval`).

        Parameters
        ----------
        theta : array_like
            Data-coordinate vectors (log10 G_c, log10 V1, log10 V2 first), shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Per row, "lam" (its own upper bound), "G0" (G0 = G_c/lam at its lower bound), "V0"
            (V0 = V1/sqrt(lam) at its lower bound) or "Lam" (Lam at its upper bound), shape (batch,).
        """
        theta = np.atleast_2d(theta)
        gc, v1, v2 = theta[:, 0], theta[:, 1], theta[:, 2]
        g0, v0, lm, L = (self._lg_bounds(n) for n in ("G0", "V0", "lam", "Lam"))
        ends = np.stack([np.full(gc.shape, lm[1]), gc - g0[0], 2 * (v1 - v0[0]), L[1] - 2 * (v2 - v1)])
        return np.array(["lam", "G0", "V0", "Lam"])[np.argmin(ends, axis=0)]

    @cached_property
    def max_lam_width(self) -> float:
        """Length of the lam coordinate's prior range (the widest possible t interval)."""
        b = self.param("lam").coord_bounds
        return float(b[1] - b[0])

    def violation(self, theta: Array) -> Array:
        """Decades by which each row lies outside the support (0 inside), shape (batch,).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Summed distance outside the bounds, decades (log10 units), shape (batch,).
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        box = np.sum(np.maximum(self.lower - theta, 0.0) + np.maximum(theta - self.upper, 0.0), axis=1)
        if self.noise_pair:
            for n, v in self.noise_log10(theta).items():
                lo, hi = self.param(n).coord_bounds
                box = box + np.maximum(lo - v, 0.0) + np.maximum(v - hi, 0.0)
        if self.system == "native":
            return box
        if self.scene == "limit":
            t_lo, t_hi = self.lam_interval(theta)
            return box + np.maximum(t_lo - t_hi, 0.0)
        lg = self._lg(theta)
        extra = np.zeros(theta.shape[0])
        for n in ("G0", "V0", "Lam"):
            lo, hi = self._lg_bounds(n)
            extra += np.maximum(lo - lg[n], 0.0) + np.maximum(lg[n] - hi, 0.0)
        return box + extra

    def in_support(self, theta: Array) -> Array:
        """Rows inside the prior's support (every physical parameter within its bounds).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray of bool
            Shape (batch,); rows with a non-finite coordinate are outside.
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        ok = np.all(np.isfinite(theta), axis=1)
        out = np.zeros(theta.shape[0], dtype=bool)
        if ok.any():
            v = self.violation(theta[ok])
            if self.scene == "limit":
                t_lo, t_hi = self.lam_interval(theta[ok])
                out[ok] = (v == 0.0) & (t_hi > t_lo)
            else:
                out[ok] = v == 0.0
        return out

    def log_prior_extra(self, theta: Array) -> Array:
        """Log of the coordinate-specific prior factor, relative to its maximum (<= 0).

        0 in "native" and scene "full" (the Jacobian is constant); in scene "limit" the log of
        the allowed t interval's length over the largest possible length (the marginal of the
        full model's prior over t).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Shape (batch,); -inf where the allowed t interval is empty.
        """
        theta = np.atleast_2d(theta)
        if self.scene != "limit":
            return np.zeros(theta.shape[0])
        t_lo, t_hi = self.lam_interval(theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.log(np.clip((t_hi - t_lo) / self.max_lam_width, 0.0, 1.0))
