"""The DE sampler's step loop: the compiled block equals the numpy loop; both sample a known law."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest

from gvfit.fitting import fused, sampling
from gvfit.fitting.api import _objective
from gvfit.fitting.diagnostics import ess_bulk
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.synthetic import synthetic_measurement


def _start(obj, n: int, seed: int) -> np.ndarray:
    """The n best of 100 000 uniform points of the box (inside the support, spread over the mode)."""
    rng = np.random.default_rng(seed)
    pts = obj.lower + (obj.upper - obj.lower) * rng.random((100_000, obj.nfree))
    return pts[np.argsort(obj.log_posterior(pts))[-n:]].copy()


@pytest.mark.parametrize("noise", ["lognormal", "errors-in-variables"])
@pytest.mark.parametrize("scene", ["full", "limit"])
def test_compiled_block_gives_the_same_chain_as_the_numpy_loop(scene, noise):
    """Same seed, same draws: the compiled loop must reproduce the numpy loop step for step.

    Both evaluate the same compiled log-posterior row code; the only difference is the t
    interval of the lam redraw (numpy's vectorised log10/expm1 against the C library's, which
    can differ in the last bit), so positions agree to rounding (1e-12 absolute in log10
    coordinates of order 1-10; differences of order 1e-14 seen) and every accept/reject
    decision is the same.
    """
    if fused.compiled() is None:
        pytest.skip("no compiled kernel")
    data = as_fit_data(synthetic_measurement(seed=0, n_points=30), None)
    obj = _objective(data, "zener", noise, {}, {}, {}, 4.0, "data", scene)
    x0 = _start(obj, 48, 3)
    lp0 = obj.log_posterior(x0)
    n = sampling.BLOCK + 44  # two blocks, the second partial
    ca, la, aa, ea = sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(7))
    cn, ln, an, en = sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(7), backend="numpy")
    assert np.max(np.abs(ca - cn)) < 1e-12
    assert np.max(np.abs(la - ln)) < 1e-9  # ln p of order 10-100, 30 points
    assert np.array_equal(aa, an)
    assert ea == en
    assert aa.mean() > 5  # the walkers moved (not a trivially equal frozen chain)
    assert np.array_equal(la[-1], obj.log_posterior(ca[-1]))


@pytest.mark.parametrize("scene", ["full", "limit"])
def test_threaded_block_gives_the_chain_of_the_serial_block(scene, monkeypatch):
    """Above THREADS_MIN_POINTS each half-step's walkers run in threads: every proposal reads
    only the other half and its own pre-drawn numbers, so the chain, log-probabilities,
    acceptances and evaluation count equal the serial block's bit for bit."""
    if fused.compiled() is None:
        pytest.skip("no compiled kernel")
    data = as_fit_data(synthetic_measurement(seed=0, n_points=sampling.THREADS_MIN_POINTS + 100), None)
    obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", scene)
    x0 = _start(obj, 48, 3)
    lp0 = obj.log_posterior(x0)
    n = sampling.BLOCK + 44
    from gvfit.fitting import _fused_numba

    calls = []
    real = _fused_numba.de_block_threads
    monkeypatch.setattr(_fused_numba, "de_block_threads", lambda *a: calls.append(1) or real(*a))
    ct, lt, at, et = sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(7))
    assert calls  # the threaded loop ran
    monkeypatch.setattr(sampling, "THREADS_MIN_POINTS", 10**9)
    cs, ls, as_, es = sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(7))
    assert len(calls) == 2  # ... and the serial one the second time (two blocks each)
    assert np.array_equal(ct, cs) and np.array_equal(lt, ls) and np.array_equal(at, as_) and et == es
    assert at.mean() > 5


