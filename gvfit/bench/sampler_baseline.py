"""Effective samples per second of the full fit against what a competent user would write.

On one SYNTHETIC 30-point dataset (:func:`gvfit.fitting.synthetic.synthetic_measurement`,
seed 0), in the same run, same repeats:

* ``gvfit.fit`` — the public pipeline as it stands (least squares from data starts, emcee
  to the convergence gate, derived quantities); all of it timed;
* (a) ``lmfit Minimizer.emcee`` — lmfit's documented route: a residual called once per
  walker, lmfit's defaults (100 walkers, stretch move, ``__lnsigma`` for the scatter),
  started from lmfit's own least-squares optimum (not timed);
* (b) a hand-written script: emcee with ``vectorize=True`` and the DE move, the log-posterior
  in numpy calling :func:`gvfit.model.w_ratio` for all walkers at once;
* (c) the same with the log-posterior compiled (numba: the root solve, Theorem 1 and the
  Gaussian likelihood in one loop over walkers x points).

(b) and (c) sample gvfit's default posterior exactly: coordinates log10 G0, log10 V0,
log10(lam - 1), log10 Lam, log10 sigma, flat inside gvfit's default bounds, ln G ~ Normal
(model, sigma); lmfit's is the same up to its own __lnsigma bound. Baselines (b) and (c)
start their 32 walkers in a small ball around the true parameters (not timed), which favours
them. Every chain is scored the same way: burn-in of 5 integrated autocorrelation times
(as gvfit's gate), then the minimum over parameters of the rank-normalised bulk ESS
(:func:`gvfit.fitting.diagnostics.ess_bulk`) of the chain each method returns (gvfit's
included: :func:`chain_ess` on ``FitResult.chain``), over the CPU time of the run
(``time.process_time``: on a shared machine wall time mostly measures the other users;
the wall time is recorded as well).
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


def run_handwritten(
    data: Any, log_prob: Callable[[np.ndarray], np.ndarray], steps: int, seed: int, method: str, walkers: int = 32
) -> Run:
    """Baselines (b)/(c): emcee, vectorised, DE move, walkers in a 1e-3 ball at the truth.

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement (its truth is the start).
    log_prob : callable
        The vectorised log-posterior (:func:`numpy_log_posterior` or
        :func:`compiled_log_posterior`).
    steps : int
        Steps per walker.
    seed : int
        Seed of the start and of the sampler.
    method : str
        The run's key in :data:`LABELS`.
    walkers : int
        Walkers.

    Returns
    -------
    Run
        The run's ESS and CPU time (the start and a warm-up call are not timed).
    """
    import emcee

    rng = np.random.default_rng(seed)
    p0 = truth_point(data) + 1e-3 * rng.standard_normal((walkers, len(NAMES)))
    sampler = emcee.EnsembleSampler(walkers, len(NAMES), log_prob, vectorize=True, moves=[(emcee.moves.DEMove(), 1.0)])
    sampler.random_state = np.random.RandomState(seed).get_state()
    log_prob(p0)  # compile / warm up outside the timing
    t, w = time.process_time(), time.perf_counter()
    sampler.run_mcmc(p0, steps, progress=False)
    sec, wall = time.process_time() - t, time.perf_counter() - w
    return Run(method, chain_ess(sampler.get_chain()), sec, steps, walkers, "start: ball at the truth, untimed", wall)


LABELS = {
    "gvfit_fit": "gvfit.fit",
    "lmfit_emcee": "lmfit Minimizer.emcee",
    "handwritten_numpy": "hand-written emcee + DE (numpy)",
    "handwritten_compiled": "hand-written emcee + DE (compiled)",
}


def run_lmfit(data: Any, steps: int, seed: int) -> Run:
    """Baseline (a): lmfit Minimizer.emcee with a per-walker residual (lmfit's defaults).

    Parameters
    ----------
    data : Measurement
        The SYNTHETIC measurement.
    steps : int
        Steps per walker (100 walkers).
    seed : int
        The sampler's seed.

    Returns
    -------
    Run
        The run's ESS and CPU time (the least-squares start is not timed).
    """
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
        pars.add(name, value=start[j] + 0.1, min=lo[j], max=hi[j])
    first = lmfit.minimize(residual, pars, method="least_squares")
    t, w = time.process_time(), time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):  # lmfit prints emcee's short-chain warning
        res = lmfit.minimize(
            residual,
            first.params,
            method="emcee",
            steps=steps,
            burn=0,
            nwalkers=100,
            is_weighted=False,
            progress=False,
            seed=seed,
        )
    sec, wall = time.process_time() - t, time.perf_counter() - w
    return Run(
        "lmfit_emcee",
        chain_ess(np.asarray(res.chain)),
        sec,
        steps,
        100,
        "start: lmfit least-squares optimum, untimed",
        wall,
    )


def run_gvfit(data: Any, seed: int) -> Run:
    """The full public pipeline, all of it timed; ESS by :func:`chain_ess`, as the baselines'.

    The returned chain (steps, all walkers of all ensembles, k) holds the same five
    parameters as the baselines' coordinates up to a monotone map of each (the rank-normalised
    ESS does not change under such a map). The gate's own minimum ESS (in the sampler's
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
    r = gvfit.fit(data, seed=seed)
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


