"""The fast reading at finite lam: its curve against the exact relation, and what it reads."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from gvfit.fitting import branches
from gvfit.fitting.selection import jump_in_data
from gvfit.model import nu_of_w, w_ratio


def _exact(V: np.ndarray, v2: float, t: float, lam: float) -> np.ndarray:
    """ln(G/G_c) from Theorem 1 in the user's parameters: G_c = lam G0, V1 = sqrt(lam) V0, V2 = sqrt(Lam) V0."""
    V1, V2 = 10.0 ** (v2 - t), 10.0**v2
    V0 = V1 / np.sqrt(lam)
    Lam = (V2 / V0) ** 2
    return np.log(w_ratio(V / V0, lam, Lam)) - np.log(lam)


@pytest.mark.parametrize("lam", [101.0, 1001.0, 1e4])
@pytest.mark.parametrize("t", [1.0, 2.5])
def test_fast_reading_curve_is_the_exact_relation_at_finite_lam(lam, t):
    """log_shape_lam is Theorem 1 in the reading's coordinates (rounding only), and the grid's
    table interpolates it within X_STEP^2/8 times its largest curvature."""
    V = np.geomspace(10.0 ** (-t - 0.5), 10.0 ** (t + 1.5), 400)  # V2 = 1: floor to G_inf
    tau = np.log10(lam - 1.0)
    got = branches.log_shape_lam(V, np.array([0.0]), np.array([t]), np.array([tau]))[0]
    want = _exact(V, 0.0, t, lam)
    assert np.max(np.abs(got - want)) < 1e-12 * max(1.0, float(np.max(np.abs(want))))
    # the table: x = log10(V/V2) nodes every X_STEP decades, linear in between
    table = branches._FastTable(np.array([t]), np.log10(V), (-0.5, 0.5))
    v2 = np.array([-0.3, 0.0, 0.27])  # V* off the nodes
    tab = table.shape(np.log10(V), v2, np.zeros(v2.size, dtype=int), float(tau))
    ref = np.vstack([_exact(V, float(x), t, lam) for x in v2])
    xf = np.linspace(-t - 1.0, t + 2.0, 30001)
    sf = branches.log_shape_lam(10.0**xf, np.array([0.0]), np.array([t]), np.array([tau]))[0]
    curv = float(np.max(np.abs(np.diff(sf, 2)))) / (xf[1] - xf[0]) ** 2  # per decade^2
    tol = branches.X_STEP**2 / 8.0 * curv * 1.05
    assert tol < 3e-4  # far below the 3 % scatter of the least noisy lab data
    assert np.max(np.abs(tab - ref)) < tol


def test_fast_reading_at_finite_lam_tends_to_the_scaling_limit_like_one_over_lam():
    """At fixed G_c, V1, V2 the exact curve approaches log_shape("fast", t) as 1/lam; at lab
    values of lam the distance at the top of a fast window is far above the scatter."""
    t = 1.5
    w = np.geomspace(1.1, 30.0, 30)
    lim_V = np.geomspace(0.3, 40.0, 200)
    lim = branches.log_shape("fast", lim_V, np.array([0.0]), np.array([t]))[0]
    d = []
    for lam in (1e5, 1e6):
        ex = branches.log_shape_lam(lim_V, np.array([0.0]), np.array([t]), np.array([np.log10(lam - 1)]))[0]
        d.append(float(np.max(np.abs(ex - lim)[lim <= np.log(30.0)])))
    assert d[0] / d[1] == pytest.approx(10.0, rel=0.02)
    # lam = 130, a lab value: the top of the window (30 G_c) sits well below the limit
    lam = 130.0
    nu = np.asarray(nu_of_w(w * lam, lam, lam * 10 ** (2 * t)))
    V = nu * 10.0**-t / np.sqrt(lam)  # V0 = V1/sqrt(lam), V2 = 1
    gap = branches.log_shape("fast", V, np.array([0.0]), np.array([t]))[0] - np.log(w)
    assert gap[-1] > 0.2


def _window(lam: float, sigma: float, seed: int) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float]]:
    """SYNTHETIC fast-branch window, 1.1-30 G_c, exact relation, lognormal scatter in G."""
    rng = np.random.default_rng(seed)
    G0, V0, Lam = 5.0, 1e-6, lam * 10**8.0
    r = np.geomspace(1.1, 30.0, 30) * lam
    V = V0 * np.asarray(nu_of_w(r, lam, Lam))
    G = G0 * r * np.exp(sigma * rng.standard_normal(r.size))
    return V, G, (np.log10(lam * G0), np.log10(np.sqrt(Lam) * V0), np.log10(lam - 1.0))


