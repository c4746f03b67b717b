"""Refit with the robust (Student-t) noise model when a point looks like an outlier.

The log-normal model lets one bad point (a slipped grip, a misread velocity) inflate the
scatter and pull the curve; Student-t with 4 degrees of freedom does not. (The default noise
model, "auto", fits the scatter of V as well; both here model the scatter of ln G only.)

Usage:  python examples/refit_robust.py [FILE]
"""

import sys

from _synthetic_file import synthetic_csv

import gvfit

FILE = sys.argv[1] if len(sys.argv) > 1 else synthetic_csv(seed=6, outliers=1)
m = gvfit.load(FILE, sample_height="10 mm")

normal = gvfit.fit(m, noise="lognormal", seed=0)
robust = gvfit.fit(m, noise="student-t", seed=0)

for name, r in (("log-normal", normal), ("Student-t", robust)):
    G_c, s = r.derived["G_c"], r.parameters["sigma"]
    print(f"{name:10s} G_c = {G_c.median:.4g} J/m^2 95 % {G_c.ci95}  scatter = {s.median:.3f}  status = {r.status}")
# the robust fit's scatter stays near the typical point-to-point scatter; a large gap
# between the two scatters is itself a sign of outliers worth checking in the lab book
