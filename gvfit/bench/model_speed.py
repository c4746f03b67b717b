"""Speed against accuracy of every way gvfit can evaluate the exact relation.

For each evaluation method: the median wall time per point of ``w_ratio`` on N points spread
log-uniformly over the documented domain, and the maximum and median relative error of the
positive root and of w/w0 against 60-digit mpmath values (:mod:`gvfit.bench.reference`) on a
seeded sample of the same domain. Timings are medians over repeats, side by side in one run
(the machine is noisy; quote ratios).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

import gvfit.model as m
from gvfit.bench import reference

# The documented domain of the accuracy target (issue 2).
NU_RANGE = (1e-10, 1e16)
LAM_RANGE = (1 + 1e-6, 1e12)
LAM_BIG_RANGE = (1.0, 1e14)


@dataclass(frozen=True)
class MethodFigures:
    """One row of the speed-accuracy table."""

    method: str
    seconds_per_point: float
    max_rel_error_w: float
    median_rel_error_w: float
    max_rel_error_xi: float
    nonfinite_fraction: float
    n_timed: int
    n_accuracy: int


def domain_sample(n: int, seed: int, kv_fraction: float = 0.1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nu, lam, Lam) log-uniform over the documented domain, a fraction at lam = inf."""
    rng = np.random.default_rng(seed)
    nu = 10 ** rng.uniform(*np.log10(NU_RANGE), n)
    lam = 1 + 10 ** rng.uniform(np.log10(LAM_RANGE[0] - 1), np.log10(LAM_RANGE[1]), n)
    lam = np.where(rng.uniform(size=n) < kv_fraction, np.inf, lam)
    Lam = 10 ** rng.uniform(*np.log10(LAM_BIG_RANGE), n)
    return nu, lam, Lam


def reference_values(nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(xi_Lam, w/w0) from mpmath, as the nearest doubles."""
    xi = np.array([float(reference.cubic_roots(a, b, c)[2]) for a, b, c in zip(nu, lam, Lam, strict=True)])
    w = np.array([float(reference.w_ratio(a, b, c)) for a, b, c in zip(nu, lam, Lam, strict=True)])
    return xi, w


def median_time(fn: Callable[[], Any], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times))


def _rel_err(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        err = np.abs(got / ref - 1.0)
    return np.where(np.isfinite(err), err, np.inf)


def evaluate_methods(n_time: int, n_acc: int, repeats: int, seed: int = 1,
                     numpy_points: int = 2000) -> tuple[list[MethodFigures], dict[str, Any]]:
    """Time and check every root method of :func:`gvfit.model.w_ratio`.

    ``numpy`` (per-point ``numpy.roots``) is timed on ``numpy_points`` points only and
    scaled per point: on 10^6 points it would take minutes.
    """
    nu_t, lam_t, Lam_t = domain_sample(n_time, seed)
    nu_a, lam_a, Lam_a = domain_sample(n_acc, seed + 1)
    xi_ref, w_ref = reference_values(nu_a, lam_a, Lam_a)
    rows = []
    for method in m.ROOT_METHODS:
        k = min(numpy_points, n_time) if method == "numpy" else n_time

        def run(method: str = method, k: int = k) -> Any:
            with np.errstate(all="ignore"):
                return m.w_ratio(nu_t[:k], lam_t[:k], Lam_t[:k], method=method)

        t = median_time(run, 1 if method == "numpy" else repeats) / k
        with np.errstate(all="ignore"):
            w = m.w_ratio(nu_a, lam_a, Lam_a, method=method)  # type: ignore[arg-type]
            x = m.xi(nu_a, lam_a, Lam_a, method=method)  # type: ignore[arg-type]
        ew, ex = _rel_err(w, w_ref), _rel_err(x, xi_ref)
        rows.append(MethodFigures(method, t, float(ew.max()), float(np.median(ew)), float(ex.max()),
                                  float(np.mean(~np.isfinite(w))), k, n_acc))
    by = {r.method: r for r in rows}
    ratios = {
        "numpy_roots_over_stable": by["numpy"].seconds_per_point / by["stable"].seconds_per_point,
        "stable_over_cardano": by["stable"].seconds_per_point / by["cardano"].seconds_per_point,
    }
    return rows, ratios


def as_records(rows: list[MethodFigures]) -> list[dict[str, Any]]:
    return [asdict(r) for r in rows]


def format_table(rows: list[MethodFigures], ratios: dict[str, float]) -> str:
    lines = [f"{'method':<9} {'ns/point':>10} {'max rel err w':>14} {'median':>10} {'max rel err xi':>15} "
             f"{'non-finite':>10}"]
    for r in rows:
        lines.append(f"{r.method:<9} {r.seconds_per_point * 1e9:10.1f} {r.max_rel_error_w:14.2e} "
                     f"{r.median_rel_error_w:10.2e} {r.max_rel_error_xi:15.2e} {r.nonfinite_fraction:10.3%}")
    lines.append(f"per point, numpy.roots / stable = {ratios['numpy_roots_over_stable']:.0f}x "
                 "(target >= 100x)")
    lines.append(f"stable / vectorised paper Cardano = {ratios['stable_over_cardano']:.2f} (target <= 1.5)")
    return "\n".join(lines)
