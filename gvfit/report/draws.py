"""Posterior draws of a :class:`~gvfit.fitting.FitResult` in physical units.

The chain stores the fitted *coordinates* (``log10 G0``, ``log10 V0``, ``log10(lam - 1)``,
``log10 Lam``, ``log10 sigma``; see :mod:`gvfit.fitting.parameters`); fixed parameters are
not in it and come from ``result.settings["fix"]``. The burn-in (``gate.discard``) is
dropped. Every guidance probability in :mod:`gvfit.report.guidance` is a fraction of these
draws, never a statement about a point estimate.

Without a chain (``--no-mcmc`` fits, status "least-squares-only") there are no draws; the
caller then falls back to a log-normal matched to the reported 68 % interval and says so
(:func:`lognormal_from_summary`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gvfit.report.errors import ReportError

Array = NDArray[np.float64]
MODEL_PARAMETERS = ("G0", "V0", "lam", "Lam", "sigma", "sigma_V")


@dataclass(frozen=True)
class Draws:
    """Physical parameters and derived quantities per posterior draw (all shape (n,)).

    ``source`` is "mcmc" (kept chain after burn-in) or "laplace-lognormal" (no chain: a
    log-normal matched to the 68 % interval of each reported summary, *independent*
    between quantities, so joint statements are approximate).
    """

    values: dict[str, Array]
    source: str
    n: int

    def get(self, name: str) -> Array | None:
        return self.values.get(name)


def _from_coord(name: str, u: Array) -> Array:
    return 1.0 + 10.0**u if name == "lam" else 10.0**u


def chain_draws(result, max_draws: int | None = 20000, seed: int = 0) -> Draws | None:
    """Physical draws from the kept chain, or None when the result has no chain.

    Parameters
    ----------
    result : FitResult
    max_draws : int, optional
        Thin (uniformly at random, reproducibly) to at most this many draws.
    seed : int
        Seed of the thinning.
    """
    if result.chain is None:
        return None
    chain = np.asarray(result.chain, dtype=float)
    names = tuple(result.chain_names)
    if chain.ndim != 3 or chain.shape[-1] != len(names):
        raise ReportError(f"chain of shape {chain.shape} does not match its names {names}",
                          value=chain.shape)
    discard = int((result.diagnostics.get("gate") or {}).get("discard") or 0)
    flat = chain[discard:].reshape(-1, chain.shape[-1])
    if max_draws is not None and flat.shape[0] > max_draws:
        idx = np.random.default_rng(seed).choice(flat.shape[0], max_draws, replace=False)
        flat = flat[np.sort(idx)]
    n = flat.shape[0]
    phys: dict[str, Array] = {nm: _from_coord(nm, flat[:, j]) for j, nm in enumerate(names)}
    for nm, v in (result.settings.get("fix") or {}).items():
        phys.setdefault(nm, np.full(n, float(v)))
    if result.model == "kelvin-voigt":
        phys["lam"] = np.full(n, np.inf)
    missing = [nm for nm in ("G0", "V0", "lam", "Lam") if nm not in phys]
    if missing:
        raise ReportError(f"chain lacks {missing} and settings.fix does not give them",
                          value=missing)
    from gvfit.fitting.derived import KnownPhysical, derived_samples

    known = result.settings.get("known") or {}
    L = result.data.get("sample_height")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        derived = derived_samples(phys, L, KnownPhysical(**known) if known else None)
    values = {**phys, **{k: np.asarray(v, dtype=float) for k, v in derived.items()}}
    return Draws(values=values, source="mcmc", n=n)


def lognormal_from_summary(summary, n: int = 20000, seed: int = 0) -> Array | None:
    """Draws of a log-normal with the summary's median and 68 % interval (None if absent)."""
    if summary is None or summary.median is None or summary.ci68 is None:
        return None
    lo, hi = summary.ci68
    if not (summary.median > 0 and lo > 0 and hi > 0):
        return None
    s = max((np.log(hi) - np.log(lo)) / 2.0, 0.0)
    z = np.random.default_rng(seed).standard_normal(n)
    return np.exp(np.log(summary.median) + s * z)


def draws_for(result, names: tuple[str, ...] = ("G_c", "w_c", "l", "lam", "Lam", "E0", "E_inf"),
              seed: int = 0) -> Draws:
    """Chain draws when there is a chain, else the log-normal fallback for ``names``."""
    d = chain_draws(result, seed=seed)
    if d is not None:
        return d
    values: dict[str, Array] = {}
    for nm in names:
        s = result.derived.get(nm) or result.parameters.get(nm)
        x = lognormal_from_summary(s, seed=seed)
        if x is not None:
            values[nm] = x
    n = next(iter(values.values())).size if values else 0
    return Draws(values=values, source="laplace-lognormal", n=n)
