"""gvfit: fixed-grip crack-propagation data -> the exact Zener velocity-jump model.

The top level is kept light: ``import gvfit`` imports numpy only. The heavy parts
(pandas/pint loaders, lmfit/emcee fitting, matplotlib reports) are imported on first use
of :func:`gvfit.load` or :func:`gvfit.fit`.
"""

from __future__ import annotations

from typing import Any

from gvfit._version import __version__

__all__ = ["__version__", "fit", "load", "model"]


def __getattr__(name: str) -> Any:
    # Lazy attributes (PEP 562) so that ``import gvfit`` stays cheap.
    if name == "model":
        import gvfit.model as _model

        return _model
    if name == "load":
        from gvfit.data import load

        return load
    if name == "fit":
        from gvfit.fitting import fit

        return fit
    raise AttributeError(f"module 'gvfit' has no attribute {name!r}")
