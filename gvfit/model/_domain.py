"""Argument checks shared by the model functions.

One place for the model's domain rules, so that every public function rejects the same
inputs with the same words: nu >= 0, 1 < lam <= inf, 1 <= Lam < inf. NaN is not an error:
it propagates to the output, as in numpy, so that a masked or missing value stays visible.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gvfit._types import Array
from gvfit.errors import ModelDomainError


def as_float(x: ArrayLike, name: str) -> Array:
    """Return ``x`` as a float64 array; complex or non-numeric input is a TypeError."""
    arr = np.asarray(x)
    if arr.dtype.kind == "c":
        raise TypeError(f"{name} must be real, got complex dtype {arr.dtype}")
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be a real number or array of numbers, got dtype {arr.dtype}")
    return arr.astype(np.float64, copy=False)


def _first_bad(arr: Array, bad: NDArray[np.bool_]) -> str:
    idx = np.argwhere(bad)[0]
    where = "" if arr.ndim == 0 else f" at index {tuple(int(i) for i in idx)}"
    return f"{arr[tuple(idx)]!r}{where}"


def check_nu(nu: ArrayLike) -> Array:
    """Dimensionless crack velocity nu = V/V0: must be >= 0 (inf allowed: the nu -> inf limit)."""
    arr = as_float(nu, "nu")
    bad = arr < 0
    if bad.any():
        raise ModelDomainError(f"nu = V/V0 must be >= 0, got {_first_bad(arr, bad)}")
    return arr


def check_lam(lam: ArrayLike) -> Array:
    """Modulus ratio lam = E_inf/E0: must be > 1; lam = inf is the Kelvin-Voigt limit."""
    arr = as_float(lam, "lam")
    bad = arr <= 1
    if bad.any():
        raise ModelDomainError(
            f"lam = E_inf/E0 must be > 1 (lam = inf is the Kelvin-Voigt limit), got {_first_bad(arr, bad)}"
        )
    return arr


def check_Lam(Lam: ArrayLike) -> Array:
    """Length ratio Lam = L/l: must be finite and >= 1."""
    arr = as_float(Lam, "Lam")
    bad = (arr < 1) | np.isinf(arr)
    if bad.any():
        raise ModelDomainError(f"Lam = L/l must be finite and >= 1, got {_first_bad(arr, bad)}")
    return arr


def s_of_lam(lam: Array) -> Array:
    """Modulus ratio s = E0/E1 = 1/(lam - 1) of the Zener element.

    Exact for lam near 1: lam - 1 is computed without rounding there (Sterbenz).

    Parameters
    ----------
    lam : array_like
        Modulus ratio lam = E_inf/E0 (dimensionless, > 1).

    Returns
    -------
    ndarray
        s (dimensionless); 0 at lam = inf (the Kelvin-Voigt limit).
    """
    with np.errstate(divide="ignore"):
        return 1.0 / (lam - 1.0)
