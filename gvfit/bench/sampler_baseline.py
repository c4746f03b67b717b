"""Effective samples per second of the full fit against what a competent user would write.

On one SYNTHETIC 30-point dataset (:func:`gvfit.fitting.synthetic.synthetic_measurement`,
seed 0), in the same run, the same repeats (interleaved) and the same statistic (median of
the per-repeat ESS per CPU second, minimum and maximum recorded), two comparisons:

**The same job** (:func:`compare`, ``summary``): from the data to a posterior sample of a
given minimum bulk ESS. Every method is timed whole and stopped by the same rule.

* ``gvfit.fit`` — the public pipeline (its starts, least squares, emcee-style DE ensembles
  to its own convergence gate, derived quantities); its ESS sets the repeat's target;
* (a) lmfit's documented route: ``lmfit.minimize(method="least_squares")`` from a guess,
  then ``Minimizer.emcee`` from that optimum (lmfit's own start ball; a residual called once
  per walker; ``__lnsigma`` for the scatter), continued with ``reuse_sampler=True``;
* (b) a hand-written script: ``scipy.optimize.least_squares`` from the same guess, walkers
  drawn from the Laplace approximation at that optimum (N(theta*, s^2 (J^T J)^-1), and
  log10 sigma with sd 1/(ln 10 sqrt(2 n))), then ``emcee.EnsembleSampler(vectorize=True,
  moves=[DEMove()])`` (emcee's default gamma = 2.38/sqrt(2 d)), the log-posterior in numpy
  calling :func:`gvfit.model.w_ratio` for all walkers at once;
* (c) the same with the log-posterior compiled (numba: the root solve, Theorem 1 and the
  Gaussian likelihood in one loop over walkers x points; compiled before the timing).

The guess the baselines' least squares start from is the truth offset by 0.1 in every
log10 coordinate (a user's guess from the data would be worse: this favours them).
The stopping rule for (a)-(c): run :data:`FIRST_CHUNK` steps, score the chain, and extend
to the length its ESS predicts (x 1.1, at least :data:`MIN_CHUNK` steps, at most doubling)
until the score reaches gvfit's ESS of the same repeat (or :data:`MAX_STEPS`); the scoring
is timed. gvfit's own gate is stricter (R-hat over four independent ensembles, tail ESS,
30 tau, stranded walkers), which the baselines are not asked for.

**Equal steps, sampling only** (``sampler_only``): every sampler started from the same
Laplace draws at the same least-squares optimum (not timed), :data:`EQUAL_STEPS` steps of
:data:`WALKERS` walkers, only the sampling timed: gvfit's sampler
(:func:`gvfit.fitting.sampling._de_steps`, compiled block loop, and its numpy loop), (a)
lmfit (``pos`` set to the same draws), (b) and (c).

Scoring, the same for every chain: burn-in of 5 integrated autocorrelation times (as
gvfit's gate), then the minimum over the five coordinates log10 G0, log10 V0,
log10(lam - 1), log10 Lam, log10 sigma of the rank-normalised bulk ESS
(:func:`gvfit.fitting.diagnostics.ess_bulk`, walkers as chains) — :func:`chain_ess`.
Every method runs :data:`WALKERS` walkers, so the ESS is computed over the same number of
chains. gvfit's chain is mapped to these coordinates (``FitResult.chain`` is in them; the
sampler-only chain through ``Coordinates.native``); lmfit's ln sigma is a monotone map of
log10 sigma (the rank ESS does not change). Times are CPU seconds of the process
(``time.process_time``: on a shared machine wall time mostly measures the other users; the
wall time is recorded as well).
"""

from __future__ import annotations

import contextlib
import io
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from gvfit.fitting.diagnostics import autocorr_time, ess_bulk
from gvfit.fitting.parameters import DEFAULT_BOUNDS
from gvfit.model import w_ratio

NAMES = ("lg_G0", "lg_V0", "lg_lam_m1", "lg_Lam", "lg_sigma")


