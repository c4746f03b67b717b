"""High-precision reference values for the model, computed with mpmath.

Independent of gvfit's algorithms: the cubic g(xi) = xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam
is solved with ``mpmath.polyroots`` at 60 significant digits (plus 600 guard bits, for
coefficients spanning 1e-10 .. 1e66); every root is checked against the cubic's residual and
the Lemma-1 bracket, and w/w0 follows Theorem 1 in the same precision. Inputs are exact binary
doubles, so s = 1/(lam-1) is formed exactly, not rounded.

Used by the committed test-case generator (``tests/cases/generate_model_cases.py``) and by
``gvfit bench`` for the speed-accuracy charts.
"""

from __future__ import annotations

import mpmath as mp

DPS = 60


def _s(lam: float) -> mp.mpf:
    return mp.mpf(0) if lam == float("inf") else 1 / (mp.mpf(lam) - 1)


def cubic_roots(nu: float, lam: float, Lam: float) -> tuple[mp.mpf, mp.mpf, mp.mpf]:
    """(neg1, neg2, pos) of g_Lam at DPS digits.

    Parameters
    ----------
    nu : float
        Crack velocity V/V0 >= 0, dimensionless.
    lam : float
        E_inf/E0 > 1 (inf for Kelvin-Voigt), dimensionless.
    Lam : float
        The cubic's L/l (1 for g_1), dimensionless.

    Returns
    -------
    tuple of mpmath.mpf
        The two negative roots (increasing) and the positive root. Where the cubic degenerates
        to a quadratic (nu = 0 or Kelvin-Voigt) the middle entry is 0.

    Raises
    ------
    ArithmeticError
        When a root is complex, does not satisfy the cubic to 1e-50 relative, or violates
        the bracket of Lemma 1.
    """
    with mp.workdps(DPS):
        nu_m, Lam_m = mp.mpf(nu), mp.mpf(Lam)
        s = _s(lam)
        if nu == 0.0:
            r = mp.sqrt(Lam_m)
            return (-r, mp.mpf(0), r)
        if s == 0:
            d = mp.sqrt(nu_m**2 + 4 * Lam_m)
            return (-(nu_m + d) / 2, mp.mpf(0), (d - nu_m) / 2)
        coeffs = [1, (1 + s) * nu_m, -Lam_m, -s * nu_m * Lam_m]
        rts = mp.polyroots(coeffs[::-1], maxsteps=500, extraprec=600, asc=True)
        for x in rts:
            if abs(mp.im(x)) > mp.mpf(10) ** -40 * (1 + abs(x)):
                raise ArithmeticError(f"complex root at nu={nu!r}, lam={lam!r}, Lam={Lam!r}: {x}")
        re = sorted(mp.re(x) for x in rts)

        def g(x: mp.mpf) -> mp.mpf:
            return x**3 + coeffs[1] * x**2 + coeffs[2] * x + coeffs[3]

        def scale(x: mp.mpf) -> mp.mpf:
            return abs(x) ** 3 + abs(coeffs[1]) * x**2 + abs(coeffs[2] * x) + abs(coeffs[3])

        for x in re:
            if abs(g(x)) > mp.mpf(10) ** -50 * scale(x):
                raise ArithmeticError(f"inaccurate root at nu={nu!r}, lam={lam!r}, Lam={Lam!r}")
        pos = re[2]
        if not (mp.sqrt(Lam_m / (1 + 1 / s)) < pos <= mp.sqrt(Lam_m) and re[0] <= re[1] < 0):
            raise ArithmeticError(f"roots violate Lemma 1 at nu={nu!r}, lam={lam!r}, Lam={Lam!r}")
        return (re[0], re[1], pos)


def w_ratio(nu: float, lam: float, Lam: float) -> mp.mpf:
    """w/w0 (main-text Eq. Result-Zener) at DPS digits.

    Parameters
    ----------
    nu : float
        Crack velocity V/V0 >= 0, dimensionless.
    lam : float
        E_inf/E0 > 1 (inf for Kelvin-Voigt), dimensionless.
    Lam : float
        L/l > 1, dimensionless.

    Returns
    -------
    mpmath.mpf
        The applied energy density w/w0 (dimensionless).

    Raises
    ------
    ArithmeticError
        From :func:`cubic_roots`.
    """
    with mp.workdps(DPS):
        nu_m, Lam_m = mp.mpf(nu), mp.mpf(Lam)
        s = _s(lam)
        xi1 = cubic_roots(nu, lam, 1.0)[2]
        xiL = cubic_roots(nu, lam, Lam)[2]
        sLP = s * Lam_m / (xi1 * xiL)
        num = nu_m * (1 + s + sLP) + xi1 + xiL
        den = nu_m * (1 + s * Lam_m + sLP) + Lam_m * xi1 + xiL
        return Lam_m * (num / den) ** 2
