"""The exact Zener relation as an ``lmfit.Model``, for lmfit users.

>>> model = gvfit.lmfit_model()                      # ln G(V; G0, V0, lam, Lam)
>>> params = model.guess(np.log(G), V=V)             # gvfit's data-read start
>>> out = model.fit(np.log(G), params, V=V)
>>> print(out.fit_report()); out.eval_uncertainty(V=V_grid, sigma=2)

The model function is G0 w_ratio(V/V0; lam, Lam) (:func:`gvfit.model.w_ratio`, main-text
Eq. Result-Zener; the Kelvin-Voigt limit lam = inf with ``kind="kelvin-voigt"``). Fracture
energies scatter multiplicatively (the fitted scatter is a relative one), so the default model
returns **ln G** and is fitted to ``np.log(G)`` with equal weights: this is gvfit's log-normal
likelihood, and the optimum is the one ``gvfit.fit`` finds by least squares (the test suite
checks it). ``log=False`` returns G itself, for users who want to weight residuals their own
way (e.g. ``weights=1/G`` approximates the same relative errors).

lmfit gives a local optimum and a Gaussian (covariance) interval around it. gvfit's own fit
adds multi-start least squares over every reading of the jump, an MCMC posterior with a
convergence gate, and identifiability checks; use it for numbers to report.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.model import w_ratio

ModelKind = Literal["zener", "kelvin-voigt"]
KINDS: tuple[ModelKind, ...] = ("zener", "kelvin-voigt")


def zener_G(V: Any, G0: float, V0: float, lam: float, Lam: float) -> np.ndarray:
    """G = G0 w_ratio(V/V0; lam, Lam), J/m^2 (V m/s, G0 J/m^2, V0 m/s, lam and Lam dimensionless).

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s, >= 0.
    G0 : float
        Threshold fracture energy, J/m^2, > 0.
    V0 : float
        Velocity scale, m/s, > 0.
    lam : float
        E_inf/E0, dimensionless, > 1.
    Lam : float
        L/l, dimensionless, > 1.

    Returns
    -------
    numpy.ndarray
        G, J/m^2, shape of ``V``.
    """
    return G0 * np.asarray(w_ratio(np.asarray(V, dtype=float) / V0, lam, Lam))


def zener_lnG(V: Any, G0: float, V0: float, lam: float, Lam: float) -> np.ndarray:
    """Return ln G of :func:`zener_G` (G in J/m^2).

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s, >= 0.
    G0 : float
        Threshold fracture energy, J/m^2, > 0.
    V0 : float
        Velocity scale, m/s, > 0.
    lam : float
        E_inf/E0, dimensionless, > 1.
    Lam : float
        L/l, dimensionless, > 1.

    Returns
    -------
    numpy.ndarray
        ln(G / (1 J/m^2)), shape of ``V``.
    """
    return np.log(zener_G(V, G0, V0, lam, Lam))


def kelvin_voigt_G(V: Any, G0: float, V0: float, Lam: float) -> np.ndarray:
    """G of the Kelvin-Voigt limit (lam = inf), J/m^2.

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s, >= 0.
    G0 : float
        Threshold fracture energy, J/m^2, > 0.
    V0 : float
        Velocity scale, m/s, > 0.
    Lam : float
        L/l, dimensionless, > 1.

    Returns
    -------
    numpy.ndarray
        G, J/m^2, shape of ``V``.
    """
    return zener_G(V, G0, V0, np.inf, Lam)


def kelvin_voigt_lnG(V: Any, G0: float, V0: float, Lam: float) -> np.ndarray:
    """Return ln G of :func:`kelvin_voigt_G`.

    Parameters
    ----------
    V : array_like
        Crack velocity, m/s, >= 0.
    G0 : float
        Threshold fracture energy, J/m^2, > 0.
    V0 : float
        Velocity scale, m/s, > 0.
    Lam : float
        L/l, dimensionless, > 1.

    Returns
    -------
    numpy.ndarray
        ln(G / (1 J/m^2)), shape of ``V``.
    """
    return np.log(kelvin_voigt_G(V, G0, V0, Lam))


def _start(V: np.ndarray, G: np.ndarray, kind: ModelKind) -> dict[str, float]:
    """Start of gvfit's least squares: the better of the data-read start and the grid points."""
    from gvfit.fitting.inputs import as_fit_data
    from gvfit.fitting.likelihood import Objective
    from gvfit.fitting.parameters import build_parameters
    from gvfit.fitting.start import data_start, grid_starts

    names = ("G0", "V0", "Lam", "sigma") if kind == "kelvin-voigt" else ("G0", "V0", "lam", "Lam", "sigma")
    obj = Objective(as_fit_data((V, G)), kind, "lognormal", build_parameters(names), dof=4.0)
    candidates = [data_start(obj), *grid_starts(obj)]
    cost = [
        float(np.sum(obj.residuals(c) ** 2)) if np.all(np.isfinite(obj.residuals(c))) else np.inf for c in candidates
    ]
    best = candidates[int(np.argmin(cost))]
    phys = obj.physical(best)
    return {k: float(phys[k][0]) for k in names if k != "sigma"}


def lmfit_model(kind: ModelKind = "zener", *, log: bool = True) -> Any:
    """An ``lmfit.Model`` of the exact relation (see the module notes).

    Parameters
    ----------
    kind : {"zener", "kelvin-voigt"}
        The full Zener relation or its Kelvin-Voigt limit (lam = inf).
    log : bool
        True (default): the model returns ln G; fit it to ``np.log(G)``. False: it returns G.

    Returns
    -------
    lmfit.Model
        Independent variable ``V`` (m/s); parameters ``G0`` (J/m^2), ``V0`` (m/s), ``lam`` and
        ``Lam`` (dimensionless; no ``lam`` for Kelvin-Voigt), with bounds G0, V0 > 0 and
        lam, Lam > 1. ``model.guess(data, V=V)`` returns gvfit's start.

    Raises
    ------
    FitError
        For an unknown ``kind`` (and, from ``model.guess``, when ``V`` is not given).
    """
    import lmfit

    if kind not in KINDS:
        raise FitError(f"model kind {kind!r} must be one of {list(KINDS)}", value=kind)
    funcs = {
        ("zener", True): zener_lnG,
        ("zener", False): zener_G,
        ("kelvin-voigt", True): kelvin_voigt_lnG,
        ("kelvin-voigt", False): kelvin_voigt_G,
    }

    class ZenerModel(lmfit.Model):  # type: ignore[misc]
        """The exact Zener velocity-jump relation (gvfit)."""

        def __init__(self, **kwargs: Any) -> None:
            super().__init__(funcs[(kind, log)], independent_vars=["V"], **kwargs)
            self.set_param_hint("G0", min=0.0)
            self.set_param_hint("V0", min=0.0)
            self.set_param_hint("Lam", min=1.0)
            if kind == "zener":
                self.set_param_hint("lam", min=1.0)

        def guess(self, data: Any, V: Any = None, **kws: Any) -> Any:
            """Parameters started where gvfit starts: read off the G-V curve and a profiled grid."""
            if V is None:
                raise FitError("guess needs the crack velocities: model.guess(data, V=V)")
            y = np.asarray(data, dtype=float)
            G = np.exp(y) if log else y
            params = self.make_params(**_start(np.asarray(V, dtype=float), G, kind))
            return lmfit.models.update_param_vals(params, self.prefix, **kws)

    return ZenerModel()
