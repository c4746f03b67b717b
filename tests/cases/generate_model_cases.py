"""Generate high-precision reference values for gvfit.model (run: python tests/cases/generate_model_cases.py).

Independent of gvfit's algorithms: the cubic g(xi) = xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam
is solved with mpmath.polyroots at 60 significant digits (plus 600 guard bits, for
coefficients spanning 1e-10 .. 1e66), every root is checked against the cubic's residual and
the Lemma-1 bracket, and w/w0 follows Theorem 1 in the same precision. Inputs are exact
binary doubles (written with repr), so s = 1/(lam-1) is formed exactly in mpmath, not
rounded; outputs are the doubles nearest to the 60-digit values (error <= 0.5 ulp).

Output: tests/cases/model_reference.json.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath as mp
import numpy as np

mp.mp.dps = 60
SEED = 20261213
HERE = Path(__file__).resolve().parent

NU_GRID = [0.0] + [float(x) for x in np.logspace(-10, 16, 27)]
LAM_GRID = [1 + 1e-6, 1 + 1e-3, 1.5, 2.0, 10.0, 1e2, 1e3, 1e4, 1e6, 1e9, 1e12, float("inf")]
LAM_BIG_GRID = [1.0, 10.0, 1e3, 1e6, 1e9, 1e12, 1e14]


def cubic_roots(nu: float, lam: float, Lam: float) -> tuple[mp.mpf, mp.mpf, mp.mpf]:
    """(neg1, neg2, pos) of g_Lam, 60 digits."""
    nu_m, Lam_m = mp.mpf(nu), mp.mpf(Lam)
    s = mp.mpf(0) if lam == float("inf") else 1 / (mp.mpf(lam) - 1)
    if nu == 0.0:
        r = mp.sqrt(Lam_m)
        return (-r, mp.mpf(0), r)
    if s == 0:
        d = mp.sqrt(nu_m**2 + 4 * Lam_m)
        return (-(nu_m + d) / 2, mp.mpf(0), (d - nu_m) / 2)
    coeffs = [1, (1 + s) * nu_m, -Lam_m, -s * nu_m * Lam_m]
    rts = mp.polyroots(coeffs[::-1], maxsteps=500, extraprec=600, asc=True)
    re = sorted(mp.re(x) for x in rts)
    for x in rts:
        assert abs(mp.im(x)) <= mp.mpf(10) ** -40 * (1 + abs(x)), (nu, lam, Lam, x)
    g = lambda x: x**3 + coeffs[1] * x**2 + coeffs[2] * x + coeffs[3]  # noqa: E731
    scale = lambda x: abs(x) ** 3 + abs(coeffs[1]) * x**2 + abs(coeffs[2] * x) + abs(coeffs[3])  # noqa: E731
    for x in re:
        assert abs(g(x)) <= mp.mpf(10) ** -50 * scale(x), (nu, lam, Lam, x)
    pos = re[2]
    assert mp.sqrt(Lam_m / (1 + 1 / s)) < pos <= mp.sqrt(Lam_m), (nu, lam, Lam)
    assert re[0] <= re[1] < 0
    return (re[0], re[1], pos)


def w_ratio(nu: float, lam: float, Lam: float) -> mp.mpf:
    nu_m, Lam_m = mp.mpf(nu), mp.mpf(Lam)
    s = mp.mpf(0) if lam == float("inf") else 1 / (mp.mpf(lam) - 1)
    xi1 = cubic_roots(nu, lam, 1.0)[2]
    xiL = cubic_roots(nu, lam, Lam)[2]
    sLP = s * Lam_m / (xi1 * xiL)
    num = nu_m * (1 + s + sLP) + xi1 + xiL
    den = nu_m * (1 + s * Lam_m + sLP) + Lam_m * xi1 + xiL
    return Lam_m * (num / den) ** 2


def main() -> None:
    rng = np.random.default_rng(SEED)
    points = [(nu, lam, Lam) for nu in NU_GRID for lam in LAM_GRID for Lam in LAM_BIG_GRID]
    n_random = 1500
    nus = 10 ** rng.uniform(-10, 16, n_random)
    lams = np.where(rng.uniform(size=n_random) < 0.1, np.inf,
                    1 + 10 ** rng.uniform(-6, 12, n_random))
    Lams = 10 ** rng.uniform(0, 14, n_random)
    points += [(float(a), float(b), float(c)) for a, b, c in zip(nus, lams, Lams, strict=True)]
    rows = []
    for nu, lam, Lam in points:
        neg1, neg2, pos = cubic_roots(nu, lam, Lam)
        rows.append({
            "nu": repr(nu), "lam": repr(lam), "Lam": repr(Lam),
            "xi_pos": float(pos), "xi_neg1": float(neg1), "xi_neg2": float(neg2),
            "xi1": float(cubic_roots(nu, lam, 1.0)[2]),
            "w_ratio": float(w_ratio(nu, lam, Lam)),
        })
    out = {
        "source": f"tests/cases/generate_model_cases.py, mpmath {mp.__version__} at {mp.mp.dps} digits, seed {SEED}",
        "columns": {
            "nu, lam, Lam": "inputs, repr() of exact doubles",
            "xi_pos, xi_neg1, xi_neg2": "roots of g_Lam (Supplement Eq. def:gLambda), nearest doubles",
            "xi1": "positive root at Lam = 1",
            "w_ratio": "w/w0 (main-text Eq. Result-Zener), nearest double",
        },
        "rows": rows,
    }
    (HERE / "model_reference.json").write_text(json.dumps(out, indent=0) + "\n")
    print(f"wrote {len(rows)} reference points")


if __name__ == "__main__":
    main()
