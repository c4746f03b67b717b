"""Rival readings sampled basin by basin and combined by evidence (gvfit.fitting.basins).

A two-mode target with known mode weights stands in for the model: the sampler runs on any
object with the Objective's sampling methods (no ``_fused``), so the weights and the
combined draws can be checked against the exact answer.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from gvfit.fitting.basins import DROP_WEIGHT, Basin, basins_of, combine, run_basin, weights

# two normal modes in (log10 G_c, b); exact weights W_TRUE (the box holds both to ~1e-30)
M = np.array([[1.0, 0.0], [4.0, 1.0]])
SD = np.array([[0.1, 0.3], [0.2, 0.15]])


class _TwoModes:
    names = ("G_c", "b")
    system = "native"
    nfree = 2

    def __init__(self, w: float) -> None:
        self.w = np.array([w, 1.0 - w])
        self.lower = np.array([-2.0, -5.0])
        self.upper = np.array([7.0, 5.0])

    def physical(self, x):
        x = np.atleast_2d(x)
        return {"G_c": 10.0 ** x[:, 0], "b": x[:, 1]}

    def log_posterior(self, x):
        x = np.atleast_2d(np.asarray(x, dtype=float))
        z = (x[:, None, :] - M[None]) / SD[None]
        comp = np.log(self.w)[None] - 0.5 * np.sum(z * z, axis=2) - np.sum(np.log(SD), axis=1)[None]
        lp = np.logaddexp.reduce(comp, axis=1)
        inside = np.all((x >= self.lower) & (x <= self.upper), axis=1)
        return np.where(inside, lp, -np.inf)


def _runs(w: float, seed: int):
    obj = _TwoModes(w)
    rng = np.random.default_rng(seed)
    groups = basins_of([(10.0, 0.0), (1e4, 1.0)], g_max=100.0)

    def start(sl):  # draws around both optima; those in the slice are kept
        x = (M[None] + 0.5 * SD[None] * rng.standard_normal((400, 2, 2))).reshape(-1, 2)
        return x[sl.inside(x)][:48]

    return obj, [run_basin(obj, b, start, rng, 4, 600, 8000, None) for b in groups]  # type: ignore[arg-type]


def test_basins_partition_the_axis_and_merge_the_threshold_reading():
    """Optima above the largest G are one reading (the data do not see G_c there); the cuts
    are geometric midpoints between neighbouring basins."""
    b = basins_of([(8153.0, 0.0), (137.0, 0.2), (21768.0, 0.3)], g_max=4849.0)
    assert [x.optima for x in b] == [(137.0,), (8153.0, 21768.0)]
    assert b[0].lo == -np.inf and b[1].hi == np.inf
    assert b[0].hi == b[1].lo == pytest.approx(0.5 * (np.log10(137.0) + np.log10(8153.0)), rel=1e-15)
    assert [x.threshold for x in b] == [False, True]
    # within the data range, distinct optima stay distinct basins
    assert len(basins_of([(100.0, 0.0), (300.0, 1.0)], g_max=1e4)) == 2


@pytest.mark.parametrize("w_true", [0.3, 0.9])
def test_weights_match_the_exact_ones_within_their_error(w_true):
    """Bridge-sampling weights of each slice against the exact mode weights: within 4 of their
    standard errors, and those errors are small enough for the weights to count as determined.
    The combined draws put the same fraction in each mode and their 95 % interval of G_c
    spans both readings."""
    obj, runs = _runs(w_true, seed=3)
    assert all(r.run.gate.passed for r in runs), [r.run.gate.reasons for r in runs]
    w, se = weights(runs)
    assert abs(w[0] - w_true) < 4 * se[0] + 1e-12, (w, se)
    assert 0 < se[0] <= 0.02
    post = combine(obj, runs)  # type: ignore[arg-type]
    assert post.gate.passed, post.gate.reasons
    frac = np.mean(post.samples[:, 0] < 2.5)
    assert abs(frac - w[0]) <= 0.5 / (10 * 48) + 1e-12  # cells of the pooled chain, largest remainder
    assert post.gate.discard == 0 and post.chain.shape[1] == 48
    if w_true < 0.95:  # both modes hold more than 2.5 % of the mass
        lo, hi = np.quantile(post.samples[:, 0], [0.025, 0.975])
        assert lo < 1.5 and hi > 3.5
    modes = post.modes
    assert [m["G_c"] for m in modes] == [10.0, 1e4]
    assert modes[0]["summaries"]["G_c"]["median"] == pytest.approx(10.0, rel=0.05)
    assert modes[1]["summaries"]["G_c"]["median"] == pytest.approx(1e4, rel=0.1)


def test_weight_errors_are_honest():
    """Over independent runs, the weights scatter about the truth by about their stated
    standard error (mean squared z between 0.1 and 4 over 6 runs: a chi-square/6 with 6 dof
    lies there with probability > 0.99)."""
    z = []
    for seed in range(6):
        _, runs = _runs(0.3, seed=100 + seed)
        w, se = weights(runs)
        z.append((w[0] - 0.3) / se[0])
    assert 0.1 < np.mean(np.square(z)) < 4.0, z


def test_a_negligible_basin_is_dropped_with_a_note():
    obj, runs = _runs(0.5, seed=7)
    # the same runs, the second basin's evidence lowered by ln(1e4): weight ~1e-4 < DROP_WEIGHT
    runs[1] = type(runs[1])(runs[1].basin, runs[1].run, runs[1].ln_z - np.log(1e4), runs[1].ln_z_se)
    post = combine(obj, runs)  # type: ignore[arg-type]
    assert post.modes[1]["weight"] < DROP_WEIGHT and post.modes[1]["pooled_fraction"] == 0.0
    assert "dropped" in post.modes[1]["note"]
    assert np.all(post.samples[:, 0] < 2.5)
    assert isinstance(runs[0].basin, Basin)


@pytest.mark.parametrize("shift", [np.log(300.0), np.log(30.0)])
def test_a_minor_basin_need_not_pass_the_gate(shift):
    """A kept basin whose own run failed the gate: below MINOR_WEIGHT (by two standard errors)
    the combined gate still passes and its entry names its reasons; at a weight above it the
    combined gate fails with them."""
    from dataclasses import replace

    from gvfit.fitting.basins import MINOR_WEIGHT

    obj, runs = _runs(0.5, seed=7)
    failed = replace(runs[1].run, gate=replace(runs[1].run.gate, passed=False, reasons=("tail ESS of b = 300 < 400",)))
    runs[1] = type(runs[1])(runs[1].basin, failed, runs[1].ln_z - shift, runs[1].ln_z_se)
    post = combine(obj, runs)  # type: ignore[arg-type]
    w, se = post.modes[1]["weight"], post.modes[1]["weight_se"]
    assert DROP_WEIGHT <= w and post.modes[1]["pooled_fraction"] > 0.0
    minor = w + 2.0 * se < MINOR_WEIGHT
    assert minor == (shift > np.log(100.0))
    assert post.gate.passed == minor
    if minor:
        assert "tail ESS of b = 300 < 400" in post.modes[1]["note"]
    else:
        assert any("tail ESS of b = 300 < 400" in why for why in post.gate.reasons)


class _Ridge:
    """A target in (log10 G_c, log10 V1, t) that lives on the threshold ridge: normal in
    u = (log10 G_c - log10 lam, log10 V1 - log10 lam / 2) (the floor G0 and V0, which such
    data see) and uniform in t = log10(lam - 1) over its box (lam, which they do not)."""

    names = ("G_c", "V1", "lam")
    system = "data"
    nfree = 3
    lower = np.array([-10.0, -20.0, 1.0])
    upper = np.array([20.0, 20.0, 6.0])

    def __init__(self) -> None:
        self.coords = self

    def lam_interval(self, x):
        x = np.atleast_2d(x)
        return np.full(x.shape[0], self.lower[2]), np.full(x.shape[0], self.upper[2])

    def log_posterior(self, x):
        x = np.atleast_2d(np.asarray(x, dtype=float))
        lg = np.log10(1.0 + 10.0 ** x[:, 2])
        u1, u2 = x[:, 0] - lg - 2.0, x[:, 1] - 0.5 * lg + 3.0
        inside = np.all((x >= self.lower) & (x <= self.upper), axis=1)
        return np.where(inside, -0.5 * (u1 / 0.05) ** 2 - 0.5 * (u2 / 0.05) ** 2, -np.inf)


def test_the_lam_slide_samples_the_ridge_exactly():
    """With the slide (proposals across 5 decades of lam at fixed G0, V0) the draws keep the
    target's marginals: t uniform on its box (mean 3.5, variance
    25/12) and u normal (sd 0.05) -- a proposal with a wrong Jacobian would tilt them. The
    tolerances are 5 Monte-Carlo standard errors at the gate's ESS."""
    from gvfit.fitting.sampling import sample

    obj = _Ridge()
    rng = np.random.default_rng(11)
    t0 = rng.uniform(3.0, 3.2, 48)
    lg = np.log10(1.0 + 10.0**t0)
    start = np.column_stack([lg + 2.0 + 0.01 * rng.standard_normal(48), 0.5 * lg - 3.0, t0])
    run = sample(obj, start, rng, 4, 600, 20000, None, slide=True)  # type: ignore[arg-type]
    assert run.gate.passed, run.gate.reasons
    x = run.samples
    t = x[:, 2]
    ess = run.gate.ess["lam"]
    assert abs(np.mean(t) - 3.5) < 5 * np.sqrt(25 / 12 / ess)
    assert abs(np.var(t) - 25 / 12) < 5 * np.sqrt(25 / 12) ** 2 * np.sqrt(0.8 / ess)  # var of U^2: 4/5 sigma^4
    lgl = np.log10(1.0 + 10.0**t)
    u1 = x[:, 0] - lgl - 2.0
    assert abs(np.std(u1) - 0.05) < 5 * 0.05 / np.sqrt(2 * run.gate.ess["G_c"])


