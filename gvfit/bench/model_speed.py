"""Speed against accuracy of every way gvfit can evaluate the exact relation.

Side by side in one run, every method timed the same way: the median over ``repeats`` of the
CPU time of one call (the spread, min and max over the repeats, is recorded too), divided
by the number of points. CPU time (``time.process_time``), not wall time: on a shared,
loaded machine a process is descheduled for tens of milliseconds at a time, which inflates
long calls more than short ones and would distort the ratios; every timed call here runs
on one thread. Methods:

* ``compiled`` — the default: gvfit's compiled kernel (:mod:`gvfit.model._kernel`);
* ``numpy`` — the same algorithm in numpy (``backend="numpy"``, the reference);
* ``cardano``, ``trig`` — the closed forms (numpy);
* ``numpy_roots`` — ``numpy.roots`` per point (on ``numpy_points`` points: on 10^6 it would
  take minutes), the textbook approach;
* ``plain_loop`` — the strong baseline: a straightforward compiled loop (numba, one thread,
  no domain checks, no broadcasting) with the same root algorithm (start, two Chebyshev and
  one Newton step, the two roots' divisions merged) and the same closed form
  (:func:`plain_loop`).

Accuracy: maximum and median relative error of w/w0 (and of the positive root) against
60-digit mpmath values (:mod:`gvfit.bench.reference`) on a seeded sample of the documented
domain. Also timed: one call at the sampler's size (16 walkers x 30 points), ``nu_of_w`` and
``log_gradient`` against ``w_ratio`` on the same points, and start-up (imports, first call,
``gvfit fit --help``) in fresh processes.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any, cast

import numpy as np

import gvfit.model as m
from gvfit.bench import reference

# The documented domain of the accuracy target.
NU_RANGE = (1e-10, 1e16)
LAM_RANGE = (1 + 1e-6, 1e12)
LAM_BIG_RANGE = (1.0, 1e14)

METHODS = ("compiled", "numpy", "cardano", "trig", "numpy_roots", "plain_loop")


@dataclass(frozen=True)
class Timing:
    """Median and spread of ``repeats`` CPU times of one call [s] (see :func:`timing`).

    Attributes
    ----------
    median : float
        Median over the repeats, s.
    minimum : float
        Fastest repeat, s.
    maximum : float
        Slowest repeat, s.
    repeats : int
        Number of repeats.
    """

    median: float
    minimum: float
    maximum: float
    repeats: int

    def per(self, n: int) -> Timing:
        """The same figures per point, for a call over ``n`` points.

        Parameters
        ----------
        n : int
            Points the timed call evaluated (> 0).

        Returns
        -------
        Timing
            Median, minimum and maximum divided by ``n`` (s per point).
        """
        return Timing(self.median / n, self.minimum / n, self.maximum / n, self.repeats)


@dataclass(frozen=True)
class MethodFigures:
    """One row of the speed-accuracy table (times per point, s).

    Attributes
    ----------
    method : str
        The method (one of :data:`METHODS`).
    seconds_per_point : float
        Median CPU time per point, s.
    seconds_per_point_min, seconds_per_point_max : float
        Fastest and slowest repeat per point, s.
    repeats : int
        Timing repeats.
    max_rel_error_w, median_rel_error_w : float
        Largest and median relative error of w/w0 against the mpmath reference (inf where
        the method returned a non-finite value).
    max_rel_error_xi : float
        Largest relative error of the positive root xi_Lam.
    nonfinite_fraction : float
        Fraction of the accuracy sample where w/w0 is not finite.
    n_timed : int
        Points of the timed call.
    n_accuracy : int
        Points of the accuracy sample.
    """

    method: str
    seconds_per_point: float
    seconds_per_point_min: float
    seconds_per_point_max: float
    repeats: int
    max_rel_error_w: float
    median_rel_error_w: float
    max_rel_error_xi: float
    nonfinite_fraction: float
    n_timed: int
    n_accuracy: int


def domain_sample(n: int, seed: int, kv_fraction: float = 0.1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nu, lam, Lam) log-uniform over the documented domain, a fraction at lam = inf.

    Parameters
    ----------
    n : int
        Number of points.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    kv_fraction : float
        Expected fraction of points at lam = inf (Kelvin-Voigt).

    Returns
    -------
    nu, lam, Lam : ndarray
        V/V0 in :data:`NU_RANGE`, E_inf/E0 with lam - 1 log-uniform up to :data:`LAM_RANGE`,
        and L/l in :data:`LAM_BIG_RANGE` (all dimensionless).
    """
    rng = np.random.default_rng(seed)
    # the casts: numpy's stubs cannot type a star-unpacked array as the (low, high) pair
    nu = 10 ** rng.uniform(*cast(tuple[float, float], np.log10(NU_RANGE)), n)
    lam = 1 + 10 ** rng.uniform(np.log10(LAM_RANGE[0] - 1), np.log10(LAM_RANGE[1]), n)
    lam = np.where(rng.uniform(size=n) < kv_fraction, np.inf, lam)
    Lam = 10 ** rng.uniform(*cast(tuple[float, float], np.log10(LAM_BIG_RANGE)), n)
    return nu, lam, Lam