def test_threaded_block_called_from_two_threads_at_once():
    """Two fits in threads of one process (e.g. a Dask worker's) sample at once: numba's thread
    pool takes one caller at a time (a lock; a caller that finds it taken runs the serial loop),
    and both get the serial chain."""
    import threading

    if fused.compiled() is None:
        pytest.skip("no compiled kernel")
    data = as_fit_data(synthetic_measurement(seed=1, n_points=sampling.THREADS_MIN_POINTS + 100), None)
    obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
    x0 = _start(obj, 48, 3)
    lp0 = obj.log_posterior(x0)
    n = 3 * sampling.BLOCK
    want = sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(11))[0]
    got: list[np.ndarray] = []
    threads = [
        threading.Thread(
            target=lambda: got.append(
                sampling._de_steps(obj, x0.copy(), lp0.copy(), n, 4, np.random.default_rng(11))[0]
            )
        )
        for _ in range(2)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(got) == 2 and all(np.array_equal(g, want) for g in got)


_FORK_SCRIPT = """
import multiprocessing as mp, numpy as np
from gvfit.fitting import sampling
from gvfit.fitting.api import _objective
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.synthetic import synthetic_measurement
data = as_fit_data(synthetic_measurement(seed=1, n_points=sampling.THREADS_MIN_POINTS + 100), None)
obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
pts = obj.lower + (obj.upper - obj.lower) * np.random.default_rng(3).random((20000, obj.nfree))
x0 = pts[np.argsort(obj.log_posterior(pts))[-48:]].copy()
def steps(_=None):
    return float(sampling._de_steps(obj, x0.copy(), obj.log_posterior(x0), 60, 4, np.random.default_rng(1))[1].sum())
if __name__ == "__main__":
    here = steps()  # threads launched in this process
    with mp.get_context("fork").Pool(1) as pool:
        print(pool.apply_async(steps).get(timeout=120) == here)
"""


def test_threaded_block_after_fork(tmp_path):
    """A process that ran the threaded block forks a worker that runs it too (a lab script's
    multiprocessing pool after a large fit): the worker finishes with the same numbers. With
    GNU OpenMP as numba's threading layer the worker would be terminated at its first
    parallel call; gvfit asks numba for a fork-safe layer."""
    import subprocess
    import sys

    if fused.compiled() is None:
        pytest.skip("no compiled kernel")
    script = tmp_path / "fork_after_threads.py"
    script.write_text(_FORK_SCRIPT)
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0 and out.stdout.strip() == "True", out.stderr[-2000:]


@dataclass
class _Box:
    """Coordinates stub: a box whose lam interval is its t column's bounds."""

    lower: np.ndarray
    upper: np.ndarray
    j: int

    def lam_interval(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = np.atleast_2d(x).shape[0]
        return np.full(n, self.lower[self.j]), np.full(n, self.upper[self.j])


@dataclass
class _Gaussian:
    """An objective stub whose log-posterior is a correlated Gaussian cut to a +-7 sd box."""

    mean: np.ndarray
    cov: np.ndarray
    names: tuple[str, ...] = ("G_c", "V1", "V2", "lam", "sigma")
    system: str = "data"
    _fused: None = None
    coords: _Box = field(init=False)

    def __post_init__(self) -> None:
        sd = np.sqrt(np.diag(self.cov))
        self.lower, self.upper = self.mean - 7 * sd, self.mean + 7 * sd
        self.prec = np.linalg.inv(self.cov)
        self.coords = _Box(self.lower, self.upper, self.names.index("lam"))

    def log_posterior(self, x: np.ndarray) -> np.ndarray:
        d = np.atleast_2d(x) - self.mean
        lp = -0.5 * np.einsum("ij,jk,ik->i", d, self.prec, d)
        inside = np.all((x >= self.lower) & (x <= self.upper), axis=1)
        return np.where(inside, lp, -np.inf)


def test_de_moves_and_redraws_sample_a_known_gaussian_to_monte_carlo_error():
    """The numpy loop (which the compiled block reproduces) samples N(mean, cov).

    DE half-steps plus the prior redraws of lam, V1, V2 (uniform on the box) must leave the
    law invariant: every coordinate's mean within 4 Monte-Carlo standard errors (sd/sqrt(ESS),
    ESS from the chain) and its variance within 4 standard errors (var sqrt(2/ESS)).
    """
    rng = np.random.default_rng(11)
    A = rng.standard_normal((5, 5))
    cov = A @ A.T / 5 + 0.2 * np.eye(5)
    mean = np.array([3.0, -2.0, 0.5, 1.0, -1.5])
    obj = _Gaussian(mean, cov)
    x0 = rng.multivariate_normal(mean, cov, size=48)
    chain, lps, acc, _ = sampling._de_steps(
        obj,  # type: ignore[arg-type]
        x0,
        obj.log_posterior(x0),
        3000,
        4,
        np.random.default_rng(5),
        backend="numpy",
    )
    kept = chain[500:]
    sd = np.sqrt(np.diag(cov))
    for j in range(5):
        ess = ess_bulk(kept[:, :, j].T)
        assert ess > 2000  # the chain is informative enough for the tolerances below
        m = kept[:, :, j].mean()
        v = kept[:, :, j].var()
        assert abs(m - mean[j]) < 4 * sd[j] / np.sqrt(ess), (j, m, mean[j])
        assert abs(v - cov[j, j]) < 4 * cov[j, j] * np.sqrt(2 / ess), (j, v, cov[j, j])
    assert 0.1 < acc.mean() / 3000 < 0.9


def test_a_block_the_compiled_loop_gives_up_on_is_rerun_in_numpy_from_its_start(monkeypatch):
    """Status 1 (an input outside the model's domain) after scribbling on the state: the numpy
    loop reruns the block from the saved start, so the chain is the numpy loop's."""
    data = as_fit_data(synthetic_measurement(seed=0, n_points=30), None)
    obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "limit")
    x0 = _start(obj, 48, 4)
    lp0 = obj.log_posterior(x0)

    def failing(obj):  # noqa: ARG001 - the stub ignores the objective
        def run(x, lp, acc, chain, lps, movers, d):
            x += 1.0
            lp[:] = 0.0
            acc += 7.0
            return 1

        return run

    monkeypatch.setattr(sampling, "_block_kernel", failing)
    c1, l1, a1, e1 = sampling._de_steps(obj, x0.copy(), lp0.copy(), 40, 4, np.random.default_rng(9))
    c2, l2, a2, e2 = sampling._de_steps(obj, x0.copy(), lp0.copy(), 40, 4, np.random.default_rng(9), backend="numpy")
    assert np.array_equal(c1, c2) and np.array_equal(l1, l2) and np.array_equal(a1, a2) and e1 == e2