@dataclass(frozen=True)
class Run:
    """One sampler run: minimum bulk ESS over the parameters, CPU time, steps and walkers.

    Attributes
    ----------
    method : str
        Key of :data:`LABELS`.
    ess : float
        Minimum bulk ESS over the parameters (:func:`chain_ess`).
    seconds : float
        CPU time of the run (``time.process_time``), s.
    steps : int
        Steps per walker.
    walkers : int
        Walkers.
    note : str
        How the run was started and what was timed.
    wall_seconds : float
        Wall time of the run, s (recorded; the ESS rate uses CPU time).
    """

    method: str
    ess: float
    seconds: float
    steps: int
    walkers: int
    note: str = ""
    wall_seconds: float = float("nan")

    @property
    def ess_per_second(self) -> float:
        """Effective samples per second of CPU time."""
        return self.ess / self.seconds


def chain_ess(chain: np.ndarray) -> float:
    """Minimum bulk ESS over the parameters of an emcee chain (steps, walkers, k).

    After a burn-in of 5 autocorrelation times (capped at half the chain), as gvfit's gate.

    Parameters
    ----------
    chain : ndarray
        The chain, shape (steps, walkers, k).

    Returns
    -------
    float
        The smallest rank-normalised bulk ESS of the kept draws over the k parameters.
    """
    n = chain.shape[0]
    tau0 = autocorr_time(chain[n // 2 :])
    discard = int(min(n // 2, np.ceil(5.0 * np.nanmax(tau0)))) if np.all(np.isfinite(tau0)) else n // 2
    kept = np.transpose(chain[discard:], (1, 0, 2))
    return float(min(ess_bulk(kept[:, :, j]) for j in range(kept.shape[2])))


def _bounds() -> tuple[np.ndarray, np.ndarray]:
    b = DEFAULT_BOUNDS
    lo = np.array(
        [
            math.log10(b["G0"][0]),
            math.log10(b["V0"][0]),
            math.log10(b["lam"][0] - 1),
            math.log10(b["Lam"][0]),
            math.log10(b["sigma"][0]),
        ]
    )
    hi = np.array(
        [
            math.log10(b["G0"][1]),
            math.log10(b["V0"][1]),
            math.log10(b["lam"][1] - 1),
            math.log10(b["Lam"][1]),
            math.log10(b["sigma"][1]),
        ]
    )
    return lo, hi


def numpy_log_posterior(V: np.ndarray, lnG: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """Baseline (b): the vectorised log-posterior a user writes with gvfit.model.w_ratio.

    Parameters
    ----------
    V : ndarray
        Crack velocities, m/s.
    lnG : ndarray
        ln G of the data (G in J/m^2).

    Returns
    -------
    callable
        ``log_prob(theta)`` for theta of shape (walkers, 5) in the coordinates :data:`NAMES`;
        -inf outside gvfit's default bounds.
    """
    lo, hi = _bounds()

    def log_prob(theta: np.ndarray) -> np.ndarray:
        out = np.full(theta.shape[0], -np.inf)
        ok = np.all((theta >= lo) & (theta <= hi), axis=1)
        t = theta[ok]
        G0, V0, lam, Lam, sig = 10 ** t[:, 0], 10 ** t[:, 1], 1 + 10 ** t[:, 2], 10 ** t[:, 3], 10 ** t[:, 4]
        model = np.log(G0)[:, None] + np.log(w_ratio(V[None, :] / V0[:, None], lam[:, None], Lam[:, None]))
        z = (lnG[None, :] - model) / sig[:, None]
        out[ok] = -0.5 * np.sum(z * z, axis=1) - V.size * np.log(sig)
        return out

    return log_prob


_COMPILED: dict[str, Any] = {}


def compiled_log_posterior(V: np.ndarray, lnG: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """Baseline (c): the same posterior as one numba loop over walkers x points.

    Parameters
    ----------
    V : ndarray
        Crack velocities, m/s.
    lnG : ndarray
        ln G of the data (G in J/m^2).

    Returns
    -------
    callable
        ``log_prob(theta)`` as :func:`numpy_log_posterior` (compiled on the first call of
        this function in the process).
    """
    if not _COMPILED:
        import numba

        from gvfit.bench import model_speed

        model_speed.plain_loop()
        pos = model_speed._PLAIN["pos"]

        @numba.njit(cache=True, error_model="numpy")
        def lp(theta: np.ndarray, V: np.ndarray, lnG: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
            nw, k = theta.shape
            out = np.empty(nw)
            for i in range(nw):
                inside = True
                for j in range(k):
                    if not (lo[j] <= theta[i, j] <= hi[j]):
                        inside = False
                if not inside:
                    out[i] = -np.inf
                    continue
                lnG0 = theta[i, 0] * math.log(10.0)
                V0 = 10.0 ** theta[i, 1]
                lam = 1.0 + 10.0 ** theta[i, 2]
                L = 10.0 ** theta[i, 3]
                sig = 10.0 ** theta[i, 4]
                s = 1.0 / (lam - 1.0)
                rL = math.sqrt(L)
                acc = 0.0
                for j in range(V.size):
                    v = V[j] / V0
                    x1 = pos(v, lam, s)
                    xL = rL * pos(v / rL, lam, s)
                    sLP = s * L / (x1 * xL)
                    e = (v * ((1.0 + s) + sLP) + x1 + xL) / (v * ((1.0 + s * L) + sLP) + L * x1 + xL)
                    z = (lnG[j] - lnG0 - math.log(L * e * e)) / sig
                    acc += z * z
                out[i] = -0.5 * acc - V.size * math.log(sig)
            return out

        _COMPILED["lp"] = lp
    lo, hi = _bounds()
    lp = _COMPILED["lp"]
    return lambda theta: lp(np.ascontiguousarray(theta), V, lnG, lo, hi)


def truth_point(data: Any) -> np.ndarray:
    """The synthetic dataset's true parameters in the baselines' coordinates.

    Parameters
    ----------
    data : Measurement
        A SYNTHETIC measurement carrying its ``truth``.

    Returns
    -------
    ndarray
        (log10 G0, log10 V0, log10(lam - 1), log10 Lam, log10 sigma), G0 in J/m^2, V0 in m/s.
    """
    t = data.truth
    return np.array([math.log10(t.G0), math.log10(t.V0), math.log10(t.lam - 1), math.log10(t.Lam), math.log10(t.sigma)])


WALKERS = 48
"""Walkers of every method (gvfit's 4 ensembles x 12): the ESS is over the same number of chains."""
FIRST_CHUNK = 200
MIN_CHUNK = 100
MAX_STEPS = 20000
EQUAL_STEPS = 1500


def _lp_start(log_prob: Callable[[np.ndarray], np.ndarray], opt: np.ndarray, cov: np.ndarray, seed: int) -> np.ndarray:
    """WALKERS draws of N(opt, cov) inside the support (draws outside redrawn)."""
    rng = np.random.default_rng(seed)
    out = np.empty((0, opt.size))
    while out.shape[0] < WALKERS:
        d = rng.multivariate_normal(opt, cov, size=WALKERS)
        out = np.concatenate([out, d[np.isfinite(log_prob(d))]])
    return out[:WALKERS]


def least_squares_start(data: Any) -> tuple[np.ndarray, np.ndarray]:
    """The hand-written script's optimum (5 coordinates, sigma from the residuals) and Laplace covariance.

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement (its truth, offset by 0.1, is the least-squares guess).

    Returns
    -------
    tuple of ndarray
        The optimum in the coordinates :data:`NAMES` (log10 sigma the maximum-likelihood
        scatter of the residuals) and its 5 x 5 Laplace covariance.
    """
    from scipy.optimize import least_squares

    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    lo, hi = _bounds()

    def resid(p: np.ndarray) -> np.ndarray:
        G0, V0, lam, Lam = 10 ** p[0], 10 ** p[1], 1 + 10 ** p[2], 10 ** p[3]
        return lnG - np.log(G0 * w_ratio(V / V0, lam, Lam))

    guess = np.clip(truth_point(data)[:4] + 0.1, lo[:4], hi[:4])
    r = least_squares(resid, guess, bounds=(lo[:4], hi[:4]))
    n = V.size
    s2 = float(np.sum(r.fun**2) / (n - 4))
    cov = np.zeros((5, 5))
    cov[:4, :4] = s2 * np.linalg.pinv(r.jac.T @ r.jac)
    cov[4, 4] = (1.0 / (math.log(10.0) * math.sqrt(2.0 * n))) ** 2
    opt = np.append(r.x, 0.5 * math.log10(float(np.sum(r.fun**2)) / n))
    return opt, cov


def _run_to_target(advance: Callable[[int], None], chain: Callable[[], np.ndarray], target: float) -> tuple[float, int]:
    """Advance in chunks until :func:`chain_ess` of the whole chain reaches ``target``; (ESS, steps)."""
    n, steps = 0, FIRST_CHUNK
    while True:
        advance(steps)
        n += steps
        ess = chain_ess(chain())
        if ess >= target or n >= MAX_STEPS:
            return ess, n
        want = 1.1 * n * target / max(ess, 1.0)
        steps = int(min(max(want - n, MIN_CHUNK), n, MAX_STEPS - n))


def run_handwritten(
    data: Any, log_prob: Callable[[np.ndarray], np.ndarray], target: float, seed: int, method: str
) -> Run:
    """Baselines (b)/(c), the same job: least squares, Laplace start, emcee + DE to the target ESS.

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement.
    log_prob : callable
        The vectorised log-posterior (:func:`numpy_log_posterior` or
        :func:`compiled_log_posterior`; warmed up before the timing).
    target : float
        The minimum bulk ESS (:func:`chain_ess`) to reach.
    seed : int
        Seed of the start and of the sampler.
    method : str
        The run's key in :data:`LABELS`.

    Returns
    -------
    Run
        The run's ESS and CPU time (least squares, start, sampling and scoring all timed).
    """
    import emcee

    log_prob(np.zeros((1, len(NAMES))))  # compile / warm up outside the timing
    t, w = time.process_time(), time.perf_counter()
    opt, cov = least_squares_start(data)
    p0 = _lp_start(log_prob, opt, cov, seed)
    sampler = emcee.EnsembleSampler(WALKERS, len(NAMES), log_prob, vectorize=True, moves=[(emcee.moves.DEMove(), 1.0)])
    sampler.random_state = np.random.RandomState(seed).get_state()
    state: list[Any] = [p0]

    def advance(steps: int) -> None:
        state[0] = sampler.run_mcmc(state[0], steps, progress=False)

    ess, n = _run_to_target(advance, sampler.get_chain, target)
    sec, wall = time.process_time() - t, time.perf_counter() - w
    note = f"least squares + Laplace start + emcee DE to ESS >= {target:.0f}, all timed"
    return Run(method, ess, sec, n, WALKERS, note, wall)


LABELS = {
    "gvfit_fit": "gvfit.fit",
    "gvfit_sampler": "gvfit sampler (compiled block loop)",
    "gvfit_sampler_numpy": "gvfit sampler (numpy loop)",
    "lmfit_emcee": "lmfit Minimizer.emcee",
    "handwritten_numpy": "hand-written emcee + DE (numpy)",
    "handwritten_compiled": "hand-written emcee + DE (compiled)",
}


def _lmfit_parts(data: Any) -> tuple[Any, Any]:
    import lmfit

    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    lo, hi = _bounds()

    def residual(p: Any) -> np.ndarray:
        G0, V0 = 10 ** p["lg_G0"].value, 10 ** p["lg_V0"].value
        lam, Lam = 1 + 10 ** p["lg_lam_m1"].value, 10 ** p["lg_Lam"].value
        return lnG - np.log(G0 * w_ratio(V / V0, lam, Lam))

    pars = lmfit.Parameters()
    start = truth_point(data)
    for j, name in enumerate(NAMES[:4]):
        pars.add(name, value=min(max(start[j] + 0.1, lo[j]), hi[j]), min=lo[j], max=hi[j])
    return residual, pars


def run_lmfit(data: Any, target: float, seed: int) -> Run:
    """Baseline (a), the same job: lmfit least squares, then Minimizer.emcee to the target ESS.

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement.
    target : float
        The minimum bulk ESS (:func:`chain_ess`) to reach.
    seed : int
        The sampler's seed.

    Returns
    -------
    Run
        The run's ESS and CPU time (least squares, sampling and scoring all timed).
    """
    import lmfit

    residual, pars = _lmfit_parts(data)
    t, w = time.process_time(), time.perf_counter()
    first = lmfit.minimize(residual, pars, method="least_squares")
    mini = lmfit.Minimizer(residual, first.params)
    calls = [0]

    def advance(steps: int) -> None:
        with contextlib.redirect_stdout(io.StringIO()):  # lmfit prints emcee's short-chain warning
            mini.emcee(
                params=first.params,
                steps=steps,
                nwalkers=WALKERS,
                is_weighted=False,
                progress=False,
                seed=seed,
                reuse_sampler=calls[0] > 0,
            )
        calls[0] += 1

    ess, n = _run_to_target(advance, lambda: np.asarray(mini.sampler.get_chain()), target)
    sec, wall = time.process_time() - t, time.perf_counter() - w
    note = f"lmfit least squares + Minimizer.emcee (its own start ball) to ESS >= {target:.0f}, all timed"
    return Run("lmfit_emcee", ess, sec, n, WALKERS, note, wall)


def run_gvfit(data: Any, seed: int) -> Run:
    """The full public pipeline, all of it timed; ESS by :func:`chain_ess`, as the baselines'.

    With the log-normal noise model, the posterior the baselines sample (the default, "auto",
    would fit the scatter of V too: one more parameter, another posterior).

    ``FitResult.chain`` (steps, all walkers of all ensembles, k) is in the baselines'
    coordinates (the free parameters' native coordinates: log10 G0, log10 V0,
    log10(lam - 1), log10 Lam, log10 sigma). The gate's own minimum ESS (in the sampler's
    coordinates) is recorded in the note.

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement.
    seed : int
        The fit's seed.

    Returns
    -------
    Run
        The fit's ESS and CPU time, the gate's step count and the walkers.
    """
    import gvfit

    t, w = time.process_time(), time.perf_counter()
    r = gvfit.fit(data, seed=seed, noise="lognormal")  # the baselines' posterior (one scatter of ln G)
    sec, wall = time.process_time() - t, time.perf_counter() - w
    gate = r.diagnostics["gate"]
    gate_ess = min(gate["ess"].values()) if gate.get("ess") else float("nan")
    ess = chain_ess(np.asarray(r.chain)) if r.chain is not None else float("nan")
    n_walkers = int(np.shape(r.chain)[1]) if r.chain is not None else 0
    return Run(
        "gvfit_fit",
        float(ess),
        sec,
        int(gate.get("n_steps") or 0),
        n_walkers,
        f"status {r.status}; whole fit timed (least squares, MCMC to the gate, derived); "
        f"the gate's own minimum bulk ESS {gate_ess:.0f}",
        wall,
    )


def _sampler_only(
    data: Any, lp_b: Callable[[np.ndarray], np.ndarray], lp_c: Callable[[np.ndarray], np.ndarray], seed: int
) -> list[Run]:
    """Equal steps from the same Laplace draws at the same optimum; only the sampling timed."""
    import emcee
    import lmfit

    from gvfit.fitting import sampling
    from gvfit.fitting.api import _objective
    from gvfit.fitting.inputs import as_fit_data

    opt, cov = least_squares_start(data)
    p0 = _lp_start(lp_b, opt, cov, seed)
    note = f"{EQUAL_STEPS} steps from Laplace draws at the least-squares optimum; sampling only timed"
    runs = []
    obj = _objective(as_fit_data(data, None), "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
    x0 = np.array(
        [
            obj.coords.from_physical(
                {"G0": 10 ** p[0], "V0": 10 ** p[1], "lam": 1 + 10 ** p[2], "Lam": 10 ** p[3], "sigma": 10 ** p[4]}
            )
            for p in p0
        ]
    )
    lp0 = obj.log_posterior(x0)
    for method, backend in (("gvfit_sampler", "auto"), ("gvfit_sampler_numpy", "numpy")):
        rng = np.random.default_rng(seed)
        t, w = time.process_time(), time.perf_counter()
        chain = sampling._de_steps(obj, x0.copy(), lp0.copy(), EQUAL_STEPS, 4, rng, backend=backend)[0]  # type: ignore[arg-type]
        sec, wall = time.process_time() - t, time.perf_counter() - w
        native = obj.coords.native(chain.reshape(-1, chain.shape[-1])).reshape(*chain.shape[:2], -1)
        runs.append(Run(method, chain_ess(native), sec, EQUAL_STEPS, WALKERS, note, wall))
    for method, lp in (("handwritten_numpy", lp_b), ("handwritten_compiled", lp_c)):
        sampler = emcee.EnsembleSampler(WALKERS, len(NAMES), lp, vectorize=True, moves=[(emcee.moves.DEMove(), 1.0)])
        sampler.random_state = np.random.RandomState(seed).get_state()
        t, w = time.process_time(), time.perf_counter()
        sampler.run_mcmc(p0, EQUAL_STEPS, progress=False)
        sec, wall = time.process_time() - t, time.perf_counter() - w
        runs.append(Run(method, chain_ess(sampler.get_chain()), sec, EQUAL_STEPS, WALKERS, note, wall))
    residual, pars = _lmfit_parts(data)
    for j, name in enumerate(NAMES[:4]):
        pars[name].value = float(np.clip(opt[j], pars[name].min, pars[name].max))
    pos = p0.copy()
    pos[:, 4] = p0[:, 4] * math.log(10.0)  # lmfit's __lnsigma is ln sigma
    mini = lmfit.Minimizer(residual, pars)
    t, w = time.process_time(), time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        res = mini.emcee(steps=EQUAL_STEPS, nwalkers=WALKERS, pos=pos, is_weighted=False, progress=False, seed=seed)
    sec, wall = time.process_time() - t, time.perf_counter() - w
    runs.append(Run("lmfit_emcee", chain_ess(np.asarray(res.chain)), sec, EQUAL_STEPS, WALKERS, note, wall))
    return runs


def _summary(runs: dict[str, list[Run]]) -> dict[str, Any]:
    summary: dict[str, dict[str, Any]] = {}
    for name, rs in runs.items():
        eps = np.array([r.ess_per_second for r in rs])
        summary[name] = {
            "label": LABELS[name],
            "ess_per_second": float(np.median(eps)),
            "min": float(eps.min()),
            "max": float(eps.max()),
            "median_ess": float(np.median([r.ess for r in rs])),
            "median_seconds": float(np.median([r.seconds for r in rs])),
            "median_steps": float(np.median([r.steps for r in rs])),
            "repeats": len(rs),
            "runs": [asdict(r) for r in rs],
        }
    return summary


def _print(k: int, run: Run) -> None:
    print(
        f"    repeat {k}: {LABELS[run.method]:<38} ESS {run.ess:7.0f} in {run.steps:5d} steps, "
        f"{run.seconds:6.2f} s = {run.ess_per_second:8.1f}/s",
        flush=True,
    )


def compare(repeats: int, seed0: int = 0, equal_steps: bool = True) -> dict[str, Any]:
    """Both comparisons, ``repeats`` times each (interleaved); medians and ratios.

    Parameters
    ----------
    repeats : int
        Runs of each method.
    seed0 : int
        Repeat k uses seed ``seed0 + k`` for every method.
    equal_steps : bool
        Also run the equal-steps, sampling-only comparison.

    Returns
    -------
    dict of str to object
        The dataset, the rules, per method (``summary``; ``sampler_only``) the median, minimum
        and maximum ESS per CPU second with every run, and the ratios of gvfit's median to
        each baseline's (``ratios``; ``sampler_only_ratios``).
    """
    from gvfit.fitting.synthetic import synthetic_measurement

    data = synthetic_measurement(seed=0, n_points=30)
    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    lp_b, lp_c = numpy_log_posterior(V, lnG), compiled_log_posterior(V, lnG)
    runs: dict[str, list[Run]] = {}
    only: dict[str, list[Run]] = {}
    for k in range(repeats):
        g = run_gvfit(data, seed0 + k)
        _print(k, g)
        runs.setdefault(g.method, []).append(g)
        for run in (
            run_lmfit(data, g.ess, seed0 + k),
            run_handwritten(data, lp_b, g.ess, seed0 + k, "handwritten_numpy"),
            run_handwritten(data, lp_c, g.ess, seed0 + k, "handwritten_compiled"),
        ):
            runs.setdefault(run.method, []).append(run)
            _print(k, run)
        if equal_steps:
            for run in _sampler_only(data, lp_b, lp_c, seed0 + k):
                only.setdefault(run.method, []).append(run)
                print("    equal steps,", end="")
                _print(k, run)
    summary = _summary(runs)
    g = summary["gvfit_fit"]["ess_per_second"]
    ratios = {
        f"gvfit_over_{key}": g / summary[key]["ess_per_second"]
        for key in ("lmfit_emcee", "handwritten_numpy", "handwritten_compiled")
    }
    out: dict[str, Any] = {
        "dataset": "synthetic_measurement(seed=0, n_points=30) (SYNTHETIC)",
        "statistic": "median over interleaved repeats of ESS per CPU second (min and max recorded)",
        "same_job": (
            "every method from the data: least squares (the baselines from the truth offset by 0.1 "
            "in every log10 coordinate), starts, sampling to gvfit's ESS of the same repeat "
            f"(chain_ess checked after {FIRST_CHUNK} steps and at predicted lengths, checks timed), "
            f"{WALKERS} walkers each"
        ),
        "walkers": WALKERS,
        "summary": summary,
        "ratios": ratios,
    }
    if equal_steps:
        so = _summary(only)
        gs = so["gvfit_sampler"]["ess_per_second"]
        out["equal_steps"] = EQUAL_STEPS
        out["sampler_only"] = so
        out["sampler_only_ratios"] = {
            f"gvfit_sampler_over_{key}": gs / so[key]["ess_per_second"]
            for key in ("gvfit_sampler_numpy", "lmfit_emcee", "handwritten_numpy", "handwritten_compiled")
        }
    return out


def _table(summary: dict[str, Any]) -> list[str]:
    lines = [f"  {'method':<38} {'ESS/s':>9} {'(min-max)':>17} {'ESS':>7} {'steps':>6} {'s':>7}"]
    for s in summary.values():
        spread = f"({s['min']:.1f}-{s['max']:.1f})"
        lines.append(
            f"  {s['label']:<38} {s['ess_per_second']:9.1f} {spread:>17} "
            f"{s['median_ess']:7.0f} {s['median_steps']:6.0f} {s['median_seconds']:7.2f}"
        )
    return lines


def format_compare(res: dict[str, Any]) -> str:
    """The comparison as printed by ``gvfit bench``.

    Parameters
    ----------
    res : dict
        The result of :func:`compare`.

    Returns
    -------
    str
        Tables of ESS/s per method and the ratios with their targets.
    """
    lines = ["  the same job (from the data to gvfit's ESS, all timed):", *_table(res["summary"])]
    r = res["ratios"]
    lines.append(
        f"  gvfit.fit ESS/s over: lmfit {r['gvfit_over_lmfit_emcee']:.1f}x (target >= 50x), "
        "hand-written numpy "
        f"{r['gvfit_over_handwritten_numpy']:.2f}x (target >= 1.5x), hand-written compiled "
        f"{r['gvfit_over_handwritten_compiled']:.2f}x"
    )
    if "sampler_only" in res:
        lines += [f"  equal steps ({res['equal_steps']}), sampling only:", *_table(res["sampler_only"])]
        q = res["sampler_only_ratios"]
        lines.append(
            "  gvfit sampler ESS/s over: "
            + ", ".join(f"{LABELS[k.removeprefix('gvfit_sampler_over_')]} {v:.2f}x" for k, v in q.items())
        )
    return "\n".join(lines)