def test_the_sampling_stage_runs_one_sampler_per_basin():
    """Least squares with a rival optimum in another basin of G_c: the sampling stage samples
    each basin, its samples are the weighted combination and the record's mode weights carry
    each basin's weight, error and summaries."""
    from types import SimpleNamespace

    from gvfit.fitting.api import _sampling_stage
    from gvfit.fitting.basins import BasinPosterior

    obj = _TwoModes(0.4)
    ls = SimpleNamespace(
        theta=M[1], covariance=np.diag([0.04, 0.04]), rivals=((10.0, 1.0),), rival_thetas=(M[0],), at_bound=()
    )
    lf = SimpleNamespace(obj=obj, ls=ls, limit=None, limit_ls=None)
    s = SimpleNamespace(rng=np.random.default_rng(5), data=SimpleNamespace(G=np.array([20.0, 50.0, 100.0])))
    post = _sampling_stage(s, lf, True, None, 600, 8000, None)  # type: ignore[arg-type]
    assert isinstance(post.full, BasinPosterior) and post.full.gate.passed
    assert np.array_equal(post.samples, post.full.samples)
    w = {m["G_c"]: (m["weight"], m["weight_se"]) for m in post.modes}
    assert set(w) == {10.0, 1e4}
    assert abs(w[10.0][0] - 0.4) < 4 * w[10.0][1]
    assert abs(np.mean(post.samples[:, 0] < 2.5) - w[10.0][0]) <= 0.5 / (10 * post.full.chain.shape[1]) + 1e-12


