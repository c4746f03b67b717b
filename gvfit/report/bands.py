"""Best-fit curve and predictive bands for the plots.

Computed in :mod:`gvfit.fitting.predict` (statistics live with the fit; this layer only draws
them).
"""

from gvfit.fitting.predict import Prediction as Bands
from gvfit.fitting.predict import best_fit, best_fit_G, model_G
from gvfit.fitting.predict import predict as predictive_bands

__all__ = ["Bands", "best_fit", "best_fit_G", "model_G", "predictive_bands"]
