"""Best-fit curve and 68 %/95 % posterior predictive bands of G(V), as numbers.

* best fit: the least-squares optimum (``diagnostics.least_squares.optimum``, in the fitted
  coordinates), the curve the residuals are taken from;
* median and bands of the model curve and of a *new measurement* (the curve plus the fitted
  scatter: log-normal sigma, or Student-t for that noise model) from up to ``n_draws``
  posterior draws.

Without a chain only the record's stored 95 % bands exist (``result.predictive``, on its own
grid); the 68 % bands are then None and ``note`` says so.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from gvfit.fitting.draws import chain_draws
from gvfit.fitting.parameters import default_parameter
from gvfit.fitting.priors import Array
from gvfit.model import w_ratio

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

BandSource = Literal["mcmc", "record", "none"]


@dataclass(frozen=True)
class Prediction:
    """G(V) of a fit: best fit, median and bands of the curve and of a new measurement.

    Attributes
    ----------
    V : Array
        Crack velocity, m/s.
    best : Array | None
        G of the least-squares optimum, J/m^2.
    median : Array
        Posterior median of the model curve, J/m^2.
    curve_ci68 : tuple[Array, Array] | None
        (low, high) equal-tailed 68 % band of the model curve, J/m^2; None without draws.
    curve_ci95 : tuple[Array, Array] | None
        (low, high) equal-tailed 95 % band of the model curve, J/m^2; None without draws.
    new_ci68 : tuple[Array, Array] | None
        Where a new measurement at V falls with 68 % probability (curve + scatter), J/m^2.
    new_ci95 : tuple[Array, Array] | None
        Where a new measurement at V falls with 95 % probability (curve + scatter), J/m^2.
    source : BandSource
        Where the bands come from: "mcmc" (the kept chain), "record" (the fit record's stored 95 % bands on its
        own grid) or "none".
    note : str
        What the bands are or why they are missing, in one sentence.
    """

    V: Array
    best: Array | None
    median: Array
    curve_ci68: tuple[Array, Array] | None
    curve_ci95: tuple[Array, Array] | None
    new_ci68: tuple[Array, Array] | None
    new_ci95: tuple[Array, Array] | None
    source: BandSource
    note: str

    def to_frame(self) -> Any:
        """The prediction as a pandas DataFrame, one row per V (columns with units)."""
        import pandas as pd  # type: ignore[import-untyped]

        cols: dict[str, Array] = {"V [m/s]": self.V, "G_median [J/m^2]": self.median}
        if self.best is not None:
            cols["G_best [J/m^2]"] = self.best
        for key, band in (
            ("curve_ci68", self.curve_ci68),
            ("curve_ci95", self.curve_ci95),
            ("new_ci68", self.new_ci68),
            ("new_ci95", self.new_ci95),
        ):
            if band is not None:
                cols[f"G_{key}_lo [J/m^2]"], cols[f"G_{key}_hi [J/m^2]"] = band
        return pd.DataFrame(cols)


def _phys_from_coords(result: FitResult, coords: dict[str, float]) -> dict[str, float]:
    out = {name: float(default_parameter(name).from_coord(u)) for name, u in coords.items()}
    for name, v in (result.settings.get("fix") or {}).items():
        out.setdefault(name, float(v))
    if result.model == "kelvin-voigt":
        out["lam"] = np.inf
    return out


def model_G(V: Array, G0, V0, lam, Lam) -> Array:
    """G = G0 w_ratio(V/V0; lam, Lam), J/m^2, broadcasting parameters over rows.

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities, m/s, shape (n,).
    G0 : array_like
        G0 draws, J/m^2, shape (m,) or scalar.
    V0 : array_like
        V0 draws, m/s, same shape as ``G0``.
    lam : array_like
        lam = E_inf/E0 draws, dimensionless, same shape.
    Lam : array_like
        Lam = L/l draws, dimensionless, same shape.

    Returns
    -------
    numpy.ndarray
        G, J/m^2, shape (m, n) (one row per parameter draw; (1, n) for scalars).
    """
    G0, V0, lam, Lam = (np.asarray(x, dtype=float)[..., None] for x in (G0, V0, lam, Lam))
    return G0 * np.asarray(w_ratio(np.asarray(V)[None, :] / V0, lam, Lam))


def best_fit(result: FitResult) -> dict[str, float] | None:
    """Physical parameters at the least-squares optimum (None when not recorded).

    Parameters
    ----------
    result : FitResult
        A fit.

    Returns
    -------
    dict of str to float or None
        Physical parameters (SI units) by name, None without a recorded least-squares optimum.
    """
    ls = result.diagnostics.least_squares
    if ls is None or not ls.optimum:
        return None
    return _phys_from_coords(result, {k: float(v) for k, v in ls.optimum.items()})


def best_fit_G(result: FitResult, V: Array) -> Array | None:
    """G at the least-squares optimum on ``V`` (m/s), J/m^2; None when not recorded.

    Parameters
    ----------
    result : FitResult
        A fit.
    V : numpy.ndarray
        Crack velocities, m/s.

    Returns
    -------
    numpy.ndarray or None
        G on ``V``, J/m^2, same shape as ``V``.
    """
    p = best_fit(result)
    if p is None or not all(k in p for k in ("G0", "V0", "lam", "Lam")):
        return None
    return model_G(V, p["G0"], p["V0"], p["lam"], p["Lam"])[0]


def _q(x: Array, lo: float, hi: float) -> tuple[Array, Array]:
    q = np.quantile(x, [lo, hi], axis=0)
    return q[0], q[1]


def predict(result: FitResult, V: Array | None = None, n_draws: int = 400, seed: int = 0) -> Prediction:
    """See the module notes. ``V`` (m/s) defaults to the record's predictive grid.

    Parameters
    ----------
    result : FitResult
        A fit.
    V : array_like or None, optional
        Crack velocities, m/s; None: the record's predictive grid (or 60 points from 1e-9 to
        1 m/s when it has none).
    n_draws : int, optional
        At most this many posterior draws make the bands.
    seed : int, optional
        Seed of the draw subsampling and the new-measurement noise.

    Returns
    -------
    Prediction
        Best-fit and median G with 68 % and 95 % bands of the curve and of a new measurement
        (J/m^2, on ``V``); bands are None where they are not available, and ``source`` says
        where they come from (``"mcmc"``, ``"record"`` or ``"none"``).
    """
    pred = result.predictive or {}
    if V is None:
        V = np.asarray(pred.get("V") or np.geomspace(1e-9, 1.0, 60), dtype=float)
    V = np.atleast_1d(np.asarray(V, dtype=float))
    best = best_fit_G(result, V)
    draws = chain_draws(result, max_draws=n_draws, seed=seed)
    if draws is None:
        same = pred.get("V") is not None and np.array_equal(V, np.asarray(pred["V"], float))
        if not same:
            med = best if best is not None else np.full(V.shape, np.nan)
            return Prediction(
                V,
                best,
                med,
                None,
                None,
                None,
                None,
                "none",
                "no chain and no stored band on this grid: bands not available "
                "(refit with MCMC, or ask for the record's grid result.predictive['V'])",
            )
        c95 = (np.asarray(pred["G_ci95"][0], float), np.asarray(pred["G_ci95"][1], float))
        n95 = (np.asarray(pred["G_new_point_ci95"][0], float), np.asarray(pred["G_new_point_ci95"][1], float))
        return Prediction(
            V,
            best,
            np.asarray(pred["G_median"], float),
            None,
            c95,
            None,
            n95,
            "record",
            "95 % bands from the fit record (Laplace draws); 68 % bands need a posterior chain",
        )
    v = draws.values
    with np.errstate(all="ignore"):
        lnG = np.log(model_G(V, v["G0"], v["V0"], v["lam"], v["Lam"]))
    rng = np.random.default_rng(seed + 1)
    noise = rng.standard_normal(lnG.shape)
    if result.noise.get("name") == "student-t":
        noise = rng.standard_t(float(result.noise.get("dof", 4.0)), size=lnG.shape)
    sig = v.get("sigma", np.zeros(draws.n))[:, None]
    new = lnG + sig * noise
    e = np.exp
    c68, c95 = _q(lnG, 0.16, 0.84), _q(lnG, 0.025, 0.975)
    n68, n95 = _q(new, 0.16, 0.84), _q(new, 0.025, 0.975)
    return Prediction(
        V,
        best,
        e(np.median(lnG, axis=0)),
        (e(c68[0]), e(c68[1])),
        (e(c95[0]), e(c95[1])),
        (e(n68[0]), e(n68[1])),
        (e(n95[0]), e(n95[1])),
        "mcmc",
        f"{draws.n} posterior draws; 'new measurement' bands add the fitted scatter ({result.noise.get('name')})",
    )