def test_basin_entries_follow_the_schema():
    """The basin entries of diagnostics.mode_weights validate against the record schema."""
    import json
    from pathlib import Path

    import jsonschema

    schema = json.loads((Path(__file__).resolve().parents[2] / "data_schemas" / "fit_result.schema.json").read_text())
    item = schema["properties"]["diagnostics"]["properties"]["mode_weights"]["items"]
    obj, runs = _runs(0.5, seed=7)
    runs[1] = type(runs[1])(runs[1].basin, runs[1].run, runs[1].ln_z - np.log(1e4), runs[1].ln_z_se)
    for m in combine(obj, runs).modes:  # type: ignore[arg-type]
        jsonschema.validate(json.loads(json.dumps(m)), item)


class _Arms:
    """A target in data coordinates (log10 G_c, log10 V1, log10 V2) whose two modes in G_c
    (weights W, 1 - W) spread their V1 and V2 across the cuts of :func:`pieces_of` (measured V
    from 1e-3 to 1e-1 m/s: the fast mode is cut at log10 V1 = -4 and -3.75, the threshold
    mode at log10 V2 = -1, -0.75 and -0.5). Exact: normal in each coordinate, the box holds it to ~1e-30."""

    names = ("G_c", "V1", "V2")
    system = "data"
    nfree = 3
    lower = np.array([-2.0, -9.0, -6.0])
    upper = np.array([7.0, 1.0, 4.0])
    mean = np.array([[1.0, -3.9, -2.0], [4.0, -1.5, -1.0]])
    sd = np.array([[0.1, 0.3, 0.2], [0.2, 0.2, 0.6]])

    def __init__(self, w: float) -> None:
        self.w = np.array([w, 1.0 - w])
        self.data = SimpleNamespace(V=np.array([1e-3, 1e-2, 1e-1]), G=np.array([20.0, 50.0, 100.0]))

    def physical(self, x):
        x = np.atleast_2d(x)
        return {n: 10.0 ** x[:, j] for j, n in enumerate(self.names)}

    def log_posterior(self, x):
        x = np.atleast_2d(np.asarray(x, dtype=float))
        z = (x[:, None, :] - self.mean[None]) / self.sd[None]
        comp = np.log(self.w)[None] - 0.5 * np.sum(z * z, axis=2) - np.sum(np.log(self.sd), axis=1)[None]
        lp = np.logaddexp.reduce(comp, axis=1)
        return np.where(np.all((x >= self.lower) & (x <= self.upper), axis=1), lp, -np.inf)


