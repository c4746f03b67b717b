"""Type aliases shared by every layer (imports numpy only)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
"""A float64 numpy array (the one alias of gvfit; units are given where it is used)."""
