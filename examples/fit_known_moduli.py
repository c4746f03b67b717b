"""Fit with what the lab already knows: E0 (tensile), E_inf (DMA) and the cutoff length.

Two ways to use DMA's lam = E_inf/E0:
  * fix it (trust DMA fully)            -> fix={"lam": E_inf / E0}
  * give it as a log-normal prior       -> priors={"lam": LogNormal(E_inf / E0, 0.2)}
and a known cutoff l fixes Lam = L/l. Known E0 then gives eps_c and E_inf in result.derived.

Usage:  python examples/fit_known_moduli.py [FILE]
"""

import sys

from _synthetic_file import synthetic_csv

import gvfit
from gvfit.fitting import KnownPhysical, LogNormal

FILE = sys.argv[1] if len(sys.argv) > 1 else synthetic_csv(seed=1)
E0 = 1.0e6  # Pa, rubbery modulus from a slow tensile test
E_INF = 1.0e8  # Pa, glassy modulus from DMA
CUTOFF = 1.0e-8  # m, cutoff length l (e.g. from the crack-tip radius)

m = gvfit.load(FILE, sample_height="10 mm")

# DMA as a prior (20 % scatter): the G-V data may still move lam within that
prior_fit = gvfit.fit(
    m, priors={"lam": LogNormal(E_INF / E0, 0.2)}, cutoff_length=CUTOFF, known=KnownPhysical(E0=E0), seed=0
)
print(prior_fit.summary())

# DMA trusted: lam fixed; only G0, V0 and the scatter are fitted
fixed_fit = gvfit.fit(m, fix={"lam": E_INF / E0}, cutoff_length=CUTOFF, known=KnownPhysical(E0=E0), seed=0)
for name, r in (("lam from prior", prior_fit), ("lam fixed", fixed_fit)):
    w = r.derived["w_c"]
    print(
        f"{name:15s} w_c = {w.median:.4g} J/m^3  95 % {w.ci95}  eps_c = "
        f"{r.derived['eps_c'].median:.3g}  status={r.status}"
    )