def test_pieces_partition_the_basin():
    """The fast reading is cut by V1 below the lowest V, the threshold reading by V2 at the
    highest; the pieces' edges are contiguous and run from -inf to +inf."""
    from gvfit.fitting.basins import FAST_CUTS, THRESHOLD_CUTS, pieces_of

    fast, thr = basins_of([(10.0, 0.0), (1e4, 1.0)], g_max=100.0)
    for b, cut, at in ((fast, "V1", np.array(FAST_CUTS) - 3.0), (thr, "V2", np.array(THRESHOLD_CUTS) - 1.0)):
        p = pieces_of(b, 1e-3, 1e-1)
        assert [x.cut for x in p] == [cut] * len(p) and len(p) == len(at) + 1
        edges = [p[0].cut_lo, *(x.cut_hi for x in p)]
        assert edges[0] == -np.inf and edges[-1] == np.inf
        assert np.allclose(edges[1:-1], np.sort(at), rtol=0, atol=1e-15)
        assert all(x.cut_hi == y.cut_lo for x, y in zip(p[:-1], p[1:], strict=True))
        assert all((x.lo, x.hi, x.optima) == (b.lo, b.hi, b.optima) for x in p)


class _Arm:
    """Data coordinates (log10 G_c, log10 V1, log10 V2, t) for lam_arm_edge."""

    names = ("G_c", "V1", "V2", "lam")

    def physical(self, x):
        return {"V1": 10.0 ** np.atleast_2d(x)[:, 1]}


def _arm_draws(t_lo, t_hi, v1_arm, v1_sd, n=2000, seed=1):
    rng = np.random.default_rng(seed)
    x = np.zeros((n, 4))
    x[:, 3] = rng.uniform(t_lo, t_hi, n)
    upper = x[:, 3] >= np.median(x[:, 3])
    x[:, 1] = np.where(upper, v1_arm + v1_sd * rng.standard_normal(n), v1_arm - rng.uniform(0, 4, n))
    return x


