"""Posterior draws of a :class:`~gvfit.fitting.result.FitResult` in physical units.

The chain stores the fitted *coordinates* (``log10 G0``, ``log10 V0``, ``log10(lam - 1)``,
``log10 Lam``, ``log10 sigma``; the table in :mod:`gvfit.fitting.parameters`); fixed
parameters are not in it and come from ``result.settings["fix"]``. The kept chain is the one
:meth:`FitResult.kept_chain` returns: burn-in (``gate.discard``) dropped; after
``save``/``load`` the saved, thinned rows (:mod:`gvfit.fitting.result_io`). Every
guidance probability of the report is a fraction of these draws, never a statement about a
point estimate.

Without a chain (``mcmc=False`` fits, status "least-squares-only") there are no draws;
:func:`draws_for` then falls back to a log-normal matched to the reported 68 % interval and
says so (``Draws.source``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.parameters import default_parameter
from gvfit.fitting.priors import Array

if TYPE_CHECKING:
    from gvfit.fitting.derived import Estimate
    from gvfit.fitting.result import FitResult

DrawSource = Literal["mcmc", "laplace-lognormal"]
MAX_DRAWS = 20000


@dataclass(frozen=True)
class Draws:
    """Physical parameters and derived quantities per posterior draw (all shape (n,)).

    ``source`` is "mcmc" (kept chain) or "laplace-lognormal" (no chain: a log-normal per
    quantity matched to its reported summary, *independent* between quantities, so joint
    statements are approximate).

    Attributes
    ----------
    values : dict[str, Array]
        Draws of each quantity (SI units), by name, each of shape (n,).
    source : DrawSource
        "mcmc" or "laplace-lognormal" (see above).
    n : int
        Number of draws.
    """

    values: dict[str, Array]
    source: DrawSource
    n: int

    def get(self, name: str) -> Array | None:
        """Draws of ``name`` or None when the fit has none.

        Parameters
        ----------
        name : str
            A parameter or derived quantity, e.g. ``"G_c"``.

        Returns
        -------
        numpy.ndarray or None
            Its draws (SI units), None when there are none.
        """
        return self.values.get(name)


def coordinate_draws(result: FitResult, max_draws: int | None = MAX_DRAWS, seed: int = 0) -> dict[str, Array] | None:
    """Draws of the fitted coordinates, ``{coordinate name: (n,)}``; None without a chain.

    Parameters
    ----------
    result : FitResult
        A fit record (its kept MCMC chain is read).
    max_draws : int, optional
        Subsample (uniformly at random, reproducibly) to at most this many draws.
    seed : int
        Seed of the subsampling.

    Returns
    -------
    dict of str to numpy.ndarray or None
        Draws by coordinate name (e.g. ``"G0"`` holding log10 G0), aligned; None without a
        chain.
    """
    kept = result.kept_chain()
    if kept is None:
        return None
    chain, _ = kept
    names = tuple(result.chain_names)
    flat = chain.reshape(-1, chain.shape[-1])
    if max_draws is not None and flat.shape[0] > max_draws:
        idx = np.random.default_rng(seed).choice(flat.shape[0], max_draws, replace=False)
        flat = flat[np.sort(idx)]
    return {nm: flat[:, j] for j, nm in enumerate(names)}


def _check_coordinates(result: FitResult) -> None:
    ls = result.diagnostics.least_squares
    recorded = tuple(ls.coordinates) if ls is not None else ()
    if not recorded:
        return
    current = tuple(default_parameter(n).coordinate for n in result.chain_names)
    if recorded != current:
        raise FitError(
            f"the chain was saved in coordinates {list(recorded)}; this version of gvfit "
            f"reads {list(current)}: refit with this version",
            value=recorded,
        )


def chain_draws(result: FitResult, max_draws: int | None = MAX_DRAWS, seed: int = 0) -> Draws | None:
    """Physical draws (parameters and derived quantities) from the kept chain; None without one.

    Parameters
    ----------
    result : FitResult
        A fit record (its kept MCMC chain is read).
    max_draws : int, optional
        Subsample (uniformly at random, reproducibly) to at most this many draws.
    seed : int
        Seed of the subsampling.

    Returns
    -------
    Draws or None
        Physical values (SI units) of every parameter and derived quantity, aligned by draw;
        None without a chain.

    Raises
    ------
    FitError
        If the chain lacks a model parameter that the record's fixed values do not give.
    """
    coords = coordinate_draws(result, max_draws, seed)
    if coords is None:
        return None
    _check_coordinates(result)
    n = next(iter(coords.values())).size
    phys: dict[str, Array] = {nm: default_parameter(nm).from_coord(u) for nm, u in coords.items()}
    for nm, v in (result.settings.get("fix") or {}).items():
        phys.setdefault(nm, np.full(n, float(v)))
    if result.model == "kelvin-voigt":
        phys["lam"] = np.full(n, np.inf)
    missing = [nm for nm in ("G0", "V0", "lam", "Lam") if nm not in phys]
    if missing:
        raise FitError(f"chain lacks {missing} and settings.fix does not give them", value=missing)
    from gvfit.fitting.derived import KnownPhysical, derived_samples

    known = result.settings.get("known") or {}
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        derived = derived_samples(phys, result.data.sample_height, KnownPhysical(**known) if known else None)
    values = {**phys, **{k: np.asarray(v, dtype=float) for k, v in derived.items()}}
    return Draws(values=values, source="mcmc", n=n)


def undetermined_note(result: FitResult, name: str) -> str | None:
    """Why the record leaves ``name`` undetermined (its summary is null), else None.

    A scaling-limit fit (lam, Lam -> inf) has a chain of the full model, whose draws give
    numbers for G0, V0, lam, Lam, l, ...; the record says the data do not determine them
    (median null, ``note`` saying why). Those numbers are the prior's, not the data's.

    Parameters
    ----------
    result : FitResult
        A fit record.
    name : str
        A parameter or derived quantity.

    Returns
    -------
    str or None
        The record's note (or a generic reason) when the summary's median is null; None when
        the record determines it or does not summarise it.
    """
    s = result.parameters.get(name) or result.derived.get(name)
    if s is None or s.median is not None:
        return None
    return s.note or f"{name}: the record gives no value"


def lognormal_from_summary(summary: Estimate | None, n: int = MAX_DRAWS, seed: int = 0) -> Array | None:
    """Draws of a log-normal with the summary's median and 68 % interval (None if absent).

    Parameters
    ----------
    summary : Estimate or None
        A positive quantity's summary (median and 68 % interval).
    n : int, optional
        Number of draws.
    seed : int, optional
        Seed of the normal deviates.

    Returns
    -------
    numpy.ndarray or None
        ``n`` draws whose log has the summary's log-median and half the log-width of its 68 %
        interval as standard deviation; None when the summary, its median or its 68 % interval
        is missing or not positive.
    """
    if summary is None or summary.median is None or summary.ci68 is None:
        return None
    lo, hi = summary.ci68
    if not (summary.median > 0 and lo > 0 and hi > 0):
        return None
    s = max((np.log(hi) - np.log(lo)) / 2.0, 0.0)
    z = np.random.default_rng(seed).standard_normal(n)
    return np.exp(np.log(summary.median) + s * z)


def draws_for(
    result: FitResult, names: tuple[str, ...] = ("G_c", "w_c", "l", "lam", "Lam", "E0", "E_inf"), seed: int = 0
) -> Draws:
    """Chain draws when there is a chain, else the log-normal fallback for ``names``.

    Parameters
    ----------
    result : FitResult
        A fit.
    names : tuple of str, optional
        Quantities for the fallback draws (ignored when there is a chain, which gives all).
    seed : int, optional
        Seed of the subsampling or of the log-normal draws.

    Returns
    -------
    Draws
        Draws with their source: the chain, or ``"laplace-lognormal"``.
    """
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


def select_draws(
    result: FitResult, names: tuple[str, ...], physical: bool, max_draws: int | None, seed: int
) -> dict[str, Array]:
    """What :meth:`FitResult.draws` returns (see there).

    Parameters
    ----------
    result : FitResult
        A fit made with MCMC.
    names : tuple of str
        Quantities wanted; empty: all that have draws.
    physical : bool
        True: physical values in SI units; False: the fitted coordinates of the chain.
    max_draws : int or None
        Subsample to at most this many draws; None: every kept draw.
    seed : int
        Seed of the subsampling.

    Returns
    -------
    dict of str to numpy.ndarray
        One array per name, aligned by draw.

    Raises
    ------
    FitError
        Without a chain, for a name without draws, or for a name the record leaves
        undetermined (:func:`undetermined_note`; asked for all, those are left out with a
        ``UserWarning`` naming them and why).
    """
    if result.kept_chain() is None:
        raise FitError(
            f"this fit has no posterior draws (status {result.status!r}: "
            "it was made without MCMC); refit with mcmc=True"
        )
    if physical:
        d = chain_draws(result, max_draws, seed)
        assert d is not None
        pool = d.values
    else:
        pool = coordinate_draws(result, max_draws, seed) or {}
    if physical:
        undetermined = {n: why for n in (names or tuple(pool)) if (why := undetermined_note(result, n)) is not None}
        if names and undetermined:
            raise FitError(
                f"no draws of {sorted(undetermined)}: this fit's record does not determine them ("
                + "; ".join(undetermined.values())
                + "); the chain's numbers for them would be the prior's",
                value=sorted(undetermined),
            )
        if undetermined:
            warnings.warn(
                f"draws(): left out {sorted(undetermined)}, which this fit does not determine ("
                + "; ".join(undetermined.values())
                + ")",
                UserWarning,
                stacklevel=3,
            )
            pool = {n: v for n, v in pool.items() if n not in undetermined}
    want = names or tuple(pool)
    unknown = [n for n in want if n not in pool]
    if unknown:
        kind = "physical quantities" if physical else "fitted coordinates"
        raise FitError(f"no draws of {unknown}; the {kind} with draws are {sorted(pool)}", value=unknown)
    return {n: pool[n] for n in want}
