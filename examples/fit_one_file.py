"""Fit one specimen's G-V file and print w_c with its credible interval.

Usage:  python examples/fit_one_file.py [FILE] [SAMPLE_HEIGHT]
        (without FILE a labelled synthetic file is made, so the script runs as is)
Copy this and change FILE / SAMPLE_HEIGHT / OUT for your lab.
"""

import sys

from _synthetic_file import synthetic_csv

import gvfit

FILE = sys.argv[1] if len(sys.argv) > 1 else synthetic_csv()
SAMPLE_HEIGHT = sys.argv[2] if len(sys.argv) > 2 else "10 mm"  # unstrained height L
OUT = "fit-one-file"

measurement = gvfit.load(FILE, sample_height=SAMPLE_HEIGHT)  # SI arrays + provenance
result = gvfit.fit(measurement, seed=0)  # least squares, then MCMC to the convergence gate

print(result.summary())
if not result.final:  # never report a non-converged fit as a result
    sys.exit(f"fit is {result.status}: see the reasons above")

w_c = result.derived["w_c"]
print(f"transition energy w_c = {w_c.median:.4g} J/m^3, 95 % CI {w_c.ci95}")
print("saved", result.save(OUT))  # result.json (with the points) + chain.npz; reload: gvfit.FitResult.load