def reference_values(nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(xi_Lam, w/w0) from mpmath, as the nearest doubles.

    Parameters
    ----------
    nu, lam, Lam : ndarray
        V/V0, E_inf/E0 and L/l of each point (dimensionless).

    Returns
    -------
    xi : ndarray
        The positive root xi_Lam per point.
    w : ndarray
        w/w0 per point.
    """
    xi = np.array([float(reference.cubic_roots(a, b, c)[2]) for a, b, c in zip(nu, lam, Lam, strict=True)])
    w = np.array([float(reference.w_ratio(a, b, c)) for a, b, c in zip(nu, lam, Lam, strict=True)])
    return xi, w


# fn is called without arguments; Callable[..., Any] lets callers pass lambdas with default
# arguments (lambda n=n: ...), whose type mypy cannot infer against Callable[[], Any]
def timing(fn: Callable[..., Any], repeats: int, inner: int = 1) -> Timing:
    """CPU time of one call of ``fn``: median, min and max over ``repeats``.

    Each repeat is the mean over ``inner`` back-to-back calls, after one untimed warm-up call.

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    repeats : int
        Timed repeats (>= 1).
    inner : int
        Calls per repeat (>= 1), for calls too short to time one by one.

    Returns
    -------
    Timing
        CPU seconds (``time.process_time``) per call.
    """
    fn()
    times = []
    for _ in range(repeats):
        t = time.process_time()
        for _ in range(inner):
            fn()
        times.append((time.process_time() - t) / inner)
    return Timing(float(np.median(times)), float(np.min(times)), float(np.max(times)), repeats)


def median_time(fn: Callable[..., Any], repeats: int) -> float:  # Callable[...]: as timing
    """Median wall time of ``repeats`` calls (no warm-up; kept for the fitting benchmarks).

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    repeats : int
        Timed calls (>= 1).

    Returns
    -------
    float
        Median wall time (``time.perf_counter``) of one call, s.
    """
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


# -- the strong baseline: a straightforward compiled loop -------------------------------------

_PLAIN: dict[str, Any] = {}


def plain_loop() -> tuple[Callable[..., Any], Callable[..., Any]]:
    """The strong baseline: a plain compiled loop, ``(loop, xi_loop)``.

    ``loop(nu, lam, Lam, out)`` fills ``out`` with w/w0 and ``xi_loop(nu, lam, Lam, out)``
    with xi_Lam, for 1-d float64 arrays of one length.

    What a competent user would write with numba from the paper: the cubic's two positive
    roots by the same algorithm as gvfit (the start of ``roots._start``, two Chebyshev steps
    and one Newton step, each step's two divisions merged into one), Theorem 1 over one
    division, one thread, no checks, nu = 0 and inf not special-cased. Compiled on first use
    (cached).
    """
    if not _PLAIN:
        import numba

        @numba.njit(cache=True, error_model="numpy", inline="always")
        def start(a: float, lb: float) -> tuple[float, float]:
            N = 2.0 + a
            D = 2.0 + a * N
            kv, big = N >= lb * D, a > 1e20
            num = (1.0 if big else N * D) if kv else 1.0
            return num, (a * (1.0 + a * lb) if big else (a * D + N) * (N + lb * D)) if kv else 2.0 * (a + lb)

        @numba.njit(cache=True, error_model="numpy", inline="always")
        def pos2(u: float, v: float, s: float, lb: float) -> tuple[float, float]:
            a, b, c, d = (1.0 + s) * u, s * u, (1.0 + s) * v, s * v
            n1, d1 = start(a, lb)
            n2, d2 = start(c, lb)
            t = (1.0 - lb * lb) / (d1 * d2)
            x, y = lb + n1 * d2 * t, lb + n2 * d1 * t
            for _ in range(2):
                h, k = 3.0 * x + a, 3.0 * y + c
                f, g = x * x * (x + a) - (x + b), y * y * (y + c) - (y + d)
                f1, g1 = x * (h + a) - 1.0, y * (k + c) - 1.0
                t = 1.0 / (f1 * g1)
                q, p = g1 * t, f1 * t
                r, z = f * q, g * p
                x, y = x - r * (1.0 + r * h * q), y - z * (1.0 + z * k * p)
            f, g = x * x * (x + a) - (x + b), y * y * (y + c) - (y + d)
            f1, g1 = x * (3.0 * x + 2.0 * a) - 1.0, y * (3.0 * y + 2.0 * c) - 1.0
            t = 1.0 / (f1 * g1)
            return x - f * g1 * t, y - g * f1 * t

        @numba.njit(cache=True, error_model="numpy")
        def pos(u: float, lam: float, s: float) -> float:
            a, b = (1.0 + s) * u, s * u
            lb = 1.0 / math.sqrt(lam)
            n, d = start(a, lb)
            x = lb + (1.0 - lb * lb) * (n / d)
            for _ in range(2):
                h = 3.0 * x + a
                q = 1.0 / (x * (h + a) - 1.0)
                r = (x * x * (x + a) - (x + b)) * q
                x = x - r * (1.0 + r * h * q)
            return x - (x * x * (x + a) - (x + b)) / (x * (3.0 * x + 2.0 * a) - 1.0)

        @numba.njit(cache=True, error_model="numpy")
        def loop(nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray, out: np.ndarray) -> None:
            for i in range(nu.size):
                v, la, L = nu[i], lam[i], Lam[i]
                s = 1.0 / (la - 1.0)
                rL = math.sqrt(L)
                x1, y = pos2(v, v / rL, s, 1.0 / math.sqrt(la))
                xL = rL * y
                P, sr = x1 * y, s * rL
                e = (v * ((1.0 + s) * P + sr) + P * (x1 + xL)) / (v * ((1.0 + s * L) * P + sr) + P * (L * x1 + xL))
                out[i] = L * e * e

        @numba.njit(cache=True, error_model="numpy")
        def xi_loop(nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray, out: np.ndarray) -> None:
            for i in range(nu.size):
                rL = math.sqrt(Lam[i])
                out[i] = rL * pos(nu[i] / rL, lam[i], 1.0 / (lam[i] - 1.0))

        _PLAIN.update(loop=loop, xi_loop=xi_loop, pos=pos)
    return _PLAIN["loop"], _PLAIN["xi_loop"]


def _w_by(method: str, nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        if method == "compiled":
            return np.asarray(m.w_ratio(nu, lam, Lam, backend="compiled"))
        if method == "numpy":
            return np.asarray(m.w_ratio(nu, lam, Lam, backend="numpy"))
        if method == "numpy_roots":
            return np.asarray(m.w_ratio(nu, lam, Lam, method="numpy"))
        if method == "plain_loop":
            out = np.empty(nu.size)
            plain_loop()[0](nu, lam, Lam, out)
            return out
        return np.asarray(m.w_ratio(nu, lam, Lam, method=method))  # type: ignore[arg-type]


def _xi_by(method: str, nu: np.ndarray, lam: np.ndarray, Lam: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        if method in ("compiled", "numpy"):
            return np.asarray(m.xi(nu, lam, Lam, backend=method))  # type: ignore[arg-type]
        if method == "numpy_roots":
            return np.asarray(m.xi(nu, lam, Lam, method="numpy"))
        if method == "plain_loop":
            out = np.empty(nu.size)
            plain_loop()[1](nu, lam, Lam, out)
            return out
        return np.asarray(m.xi(nu, lam, Lam, method=method))  # type: ignore[arg-type]


def evaluate_methods(
    n_time: int, n_acc: int, repeats: int, seed: int = 1, numpy_points: int = 2000
) -> tuple[list[MethodFigures], dict[str, Any]]:
    """Time and check every method; ratios of the per-point medians.

    ``numpy_roots`` is timed on the first ``numpy_points`` of the same points, with the same
    repeats and statistic, and scaled per point.

    Parameters
    ----------
    n_time : int
        Points of the timed call (:func:`domain_sample` with ``seed``).
    n_acc : int
        Points of the accuracy sample (seed ``seed + 1``), checked against mpmath.
    repeats : int
        Timing repeats.
    seed : int
        Seed of the timed sample.
    numpy_points : int
        Points ``numpy_roots`` is timed on.

    Returns
    -------
    rows : list of MethodFigures
        One per method of :data:`METHODS`.
    ratios : dict of str to float
        Ratios of the median CPU times per point (e.g. ``compiled_over_plain_loop``).
    """
    nu_t, lam_t, Lam_t = domain_sample(n_time, seed)
    nu_a, lam_a, Lam_a = domain_sample(n_acc, seed + 1)
    xi_ref, w_ref = reference_values(nu_a, lam_a, Lam_a)
    rows = []
    for method in METHODS:
        k = min(numpy_points, n_time) if method == "numpy_roots" else n_time
        sl = slice(0, k)
        t = timing(lambda method=method, sl=sl: _w_by(method, nu_t[sl], lam_t[sl], Lam_t[sl]), repeats).per(k)
        w, x = _w_by(method, nu_a, lam_a, Lam_a), _xi_by(method, nu_a, lam_a, Lam_a)
        ew, ex = _rel_err(w, w_ref), _rel_err(x, xi_ref)
        rows.append(
            MethodFigures(
                method,
                t.median,
                t.minimum,
                t.maximum,
                t.repeats,
                float(ew.max()),
                float(np.median(ew)),
                float(ex.max()),
                float(np.mean(~np.isfinite(w))),
                k,
                n_acc,
            )
        )
    by = {r.method: r.seconds_per_point for r in rows}
    ratios = {
        "compiled_over_plain_loop": by["compiled"] / by["plain_loop"],
        "numpy_roots_over_compiled": by["numpy_roots"] / by["compiled"],
        "numpy_over_compiled": by["numpy"] / by["compiled"],
        "cardano_over_compiled": by["cardano"] / by["compiled"],
        "numpy_roots_over_numpy": by["numpy_roots"] / by["numpy"],
    }
    return rows, ratios


def call_size_study(
    repeats: int, walkers: int = 16, points: int = 30, inner: int = 2000, seed: int = 3
) -> dict[str, Any]:
    """CPU time of one model call at the sampler's size (walkers x points), each method.

    Rows of walkers have their own (V0, lam, Lam), as in emcee's vectorised call; the plain
    loop gets the same 480 points already broadcast and flattened (it does not broadcast).

    Parameters
    ----------
    repeats : int
        Timing repeats.
    walkers : int
        Rows of parameters (walkers).
    points : int
        Velocities per row, log-spaced from 1e-9 to 0.1 m/s.
    inner : int
        Calls per repeat (the numpy backend gets a twentieth, at least 10).
    seed : int
        Seed of the walkers' parameters.

    Returns
    -------
    dict of str to object
        The sizes, :class:`Timing` (as a dict) per case, and the compiled / plain-loop ratio.
    """
    rng = np.random.default_rng(seed)
    V = np.geomspace(1e-9, 1e-1, points)
    V0 = 10 ** rng.uniform(-6, -4, walkers)
    lam = 1 + 10 ** rng.uniform(1, 4, walkers)
    Lam = 10 ** rng.uniform(4, 10, walkers)
    nu2, lam2, Lam2 = V[None, :] / V0[:, None], lam[:, None], Lam[:, None]
    flat = [np.ascontiguousarray(np.broadcast_to(a, nu2.shape)).ravel() for a in (nu2, lam2, Lam2)]
    out = np.empty(flat[0].size)
    loop = plain_loop()[0]
    from gvfit.model import _kernel

    k = _kernel.get()
    empty = [a[:0] for a in flat] + [out[:0]]
    cases: dict[str, Callable[[], Any]] = {
        "compiled_w_ratio": lambda: m.w_ratio(nu2, lam2, Lam2),
        "compiled_log_w_ratio_rows": lambda: m.log_w_ratio_rows(V, V0, lam, Lam),
        "numpy_w_ratio": lambda: m.w_ratio(nu2, lam2, Lam2, backend="numpy"),
        "plain_loop": lambda: loop(flat[0], flat[1], flat[2], out),
        # where the time of one call goes: the compiled driver called directly (no Python-side
        # lane checks), and the plain loop's call on empty arrays (numba's dispatch alone)
        "plain_loop_dispatch_only": lambda: loop(*empty),
    }
    if k is not None:
        cases["compiled_driver_only"] = lambda: k.w_ratio(nu2, lam2, Lam2)
    res = {
        name: asdict(timing(fn, repeats, inner=inner if "numpy" not in name else max(inner // 20, 10)))
        for name, fn in cases.items()
    }
    med = {name: t["median"] for name, t in res.items()}
    breakdown = {
        "plain_loop_dispatch": med["plain_loop_dispatch_only"],
        "plain_loop_loop": med["plain_loop"] - med["plain_loop_dispatch_only"],
    }
    if k is not None:
        breakdown.update(
            python_lane=med["compiled_w_ratio"] - med["compiled_driver_only"],
            compiled_driver=med["compiled_driver_only"],
            compiled_driver_over_plain_loop=med["compiled_driver_only"] / med["plain_loop"],
        )
    return {
        "walkers": walkers,
        "points": points,
        "seconds_per_call": res,
        "breakdown_seconds": breakdown,
        "compiled_over_plain_loop": med["compiled_w_ratio"] / med["plain_loop"],
    }


def inverse_and_gradient_study(n: int, repeats: int, seed: int = 4) -> dict[str, Any]:
    """Per-point cost of nu_of_w and log_gradient against w_ratio, both backends.

    On the same points: r = w_ratio(nu) at a domain sample, so the inverse recovers those nu.

    Parameters
    ----------
    n : int
        Points of the sample (the numpy backend times at most 20000 of them).
    repeats : int
        Timing repeats.
    seed : int
        Seed of the sample.

    Returns
    -------
    dict of str to object
        Per backend: the timings of the three functions, their ratios to w_ratio and the
        largest relative round-trip error w_ratio(nu_of_w(r)) / r - 1.
    """
    nu, lam, Lam = domain_sample(n, seed)
    r = np.asarray(m.w_ratio(nu, lam, Lam))
    out: dict[str, Any] = {"n": n}
    for backend in ("compiled", "numpy"):
        k = n if backend == "compiled" else min(n, 20000)
        sl = slice(0, k)
        tw = timing(lambda b=backend, sl=sl: m.w_ratio(nu[sl], lam[sl], Lam[sl], backend=b), repeats).per(k)
        ti = timing(lambda b=backend, sl=sl: m.nu_of_w(r[sl], lam[sl], Lam[sl], backend=b), repeats).per(k)
        tg = timing(lambda b=backend, sl=sl: m.log_gradient(nu[sl], lam[sl], Lam[sl], backend=b), repeats).per(k)
        back = np.asarray(m.w_ratio(m.nu_of_w(r[sl], lam[sl], Lam[sl], backend=backend), lam[sl], Lam[sl]))
        inside = (r[sl] > 1) & np.isfinite(back)
        out[backend] = {
            "n": k,
            "w_ratio": asdict(tw),
            "nu_of_w": asdict(ti),
            "log_gradient": asdict(tg),
            "nu_of_w_over_w_ratio": ti.median / tw.median,
            "log_gradient_over_w_ratio": tg.median / tw.median,
            "max_round_trip_rel_error": float(np.max(np.abs(back[inside] / r[sl][inside] - 1))),
        }
    ln_nu = _ln_nu_inverse()
    if ln_nu is not None and "compiled" in out:
        # the previous compiled inverse (safeguarded Newton in ln nu, one point at a time) on the
        # same points, same repeats: the baseline of the root-variable inverse now in use
        r2, lam2, Lam2 = r[None, :], lam[None, :], Lam[None, :]
        tl = timing(lambda: ln_nu(r2, lam2, Lam2), repeats).per(n)
        got, code = ln_nu(r2, lam2, Lam2)
        back = np.asarray(m.w_ratio(got[0], lam, Lam)) if code == 0 else np.full(n, np.nan)
        inside = (r > 1) & np.isfinite(back)
        tw = out["compiled"]["w_ratio"]["median"]
        out["compiled_ln_nu_newton"] = {
            "n": n,
            "nu_of_w": asdict(tl),
            "nu_of_w_over_w_ratio": tl.median / tw,
            "max_round_trip_rel_error": float(np.max(np.abs(back[inside] / r[inside] - 1))),
            "speed_up_of_root_variable_inverse": tl.median / out["compiled"]["nu_of_w"]["median"],
        }
    return out


def _ln_nu_inverse() -> Callable[..., Any] | None:
    """The compiled safeguarded Newton inverse in ln(nu) (the kernel module's), or None."""
    from gvfit.model import _kernel

    k = _kernel.get()
    return None if k is None else k.nu_of_w


# -- start-up, in fresh processes -------------------------------------------------------------

_STARTUP = {  # id: (label, code; None = gvfit fit --help)
    "python_pass": ("python -c pass", "pass"),
    "import_gvfit_model": ("import gvfit.model", "import gvfit.model"),
    "first_w_ratio_call": (
        "import gvfit.model + first w_ratio call (numba import, cached kernel load)",
        "import gvfit.model as m; m.w_ratio(1.0, 10.0, 10.0)",
    ),
    "import_numba": ("import numba", "import numba"),
    "fit_help": ("gvfit fit --help", None),
}


def _run_fresh(code: str | None, env: dict[str, str]) -> tuple[float, float]:
    """(CPU time (user + system), wall time) of a fresh interpreter running ``code``.

    ``code`` None: ``gvfit fit --help``.
    """
    import resource

    argv = [sys.executable, "-m", "gvfit.cli", "fit", "--help"] if code is None else [sys.executable, "-c", code]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(argv, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


def startup_study(repeats: int) -> dict[str, Any]:
    """CPU and wall time of fresh interpreters (median and spread over ``repeats``).

    The cases run interleaved (one of each per round, so that the machine's load hits all of
    them alike), after one untimed warm-up round (OS file cache, byte code, numba cache);
    ``python -c pass`` in the same rounds is the floor no command can beat. The kernel's
    one-off compile into an empty cache is timed once (what the first run after
    installation pays).

    Parameters
    ----------
    repeats : int
        Timed rounds.

    Returns
    -------
    dict of str to dict
        Per case: label, CPU seconds (median, minimum, maximum), wall seconds likewise, and
        the wall-time ratio to ``python -c pass``; plus ``cold_compile``.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    cpu: dict[str, list[float]] = {key: [] for key in _STARTUP}
    wall: dict[str, list[float]] = {key: [] for key in _STARTUP}
    for warm_up in [True] + [False] * repeats:
        for key, (_, code) in _STARTUP.items():
            c, w = _run_fresh(code, env)
            if not warm_up:
                cpu[key].append(c)
                wall[key].append(w)
    rows: dict[str, Any] = {}
    for key, (label, _) in _STARTUP.items():
        rows[key] = {
            "label": label,
            "median": float(np.median(cpu[key])),
            "minimum": float(np.min(cpu[key])),
            "maximum": float(np.max(cpu[key])),
            "repeats": repeats,
            "wall_median": float(np.median(wall[key])),
            "wall_minimum": float(np.min(wall[key])),
            "wall_maximum": float(np.max(wall[key])),
            "wall_over_python_pass": float(np.median(wall[key]) / np.median(wall["python_pass"])),
        }
    with tempfile.TemporaryDirectory() as cache:
        t, w = _run_fresh("import gvfit.model as m; m.w_ratio(1.0, 10.0, 10.0)", {**env, "NUMBA_CACHE_DIR": cache})
    rows["cold_compile"] = {
        "label": "first call into an empty kernel cache (the compile, paid once)",
        "median": t,
        "minimum": t,
        "maximum": t,
        "repeats": 1,
        "wall_median": w,
        "wall_minimum": w,
        "wall_maximum": w,
    }
    return rows


def as_records(rows: list[MethodFigures]) -> list[dict[str, Any]]:
    """The rows of the speed-accuracy table as JSON-ready dicts (one per method).

    Parameters
    ----------
    rows : list of MethodFigures
        The rows of :func:`evaluate_methods`.

    Returns
    -------
    list of dict
        One dict of the row's fields per method.
    """
    return [asdict(r) for r in rows]


def format_table(rows: list[MethodFigures], ratios: dict[str, float]) -> str:
    """The speed-accuracy table as printed text, with the speed ratios and their targets.

    Parameters
    ----------
    rows : list of MethodFigures
        One per root method: time per point (shown in ns, median and min-max), maximum and
        median relative error of w/w0, maximum relative error of xi, non-finite fraction.
    ratios : dict of str to float
        ``compiled_over_plain_loop``, ``numpy_roots_over_compiled``, ``numpy_over_compiled``
        and ``cardano_over_compiled`` (time ratios per point).

    Returns
    -------
    str
    """
    lines = [
        f"{'method':<12} {'ns/point':>10} {'(min-max)':>17} {'max rel err w':>14} {'median':>10} "
        f"{'max rel err xi':>15} {'non-finite':>10}"
    ]
    for r in rows:
        spread = f"({r.seconds_per_point_min * 1e9:.1f}-{r.seconds_per_point_max * 1e9:.1f})"
        lines.append(
            f"{r.method:<12} {r.seconds_per_point * 1e9:10.1f} {spread:>17} {r.max_rel_error_w:14.2e} "
            f"{r.median_rel_error_w:10.2e} {r.max_rel_error_xi:15.2e} {r.nonfinite_fraction:10.3%}"
        )
    lines.append(f"compiled / plain compiled loop = {ratios['compiled_over_plain_loop']:.2f} (target <= 2)")
    lines.append(f"numpy.roots / compiled = {ratios['numpy_roots_over_compiled']:.0f}x per point (target >= 1000x)")
    lines.append(
        f"numpy reference / compiled = {ratios['numpy_over_compiled']:.1f}x; "
        f"Cardano / compiled = {ratios['cardano_over_compiled']:.1f}x"
    )
    return "\n".join(lines)


def format_call_size(cs: dict[str, Any]) -> str:
    """Printed text of :func:`call_size_study`: time per call (us, median and min-max) per case.

    Parameters
    ----------
    cs : dict
        The study's result.

    Returns
    -------
    str
        The lines, with the compiled / plain-loop ratio.
    """
    lines = [f"one call at {cs['walkers']} walkers x {cs['points']} points (median, min-max over repeats):"]
    for name, t in cs["seconds_per_call"].items():
        lines.append(f"  {name:<28} {t['median'] * 1e6:9.2f} us  ({t['minimum'] * 1e6:.2f}-{t['maximum'] * 1e6:.2f})")
    lines.append(f"  compiled / plain loop = {cs['compiled_over_plain_loop']:.2f}  (target: <= 10 us per call)")
    b = cs.get("breakdown_seconds", {})
    if "python_lane" in b:
        lines.append(
            f"  where it goes: Python-side lane {b['python_lane'] * 1e6:.2f} us, compiled driver "
            f"{b['compiled_driver'] * 1e6:.2f} us ({b['compiled_driver_over_plain_loop']:.2f}x the plain loop); "
            f"plain loop = dispatch {b['plain_loop_dispatch'] * 1e6:.2f} us + loop {b['plain_loop_loop'] * 1e6:.2f} us"
        )
    return "\n".join(lines)


def format_inverse(inv: dict[str, Any]) -> str:
    """Printed text of :func:`inverse_and_gradient_study`, one line per backend.

    Times per point (ns) of w_ratio, nu_of_w and log_gradient, the ratios to w_ratio, and
    the largest relative round-trip error.

    Parameters
    ----------
    inv : dict
        The study's result.

    Returns
    -------
    str
        The lines.
    """
    lines = []
    for b in ("compiled", "numpy"):
        d = inv[b]
        lines.append(
            f"  {b:<9} per point: w_ratio {d['w_ratio']['median'] * 1e9:8.1f} ns, nu_of_w "
            f"{d['nu_of_w']['median'] * 1e9:8.1f} ns ({d['nu_of_w_over_w_ratio']:.1f}x, target <= 5x), "
            f"log_gradient {d['log_gradient']['median'] * 1e9:8.1f} ns "
            f"({d['log_gradient_over_w_ratio']:.1f}x); round trip <= {d['max_round_trip_rel_error']:.1e}"
        )
    if "compiled_ln_nu_newton" in inv:
        d = inv["compiled_ln_nu_newton"]
        lines.append(
            f"  previous compiled inverse (Newton in ln nu): nu_of_w {d['nu_of_w']['median'] * 1e9:8.1f} ns "
            f"({d['nu_of_w_over_w_ratio']:.1f}x w_ratio); the root-variable inverse is "
            f"{d['speed_up_of_root_variable_inverse']:.2f}x faster; round trip <= {d['max_round_trip_rel_error']:.1e}"
        )
    return "\n".join(lines)


def format_startup(st: dict[str, Any]) -> str:
    """Printed text of :func:`startup_study`: CPU and wall time (s) per case, median and range.

    Parameters
    ----------
    st : dict
        The study's result.

    Returns
    -------
    str
        One line per case.
    """
    return "\n".join(
        f"  {t['label']:<80} CPU {t['median']:7.3f} s ({t['minimum']:.3f}-{t['maximum']:.3f}), "
        f"wall {t['wall_median']:7.3f} s ({t['wall_minimum']:.3f}-{t['wall_maximum']:.3f}), "
        f"{t['repeats']}x"
        for t in st.values()
    )
