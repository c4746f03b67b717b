"""Generate high-precision reference values for gvfit.model (run: python tests/cases/generate_model_cases.py).

The values come from gvfit.bench.reference (mpmath.polyroots at 60 digits, each root
checked against the cubic's residual and Lemma 1), which shares no code with the model's
algorithms. Inputs are exact binary doubles (written with repr); outputs are the doubles
nearest to the 60-digit values (error <= 0.5 ulp).

Output: tests/cases/model_reference.json.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath as mp
import numpy as np

from gvfit.bench.reference import DPS, cubic_roots, w_ratio

SEED = 20261213
HERE = Path(__file__).resolve().parent

NU_GRID = [0.0] + [float(x) for x in np.logspace(-10, 16, 27)]
LAM_GRID = [1 + 1e-6, 1 + 1e-3, 1.5, 2.0, 10.0, 1e2, 1e3, 1e4, 1e6, 1e9, 1e12, float("inf")]
LAM_BIG_GRID = [1.0, 10.0, 1e3, 1e6, 1e9, 1e12, 1e14]


def main() -> None:
    rng = np.random.default_rng(SEED)
    points = [(nu, lam, Lam) for nu in NU_GRID for lam in LAM_GRID for Lam in LAM_BIG_GRID]
    n_random = 1500
    nus = 10 ** rng.uniform(-10, 16, n_random)
    lams = np.where(rng.uniform(size=n_random) < 0.1, np.inf, 1 + 10 ** rng.uniform(-6, 12, n_random))
    Lams = 10 ** rng.uniform(0, 14, n_random)
    points += [(float(a), float(b), float(c)) for a, b, c in zip(nus, lams, Lams, strict=True)]
    rows = []
    for nu, lam, Lam in points:
        neg1, neg2, pos = cubic_roots(nu, lam, Lam)
        rows.append(
            {
                "nu": repr(nu),
                "lam": repr(lam),
                "Lam": repr(Lam),
                "xi_pos": float(pos),
                "xi_neg1": float(neg1),
                "xi_neg2": float(neg2),
                "xi1": float(cubic_roots(nu, lam, 1.0)[2]),
                "w_ratio": float(w_ratio(nu, lam, Lam)),
            }
        )
    out = {
        "source": f"tests/cases/generate_model_cases.py, mpmath {mp.__version__} at {DPS} digits, seed {SEED}",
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
