"""What a batch fit is run with, and the up-to-date key of one dataset."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from gvfit._version import __version__
from gvfit.data.digest import sha256_json


@dataclass(frozen=True)
class FitSettings:
    """What a batch fit is run with (part of the up-to-date key).

    Attributes
    ----------
    mcmc : bool
        Sample the posterior with emcee after least squares (False: Laplace intervals only).
    seed : int
        Seed of the fit's random generator (walkers, sampler and draws).
    model : str
        The model fitted (``"zener"``, ``"kelvin-voigt"`` or ``"auto"``; see
        :func:`gvfit.fitting.api.fit`).
    noise : str
        The noise model: ``"auto"``, ``"lognormal"``, ``"errors-in-variables"`` or
        ``"student-t"`` (see :func:`gvfit.fitting.api.fit`).
    min_steps : int
        Fewest MCMC steps per walker; the sampler then extends to the convergence gate.
    max_steps : int
        Most MCMC steps per walker.
    report : bool
        Write each dataset's HTML report next to its result.
    guidance : dict of str to float or None
        Keyword arguments of :func:`gvfit.report.write_report` (target G_c, service loads,
        E0, wave speed, density; SI units).
    load : dict
        Keyword arguments of :func:`gvfit.data.load` (read options and metadata), plain
        JSON values: they are part of the up-to-date key.
    """

    mcmc: bool = True
    seed: int = 0
    model: str = "zener"
    noise: str = "auto"
    min_steps: int = 1500
    max_steps: int = 30000
    report: bool = True
    guidance: dict[str, float | None] = field(default_factory=dict)
    load: dict[str, Any] = field(default_factory=dict)

    def fit_kwargs(self) -> dict[str, object]:
        """Keyword arguments of :func:`gvfit.fitting.api.fit`."""
        return {
            "mcmc": self.mcmc,
            "seed": self.seed,
            "model": self.model,
            "noise": self.noise,
            "min_steps": self.min_steps,
            "max_steps": self.max_steps,
        }


def task_key(sha256: str, formulation: str | None, settings: FitSettings) -> str:
    """The up-to-date key: data hash + formulation + settings + gvfit version.

    Parameters
    ----------
    sha256 : str
        SHA-256 of the data file.
    formulation : str or None
        The formulation fitted, for one of a long-format file.
    settings : FitSettings
        The fit settings (empty load options are left out, so older keys stay valid).

    Returns
    -------
    str
        Hex SHA-256 of the canonical JSON of the four.
    """
    s = asdict(settings)
    if not s["load"]:
        del s["load"]  # keys of results fitted before the option existed stay valid
    return sha256_json({"sha256": sha256, "formulation": formulation, "settings": s, "gvfit": __version__})
