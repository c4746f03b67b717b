"""Exports of a :class:`FitResult` to the formats the ecosystem reads.

A pandas DataFrame of the estimates, and an ArviZ ``InferenceData`` of the kept chain
(optional extra).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.fitting.errors import FitError

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

FRAME_COLUMNS = ("kind", "median", "ci68_low", "ci68_high", "ci95_low", "ci95_high", "unit", "fixed", "note")


def result_frame(result: FitResult) -> Any:
    """One row per parameter and derived quantity (index: the name), SI units in ``unit``.

    Quantities without a value (e.g. G_c in the Kelvin-Voigt limit) have NaN and a note.

    Parameters
    ----------
    result : FitResult
        A fit.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`FRAME_COLUMNS` (kind, median, 68 % and 95 % bounds, unit, fixed, note);
        ``attrs`` hold status, model, file and interval method.
    """
    import pandas as pd  # type: ignore[import-untyped]

    rows, index = [], []
    for kind, group in (("parameter", result.parameters), ("derived", result.derived)):
        for name, s in group.items():
            lo68, hi68 = s.ci68 if s.ci68 is not None else (np.nan, np.nan)
            lo95, hi95 = s.ci95 if s.ci95 is not None else (np.nan, np.nan)
            rows.append(
                (kind, np.nan if s.median is None else s.median, lo68, hi68, lo95, hi95, s.unit, s.fixed, s.note)
            )
            index.append(name)
    frame = pd.DataFrame(rows, index=pd.Index(index, name="quantity"), columns=list(FRAME_COLUMNS))
    frame.attrs.update(
        status=result.status, model=result.model, file=result.data.file, interval_method=result.interval_method
    )
    return frame


def inference_data(result: FitResult) -> Any:
    """The kept chain as ``arviz.InferenceData``.

    Walkers are the chains; physical parameters and derived quantities make up the posterior
    group, the log-probability ``sample_stats.lp``. Quantities the record leaves undetermined
    (null with a note, e.g. lam and l in the scaling limit) are left out and named in
    ``posterior.attrs["gvfit_left_out"]``.

    ``posterior.attrs`` also holds the convergence gate's numbers as JSON text
    (``gvfit_gate_passed``, ``gvfit_gate_rhat``, ``gvfit_gate_ess``,
    ``gvfit_gate_n_ensembles``): those decided whether the fit is final. ArviZ's own
    ``az.rhat``/``az.ess`` on this object treat every *walker* as a chain; walkers of one
    affine-invariant ensemble move together (each proposal uses the others), so they are not
    the independent chains R-hat assumes, and their R-hat and ESS differ from the gate's,
    which are computed over independent ensembles (and in the sampled coordinates, e.g.
    log10 G_c rather than G0 where the sampler used the data's coordinates). Quote the gate's.

    Parameters
    ----------
    result : FitResult
        A fit made with MCMC.

    Returns
    -------
    arviz.InferenceData
        Posterior of shape (walker, draw) per quantity and ``sample_stats.lp``.

    Raises
    ------
    ImportError
        If ArviZ is not installed (it is an optional extra).
    FitError
        If the fit has no chain.
    """
    try:
        import arviz as az
    except ImportError:
        raise ImportError(
            "to_inference_data needs ArviZ, an optional extra: pip install 'gvfit[arviz]' (or pip install arviz)"
        ) from None
    from gvfit.fitting.draws import chain_draws

    kept = result.kept_chain()
    if kept is None:
        raise FitError(
            f"this fit has no posterior chain (status {result.status!r}: made without MCMC); refit with mcmc=True"
        )
    chain, log_prob = kept
    steps, walkers, _ = chain.shape
    from gvfit.fitting.draws import undetermined_note

    d = chain_draws(result, max_draws=None)
    assert d is not None
    posterior = {}
    left_out = []
    for name, x in d.values.items():
        x = np.asarray(x, dtype=float)
        if undetermined_note(result, name) is not None:
            left_out.append(name)  # the record leaves it null: its draws are the prior's
        elif x.size == steps * walkers and np.all(np.isfinite(x)):
            posterior[name] = x.reshape(steps, walkers).T  # (chain, draw)
    stats = {} if log_prob is None else {"lp": np.asarray(log_prob, dtype=float).T}
    gate = result.diagnostics.gate
    attrs = {
        "gvfit_status": result.status,
        "gvfit_model": result.model,
        "gvfit_file": result.data.file,
        "thin": result.chain_thin,
        "note": "chains are the emcee walkers (not independent chains); burn-in dropped",
        # the gate's verdict numbers, over its independent ensembles (netCDF attrs: JSON text)
        "gvfit_gate_passed": int(bool(gate is not None and gate.passed)),
        "gvfit_gate_rhat": json.dumps(None if gate is None else gate.rhat),
        "gvfit_gate_ess": json.dumps(None if gate is None else gate.ess),
        "gvfit_gate_n_ensembles": json.dumps(None if gate is None else gate.get("n_ensembles")),
        "gvfit_left_out": json.dumps(sorted(left_out)),
    }
    idata = az.from_dict(posterior=posterior, sample_stats=stats or None)
    idata.posterior.attrs.update(attrs)  # (from_dict's attrs do not reach the groups)
    return idata
