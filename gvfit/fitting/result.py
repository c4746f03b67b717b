"""The fit result record: typed fields, JSON + companion .npz chain, no pickle.

``result.json`` follows ``data_schemas/fit_result.schema.json``. Conventions:

* Every estimate is ``{median, ci68, ci95, unit, fixed}``; intervals are equal-tailed
  posterior intervals (``interval_method: "mcmc"``) or, without MCMC, intervals of the
  Laplace approximation at the least-squares optimum (``"laplace"``).
* Quantities that do not exist for the model (lam, G_c, w_c in the Kelvin-Voigt limit,
  where lam = inf) have ``median``/``ci68``/``ci95`` = null and a ``note`` saying why;
  JSON has no infinity and a sentinel number would be read as a value.
* ``status`` is "final" only if least squares converged *and* the MCMC gate passed;
  "not-converged" otherwise; "least-squares-only" when MCMC was not run.
* The record is self-contained: ``data.points`` holds the fitted points and ``data.read``
  how the file was read, so a saved fit is re-reported without its data file.
* The chain (steps, walkers, k) goes to ``chain.npz`` next to it, thinned to what the draws
  need and referenced by its SHA-256 (:mod:`gvfit.fitting.result_io`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.fitting.derived import Estimate
from gvfit.fitting.errors import FitError
from gvfit.fitting.records import (
    STATUSES,
    AdviceRecord,
    DataRecord,
    DiagnosticsRecord,
    IdentifiabilityRecord,
    SelectionRecord,
    Status,
    plain,
    records,
)
from gvfit.fitting.result_io import CHAIN_FILE, RESULT_FILE, storage_thin

if TYPE_CHECKING:
    from gvfit.fitting.predict import Prediction

SCHEMA_VERSION = "2"
__all__ = ["CHAIN_FILE", "RESULT_FILE", "FitResult", "Status"]


@dataclass(frozen=True)
class FitResult:
    """Everything one fit produced. Reload with :meth:`load` / :meth:`from_json`.

    Attributes
    ----------
    model : {"zener", "kelvin-voigt"}
        The model fitted.
    noise : dict
        The noise model: ``name`` ("lognormal", "errors-in-variables" or "student-t"), ``dof``
        for Student-t, ``uses_file_uncertainties``, and with ``noise="auto"`` ``requested``
        ("auto") and ``reason`` (why it chose ``name``).
    status : {"final", "not-converged", "least-squares-only"}
        Only "final" results may be reported as results.
    parameters, derived : dict of str to Estimate
        Median and 68 %/95 % intervals with SI unit of each parameter / derived quantity.
    diagnostics : DiagnosticsRecord
        The verdict, its reasons, the MCMC gate and the least-squares stage.
    selection : SelectionRecord
        The model ladder: Kelvin-Voigt against Zener by information criteria.
    identifiability : tuple of IdentifiabilityRecord
        How well the data constrain each parameter, G_c and the jump velocities.
    advice : tuple of AdviceRecord
        Where one more measurement narrows w_c most.
    predictive : dict
        Posterior predictive on a velocity grid: ``V`` (m/s), ``G_median``, ``G_ci95`` (band of
        the model curve) and ``G_new_point_ci95`` (adds the fitted scatter), G in J/m^2.
    data : DataRecord
        Provenance and the fitted points.
    settings : dict
        What the fit was asked for: fixed values, priors, bounds, known physical values, the
        MCMC settings and the model requested.
    versions : dict of str to str
        Versions of gvfit and the numerical packages the fit ran with.
    seed : int or None
        Seed of the one random generator behind the walkers, the sampler and the draws;
        None: unseeded.
    command : str
        What made the fit: ``gvfit.fit(<program>)``, or the command line that called it.
    created : str
        When the fit was made, ISO 8601 in UTC.
    interval_method : {"mcmc", "laplace", "grid"}
        How the intervals were computed: the kept MCMC chain, Laplace draws around the
        least-squares optimum, or the one-branch grid posterior.
    chain : ndarray, optional
        (steps, walkers, k) in the fitted coordinates, every ``chain_thin``-th sampler step.
    log_prob : ndarray, optional
        ln posterior of each row of ``chain``, shape (steps, walkers).
    chain_names : tuple of str
        Names of the coordinates along the chain's last axis.
    lmfit_result : lmfit.MinimizerResult or None
        The least-squares stage's result (in memory only; None after reloading). Its
        parameters are the fitted *coordinates* (log10 G0, ...).
    chain_thin : int
        Sampler steps between rows of ``chain`` (1 for a fresh fit; the saved spacing after
        :meth:`load`).

    Notes
    -----
    :func:`gvfit.fit` and :meth:`from_json` build the typed records. For code written against
    the JSON layout (``dataclasses.replace(result, selection={...})``), a sub-record given as
    its JSON mapping (or a list of mappings) is converted to the typed record on construction,
    so the attributes always hold the types above.
    """

    model: str
    noise: dict[str, Any]
    status: Status
    parameters: dict[str, Estimate]
    derived: dict[str, Estimate]
    diagnostics: DiagnosticsRecord
    selection: SelectionRecord
    identifiability: tuple[IdentifiabilityRecord, ...]
    advice: tuple[AdviceRecord, ...]
    predictive: dict[str, Any]
    data: DataRecord
    settings: dict[str, Any]
    versions: dict[str, str]
    seed: int | None
    command: str
    created: str
    interval_method: str
    chain: np.ndarray | None = field(default=None, repr=False, compare=False)
    log_prob: np.ndarray | None = field(default=None, repr=False, compare=False)
    chain_names: tuple[str, ...] = ()
    lmfit_result: Any = field(default=None, repr=False, compare=False)
    chain_thin: int = field(default=1, compare=False)

    def __post_init__(self) -> None:
        # mappings become records (see Notes); records pass through unchanged
        if self.status not in STATUSES:
            raise FitError(f"status {self.status!r} must be one of {list(STATUSES)}", value=self.status)
        set_ = object.__setattr__
        set_(self, "diagnostics", DiagnosticsRecord.coerce(self.diagnostics))
        set_(self, "selection", SelectionRecord.coerce(self.selection or {}))
        set_(self, "identifiability", records(IdentifiabilityRecord, self.identifiability))
        set_(self, "advice", records(AdviceRecord, self.advice))
        set_(self, "data", DataRecord.coerce(self.data))
        set_(self, "chain_names", tuple(self.chain_names))
        if self.chain_thin < 1:
            raise FitError(f"chain_thin {self.chain_thin} must be >= 1", value=self.chain_thin)

    @property
    def final(self) -> bool:
        """True when the result may be reported: least squares converged and the gate passed."""
        return self.status == "final"

    # -- the chain --------------------------------------------------------------------------
    def storage_stride(self) -> int:
        """Rows of ``chain`` between saved rows: the thinning :meth:`save` applies.

        1 for a chain that is already the saved one; see :mod:`gvfit.fitting.result_io`.
        """
        if self.chain_thin > 1 or self.chain is None:
            return 1
        g = self.diagnostics.gate
        n_steps = g.n_steps if g.n_steps is not None else self.chain.shape[0]
        walkers = g.n_walkers or self.chain.shape[1]
        return storage_thin(g.tau, n_steps - (g.discard or 0), walkers)

    def kept_chain(self) -> tuple[np.ndarray, np.ndarray | None] | None:
        """(chain, log_prob) after burn-in (``gate.discard`` sampler steps); None without a chain.

        A fresh fit keeps every step after burn-in (the record's summaries are quantiles of
        exactly these draws); a reloaded fit keeps the saved rows after burn-in, every
        ``chain_thin``-th step, whose quantiles agree with the record's to Monte-Carlo error.

        Returns
        -------
        tuple of (numpy.ndarray, numpy.ndarray or None) or None
            The chain, shape (steps, walkers, k) in the coordinates :attr:`chain_names`, and its
            log probabilities, shape (steps, walkers).

        Raises
        ------
        FitError
            If the chain's shape does not match its names.
        """
        if self.chain is None:
            return None
        chain = np.asarray(self.chain, dtype=float)
        if chain.ndim != 3 or chain.shape[-1] != len(self.chain_names):
            raise FitError(
                f"chain of shape {chain.shape} does not match its names {self.chain_names}", value=chain.shape
            )
        discard = self.diagnostics.gate.discard or 0
        first = -(-discard // self.chain_thin)
        lp = None if self.log_prob is None else np.asarray(self.log_prob)[first:]
        return chain[first:], lp

    # -- what users do with a result --------------------------------------------------------
    def draws(
        self, *names: str, physical: bool = True, max_draws: int | None = None, seed: int = 0
    ) -> dict[str, np.ndarray]:
        """Posterior draws (burn-in dropped), one array per name, all aligned by draw.

        Parameters
        ----------
        *names : str
            Parameters (``"G0"``, ``"lam"``, ...) and derived quantities (``"G_c"``, ``"w_c"``,
            ``"l"``, ...); none: all of them.
        physical : bool
            True: physical values in SI units. False: the fitted coordinates of the chain
            (``log10 G0``, ``log10(lam - 1)``, ...; see ``diagnostics.least_squares.coordinates``).
        max_draws : int, optional
            Subsample reproducibly (``seed``) to at most this many draws.
        seed : int
            Seed of the subsampling.

        Returns
        -------
        dict of str to ndarray

        Raises
        ------
        FitError
            Without a chain (a fit with ``mcmc=False``), for a name that has no draws, or for
            a name the record leaves undetermined (null with a note, e.g. ``lam`` under the
            scaling limit): the error quotes the note. With no names, such quantities are
            left out with a :class:`UserWarning` naming them.
        """
        from gvfit.fitting.draws import select_draws

        return select_draws(self, names, physical, max_draws, seed)

    def predict(self, V: Any = None, *, n_draws: int = 400, seed: int = 0) -> Prediction:
        """G(V) with 68 %/95 % bands of the curve and of a new measurement.

        Parameters
        ----------
        V : array-like or str, optional
            Crack velocities, m/s (or quantities with units such as ``"1 mm/s"``); default:
            the record's grid spanning the data.
        n_draws : int
            Posterior draws used for the bands.
        seed : int
            Seed of the choice of draws and of the simulated new measurements.

        Returns
        -------
        Prediction
        """
        from gvfit.data.quantity import si_array
        from gvfit.fitting.predict import predict

        return predict(self, None if V is None else si_array(V, "m/s", "V"), n_draws, seed)

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Data, best fit and predictive bands on log-log axes; returns the Axes.

        Without ``ax`` the plot goes on a new pyplot figure (so it shows in Jupyter).
        Keyword arguments go to :func:`gvfit.fitting.plot.plot_fit`.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Axes to draw on (default: a new figure's).
        **kwargs
            ``points``, ``label``, ``bands``, ``levels`` of :func:`gvfit.fitting.plot.plot_fit`.

        Returns
        -------
        Axes
        """
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
        from gvfit.fitting.plot import plot_fit

        return plot_fit(self, ax=ax, **kwargs)

    def to_frame(self) -> Any:
        """Parameters and derived quantities as a pandas DataFrame (one row per quantity)."""
        from gvfit.fitting.result_frame import result_frame

        return result_frame(self)

    def to_inference_data(self) -> Any:
        """The kept chain as an ``arviz.InferenceData`` (walkers as chains, physical units).

        Needs the optional extra ``gvfit[arviz]``.
        """
        from gvfit.fitting.result_frame import inference_data

        return inference_data(self)

    # -- JSON -------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        """The JSON record (without the chain reference, which :meth:`save` adds)."""
        return plain(
            {
                "schema_version": SCHEMA_VERSION,
                "model": self.model,
                "noise": self.noise,
                "status": self.status,
                "interval_method": self.interval_method,
                "parameters": {k: v.to_json() for k, v in self.parameters.items()},
                "derived": {k: v.to_json() for k, v in self.derived.items()},
                "diagnostics": self.diagnostics,
                "selection": self.selection,
                "identifiability": self.identifiability,
                "advice": self.advice,
                "predictive": self.predictive,
                "data": self.data,
                "settings": self.settings,
                "versions": self.versions,
                "seed": self.seed,
                "command": self.command,
                "created": self.created,
                "chain": None,
            }
        )

    @classmethod
    def from_json(
        cls,
        d: dict[str, Any],
        chain: np.ndarray | None = None,
        log_prob: np.ndarray | None = None,
        *,
        chain_thin: int = 1,
    ) -> FitResult:
        """Rebuild from a record (and its chain); :class:`FitError` names a missing field.

        Parameters
        ----------
        d : dict
            The record, as :meth:`to_json` wrote it (``result.json``).
        chain : ndarray, optional
            The chain (steps, walkers, k) in the fitted coordinates.
        log_prob : ndarray, optional
            Its log posterior, (steps, walkers).
        chain_thin : int
            Sampler steps between rows of ``chain`` (the saved spacing; >= 1).

        Returns
        -------
        FitResult
        """
        try:
            return cls(
                model=d["model"],
                noise=d["noise"],
                status=d["status"],
                parameters={k: Estimate.from_json(v) for k, v in d["parameters"].items()},
                derived={k: Estimate.from_json(v) for k, v in d["derived"].items()},
                diagnostics=DiagnosticsRecord.coerce(d["diagnostics"]),
                selection=SelectionRecord.coerce(d.get("selection") or {}),
                identifiability=records(IdentifiabilityRecord, d.get("identifiability") or []),
                advice=records(AdviceRecord, d.get("advice") or []),
                predictive=d.get("predictive") or {},
                data=DataRecord.coerce(d["data"]),
                settings=d.get("settings") or {},
                versions=d["versions"],
                seed=d["seed"],
                command=d["command"],
                created=d["created"],
                interval_method=d.get("interval_method", "mcmc"),
                chain=chain,
                log_prob=log_prob,
                chain_names=tuple((d.get("chain") or {}).get("names", ())),
                chain_thin=chain_thin,
            )
        except KeyError as exc:
            raise FitError(f"fit-result record lacks required field {exc}") from exc

    def save(self, directory: str | Path) -> Path:
        """Validate, then write ``result.json`` (+ ``chain.npz``) atomically; return the json path.

        Parameters
        ----------
        directory : str or Path
            Folder to write into (created when missing).

        Returns
        -------
        Path
            The path of ``result.json``.
        """
        from gvfit.fitting.result_io import save

        return save(self, directory)

    @classmethod
    def load(cls, directory: str | Path) -> FitResult:
        """Read a saved fit (a result directory or its ``result.json``); no pickle, no data file.

        Parameters
        ----------
        directory : str or Path
            The result directory, or its ``result.json``.

        Returns
        -------
        FitResult
            With the saved (thinned) chain and its ``chain_thin``.
        """
        from gvfit.fitting.result_io import load

        return load(cls, directory)

    # -- human summary ----------------------------------------------------------------------
    def summary(self) -> str:
        """The multi-line text summary ``gvfit fit`` prints."""
        from gvfit.fitting.report_text import summary_text

        return summary_text(self)

    def __repr__(self) -> str:
        from gvfit.fitting.report_text import compact_repr

        return compact_repr(self)

    def _repr_html_(self) -> str:
        from gvfit.fitting.report_text import html_repr

        return html_repr(self)
