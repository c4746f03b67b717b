"""Posterior draws for the report modules.

Computed in :mod:`gvfit.fitting.draws` (statistics live with the fit; this layer only renders
them).
"""

from gvfit.fitting.draws import Draws, chain_draws, draws_for, lognormal_from_summary
from gvfit.fitting.priors import Array

__all__ = ["Array", "Draws", "chain_draws", "draws_for", "lognormal_from_summary"]
