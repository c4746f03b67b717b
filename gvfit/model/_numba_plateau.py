"""numba source of the jet arithmetic of :func:`gvfit.model.plateau.log_slope_curvature`.

Imported only by :func:`gvfit.model.plateau._compiled_jets`. One loop over the points: the
two roots' jets (three chord steps each, :func:`gvfit.model.plateau._root_jet`) and
Theorem 1's numerator and denominator as jets, with every operation of the numpy version in
the same order (sums left to right from 0.0, as Python's ``sum``): the same bits, without
the ~100 array passes over (draws x grid) temporaries that the numpy version makes (0.3 s
for the 2000 draws x 70 grid points of a fit's jump probability).
"""

from __future__ import annotations

import numpy as np
from numba import njit, types


@njit(error_model="numpy", inline="always")
def _root_jet(x0: float, nu: float, s: float, L: float) -> tuple[float, float, float]:  # noqa: N803
    """plateau._root_jet at one point (nu's jet is (nu, nu, nu))."""
    c = 1.0 + s
    A0, A1, A2 = c * nu, c * nu, c * nu
    cb = s * L
    B0, B1, B2 = cb * nu, cb * nu, cb * nu
    chord = 2.0 * x0 * x0 + A0 * x0 + (0.0 if B0 == 0.0 else B0 / x0)
    y0, y1, y2 = x0, 0.0, 0.0
    mL = -L
    for _ in range(3):
        # x2 = _mul(x, x)
        s0 = y0 * y0
        s1 = y0 * y1 + y1 * y0
        s2 = y0 * y2 + 2.0 * y1 * y1 + y2 * y0
        # _mul(x2, x) and _mul(A, x2) without their values (the value stays the float root)
        a1 = s0 * y1 + s1 * y0
        a2 = s0 * y2 + 2.0 * s1 * y1 + s2 * y0
        b1 = A0 * s1 + A1 * s0
        b2 = A0 * s2 + 2.0 * A1 * s1 + A2 * s0
        # _add(..., _scale(-L, x), _scale(-1, B)): Python's sum, from 0
        g1 = 0.0 + a1 + b1 + mL * y1 + -1.0 * B1
        g2 = 0.0 + a2 + b2 + mL * y2 + -1.0 * B2
        y1 = y1 - g1 / chord
        y2 = y2 - g2 / chord
    return y0, y1, y2


@njit(cache=True, error_model="numpy")
def slope_curvature(nu, s, Lam, x1, xL, slope, curv):  # type: ignore[no-untyped-def]  # noqa: ANN001, ANN201, N803
    """log_slope_curvature's (slope, curv) from the float roots, into ``slope`` and ``curv``."""
    for i in range(nu.size):
        n, si, La = nu[i], s[i], Lam[i]
        p0, p1, p2 = _root_jet(x1[i], n, si, 1.0)
        r0, r1, r2 = _root_jet(xL[i], n, si, La)
        # q = _div(_scale(s Lam, nu), _mul(j1, jL))
        c2 = si * La
        a0, a1, a2 = c2 * n, c2 * n, c2 * n
        d0 = p0 * r0
        d1 = p0 * r1 + p1 * r0
        d2 = p0 * r2 + 2.0 * p1 * r1 + p2 * r0
        q0 = a0 / d0
        q1 = (a1 - q0 * d1) / d0
        q2 = (a2 - 2.0 * q1 * d1 - q0 * d2) / d0
        c = 1.0 + si
        N0 = 0.0 + c * n + q0 + p0 + r0
        N1 = 0.0 + c * n + q1 + p1 + r1
        N2 = 0.0 + c * n + q2 + p2 + r2
        e = 1.0 + si * La
        D0 = 0.0 + e * n + q0 + La * p0 + r0
        D1 = 0.0 + e * n + q1 + La * p1 + r1
        D2 = 0.0 + e * n + q2 + La * p2 + r2
        n1, e1 = N1 / N0, D1 / D0
        slope[i] = 2.0 * (n1 - e1)
        curv[i] = 2.0 * ((N2 / N0 - n1 * n1) - (D2 / D0 - e1 * e1))
    return 0


_A = types.Array(types.float64, 1, "C")
_RO = types.Array(types.float64, 1, "C", readonly=True)
SIGNATURE = types.int64(_RO, _RO, _RO, _RO, _RO, _A, _A)
"""The one signature :func:`slope_curvature` is compiled for (inputs read-only C arrays)."""

_ = np  # numpy is numba's array type here