def compare(repeats: int, steps: int, lmfit_steps: int, seed0: int = 0) -> dict[str, Any]:
    """All four side by side, ``repeats`` times each (interleaved); medians and ratios.

    Parameters
    ----------
    repeats : int
        Runs of each method.
    steps : int
        Steps per walker of the hand-written baselines.
    lmfit_steps : int
        Steps per walker of lmfit's emcee.
    seed0 : int
        Repeat k uses seed ``seed0 + k`` for every method.

    Returns
    -------
    dict of str to object
        The dataset, step counts, per method the median, minimum and maximum ESS per CPU
        second with every run, and the ratios of gvfit's median to each baseline's.
    """
    from gvfit.fitting.synthetic import synthetic_measurement

    data = synthetic_measurement(seed=0, n_points=30)
    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    lp_b, lp_c = numpy_log_posterior(V, lnG), compiled_log_posterior(V, lnG)
    runs: dict[str, list[Run]] = {}
    for k in range(repeats):
        for run in (
            run_gvfit(data, seed0 + k),
            run_lmfit(data, lmfit_steps, seed0 + k),
            run_handwritten(data, lp_b, steps, seed0 + k, "handwritten_numpy"),
            run_handwritten(data, lp_c, steps, seed0 + k, "handwritten_compiled"),
        ):
            runs.setdefault(run.method, []).append(run)
            print(
                f"    repeat {k}: {LABELS[run.method]:<38} ESS {run.ess:7.0f} in {run.seconds:6.2f} s "
                f"= {run.ess_per_second:8.1f}/s",
                flush=True,
            )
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
            "repeats": len(rs),
            "runs": [asdict(r) for r in rs],
        }
    g = summary["gvfit_fit"]["ess_per_second"]
    ratios = {
        f"gvfit_over_{key}": g / summary[key]["ess_per_second"]
        for key in ("lmfit_emcee", "handwritten_numpy", "handwritten_compiled")
    }
    return {
        "dataset": "synthetic_measurement(seed=0, n_points=30) (SYNTHETIC)",
        "steps_handwritten": steps,
        "steps_lmfit": lmfit_steps,
        "summary": summary,
        "ratios": ratios,
    }


def format_compare(res: dict[str, Any]) -> str:
    """The comparison as printed by ``gvfit bench``.

    Parameters
    ----------
    res : dict
        The result of :func:`compare`.

    Returns
    -------
    str
        A table of ESS/s per method and the ratios with their targets.
    """
    lines = [f"  {'method':<38} {'ESS/s':>9} {'(min-max)':>17} {'ESS':>7} {'s':>7}"]
    for s in res["summary"].values():
        spread = f"({s['min']:.1f}-{s['max']:.1f})"
        lines.append(
            f"  {s['label']:<38} {s['ess_per_second']:9.1f} {spread:>17} "
            f"{s['median_ess']:7.0f} {s['median_seconds']:7.2f}"
        )
    r = res["ratios"]
    lines.append(
        f"  gvfit.fit ESS/s over: lmfit {r['gvfit_over_lmfit_emcee']:.1f}x (target >= 50x), "
        "hand-written numpy "
        f"{r['gvfit_over_handwritten_numpy']:.2f}x (target >= 1.5x), hand-written compiled "
        f"{r['gvfit_over_handwritten_compiled']:.2f}x"
    )
    return "\n".join(lines)
