"""The few special functions a single-file fit needs, in numpy and the standard library.

A fit needs the normal quantile (rank-normalised R-hat and ESS), one chi-square quantile
(the stranded-walker level of the gate), ln-sum-exp (the one-branch readings' evidence) and
ln Gamma (the Student-t normalisation). scipy has them all, but importing ``scipy.special``
costs ~0.25 s of every ``gvfit fit`` (its array-API layer imports numpy's f2py and testing
modules), more than the rest of a fit's imports. Each function here is checked against
scipy's to the rounding of its algorithm in ``tests/fitting/test_special.py``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gvfit._types import Array

# Wichura (1988), algorithm AS 241 (PPND16): the normal quantile to ~1e-16 relative
_A = (
    3.387132872796366608,
    133.14166789178437745,
    1971.5909503065514427,
    13731.693765509461125,
    45921.953931549871457,
    67265.770927008700853,
    33430.575583588128105,
    2509.0809287301226727,
)
_B = (
    1.0,
    42.313330701600911252,
    687.1870074920579083,
    5394.1960214247511077,
    21213.794301586595867,
    39307.89580009271061,
    28729.085735721942674,
    5226.495278852545925,
)
_C = (
    1.42343711074968357734,
    4.6303378461565452959,
    5.7694972214606914055,
    3.64784832476320460504,
    1.27045825245236838258,
    0.24178072517745061177,
    0.0227238449892691845833,
    7.7454501427834140764e-4,
)
_D = (
    1.0,
    2.05319162663775882187,
    1.6763848301838038494,
    0.68976733498510000455,
    0.14810397642748007459,
    0.0151986665636164571966,
    5.475938084995344946e-4,
    1.05075007164441684324e-9,
)
_E = (
    6.6579046435011037772,
    5.4637849111641143699,
    1.7848265399172913358,
    0.29656057182850489123,
    0.026532189526576123093,
    0.0012426609473880784386,
    2.71155556874348757815e-5,
    2.01033439929228813265e-7,
)
_F = (
    1.0,
    0.59983220655588793769,
    0.13692988092273580531,
    0.0148753612908506148525,
    7.868691311456132591e-4,
    1.8463183175100546818e-5,
    1.4215117583164458887e-7,
    2.04426310338993978564e-15,
)


def _poly(c: tuple[float, ...], x: Array) -> Array:
    out = np.full_like(x, c[-1])
    for a in c[-2::-1]:
        out = out * x + a
    return out


def ndtri(p: Any) -> Array:
    """The standard normal quantile Phi^-1(p), elementwise (Wichura's AS 241).

    Parameters
    ----------
    p : array_like
        Probabilities in [0, 1]; 0 and 1 give -inf and inf, others NaN.

    Returns
    -------
    numpy.ndarray
        The quantiles, the shape of ``p``.
    """
    p = np.asarray(p, dtype=float)
    q = p - 0.5
    out = np.empty_like(q)
    central = np.abs(q) <= 0.425
    qc = q[central]
    r = 0.180625 - qc * qc
    out[central] = qc * _poly(_A, r) / _poly(_B, r)
    tail = ~central
    with np.errstate(divide="ignore", invalid="ignore"):
        rt = np.sqrt(-np.log(np.minimum(p[tail], 1.0 - p[tail])))
        near = rt <= 5.0
        val = np.where(near, _poly(_C, rt - 1.6) / _poly(_D, rt - 1.6), _poly(_E, rt - 5.0) / _poly(_F, rt - 5.0))
    val = np.where(rt == np.inf, np.inf, val)
    out[tail] = np.where(q[tail] < 0, -val, val)
    out[~((p >= 0) & (p <= 1))] = np.nan
    return out


def logsumexp(a: Any, axis: int | tuple[int, ...] | None = None) -> Any:
    """Ln sum exp(a) over ``axis`` (all of ``a`` when None), without overflow.

    Parameters
    ----------
    a : array_like
        The logarithms summed; -inf entries add nothing.
    axis : int, tuple of int or None, optional
        The axes summed over.

    Returns
    -------
    numpy.ndarray or float
        The result, -inf where every entry is -inf.
    """
    a = np.asarray(a, dtype=float)
    m = np.max(a, axis=axis, keepdims=True)
    m = np.where(np.isfinite(m), m, 0.0)
    with np.errstate(divide="ignore"):
        out = np.log(np.sum(np.exp(a - m), axis=axis, keepdims=True)) + m
    return np.squeeze(out, axis=axis) if axis is not None else float(out.reshape(()))


def _gamma_q(a: float, x: float) -> float:
    """The regularised upper incomplete gamma function Q(a, x) (series or continued fraction)."""
    if x <= 0.0:
        return 1.0
    ln_pre = a * math.log(x) - x - math.lgamma(a)
    if x < a + 1.0:  # the series of P(a, x)
        term = total = 1.0 / a
        ap = a
        for _ in range(1000):
            ap += 1.0
            term *= x / ap
            total += term
            if abs(term) < abs(total) * 1e-17:
                break
        return 1.0 - total * math.exp(ln_pre)
    # the continued fraction of Q(a, x) (modified Lentz)
    tiny = 1e-300
    b = x + 1.0 - a
    c = 1.0 / tiny
    d = 1.0 / b
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-16:
            break
    return math.exp(ln_pre) * h


def chi2_isf(p: float, k: float) -> float:
    """The chi-square quantile with upper tail p and k degrees of freedom (scipy's chdtri(k, p)).

    Parameters
    ----------
    p : float
        Upper-tail probability, 0 < p < 1.
    k : float
        Degrees of freedom, > 0.

    Returns
    -------
    float
        x with P(chi2_k > x) = p, to ~1e-14 relative.

    Raises
    ------
    ValueError
        For p outside (0, 1) or k <= 0.
    """
    if not (0.0 < p < 1.0) or not k > 0:
        raise ValueError(f"chi2_isf needs 0 < p < 1 and k > 0, got p = {p}, k = {k}")
    a = 0.5 * k
    lo, hi = 0.0, max(1.0, k)
    while _gamma_q(a, 0.5 * hi) > p:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):  # bisection on Q, which falls from 1 to 0
        mid = 0.5 * (lo + hi)
        if _gamma_q(a, 0.5 * mid) > p:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


def next_fast_len(n: int) -> int:
    """The smallest 2-3-5-smooth integer >= n (a length the FFT handles fastest).

    Parameters
    ----------
    n : int
        A length, >= 1.

    Returns
    -------
    int
        The smooth length.
    """
    best = 1 << max(int(n - 1).bit_length(), 0)
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best