def test_fast_reading_with_lam_holds_the_truth_where_the_limit_misplaces_V2():
    """lam = 150: the limit reading bends the top of the window by moving V2 and G_c; with
    lam on the grid the 95 % intervals of G_c, V2 and lam hold the truth."""
    V, G, truth = _window(150.0, 0.03, 7)
    box = ((-3.0, 14.0), (-12.0, 10.0), (-4.0, 0.48))
    rng = np.random.default_rng(0)
    lim = branches.branch_posterior("fast", V, G, np.zeros(V.size), *box, rng, box_t=(0.5, 8.0))
    fin = branches.branch_posterior(
        "fast", V, G, np.zeros(V.size), *box, rng, box_t=(0.5, 8.0), box_tau=(-2.0, 8.0), lam_support=(14.0, -12.0, 3.0)
    )
    assert fin.resolved
    for j, k in ((0, 0), (1, 1), (4, 2)):
        lo, hi = np.quantile(fin.samples[:, j], [0.025, 0.975])
        assert lo <= truth[k] <= hi
    err_lim = abs(float(np.median(lim.samples[:, 1])) - truth[1])
    err_fin = abs(float(np.median(fin.samples[:, 1])) - truth[1])
    assert err_fin < 0.5 * err_lim
    assert fin.ln_like_max > lim.ln_like_max + 3.0  # the data see lam
    assert fin.ln_evidence > lim.ln_evidence


def _obj(V: np.ndarray, G: np.ndarray) -> SimpleNamespace:
    return SimpleNamespace(model="zener", data=SimpleNamespace(V=V, G=G))


def test_jump_line_quotes_what_every_reading_agrees_on_not_a_mixture_median():
    """Draws mixing a reading with the jump below the data (weight 0.6) and one with it above
    (0.4): the line gives each side's weight and bound, no velocity of the mixture."""
    rng = np.random.default_rng(0)
    obj = _obj(np.geomspace(1e-4, 1e-3, 10), np.geomspace(1.0, 5.0, 10))
    k = 4000
    below = rng.random(k) < 0.6
    vs = np.where(below, 1e-7, 1e-2) * np.exp(0.1 * rng.standard_normal(k))
    ve = np.where(below, 1e-5, 1e-1) * np.exp(0.1 * rng.standard_normal(k))
    gc = np.full(k, 3.0)  # inside the data: no G_c line
    (line,) = jump_in_data(obj, gc, vs, ve)
    assert line.name == "V_jump" and line.status == "extrapolated"
    assert "readings disagree" in line.message
    assert f"weight {np.mean(below):.2f}" in line.message and f"weight {1 - np.mean(below):.2f}" in line.message
    q_end = float(np.quantile(ve[below], 0.975))
    q_start = float(np.quantile(vs[~below], 0.025))
    assert f"V_jump_end < {q_end:.3g}" in line.message and f"V_jump_start > {q_start:.3g}" in line.message
    mixed = f"{float(np.median(vs)):.3g} .. {float(np.median(ve)):.3g}"
    assert mixed not in line.message
    # one side only: its bound; the jump inside the data: no line
    (one,) = jump_in_data(obj, gc, vs[below], ve[below])
    assert "below them: V_jump_end <" in one.message
    assert jump_in_data(obj, gc, np.full(k, 2e-4), np.full(k, 5e-4)) == []


def test_screen_bound_with_lam_is_at_least_the_grid_best():
    """The pre-screen's bound for the fast reading with lam (sigma profiled in closed form, a
    scan and a 3-d polish) is not below the grid's best ln likelihood (sigma on its grid)."""
    V, G, _ = _window(150.0, 0.03, 7)
    box = ((-3.0, 14.0), (-12.0, 10.0), (-4.0, 0.48))
    grid = branches.branch_posterior(
        "fast", V, G, np.zeros(V.size), *box, np.random.default_rng(0), box_t=(0.5, 8.0), box_tau=(-2.0, 8.0)
    )
    bound = branches.ln_like_bound("fast", V, G, box[1], (0.5, 8.0), (-2.0, 8.0))
    assert bound >= grid.ln_like_max - 1e-6
    assert bound - grid.ln_like_max < 0.5  # and close to it: the grid's sigma spacing is ~0.03 decades