def test_fast_cuts_follow_the_lam_arm():
    """With a lam arm in the start draws (t over decades, V1 tight on its upper half) the fast
    reading's cuts sit at the arm's 5 % quantile of V1 and CORNER_STEP below it when that is
    below the fixed cuts, at the fixed cuts when the arm lies above them, and no edge is
    found (the fixed cuts) when the draws show no arm: lam fixed by the data, or V1 spread."""
    from gvfit.fitting.basins import CORNER_QUANTILE, CORNER_STEP, FAST_CUTS, lam_arm_edge, pieces_of

    fast, _ = basins_of([(10.0, 0.0), (1e4, 1.0)], g_max=100.0)
    v_min = 1e-4  # log10 -4: the fixed cuts at -5.0 and -4.75
    x = _arm_draws(1.0, 7.0, -5.3, 0.05)
    upper = x[:, 3] >= np.median(x[:, 3])
    want = np.quantile(x[upper, 1], CORNER_QUANTILE)
    edge = lam_arm_edge(_Arm(), x, v_min)
    assert edge == pytest.approx(want, abs=1e-12) and edge < -4.0 + max(FAST_CUTS)
    cuts = [b.cut_hi for b in pieces_of(fast, v_min, 1.0, edge)[:-1]]
    assert cuts == pytest.approx([edge - CORNER_STEP, edge], abs=1e-12)
    high = lam_arm_edge(_Arm(), _arm_draws(1.0, 7.0, -4.3, 0.05), v_min)  # the arm above the fixed cuts
    assert high == pytest.approx(-4.0 + max(FAST_CUTS), abs=1e-12)
    fixed = [b.cut_hi for b in pieces_of(fast, v_min, 1.0, high)[:-1]]
    assert fixed == pytest.approx([-4.0 + c for c in FAST_CUTS], abs=1e-12)
    assert lam_arm_edge(_Arm(), _arm_draws(2.0, 2.8, -5.3, 0.05), v_min) is None  # lam fixed
    assert lam_arm_edge(_Arm(), _arm_draws(1.0, 7.0, -5.3, 1.0), v_min) is None  # V1 spread


@pytest.mark.parametrize("from_whole", [False, True])
def test_basins_in_pieces_keep_the_exact_weights_and_marginals(from_whole):
    """Each basin sampled in pieces: the weights of the two modes match the exact ones within
    4 standard errors, each pieced basin's entry lists its pieces, and the pooled draws keep
    the exact mean and sd of V1 (5 Monte-Carlo standard errors at the gate's ESS): pieces
    weighted wrongly would shift them. ``from_whole``: the start function yields no point
    inside a piece (FitError), so the pieces start from the whole basin's draws with the cut
    velocity redrawn (basins._start)."""
    from gvfit.fitting.errors import FitError

    w_true = 0.4
    obj = _Arms(w_true)
    rng = np.random.default_rng(21)
    groups = basins_of([(10.0, 0.0), (1e4, 1.0)], g_max=100.0)

    def start(sl):
        x = (obj.mean[None] + 0.7 * obj.sd[None] * rng.standard_normal((1000, 2, 3))).reshape(-1, 3)
        inside = sl.inside(x)
        if from_whole and sl._basin.cut:
            raise FitError("no start inside the piece")
        return x[inside][:48]

    runs = [run_basin(obj, b, start, rng, 4, 600, 12000, None) for b in groups]  # type: ignore[arg-type]
    post = combine(obj, runs)  # type: ignore[arg-type]
    assert post.gate.passed, post.gate.reasons
    w, se = weights(runs)
    assert abs(w[0] - w_true) < 4 * se[0] + 1e-12, (w, se)
    from gvfit.fitting.basins import FAST_CUTS, THRESHOLD_CUTS

    assert [len(m["pieces"]) for m in post.modes] == [len(FAST_CUTS) + 1, len(THRESHOLD_CUTS) + 1]
    assert "log10_V1_slice" in post.modes[0]["pieces"][1] and "log10_V2_slice" in post.modes[1]["pieces"][0]
    v1 = post.samples[:, 1]
    mean = w[0] * obj.mean[0, 1] + w[1] * obj.mean[1, 1]
    var = w[0] * (obj.sd[0, 1] ** 2 + obj.mean[0, 1] ** 2) + w[1] * (obj.sd[1, 1] ** 2 + obj.mean[1, 1] ** 2) - mean**2
    fast = post.samples[:, 0] < 2.5
    ess = min(r.run.gate.ess["V1"] for r in runs)
    assert abs(np.mean(v1[fast]) - obj.mean[0, 1]) < 5 * obj.sd[0, 1] / np.sqrt(ess)
    assert abs(np.std(v1[fast]) - obj.sd[0, 1]) < 5 * obj.sd[0, 1] / np.sqrt(2 * ess)
    assert abs(np.mean(v1) - mean) < 5 * np.sqrt(var / ess) + 4 * se[0] * abs(obj.mean[0, 1] - obj.mean[1, 1])
