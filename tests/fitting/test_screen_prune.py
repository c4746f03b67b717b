"""The one-branch screen's pruned scan (gvfit.fitting.branches._pruned_scan): the same answer.

SYNTHETIC data only (gvfit.fitting.synthetic.lab_window_measurement, fixed seeds).
"""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting import branches as b
from gvfit.fitting.branch_scene import SLOW_LOG_R
from gvfit.fitting.synthetic import lab_window_measurement


@pytest.mark.parametrize("reading", ["slow", "fast", "top"])
def test_shapes_do_not_decrease_in_v(reading: str) -> None:
    # the binned bound needs h(V) = ln(G/G*) non-decreasing in V on every row the scan
    # prunes: the shapes depend on V/V* only, so one V* and 28 decades of V/V* cover every
    # V* of the box; t at the scan's nodes
    V = np.logspace(-14, 14, 56001)
    t = None if reading == "top" else np.linspace(SLOW_LOG_R[0], SLOW_LOG_R[1], b.N_T)
    vv = np.zeros(1 if t is None else t.size)
    h = b.log_shape(reading, V, vv, t)
    d = np.diff(h, axis=1)
    assert np.all(np.isfinite(h[:, V.size // 2]))
    # to rounding (a few ulp where the shape saturates), far inside the bound's slack
    assert np.all(d[np.isfinite(d)] >= -1e-3 * b._SLACK)


def _scan(m: object, reading: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    V, lnG = np.asarray(m.V, float), np.log(np.asarray(m.G, float))  # type: ignore[attr-defined]
    v = np.linspace(-3.0, 3.0, 61)
    t = np.linspace(SLOW_LOG_R[0], SLOW_LOG_R[1], 9)
    pts = np.column_stack([np.repeat(v, t.size), np.tile(t, v.size)])
    n = lnG.size
    ls = b.log_shape(reading, V, pts[:, 0], pts[:, 1])
    e = lnG[None, :] - ls
    rss = np.sum((e - e.mean(axis=1, keepdims=True)) ** 2, axis=1)
    exact = 0.5 * n * (np.log(rss / n) + 1.0 + np.log(2 * np.pi))
    if reading == "slow":
        exact = np.where(ls[:, int(np.argmax(V))] <= 0.0, exact, np.inf)
    else:
        lo = ls[:, int(np.argmin(V))]
        exact = np.where((lo >= 0.0) & (lo <= b.LN10 * pts[:, 1]), exact, np.inf)
    return pts, V, lnG, exact


@pytest.mark.parametrize("scene", ["both", "slow-only", "no-slow"])
@pytest.mark.parametrize("reading", ["slow", "fast"])
def test_floor_is_below_the_exact_profile(scene: str, reading: str) -> None:
    m = lab_window_measurement(5003, scene, n_points=900)
    pts, V, lnG, exact = _scan(m, reading)
    floor = b._rss_floor_rows(reading, V, lnG, pts)
    assert np.all(floor <= exact)
    assert np.all((floor == np.inf) <= (exact == np.inf))  # ruled out: the exact profile is +inf too


@pytest.mark.parametrize("reading", ["slow", "fast"])
def test_pruned_scan_keeps_the_three_best_rows(reading: str) -> None:
    m = lab_window_measurement(5004, "both", n_points=900)
    pts, V, lnG, exact = _scan(m, reading)
    calls: list[int] = []

    def neg(x: np.ndarray) -> np.ndarray:
        calls.append(x.shape[0])
        rows = [int(np.flatnonzero(np.all(pts == r, axis=1))[0]) for r in x]
        return exact[rows]

    f = b._pruned_scan(neg, pts, b._rss_floor_rows(reading, V, lnG, pts))
    best = np.argsort(exact, kind="stable")[:3]
    assert np.array_equal(np.argsort(f, kind="stable")[:3], best)
    assert np.array_equal(f[best], exact[best])
    assert np.all((f == exact) | (f == np.inf))
    assert sum(calls) <= pts.shape[0]


def test_bound_is_the_same_with_and_without_pruning(monkeypatch: pytest.MonkeyPatch) -> None:
    m = lab_window_measurement(5001, "both", n_points=1000)
    for reading in ("slow", "fast"):
        monkeypatch.setattr(b, "PRUNE_POINTS", 800)
        pruned = b.ln_like_bound(reading, m.V, m.G, (-3.0, 3.0), SLOW_LOG_R)
        monkeypatch.setattr(b, "PRUNE_POINTS", 10**9)
        full = b.ln_like_bound(reading, m.V, m.G, (-3.0, 3.0), SLOW_LOG_R)
        assert pruned == full


def test_unchecked_limit_gives_the_same_bits() -> None:
    # the screen's polish evaluates rows with limit_unchecked instead of g_ratio_limit
    from gvfit.model.scaling import g_ratio_limit, limit_unchecked

    rng = np.random.default_rng(7)
    V = 10.0 ** rng.uniform(-4.0, 4.0, 57)
    for _ in range(50):
        Vs = 10.0 ** rng.uniform(-3.0, 3.0, (1, 1))
        r = 10.0 ** rng.uniform(*SLOW_LOG_R, (1, 1))
        assert np.array_equal(limit_unchecked(V[None, :], Vs, Vs * r), g_ratio_limit(V[None, :], Vs, Vs * r))
