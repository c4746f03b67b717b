"""Benchmarks behind ``gvfit bench``: model accuracy and speed, fitting strategies, stability.

Each module measures one thing side by side with the baseline a competent user would write
and writes JSON (and charts) under ``reports/benchmarks/``; documented figures are tied to
that output by :mod:`gvfit.bench.claims`.
"""
