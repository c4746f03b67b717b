"""The fit result record: explicit fields, JSON + companion .npz chain, no pickle.

``result.json`` follows ``data_schemas/fit_result.schema.json``. Conventions:

* Every estimate is ``{median, ci68, ci95, unit, fixed}``; intervals are equal-tailed
  posterior intervals (``interval_method: "mcmc"``) or, without MCMC, intervals of the
  Laplace approximation at the least-squares optimum (``"laplace"``).
* Quantities that do not exist for the model (lam, G_c, w_c in the Kelvin-Voigt limit,
  where lam = inf) have ``median``/``ci68``/``ci95`` = null and a ``note`` saying why;
  JSON has no infinity and a sentinel number would be read as a value.
* ``status`` is "final" only if least squares converged *and* the MCMC gate passed;
  "not-converged" otherwise; "least-squares-only" when MCMC was not run.
* The chain (steps, walkers, k) and its log-probabilities go to ``chain.npz`` next to it,
  with the coordinate names; ``FitResult.load`` reads both back with ``allow_pickle=False``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gvfit.fitting.derived import Summary
from gvfit.fitting.errors import FitError

Status = str  # "final" | "not-converged" | "least-squares-only"
CHAIN_FILE = "chain.npz"
RESULT_FILE = "result.json"
SCHEMA_VERSION = "1"


@dataclass(frozen=True)
class FitResult:
    """Everything one fit produced. Reload with :meth:`load` / :meth:`from_json`."""

    model: str
    noise: dict[str, Any]
    status: Status
    parameters: dict[str, Summary]
    derived: dict[str, Summary]
    diagnostics: dict[str, Any]
    selection: dict[str, Any]
    identifiability: list[dict[str, Any]]
    advice: list[dict[str, Any]]
    predictive: dict[str, Any]
    data: dict[str, Any]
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
    """The ``lmfit.MinimizerResult`` of the least-squares stage (in memory only; None after
    reloading). Its parameters are the fitted *coordinates* (log10 G0, ...)."""

    @property
    def final(self) -> bool:
        return self.status == "final"

    # -- JSON -------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        return _finite_or_null(self._record())

    def _record(self) -> dict[str, Any]:
        return {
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
            "chain": {"file": CHAIN_FILE, "names": list(self.chain_names)}
            if self.chain is not None else None,
        }

    @classmethod
    def from_json(cls, d: dict[str, Any], chain: np.ndarray | None = None,
                  log_prob: np.ndarray | None = None) -> FitResult:
        try:
            return cls(
                model=d["model"], noise=d["noise"], status=d["status"],
                parameters={k: Summary.from_json(v) for k, v in d["parameters"].items()},
                derived={k: Summary.from_json(v) for k, v in d["derived"].items()},
                diagnostics=d["diagnostics"], selection=d.get("selection", {}),
                identifiability=d.get("identifiability", []), advice=d.get("advice", []),
                predictive=d.get("predictive", {}), data=d["data"],
                settings=d.get("settings", {}), versions=d["versions"], seed=d["seed"],
                command=d["command"], created=d["created"],
                interval_method=d.get("interval_method", "mcmc"),
                chain=chain, log_prob=log_prob,
                chain_names=tuple((d.get("chain") or {}).get("names", ())),
            )
        except KeyError as exc:
            raise FitError(f"fit-result record lacks required field {exc}") from exc

    def save(self, directory: str | Path) -> Path:
        """Write ``result.json`` (and ``chain.npz`` when there is a chain); return the json path."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        path = out / RESULT_FILE
        path.write_text(json.dumps(self.to_json(), indent=2, allow_nan=False) + "\n")
        if self.chain is not None:
            np.savez_compressed(out / CHAIN_FILE, chain=self.chain, log_prob=self.log_prob,
                                names=np.array(self.chain_names, dtype="U32"))
        return path

    @classmethod
    def load(cls, directory: str | Path) -> FitResult:
        base = Path(directory)
        path = base / RESULT_FILE if base.is_dir() else base
        d = json.loads(path.read_text())
        chain = log_prob = None
        if d.get("chain"):
            with np.load(path.parent / d["chain"]["file"], allow_pickle=False) as z:
                chain, log_prob = z["chain"], z["log_prob"]
        return cls.from_json(d, chain, log_prob)

    # -- human summary ----------------------------------------------------------------------
    def summary(self) -> str:
        from gvfit.fitting.report_text import summary_text

        return summary_text(self)


def _finite_or_null(obj: Any) -> Any:
    """Non-finite floats -> None, recursively: JSON has no NaN or infinity, and a diagnostic
    that could not be estimated (e.g. tau of a chain too short for it) is unknown, not a
    number. The gate records why it failed in its reasons."""
    if isinstance(obj, dict):
        return {k: _finite_or_null(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_or_null(v) for v in obj]
    if isinstance(obj, (float, np.floating)) and not np.isfinite(obj):
        return None
    return obj
