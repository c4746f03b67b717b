"""gvfit: fixed-grip crack-propagation data -> the exact Zener velocity-jump model.

>>> import gvfit
>>> m = gvfit.load("A.csv", sample_height="10 mm")     # a file, or a pandas DataFrame
>>> r = gvfit.fit(m)                                   # FitResult; NotFinalWarning if not final
>>> r.draws("G_c"), r.predict([1e-6, 1e-3]), r.to_frame(), r.plot()
>>> gvfit.compare({"A": r, "B": gvfit.fit(gvfit.load("B.csv"))}).to_frame()

The top level is kept light: ``import gvfit`` imports numpy only. The heavy parts
(pandas/pint loaders, lmfit/emcee fitting, matplotlib reports) are imported on first use.
"""

from __future__ import annotations

from typing import Any

from gvfit._version import __version__

# name -> (module, attribute); imported on first access (PEP 562)
_LAZY = {
    "fit": ("gvfit.fitting.front", "fit"),
    "load": ("gvfit.data.loader", "load"),
    "FitResult": ("gvfit.fitting.result", "FitResult"),
    "compare": ("gvfit.fitting.compare", "compare"),
    "Comparison": ("gvfit.fitting.compare", "Comparison"),
    "lmfit_model": ("gvfit.fitting.lmfit_model", "lmfit_model"),
    "NotFinalWarning": ("gvfit.fitting.errors", "NotFinalWarning"),
    "FitError": ("gvfit.fitting.errors", "FitError"),
    "DataError": ("gvfit.data.problems", "DataError"),
    "GvfitError": ("gvfit.errors", "GvfitError"),
    "KnownPhysical": ("gvfit.fitting.derived", "KnownPhysical"),
    "LogNormal": ("gvfit.fitting.priors", "LogNormal"),
    "model": ("gvfit.model", None),
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'gvfit' has no attribute {name!r}")
    import importlib

    module, attr = _LAZY[name]
    mod = importlib.import_module(module)
    value = mod if attr is None else getattr(mod, attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    # the public API, loaded or not (tab completion and dir() show what a user may call)
    return sorted(__all__)
