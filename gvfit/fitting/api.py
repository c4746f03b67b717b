"""``gvfit.fit``: from a Measurement to a :class:`FitResult` (the whole pipeline).

A short pipeline of named stages with typed outputs:

1. :func:`_setup` -- checked data, fixes, generator (:class:`Setup`);
2. :func:`_least_squares_stage` -- both rungs of the model ladder by least squares, the Zener
   model in the data's coordinates (log10 G_c, V1, V2, lam), plus the scaling limit
   (:class:`LadderFits`);
3. :func:`_branch_stage` -- a one-branch window's readings on exact grids
   (:class:`gvfit.fitting.branch_scene.BranchScene`), or else :func:`_sampling_stage` --
   independent DE ensembles started from approximate-posterior draws, to the gate, for the
   full model and (when it is a candidate) the scaling limit, one sampler per basin when
   least squares finds rival readings (:mod:`gvfit.fitting.basins`) (:class:`Posteriors`);
4. :func:`gvfit.fitting.scene.choose_scene` -- full model or scaling limit, by bridge
   sampling (:class:`gvfit.fitting.scene.SceneChoice`);
5. :func:`_reasons` -- the gate's and the checks' :class:`Verdict`; :func:`_summaries` --
   the intervals (:class:`Estimates`);
6. :func:`_record` -- the record from the stages' outputs: :func:`_guidance_stage`
   (identifiability, where to measure next), :func:`_diagnostics_record`,
   :func:`_selection_record`.
"""

from __future__ import annotations

import datetime as _dt
import platform
import sys
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from gvfit._version import __version__
from gvfit.errors import keyword
from gvfit.fitting.advice import next_measurements
from gvfit.fitting.branch_scene import (
    DECIDED_WEIGHT,
    ONE_BRANCH_DELTA,
    BranchScene,
    one_branch_scene,
    threshold_rival,
    undecided_note,
)
from gvfit.fitting.choices import NOISE_CHOICES, ModelChoice, NoiseChoice
from gvfit.fitting.coords import NOISE_PAIR
from gvfit.fitting.derived import Estimate, KnownPhysical, derived_samples, summarise_derived
from gvfit.fitting.errors import FitError
from gvfit.fitting.front import python_front
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.leastsq import LeastSquaresFit, least_squares
from gvfit.fitting.likelihood import MODEL_NAMES, NoiseModel, Objective, check_choice
from gvfit.fitting.parameters import MODEL_PARAMETERS, build_parameters
from gvfit.fitting.priors import Array, Prior
from gvfit.fitting.records import (
    AdviceRecord,
    DataRecord,
    DiagnosticsRecord,
    IdentifiabilityRecord,
    SelectionRecord,
    Status,
    records,
)
from gvfit.fitting.result import FitResult
from gvfit.fitting.sampling import MAX_STEPS, GateCriteria, Posterior, sample
from gvfit.fitting.scene import LIMIT_SHIFT_NOTE, SceneChoice, choose_scene, mode_weights
from gvfit.fitting.selection import (
    JUMP_MAX_SLOPE,
    Criteria,
    identifiability,
    information_criteria,
    jump_in_data,
    jump_probability,
    jump_verdict,
    ladder_verdict,
)
from gvfit.fitting.selection import hint as selection_hint
from gvfit.fitting.start import data_start, posterior_draws

LAPLACE_DRAWS = 4000
PREDICTIVE_DRAWS = 400


def _objective(
    data: Any,
    model: str,
    noise: NoiseModel,
    fix: dict[str, float],
    priors: dict[str, Prior],
    bounds: dict[str, tuple[float, float]],
    dof: float,
    system: str = "native",
    scene: str = "full",
) -> Objective:
    names = ["G0", "V0", "lam", "Lam", "sigma"]
    if noise == "errors-in-variables":
        names.append("sigma_V")
    if model == "kelvin-voigt":
        names.remove("lam")
        fix = {k: v for k, v in fix.items() if k != "lam"}
        priors = {k: v for k, v in priors.items() if k != "lam"}
        bounds = {k: v for k, v in bounds.items() if k != "lam"}
    params = build_parameters(tuple(names), fix, priors, bounds)
    return Objective(data, model, noise, params, dof=dof, system=system, scene=scene)  # type: ignore[arg-type]


def _laplace_samples(obj: Objective, ls: LeastSquaresFit, rng: np.random.Generator) -> tuple[Array, list[str]]:
    """Draws of N(theta*, C) truncated to the prior support (the prior's own truncation).

    A coordinate whose optimum sits at a prior bound, or whose Gaussian sd exceeds a quarter
    of its prior width (e.g. sigma_V pressed against its lower bound: no excess scatter in
    V), has no Gaussian neighbourhood inside the support; nearly every draw would leave it.
    Such a coordinate is held at its optimum and the others are drawn from their
    conditional normal given it. Its own interval, and those of quantities derived from it,
    are then not meaningful: the held names are returned, and the fit is marked
    not converged with the reason (run MCMC, or fix the parameter).
    """
    if ls.covariance is None:
        raise FitError(
            "the least-squares covariance is singular: the data do not determine "
            f"all of {list(obj.names)}; fix a parameter or run MCMC",
            value=ls.condition,
        )
    k = len(obj.names)
    mean, cov = np.asarray(ls.theta, dtype=float), np.asarray(ls.covariance, dtype=float)
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    held = np.array([name in ls.at_bound for name in obj.names]) | (sd > 0.25 * (obj.upper - obj.lower))
    x = np.tile(mean, (3 * LAPLACE_DRAWS, 1))
    f = ~held
    if f.any():
        c_ff = cov[np.ix_(f, f)]
        if held.any():
            c_fb, c_bb = cov[np.ix_(f, held)], cov[np.ix_(held, held)]
            c_ff = c_ff - c_fb @ np.linalg.solve(c_bb, c_fb.T)
        x[:, f] = rng.multivariate_normal(mean[f], 0.5 * (c_ff + c_ff.T), size=x.shape[0], method="cholesky")
    x = x[obj.in_bounds(x)]
    if x.shape[0] < 100:
        kw = keyword("mcmc", True)
        raise FitError(
            f"only {x.shape[0]} of {3 * LAPLACE_DRAWS} Laplace draws fall inside the prior bounds "
            f"of {list(obj.names[:k])}: the Gaussian approximation does not describe this posterior; "
            f"run MCMC ({kw}) or fix a parameter",
            value=x.shape[0],
        ).naming(kw)
    return x[:LAPLACE_DRAWS], [n for n, h in zip(obj.names, held, strict=True) if h]


# a fixed value or prior "contradicts the data" when freeing it improves the fit this much
CONFLICT_P_VALUE = 1e-3


def _constraint_conflict(
    data: Any,
    model: str,
    noise: NoiseModel,
    fix: dict[str, float],
    priors: dict[str, Prior],
    bounds: dict[str, tuple[float, float]],
    dof: float,
    lnl_constrained: float,
) -> str | None:
    """Likelihood-ratio check of the user's fixed values and priors against the data.

    Refits with the model parameters free and flat priors; if 2 (ln L_free - ln L_fixed)
    exceeds the chi-square quantile for p = CONFLICT_P_VALUE (degrees of freedom: the
    number of fixed or prior-constrained parameters), the constraint contradicts the data
    and the result is not presented as final: it answers a question the data reject.
    """
    model_fix = {k: v for k, v in fix.items() if k in MODEL_PARAMETERS and not (model == "kelvin-voigt" and k == "lam")}
    model_priors = {k: v for k, v in priors.items() if k in MODEL_PARAMETERS}
    names = sorted(set(model_fix) | set(model_priors))
    if not names:
        return None
    from scipy.stats import chi2  # here: importing scipy.stats costs ~1 s

    rest_fix = {k: v for k, v in fix.items() if k not in model_fix}
    rest_priors = {k: v for k, v in priors.items() if k not in model_priors}
    try:
        free = _objective(data, model, noise, rest_fix, rest_priors, bounds, dof)
    except FitError:
        return None  # too few points to free them: nothing to compare with
    fl = least_squares(free)
    lnl_free = float(free.log_likelihood(fl.theta)[0])
    stat = 2.0 * (lnl_free - lnl_constrained)
    p = float(chi2.sf(max(stat, 0.0), df=len(names)))
    if p >= CONFLICT_P_VALUE:
        return None
    phys = free.physical(fl.theta)
    alt = ", ".join(f"{k} = {float(phys[k][0]):.3g}" for k in names if k in phys)
    return (
        f"the data contradict the fixed values/priors for {names}: with them free the fit is better by "
        f"2 Delta ln L = {stat:.1f} (likelihood ratio, p = {p:.1e}); the free fit gives {alt}. Check the "
        "constraint (units? a different specimen?) before using this result"
    )


def _is_synthetic(measurement: Any) -> bool:
    """True when the data say they are synthetic.

    Either a ``synthetic`` attribute (the test generator's records) or a ``synthetic``
    metadata entry (files labelled so) marks them.
    """
    if bool(getattr(measurement, "synthetic", False)):
        return True
    meta = getattr(measurement, "metadata", None) or {}
    entry = meta.get("synthetic") if hasattr(meta, "get") else None
    value = getattr(entry, "value", entry)
    return str(value).strip().lower() in ("true", "yes", "1")


def _versions() -> dict[str, str]:
    from importlib.metadata import version  # not importing lmfit and emcee (~2 s) to read them

    import scipy

    return {
        "gvfit": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "lmfit": version("lmfit"),
        "emcee": version("emcee"),
    }


def _predictive(obj: Objective, samples: Array, rng: np.random.Generator) -> dict[str, Any]:
    d = obj.data
    V = np.geomspace(d.V.min() / 3, d.V.max() * 3, 60)
    idx = rng.choice(samples.shape[0], size=min(PREDICTIVE_DRAWS, samples.shape[0]), replace=False)
    phys = obj.physical(samples[idx])
    lnG = obj.log_model(phys, V)
    sd = phys["sigma"][:, None]
    if "sigma_V" in phys:  # a new point's V scatters too: its ln G by k sigma_V more
        sd = np.sqrt(sd**2 + (obj.log_slope(phys, V) * phys["sigma_V"][:, None]) ** 2)
    noisy = lnG + sd * rng.standard_normal(lnG.shape)
    q = np.exp(np.quantile(lnG, [0.5, 0.025, 0.975], axis=0))
    qn = np.exp(np.quantile(noisy, [0.025, 0.975], axis=0))
    return {
        "V": V.tolist(),
        "G_median": q[0].tolist(),
        "G_ci95": [q[1].tolist(), q[2].tolist()],
        "G_new_point_ci95": [qn[0].tolist(), qn[1].tolist()],
        "unit": {"V": "m/s", "G": "J/m^2"},
        "note": "G_ci95: band of the model curve; G_new_point_ci95 adds the fitted scatter",
    }


N_ENSEMBLES = 4


@dataclass(frozen=True)
class Setup:
    """Checked inputs of one fit.

    Attributes
    ----------
    data : Any
        The measured points in SI units with their provenance (:class:`gvfit.fitting.inputs.FitData`).
    model : str
        Model asked for: "zener", "kelvin-voigt" or "auto".
    noise : NoiseModel
        Noise model: "lognormal", "errors-in-variables" or "student-t" (``auto`` resolved).
    fix : dict[str, float]
        Parameters held fixed, by name, in their SI units.
    priors : dict[str, Prior]
        Priors other than the default log-uniform, by parameter name.
    bounds : dict[str, tuple[float, float]]
        Bounds replacing the defaults, by parameter name, in SI units.
    dof : float
        Degrees of freedom of Student-t noise.
    rng : np.random.Generator
        Random generator every stochastic stage draws from (seeded).
    synthetic : bool
        Whether the data are labelled synthetic.
    accepted_ranges : list[Any]
        Values outside their plausible range that were accepted on request when loading (one line each).
    noise_reason : str or None
        Why ``auto`` chose ``noise``; None when the noise model was given.
    """

    data: Any
    model: str
    noise: NoiseModel
    fix: dict[str, float]
    priors: dict[str, Prior]
    bounds: dict[str, tuple[float, float]]
    dof: float
    rng: np.random.Generator
    synthetic: bool
    accepted_ranges: list[Any]
    noise_reason: str | None = None


@dataclass(frozen=True)
class LadderFits:
    """Least squares of every candidate model; ``obj``/``ls`` are the chosen rung's.

    Attributes
    ----------
    chosen : str
        Model fitted further: the preferred one under "auto", else the one asked for.
    preferred : str
        Model the information criteria prefer.
    statement : str
        One sentence stating the ladder's verdict.
    crit : dict[str, Criteria]
        Information criteria of each candidate model, by name.
    obj : Objective
        Objective of the chosen model.
    ls : LeastSquaresFit
        Least-squares fit of the chosen model.
    limit : Objective | None
        The scaling limit of the chosen Zener model, when it is a candidate scene.
    limit_ls : LeastSquaresFit | None
        Least-squares fit of the scaling-limit scene; None when it is not a candidate.
    rungs : dict[str, tuple[Objective, LeastSquaresFit]]
        Objective and least-squares fit of every rung fitted, by model name (the chosen one's
        are ``obj`` and ``ls``).
    """

    chosen: str
    preferred: str
    statement: str
    crit: dict[str, Criteria]
    obj: Objective
    ls: LeastSquaresFit
    limit: Objective | None
    limit_ls: LeastSquaresFit | None
    rungs: dict[str, tuple[Objective, LeastSquaresFit]] = field(default_factory=dict)


@dataclass(frozen=True)
class Posteriors:
    """Samples (data coordinates of each objective) and the runs that made them.

    Attributes
    ----------
    full : Posterior | None
        Sampler run of the full objective; None without MCMC.
    limit : Posterior | None
        Sampler run of the scaling-limit scene; None when not sampled.
    held : tuple[str, ...]
        Coordinates held at their optimum in the Laplace draws (not meaningful there).
    samples : Array
        Kept samples of the full (chosen-rung) model, in ``LadderFits.obj`` coordinates.
    modes : list[dict[str, Any]]
        ``diagnostics.mode_weights``: per reading ``{"G_c", "weight", "unit"}`` (J/m^2); empty for fewer than two.
    """

    full: Posterior | None
    limit: Posterior | None
    held: tuple[str, ...]
    samples: Array
    modes: list[dict[str, Any]]


def _setup(
    measurement: Any,
    sample_height: float | None,
    model: str,
    noise: NoiseChoice,
    fix: dict[str, float] | None,
    priors: dict[str, Prior] | None,
    bounds: dict[str, tuple[float, float]] | None,
    cutoff_length: float | None,
    dof: float,
    seed: int | None,
) -> Setup:
    check_choice(model, (*MODEL_NAMES, "auto"), "model")
    check_choice(noise, NOISE_CHOICES, "noise model")
    data = as_fit_data(measurement, sample_height)
    fix = dict(fix or {})
    if cutoff_length is not None:
        if data.sample_height is None:
            raise FitError("cutoff_length given but no sample height: Lam = L/l needs L")
        if not cutoff_length > 0:
            raise FitError(f"cutoff length {cutoff_length!r} m must be > 0", value=cutoff_length)
        if "Lam" in fix:
            raise FitError("give either cutoff_length or fix['Lam'], not both")
        fix["Lam"] = data.sample_height / cutoff_length
    resolved, reason = resolve_noise(noise, model, fix)
    return Setup(
        data,
        model,
        resolved,
        fix,
        dict(priors or {}),
        dict(bounds or {}),
        dof,
        np.random.default_rng(seed),
        _is_synthetic(measurement),
        list(getattr(getattr(measurement, "provenance", None), "accepted_ranges", ())),
        reason,
    )


def resolve_noise(noise: NoiseChoice, model: str, fix: dict[str, Any]) -> tuple[NoiseModel, str | None]:
    """The noise model ``noise`` stands for, and why when it is ``auto``.

    ``auto`` is errors in variables (the scatter of V fitted beside that of ln G, each point's
    variance sigma^2 + k^2 sigma_V^2 with k = d ln G/d ln V) for the Zener model with G0, V0
    and Lam free: it is sampled in the data coordinates, where the noise pair makes its
    posterior one band. Lab velocities scatter, and the log-normal model then gives the
    points beside the jump, where G_c is set and a V error hardly moves G, the scatter of
    the steep ends of the window: its G_c intervals come out too wide (the calibration in
    ``reports/benchmarks/``). ``auto`` is the log-normal model for the Kelvin-Voigt rung or
    model "auto" (their native coordinates keep the errors-in-variables posterior L-shaped)
    and when G0, V0 or Lam is fixed. Windows with one branch only are read under the
    log-normal model either way (see :func:`fit`).

    Parameters
    ----------
    noise : {"auto", "lognormal", "errors-in-variables", "student-t"}
        The noise model asked for.
    model : str
        The model asked for: "zener", "kelvin-voigt" or "auto".
    fix : dict of str to float
        The parameters held fixed, by name.

    Returns
    -------
    noise : {"lognormal", "errors-in-variables", "student-t"}
        The noise model fitted.
    reason : str or None
        Why ``auto`` chose it; None when ``noise`` was not ``auto``.
    """
    if noise != "auto":
        return noise, None
    if _system_for(model, fix) == "data":
        return "errors-in-variables", (
            "auto: errors in variables, the scatter of V fitted beside that of ln G (Zener model in "
            "the data coordinates)"
        )
    why = "G0, V0 or Lam fixed" if model == "zener" else f"model {model!r}"
    return "lognormal", (
        f"auto: log-normal ({why}: the errors-in-variables posterior is sampled in the data "
        "coordinates of the Zener model only)"
    )


def _system_for(model: str, fix: dict[str, Any]) -> str:
    """The data coordinates whenever G0, V0, Lam are free (Zener); else the native ones."""
    if model != "zener" or any(k in fix for k in ("G0", "V0", "Lam")):
        return "native"
    return "data"


def _limit_is_candidate(s: Setup, obj: Objective) -> bool:
    """Whether the scaling limit is a candidate scene.

    It is when lam is free with the default prior and no model parameter carries a user
    prior (then both scenes share one prior, see coords).
    """
    return obj.system == "data" and "lam" in obj.names and not any(k in s.priors for k in MODEL_PARAMETERS)


LOGNORMAL_READING = (
    "; read with the log-normal noise model (the one-branch readings have no errors-in-variables "
    "form: the scatter of V is absorbed into that of ln G)"
)
"""Appended to the scene's reason when a one-branch window asked for errors in variables."""


def _ladders(s: Setup) -> tuple[Setup, LadderFits | None, LadderFits]:
    """The least-squares ladders of a fit: (log-normal setup, its ladder or None, the fit's ladder).

    Under errors in variables the window is first read under the log-normal model, whose
    optima start the least squares (:func:`_seeded`) and whose reading stands for the
    one-branch scenes (they are log-normal; a one-branch scene is then recorded as such);
    otherwise the log-normal setup is ``s`` itself and its ladder None.
    """
    bs = replace(s, noise="lognormal") if s.noise == "errors-in-variables" else s
    blf = _least_squares_stage(bs) if bs is not s else None
    return bs, blf, _least_squares_stage(s, blf)


def _seeded(obj: Objective, seed: Objective, fit: LeastSquaresFit | None) -> list[Array] | None:
    """Starts for ``obj`` (errors in variables) from the optima of ``fit`` (log-normal), or None.

    The curve's optimum under errors in variables lies in a basin of the log-normal model, so
    the log-normal fit's optimum and its rival readings (``seed``'s coordinates) are the
    starts, each taking sigma (as sigma_total in the noise pair) from it and the scatter of V
    from the data start; None when ``fit`` is None (the grid starts are used then).
    """
    if fit is None:
        return None
    base = data_start(obj)
    starts = []
    for theta in (fit.theta, *fit.rival_thetas):
        x = base.copy()
        for name, v in zip(seed.names, theta, strict=True):
            target = "sigma_total" if name == "sigma" and obj.coords.noise_pair else name
            x[obj.names.index(target)] = v
        starts.append(x)
    return starts


def _least_squares_stage(s: Setup, seed: LadderFits | None = None) -> LadderFits:
    """Least squares of every rung (and of the scaling limit where it is a candidate).

    ``seed``: the same rungs fitted under the log-normal model (errors in variables only);
    their optima are then the starts (:func:`_seeded`) in place of the data and grid starts,
    and each fit reports the log-normal stage's starts and how many reached its optimum.
    """
    objs: dict[str, Objective] = {}
    fits: dict[str, LeastSquaresFit] = {}
    for m in MODEL_NAMES:
        if m == "kelvin-voigt" and s.model == "zener" and s.data.n <= 4:
            continue
        try:
            objs[m] = _objective(s.data, m, s.noise, s.fix, s.priors, s.bounds, s.dof, _system_for(m, s.fix))
        except FitError:
            if m == s.model:
                raise
            continue
    limit = limit_ls = None
    z = objs.get("zener")
    if z is not None and _limit_is_candidate(s, z):
        limit = _objective(s.data, "zener", s.noise, s.fix, s.priors, s.bounds, s.dof, "data", "limit")
        limit_ls = least_squares(limit, _seeded(limit, seed.limit, seed.limit_ls) if seed and seed.limit else None)
        if seed and seed.limit_ls is not None:
            limit_ls = replace(limit_ls, n_starts=seed.limit_ls.n_starts, n_reached=seed.limit_ls.n_reached)
    for m, obj in objs.items():
        extra = None
        if seed is not None and m in seed.rungs:  # the log-normal stage's starts: so are their counts
            first = seed.rungs[m][1]
            starts = _seeded(obj, *seed.rungs[m])
            fits[m] = replace(least_squares(obj, starts), n_starts=first.n_starts, n_reached=first.n_reached)
            continue
        if m == "zener" and limit_ls is not None:
            # the limit's optimum at large lam is a start in the basin a lab window lands in
            j = obj.names.index("lam")
            t_lo, t_hi = obj.coords.lam_interval(limit_ls.theta[None, :])
            extra = np.insert(limit_ls.theta, j, float(t_lo[0] + 0.8 * (t_hi[0] - t_lo[0])))
        fits[m] = least_squares(obj, extra_start=extra)
    crit = {m: information_criteria(objs[m], fits[m].theta) for m in fits}
    preferred, statement = ladder_verdict(crit.get("kelvin-voigt"), crit.get("zener"))
    chosen = preferred if s.model == "auto" else s.model
    if chosen != "zener":
        limit = limit_ls = None
    rungs = {m: (objs[m], fits[m]) for m in fits}
    return LadderFits(chosen, preferred, statement, crit, objs[chosen], fits[chosen], limit, limit_ls, rungs)


def _walkers(
    obj: Objective, anchors: list[tuple[Array, Array | None, bool]], rng: np.random.Generator, n_walkers: int | None
) -> Array:
    k = obj.nfree
    per = max(n_walkers or 0, 2 * k + 2, 12)
    per += per % 2
    return posterior_draws(obj, anchors, N_ENSEMBLES * per, rng)


def _rival_basins(s: Setup, lf: LadderFits, floor_G_c: float | None) -> list[Any]:
    """The basins of G_c the least-squares optima fall in (:func:`gvfit.fitting.basins.basins_of`).

    Empty for one optimum; more than one basin is rival readings, each sampled on its own.
    """
    from gvfit.fitting.basins import basins_of

    optima = [(_g_c_of(lf.obj, lf.ls.theta), 0.0), *lf.ls.rivals]
    if floor_G_c is not None and all(g > float(np.max(s.data.G)) for g, _ in optima):
        optima.append((floor_G_c, float("inf")))  # only threshold optima: the fast reading's floor is a basin
    return basins_of(optima, float(np.max(s.data.G))) if len(optima) > 1 else []


def _sampling_stage(
    s: Setup,
    lf: LadderFits,
    mcmc: bool,
    n_walkers: int | None,
    min_steps: int,
    max_steps: int,
    gate: GateCriteria | None,
    floor_G_c: float | None = None,
) -> Posteriors:
    obj, ls = lf.obj, lf.ls
    if not mcmc:
        samples, held = _laplace_samples(obj, ls, s.rng)
        return Posteriors(None, None, tuple(held), samples, [])
    anchors: list[tuple[Array, Array | None, bool]] = [(ls.theta, ls.covariance, False)]
    if lf.limit_ls is not None:
        anchors.append((lf.limit_ls.theta, lf.limit_ls.covariance, True))
    for theta in ls.rival_thetas:
        anchors.append((theta, ls.covariance, False))
    from gvfit.fitting.basins import BasinPosterior, combine, run_basin

    lo = min(min_steps, max_steps)
    groups = _rival_basins(s, lf, floor_G_c)
    full: Posterior
    if len(groups) > 1:  # rival readings: one run per basin of G_c, combined by evidence (gvfit.fitting.basins)

        def start(sl: Any) -> Array:
            return _walkers(sl, anchors, s.rng, n_walkers)

        runs = [run_basin(obj, b, start, s.rng, N_ENSEMBLES, lo, max_steps, gate) for b in groups]
        full = combine(obj, runs)
    else:
        full = sample(obj, _walkers(obj, anchors, s.rng, n_walkers), s.rng, N_ENSEMBLES, lo, max_steps, gate)
    lim = None
    if lf.limit is not None and lf.limit_ls is not None and not _limit_rejected(lf):
        la = [
            (lf.limit_ls.theta, lf.limit_ls.covariance, False),
            (np.delete(ls.theta, obj.names.index("lam")), None, False),
        ]
        lim = sample(lf.limit, _walkers(lf.limit, la, s.rng, n_walkers), s.rng, N_ENSEMBLES, lo, max_steps, gate)
    modes: list[dict[str, Any]] = []
    if isinstance(full, BasinPosterior):
        modes = list(full.modes)
    elif ls.rivals:
        gc = (
            np.log10(obj.physical(full.samples)["G_c"])
            if "G_c" in obj.names
            else np.log10(obj.physical(full.samples)["lam"] * obj.physical(full.samples)["G0"])
        )
        best = float(_g_c_of(obj, ls.theta))
        modes = mode_weights(gc, [best, *(g for g, _ in ls.rivals)])
    return Posteriors(full, lim, (), full.samples, modes)


LIMIT_REJECTED = 25.0
"""ln posterior density by which the scaling limit's optimum falls below the full model's
beyond which the limit is rejected without sampling it: an Occam factor for lam (prior range
over posterior width) above e^25 would need a lam prior wider than 10^10 posterior widths."""


def _limit_rejected(lf: LadderFits) -> bool:
    return lf.limit_ls is not None and 0.5 * (lf.limit_ls.cost - lf.ls.cost) > LIMIT_REJECTED


def _g_c_of(obj: Objective, theta: Array) -> float:
    p = obj.physical(theta)
    return float(p["G_c"][0]) if "G_c" in p else float(p["lam"][0] * p["G0"][0])


def _reasons(lf: LadderFits, post: Posteriors, conflict: str | None, scene: SceneChoice) -> tuple[list[str], bool]:
    ls = lf.ls
    reasons: list[str] = []
    if not ls.success:
        reasons.append(f"least squares did not converge: {ls.message}")
    if post.full is None and ls.at_bound:
        reasons.append(f"least-squares optimum at a prior bound for {list(ls.at_bound)}")
    used = post.limit if scene.scene == "limit" else post.full
    for run in (post.full, used):
        if run is not None and not run.gate.passed:
            reasons.extend(r for r in run.gate.reasons if r not in reasons)
    if conflict is not None:
        reasons.append(conflict)
    if ls.rivals and post.full is None:
        alt = "; ".join(f"G_c ~ {gc:.3g} J/m^2 (-2 ln p higher by {d:.1f})" for gc, d in ls.rivals[:3])
        if len(ls.rivals) > 3:
            alt += f"; and {len(ls.rivals) - 3} more"
        reasons.append(
            f"the data do not decide where the jump is: other optima fit nearly as well ({alt}); "
            "the intervals describe one of them only. Typical cause: a branch is missing, so one "
            "plateau (w0, w_c or w_inf) can be read as another; measure over a wider range of G"
        )
    held_model = [n for n in post.held if n in ("G0", "V0", "lam", "Lam", "G_c", "V1", "V2")]
    if post.held:
        reasons.append(
            f"Laplace approximation invalid for {list(post.held)} (unconstrained or at a prior bound): "
            "held at the optimum, so their intervals are not meaningful"
            + (
                " (V_share is sigma_V/sigma, sigma_total sqrt(sigma^2 + sigma_V^2): sigma and sigma_V are those)"
                if set(post.held) & set(NOISE_PAIR)
                else ""
            )
            + ("; run MCMC or fix them" if held_model else "")
        )
    converged = (
        ls.success
        and all(r is None or r.gate.passed for r in (post.full, used))
        and not held_model
        and not (ls.rivals and post.full is None)
        and conflict is None
    )
    return reasons, converged


EDGE_FRACTION = 0.05
"""The lam posterior 'runs to a prior edge' when its 95 % quantile is within this fraction
of the log10(lam - 1) prior range of the upper bound."""


def _lam_edge_position(obj: Objective, samples: Array) -> Array | None:
    """Where each sample's t = log10(lam - 1) lies in the interval its prior allows.

    The interval is the one allowed at the sample's G_c, V1, V2 (0 = lower end, 1 = upper
    end); None outside the data coordinates. The upper end is set by whichever bound binds
    first (lam, G0 = G_c/lam, V0 = V1/sqrt(lam), Lam), so this, not the lam bound alone, says
    whether lam's posterior runs to a prior edge.
    """
    if obj.system != "data" or "lam" not in obj.names:
        return None
    t_lo, t_hi = obj.coords.lam_interval(samples)
    t = samples[:, obj.names.index("lam")]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.clip((t - t_lo) / (t_hi - t_lo), 0.0, 1.0)


def _lam_at_edge(u: Array | None) -> tuple[bool, bool]:
    """(runs to the upper edge, runs to the lower edge) of the allowed lam interval.

    ``u``: the samples' :func:`_lam_edge_position`.
    """
    if u is None:
        return False, False
    q = np.quantile(u, [0.025, 0.975])
    return bool(q[1] > 1.0 - EDGE_FRACTION), bool(q[0] < EDGE_FRACTION)


def _lam_summary(obj: Objective, samples: Array, scene: str, lam: Array) -> Estimate:
    """Summary of lam: an interval, or the bound it is when its posterior runs to the prior edge.

    ``lam``: the samples' physical lam.
    """
    p = obj.param("lam")
    if p.fixed is not None:
        return Estimate.of(np.full(2, p.fixed), p.unit, fixed=True)
    lo, hi = p.coord_bounds
    t = np.log10(lam - 1.0)
    q05, q95 = np.quantile(t, [0.05, 0.95])
    u = _lam_edge_position(obj, samples)  # None outside the data coordinates
    at_edge = _lam_at_edge(u)[0] if obj.system == "data" else hi - q95 < EDGE_FRACTION * (hi - lo)
    bound = float(1.0 + 10.0**q05)
    if scene == "limit":
        return Estimate(
            None,
            None,
            None,
            p.unit,
            note=f"scaling limit: lam -> inf (the data do not see lam); lam >= {bound:.3g} "
            "(5 % quantile of the full model's posterior)",
        )
    s = Estimate.of(lam, p.unit)
    if at_edge:
        return Estimate(
            s.median,
            s.ci68,
            s.ci95,
            s.unit,
            note=f"bounded below only: lam >= {bound:.3g} (5 % quantile); the posterior runs to "
            f"{_lam_limiter(obj, samples, u)}, so {_lam_prior_part(u)} the prior's",
        )
    return s


def _lam_prior_part(u: Array | None) -> str:
    """Which of lam's summaries the prior edge sets.

    Those whose quantile of ``u``, the samples' position in the allowed t interval
    (:func:`_lam_edge_position`), lies within :data:`EDGE_FRACTION` of its upper end.
    """
    if u is None:
        return "its median and upper limits are"
    q50, q84 = np.quantile(u, [0.5, 0.84])
    if q50 > 1.0 - EDGE_FRACTION:
        return "its median and upper limits are"
    if q84 > 1.0 - EDGE_FRACTION:
        return "its upper limits (68 % and 95 %) are"
    return "its 95 % upper limit is"


def _lam_limiter(obj: Objective, samples: Array, u: Array | None) -> str:
    """The prior bound that lam's posterior runs to, in words.

    The one that sets the upper end of the allowed t interval for most samples near that end
    (``u``: the samples' :func:`_lam_edge_position`; None outside the data coordinates), else
    lam's own.
    """
    p = obj.param("lam")
    name = "lam"
    if u is not None:
        near = samples[u > 1.0 - EDGE_FRACTION]
        if near.shape[0]:
            names, counts = np.unique(obj.coords.lam_upper_limiter(near), return_counts=True)
            name = str(names[np.argmax(counts)])
    if name == "G0":
        return f"the prior bound G0 >= {obj.param('G0').lower:.3g} J/m^2 (G0 = G_c/lam)"
    if name == "V0":
        return f"the prior bound V0 >= {obj.param('V0').lower:.3g} m/s (V0 = V_jump_start/sqrt(lam))"
    if name == "Lam":
        return f"the prior bound Lam <= {obj.param('Lam').upper:.3g} (Lam = lam (V_jump_end/V_jump_start)^2)"
    return f"the prior bound lam <= {p.upper:.3g}"


def _summaries(
    s: Setup, lf: LadderFits, post: Posteriors, scene: SceneChoice, known: KnownPhysical | None
) -> tuple[dict[str, Estimate], dict[str, Estimate]]:
    obj = lf.obj
    phys = obj.physical(post.samples)
    parameters: dict[str, Estimate] = {}
    for name in (*MODEL_PARAMETERS, "sigma", "sigma_V"):
        if name not in phys:
            continue
        if name == "lam" and lf.chosen == "kelvin-voigt":
            parameters[name] = Estimate(
                None, None, None, "1", fixed=True, note="Kelvin-Voigt limit: lam = E_inf/E0 = inf"
            )
            continue
        if name == "lam" and lf.chosen == "zener":
            parameters[name] = _lam_summary(obj, post.samples, scene.scene, phys["lam"])
            continue
        p = obj.param(name)
        parameters[name] = Estimate.of(phys[name], p.unit, fixed=p.fixed is not None)
    dsamp = derived_samples(phys, s.data.sample_height, known)
    derived = summarise_derived(dsamp, lf.chosen == "kelvin-voigt", s.data.sample_height)
    if scene.scene == "limit" and post.limit is not None and lf.limit is not None:
        lp = lf.limit.physical(post.limit.samples)
        note = "scaling limit lam, Lam -> inf at fixed G_c, V1, V2: the data do not determine it"
        for name in ("G0", "V0", "Lam"):
            parameters[name] = Estimate(None, None, None, parameters[name].unit, note=f"{name}: {note}")
        parameters["sigma"] = Estimate.of(lp["sigma"], "1")
        if "sigma_V" in lp:
            parameters["sigma_V"] = Estimate.of(lp["sigma_V"], "1")
        # G_c, the jump velocities, G_inf and w_c stay the full model's, marginalised over every
        # lam the data allow: the limit fixes 1/lam = 0 and moves them by O(1/lam) (see
        # gvfit.fitting.scene.LIMIT_SHIFT_NOTE)
        for name in ("G_c", "w_c", "V_jump_start", "V_jump_end", "G_inf", "jump_decades"):
            if name in derived:
                derived[name] = replace(derived[name], note=LIMIT_SHIFT_NOTE)
        for name in ("w0", "l", "E0", "E_inf", "eps_c", "eta", "mu"):
            if name in derived:
                derived[name] = Estimate(None, None, None, derived[name].unit, note=f"{name}: {note}")
    return parameters, derived


def _lam_edges_in(ident: list[Any], obj: Objective, samples: Array) -> list[Any]:
    """Judge lam's identifiability against the interval its prior allows per sample.

    The interval is the one at each sample's (G_c, V1, V2) (see :func:`_lam_edge_position`)
    instead of the lam bounds alone; the hint is :func:`gvfit.fitting.selection.hint`'s.
    """
    u = _lam_edge_position(obj, samples)
    if u is None:
        return ident
    up, down = _lam_at_edge(u)
    status = (
        "not constrained" if up and down else "bounded below only" if up else "bounded above only" if down else None
    )
    if status is None:
        return ident
    out = []
    for i in ident:
        if i.name == "lam" and i.status != status:
            why = selection_hint("lam", status, obj, samples)
            msg = (
                f"lam is {status}: its posterior runs to the edge of what the prior allows at the fitted "
                "G_c and jump velocities (G0 = G_c/lam, V0 = V1/sqrt(lam), Lam and lam within their bounds)"
            )
            i = replace(i, status=status, message=msg + (f": {why}" if why else ""))
        out.append(i)
    return out


def _gate_json(run: Posterior | None, gate: GateCriteria | None) -> dict[str, Any]:
    if run is None:
        return {"passed": False, "tau": None, "ess": None, "acceptance": None, "rhat": None}
    g = run.gate
    return {
        "passed": g.passed,
        "tau": g.tau,
        "ess": g.ess,
        "ess_tail": g.ess_tail,
        "acceptance": g.acceptance,
        "rhat": g.rhat,
        "n_steps": g.n_steps,
        "discard": g.discard,
        "n_walkers": g.n_walkers * g.n_ensembles,
        "n_ensembles": g.n_ensembles,
        "walkers_per_ensemble": g.n_walkers,
        "stranded_walkers": list(g.stranded),
        "reasons": list(g.reasons),
        "seconds": run.seconds,
        "n_evaluations": run.n_evaluations,
        "coordinates": list(run.names),
        "criteria": asdict(gate or GateCriteria()),
    }


@python_front  # units, MeasurementSet members, points in the record
def fit(
    measurement: Any,
    *,
    sample_height: float | None = None,
    model: ModelChoice = "zener",
    noise: NoiseChoice = "auto",
    fix: dict[str, float] | None = None,
    priors: dict[str, Prior] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    cutoff_length: float | None = None,
    known: KnownPhysical | None = None,
    mcmc: bool = True,
    seed: int | None = 0,
    n_walkers: int | None = None,
    min_steps: int = 600,
    max_steps: int = MAX_STEPS,
    gate: GateCriteria | None = None,
    dof: float = 4.0,
) -> FitResult:
    """Fit the Zener (or Kelvin-Voigt) model to G-V data with honest uncertainty.

    Parameters
    ----------
    measurement : Measurement or (V, G)
        A :class:`gvfit.data.Measurement` or any object with SI arrays ``.V`` (m/s) and
        ``.G`` (J/m^2) (per-point ``G_err``/``V_err`` used when present), or a pair of arrays.
    sample_height : float, optional
        L in metres (default: from the measurement's metadata). Needed for w_c and l.
    model : {"zener", "kelvin-voigt", "auto"}
        "auto" picks by BIC (see :mod:`gvfit.fitting.selection`); both rungs are always
        fitted by least squares and compared in ``result.selection``. Within "zener" the
        scene (full model or its scaling limit lam, Lam -> inf) is chosen by bridge-sampling
        evidence, see :mod:`gvfit.fitting.scene` and ``result.selection["scene"]``.
    noise : {"auto", "lognormal", "errors-in-variables", "student-t"}
        See :mod:`gvfit.fitting.likelihood`. "auto" (default) is errors in variables (the
        scatter of V fitted too) for the Zener model with G0, V0 and Lam free, and the
        log-normal model otherwise (:func:`resolve_noise`); the record's ``noise`` names
        the model fitted and why. Windows with one branch only are read under the
        log-normal model whatever is asked (their readings have no errors-in-variables form).
    fix : dict, optional
        Known values, e.g. ``{"lam": 1000.0}`` (E_inf/E0 from DMA) or ``{"Lam": 2e5}``.
    priors : dict, optional
        e.g. ``{"lam": LogNormal(800, 0.2)}``; default log-uniform within the bounds.
    bounds : dict, optional
        Parameter name -> (lower, upper) in the parameter's SI unit, replacing its default
        bounds (e.g. ``{"G0": (1.0, 100.0)}`` in J/m^2); checked to lie inside its domain.
    cutoff_length : float, optional
        Known cutoff l in metres: fixes Lam = L/l (needs the sample height).
    known : KnownPhysical, optional
        E0 / E_inf / eps_c and mu / eta for the physical parameters in ``result.derived``.
    mcmc : bool
        False: least squares only, Laplace intervals, status "least-squares-only".
    seed : int or None
        Seeds one ``numpy.random.Generator`` for the walkers, the sampler and the draws.
    n_walkers : int, optional
        Walkers per ensemble (default max(12, 2k + 2)); 4 independent ensembles are run.
    min_steps, max_steps : int
        The sampler runs at least ``min_steps`` and extends to the gate, at most ``max_steps``.
    gate : GateCriteria, optional
        Thresholds of the sampling convergence gate (default :class:`GateCriteria`).
    dof : float
        Degrees of freedom of the Student-t noise (used when ``noise="student-t"``; > 0).

    Returns
    -------
    FitResult
        ``status == "final"`` only when least squares converged and the sampling gate passed
        (for the full model and, when reported, the scaling limit). A window on one branch
        only (scene "slow-branch" or "fast-branch", :mod:`gvfit.fitting.branch_scene`) is
        final when the exact grid posterior of every reading it samples is resolved: it
        reports what the data determine (G_c and one jump velocity when one reading carries
        95 % of the evidence; otherwise G_c per reading, as an interval or a bound, and no
        single G_c) and the rest as bounds (G_c's lower limit on the slow branch, the unseen
        jump end), with every reading, its weight and what it determines in
        ``selection["scene"]["readings"]`` and the sampled readings' weights in
        ``diagnostics["mode_weights"]``. A window the screen reads as the fast branch while
        least squares of the full model finds its threshold reading (G_c above every point)
        is weighed in the full model instead, one sampler per reading with bridge-sampling
        weights (:func:`gvfit.fitting.branch_scene.threshold_rival`); G_c is then noted "not
        decided" unless one reading carries 95 % of the evidence.

    Raises
    ------
    FitError
        For data or options that break a rule (too few points, values not finite and > 0,
        unknown parameter names, fixed values outside their bounds, invalid choices), and when
        a converged fit puts G_c outside its plausible range (almost always a unit written
        wrong; the message names the keyword that accepts it).
    """
    s = _setup(measurement, sample_height, model, noise, fix, priors, bounds, cutoff_length, dof, seed)
    bs, blf, lf = _ladders(s)
    conflict = _constraint_conflict(
        s.data, lf.chosen, s.noise, s.fix, s.priors, s.bounds, s.dof, lf.crit[lf.chosen].log_likelihood
    )
    read_lognormal = mcmc and blf is not None and lf.chosen == "zener" and lf.limit is not None
    if not read_lognormal:
        bs, blf = s, lf
    assert blf is not None
    branch = _branch_stage(bs, blf) if mcmc else None
    routed = floor_G_c = None
    if branch is not None:  # a fast reading with a threshold rival is weighed in the full model
        optima = [_g_c_of(blf.obj, blf.ls.theta), *(g for g, _ in blf.ls.rivals)]
        routed = threshold_rival(branch, optima, float(np.max(s.data.G)))
        if routed is not None:
            floor_G_c = float(10.0 ** np.median(branch.readings.posteriors["fast"].samples[:, 0]))
            branch = None
    if branch is not None:
        s, lf = bs, blf  # the record is the one-branch reading's, made under the log-normal model
        post = Posteriors(None, None, (), branch.samples, branch.mode_weights(s.data.G, s.data.V))
        scene = _branch_choice(branch, s)
        if read_lognormal:
            scene = replace(scene, reason=scene.reason + LOGNORMAL_READING)
        reasons = (
            []
            if branch.resolved
            else [
                "the one-branch posterior is not resolved on its grid (it runs to a prior bound) for "
                + ", ".join(r for r in branch.modes if not branch.readings.posteriors[r].resolved)
            ]
        )
        # final when the grid of every sampled reading holds its posterior: an undecided window
        # is final on what it determines (each reading's G_c interval or bound, with weights)
        converged = branch.resolved and conflict is None
        if conflict is not None:
            reasons.append(conflict)
        status: Status = "final" if converged else "not-converged"
        parameters, derived = _branch_summaries(s, lf, branch)
        verdict = Verdict(status, converged, reasons)
        return _record(
            s, lf, post, scene, Estimates(parameters, derived), verdict, RunOptions(known, mcmc, seed, gate), branch
        )
    # a one-branch window too (routed to its threshold rival, or with the threshold reading, all
    # points below the jump, among its rival basins): its readings are weighed log-normal
    basins = _rival_basins(bs, blf, floor_G_c) if read_lognormal and routed is None else []
    one_branch = read_lognormal and (routed is not None or (len(basins) > 1 and any(b.threshold for b in basins)))
    if one_branch:
        s, lf = bs, blf
    post = _sampling_stage(s, lf, mcmc, n_walkers, min_steps, max_steps, gate, floor_G_c)
    weighed = len(post.modes) > 1 and all("weight_se" in m for m in post.modes)
    if weighed:  # the limit against the pooled readings would compare it with a mixture of them
        scene = SceneChoice(
            "full",
            None,
            "the scaling limit is not weighed against rival readings: each reading is a basin of the "
            "full model, weighed by its evidence (diagnostics.mode_weights), and lam is reported "
            "pooled over them",
        )
    elif post.limit is not None and lf.limit is not None and post.full is not None:
        scene = choose_scene(lf.obj, lf.limit, post.full.samples, post.limit.samples, s.rng)
    elif _limit_rejected(lf) and lf.limit_ls is not None:
        d = 0.5 * (lf.limit_ls.cost - lf.ls.cost)
        scene = SceneChoice(
            "full",
            None,
            f"the data see lam: the scaling limit's best fit is worse than the "
            f"full model's by Delta ln p = {d:.1f} > {LIMIT_REJECTED:g} (decisive; not sampled)",
        )
    else:
        scene = SceneChoice(
            "full",
            None,
            "the scaling limit is not a candidate here (lam fixed or given a "
            "prior, a parameter fixed, the Kelvin-Voigt rung, or no MCMC)",
        )
    if routed is not None:
        tail = (
            f"{scene.reason[0].upper()}{scene.reason[1:]}"
            if weighed
            else f"Full model against its scaling limit: {scene.reason}"
        )
        scene = replace(scene, reason=f"{routed} {tail}")
    if one_branch:
        scene = replace(scene, reason=scene.reason + LOGNORMAL_READING)
    reasons, converged = _reasons(lf, post, conflict, scene)
    status = "not-converged" if not converged else "least-squares-only" if post.full is None else "final"
    parameters, derived = _summaries(s, lf, post, scene, known)
    undecided = undecided_note(post.modes)
    if undecided is not None:  # G_c (and w_c = G_c/L) pooled over readings that no evidence decides
        for name in ("G_c", "w_c"):
            if name in derived:
                old = derived[name].note
                derived[name] = replace(derived[name], note=undecided + (f"; {old}" if old else ""))
    implausible = _implausible_G_c(derived, measurement)
    if implausible is not None:
        if converged:  # the data demand it: almost always a unit written wrong
            from gvfit.data.plausible import accepting

            raise FitError(implausible).naming(accepting("G_c"))
        reasons.append(implausible)  # one more sign of a reading the data do not settle
    verdict = Verdict(status, converged, reasons)
    return _record(s, lf, post, scene, Estimates(parameters, derived), verdict, RunOptions(known, mcmc, seed, gate))


def _implausible_G_c(derived: dict[str, Estimate], measurement: Any) -> str | None:
    """Why the fitted G_c is implausible for a tearing energy, or None.

    Implausible means that the whole 95 % interval lies outside the range (on one side: the
    interval cannot straddle a range of eight decades while its median is outside). A final
    fit with such a G_c stops with a :class:`FitError`; a fit that is not final anyway (e.g.
    rival readings of partial data) gets it as one more reason.

    Such a G_c almost always comes from a mislabelled unit that the data's own ranges let
    through; the range is accepted with ``accept_range={"G_c"}`` when loading, which the
    measurement's provenance carries.
    """
    from gvfit.data.plausible import check_value

    G_c = derived.get("G_c")
    if G_c is None or G_c.median is None or G_c.ci95 is None:
        return None
    accept: frozenset[str] = getattr(getattr(measurement, "provenance", None), "accept_range", frozenset())
    # only a G_c the data demand: a G_c extrapolated beyond one branch (its interval reaching
    # back into the range) is an identifiability matter, reported as such, not a unit error
    if all(check_value("G_c", float(v), accept) is not None for v in G_c.ci95):
        problem = check_value("G_c", float(G_c.median), accept)
        if problem is not None:
            return f"fitted {problem} (95 % interval {G_c.ci95[0]:.3g} .. {G_c.ci95[1]:.3g})"
    return None


def _branch_stage(s: Setup, lf: LadderFits) -> BranchScene | None:
    """The one-branch scene when the window sees one branch only.

    See :mod:`gvfit.fitting.branch_scene`. None otherwise or when not a candidate (a model
    parameter fixed or given a prior, noise other than lognormal, Kelvin-Voigt).
    """
    if lf.chosen != "zener" or lf.limit is None or lf.limit_ls is None or s.noise != "lognormal":
        return None
    lnl_both = max(lf.crit["zener"].log_likelihood, float(lf.limit.log_likelihood(lf.limit_ls.theta[None, :])[0]))
    # a child generator: the main stream (walkers, Laplace draws) is the same whether or not
    # the one-branch readings were computed
    return one_branch_scene(lf.obj, lnl_both, s.rng.spawn(1)[0])


def _branch_choice(b: BranchScene, s: Setup) -> SceneChoice:
    w = b.readings.weights
    g_max, g_min = float(np.max(s.data.G)), float(np.min(s.data.G))
    rivals = "; ".join(f"{r} {w[r]:.2f}" for r in w)
    if b.reading == "slow" and b.decided:
        what = (
            f"every point lies below the jump (slow branch only): the data determine G_c by the slow "
            f"branch's approach to it and V_jump_start; G_c >= {b.lower_limit_G_c():.4g} J/m^2 (95 % lower "
            f"limit; the highest measured G is {g_max:.4g} J/m^2: the jump is not reached), "
            f"and the jump's end is beyond the data (V_jump_end > {10.0**b.unseen_bound:.3g} m/s)"
        )
        rival = (
            f"; rival reading, the top of the fast branch (then G_c < {g_min:.4g} J/m^2), weight {w['top']:.2f}"
            if w["top"] >= 0.01
            else ""
        )
    elif not b.decided:
        g_lo = b.lower_limit_G_c()
        per = {
            "slow": f"the slow branch below the jump (G* = G_c, G_c >= {g_lo:.4g} J/m^2)",
            "top": f"the top of the fast branch (G* = G_inf, G_c < {g_min:.4g} J/m^2)",
            "fast": "the fast branch rising from its floor (G* = G_c, at or below the lowest G)",
        }
        what = (
            f"the data do not decide which branch this window is on (no reading carries "
            f"{DECIDED_WEIGHT:.0%} of the evidence): "
            + "; ".join(f"{per[r]}, weight {w[r]:.2f}" for r in b.modes)
            + ". G_c is therefore not determined as one interval: it is reported per reading, with the "
            "weights; V_jump_start, V_jump_end and lam are not determined"
        )
        rival = ""
    else:
        what = (
            f"every point lies above the jump (fast branch only): the data determine its floor G_c and "
            f"V_jump_end; the jump's start is below the data (V_jump_start < {10.0**b.unseen_bound:.3g} m/s). "
            f"The same curve is also the threshold end of the slow branch (then the floor is G0 and "
            f"G_c >= {g_max:.4g} J/m^2): not weighed, least squares of the full model found no optimum in "
            "that reading; a point below the floor or a DMA value of lam decides"
        )
        rival = ""
    why = (
        f"one-branch window ({b.scene}): the both-branch models fit no better (2 Delta ln L = {b.delta:.2f} "
        f"< {ONE_BRANCH_DELTA:g}); reading weights by evidence: {rivals}. {what}{rival}. "
        + (
            "Final on what the data determine (every reading's grid holds its posterior); the rest is "
            "reported as bounds"
            if b.resolved
            else "NOT final: a reading's posterior is not resolved on its grid"
        )
    )
    return SceneChoice(
        b.scene,
        None,
        why,
        tuple(b.readings_json(s.data.G, s.data.V)),
        "one-branch readings by evidence on exact grids (gvfit.fitting.branches)",
    )


def _branch_summaries(s: Setup, lf: LadderFits, b: BranchScene) -> tuple[dict[str, Estimate], dict[str, Estimate]]:
    obj, L = lf.obj, s.data.sample_height
    phys = obj.physical(b.samples)
    one = "one-branch window: the data do not determine it"
    parameters = {n: Estimate(None, None, None, obj.param(n).unit, note=f"{n}: {one}") for n in MODEL_PARAMETERS}
    parameters["sigma"] = Estimate.of(phys["sigma"], "1")
    g_max, g_min = float(np.max(s.data.G)), float(np.min(s.data.G))
    w = b.readings.weights
    bound = 10.0**b.unseen_bound
    derived: dict[str, Estimate] = {}
    if not b.decided:
        per = []
        for r in b.modes:
            det = b.determines(r, s.data.G, s.data.V)
            ivs: dict[str, Any] = det["intervals"]  # type: ignore[assignment]
            bnd: dict[str, Any] = det["bounds"]  # type: ignore[assignment]
            if "G_c" in ivs:
                c = ivs["G_c"]
                txt = f"G_c = {c['median']:.4g} J/m^2 (95 %: {c['ci95'][0]:.4g} .. {c['ci95'][1]:.4g})"
                if "lower" in bnd.get("G_c", {}):
                    txt += f", G_c >= {bnd['G_c']['lower']:.4g} J/m^2"
            else:
                txt = f"G_c < {bnd['G_c']['upper']:.4g} J/m^2"
            per.append(f"{r} reading (weight {w[r]:.2f}): {txt}")
        gc_note = (
            "not determined: the data do not decide the reading of this one-branch window; "
            + "; ".join(per)
            + " (selection.scene.readings; measure above the plateau or at lower G to decide)"
        )
        derived["G_c"] = Estimate(None, None, None, "J/m^2", note=gc_note)
        for name in ("V_jump_start", "V_jump_end"):
            derived[name] = Estimate(
                None, None, None, "m/s", note=f"{name}: not determined (the readings disagree; see G_c)"
            )
    elif b.reading == "slow":
        gc_note = (
            f"slow branch only: G_c >= {b.lower_limit_G_c():.4g} J/m^2 (95 % lower limit; the highest "
            f"measured G is {g_max:.4g} J/m^2: the jump is not reached); median and intervals "
            "extrapolate the slow branch's approach to G_c"
            + (
                f"; rival reading, top of the fast branch (G_c < {g_min:.4g} J/m^2), weight {w['top']:.2f}"
                if w["top"] >= 0.01
                else ""
            )
        )
        derived["G_c"] = Estimate.of(phys["G_c"], "J/m^2", note=gc_note)
        derived["V_jump_start"] = Estimate.of(phys["V1"], "m/s")
        derived["V_jump_end"] = Estimate(
            None, None, None, "m/s", note=f"beyond the data: V_jump_end > {bound:.3g} m/s (slow branch only)"
        )
    else:
        gc_note = (
            "fast branch only: G_c is the floor of the fast branch; if the points are instead the "
            f"threshold end of the slow branch (the same curve), this is G0 and G_c >= {g_max:.4g} J/m^2"
        )
        derived["G_c"] = Estimate.of(phys["G_c"], "J/m^2", note=gc_note)
        derived["V_jump_start"] = Estimate(
            None, None, None, "m/s", note=f"below the data: V_jump_start < {bound:.3g} m/s (fast branch only)"
        )
        derived["V_jump_end"] = Estimate.of(phys["V2"], "m/s")
        det = b.determines("fast", s.data.G, s.data.V)
        lam_iv: dict[str, Any] = det["intervals"]  # type: ignore[assignment]
        lam_bd: dict[str, Any] = det["bounds"]  # type: ignore[assignment]
        if "lam" in lam_iv:  # the fast reading's grid marginalises lam (the exact relation)
            parameters["lam"] = Estimate.of(phys["lam"], obj.param("lam").unit)
        elif "lam" in lam_bd:
            parameters["lam"] = Estimate(
                None,
                None,
                None,
                obj.param("lam").unit,
                note=f"lam >= {lam_bd['lam']['lower']:.3g} (5 % quantile): its posterior runs out to lam -> inf "
                "(the scaling limit); the fast branch alone does not bound it above",
            )
    gc = derived["G_c"]
    if L is not None and gc.median is not None and gc.ci68 is not None and gc.ci95 is not None:
        derived["w_c"] = Estimate(
            gc.median / L, (gc.ci68[0] / L, gc.ci68[1] / L), (gc.ci95[0] / L, gc.ci95[1] / L), "J/m^3", note=gc_note
        )
    elif L is not None:
        derived["w_c"] = Estimate(None, None, None, "J/m^3", note=f"w_c = G_c/L: {gc_note}")
    else:
        derived["w_c"] = Estimate(None, None, None, "J/m^3", note="sample height L not given: w_c = G_c/L needs it")
    for name, unit in (("G_inf", "J/m^2"), ("jump_decades", "1"), ("w0", "J/m^3"), ("l", "m")):
        derived[name] = Estimate(None, None, None, unit, note=f"{name}: {one}")
    return parameters, derived


@dataclass(frozen=True)
class Estimates:
    """The summaries a fit reports.

    Attributes
    ----------
    parameters : dict of str to Estimate
        The model's parameters (null with a note where the scene has no such number).
    derived : dict of str to Estimate
        Derived quantities (G_c, w_c, the jump velocities, ...).
    """

    parameters: dict[str, Estimate]
    derived: dict[str, Estimate]


@dataclass(frozen=True)
class Verdict:
    """What the gate and the checks conclude about a fit.

    Attributes
    ----------
    status : Status
        The record's status ("final" only when every check passed).
    converged : bool
        Whether the gate (or the one-branch grid) and the constraint checks passed.
    reasons : list of str
        Why the fit is not final (empty when it is).
    """

    status: Status
    converged: bool
    reasons: list[str]


@dataclass(frozen=True)
class RunOptions:
    """The options of a fit that the record keeps beside the Setup.

    Attributes
    ----------
    known : KnownPhysical or None
        Physical values given by the user (E0, ...), for the physical parameters.
    mcmc : bool
        Whether MCMC ran (False: least squares only).
    seed : int or None
        The seed of the fit's random generator.
    gate : GateCriteria or None
        The convergence gate's thresholds (None: the defaults).
    """

    known: KnownPhysical | None
    mcmc: bool
    seed: int | None
    gate: GateCriteria | None


def _guidance_stage(
    lf: LadderFits, post: Posteriors, phys: dict[str, Array], nsamp: Array, s: Setup, branch: BranchScene | None
) -> tuple[list[Any], list[Any], str | None]:
    """Identifiability statements and where to measure next, from the posterior samples."""
    obj, data = lf.obj, s.data
    native = replace(obj, system="native")
    ident = _lam_edges_in(identifiability(native, nsamp), obj, post.samples)
    dsamp = derived_samples(phys, data.sample_height, None)
    if lf.chosen == "zener":
        ident += jump_in_data(obj, dsamp["G_c"], dsamp["V_jump_start"], dsamp["V_jump_end"])
    advice, advice_note = next_measurements(native, nsamp)
    if branch is not None:  # one more point on the same branch narrows nothing the record reports
        advice = [a for a in advice if a.ci95_shrink <= 0.9]
        advice_note = (
            "one-branch window: "
            + (
                "only another window helps -- points above the jump "
                "(G above the slow-branch plateau, on the fast branch) place V_jump_end and confirm the reading"
                if branch.reading == "slow"
                else "only another window or test helps -- points below the "
                "floor (the slow branch) place V_jump_start and tell G_c from the threshold G0, or a DMA value "
                "of lam"
            )
            + (f"; {advice_note}" if advice_note else "")
        )
    return ident, advice, advice_note


def _diagnostics_record(
    lf: LadderFits, post: Posteriors, verdict: Verdict, gate: GateCriteria | None, branch: BranchScene | None
) -> DiagnosticsRecord:
    """The record's diagnostics: the verdict, rival optima, mode weights, the gate, least squares, outliers."""
    from gvfit.fitting.outliers import screen

    obj, ls = lf.obj, lf.ls
    opt_native = obj.coords.native(ls.theta[None, :])[0]
    diagnostics = {
        "converged": bool(verdict.converged),
        "reasons": verdict.reasons,
        "rival_optima": [{"G_c": gc, "delta_minus2_ln_posterior": d, "unit": "J/m^2"} for gc, d in ls.rivals],
        "mode_weights": post.modes,
        "gate": _gate_json(post.full, gate)
        if branch is None
        else {
            "passed": branch.resolved,
            "modes": list(branch.modes),
            "tau": None,
            "ess": None,
            "acceptance": None,
            "rhat": None,
            "method": "exact grid of the one-branch reading (no MCMC needed)",
            "reasons": list(verdict.reasons),
        },
        "gate_limit": _gate_json(post.limit, gate) if post.limit is not None else None,
        "least_squares": {
            "success": ls.success,
            "message": ls.message,
            "nfev": ls.nfev,
            "cost": ls.cost,
            "n_starts": ls.n_starts,
            "n_reached_optimum": ls.n_reached,
            "at_bound": list(ls.at_bound),
            "covariance_condition": ls.condition if np.isfinite(ls.condition) else None,
            "optimum": dict(zip(obj.coords.native_names, opt_native.tolist(), strict=True)),
            "optimum_sampled_coordinates": dict(zip(obj.labels, ls.theta.tolist(), strict=True)),
            "coordinates": list(obj.coords.native_labels),
            "sampled_coordinates": list(obj.labels),
        },
        # advice only, at the best fit (gvfit.fitting.outliers); the file lines come with the points
        "outliers": screen(obj, ls.theta),
    }
    return DiagnosticsRecord.from_json(diagnostics)


def _selection_record(
    lf: LadderFits, scene: SceneChoice, phys: dict[str, Array], advice_note: str | None, branch: BranchScene | None
) -> SelectionRecord:
    """The record's model choice: the ladder's verdict, P(jump), the scene and why."""
    p_jump: float | None
    if branch is not None:  # the jump is not in the window: no P(jump) from a one-branch curve
        p_jump, statement = None, scene.reason
    else:
        p_jump = jump_probability(phys["lam"], phys["Lam"]) if lf.chosen == "zener" else 0.0
        statement = jump_verdict(lf.crit.get("kelvin-voigt"), lf.crit.get("zener"), lf.chosen, p_jump)
    selection = {
        "preferred": lf.preferred,
        "chosen": lf.chosen,
        "statement": statement,
        "p_jump": p_jump,
        "jump_max_slope": JUMP_MAX_SLOPE,
        "criteria": {m: asdict(c) for m, c in lf.crit.items()},
        "scene": scene.to_json(),
    }
    if advice_note:
        selection["advice_note"] = advice_note
    return SelectionRecord.from_json(selection)


def _record(
    s: Setup,
    lf: LadderFits,
    post: Posteriors,
    scene: SceneChoice,
    estimates: Estimates,
    verdict: Verdict,
    run: RunOptions,
    branch: BranchScene | None = None,
) -> FitResult:
    """The fit's record, made of the stages' typed outputs."""
    obj, ls, data = lf.obj, lf.ls, s.data
    phys = obj.physical(post.samples)  # once: every summary below reads the same samples
    nsamp = obj.coords.native(post.samples, phys)
    ident, advice, advice_note = _guidance_stage(lf, post, phys, nsamp, s, branch)
    # the calling program; a caller with more to say (the command line) stamps its own
    cmd = "gvfit.fit(" + " ".join(sys.argv[:1]) + ")"
    pred_obj, pred_samples = obj, post.samples
    if scene.scene == "limit" and post.limit is not None and lf.limit is not None:
        pred_obj, pred_samples = lf.limit, post.limit.samples
    chain = (
        None
        if post.full is None
        else obj.coords.native(post.full.chain.reshape(-1, obj.nfree)).reshape(*post.full.chain.shape[:2], -1)
    )
    known, mcmc, seed = run.known, run.mcmc, run.seed
    return FitResult(
        model=lf.chosen,
        noise={
            "name": s.noise,
            **({"dof": s.dof} if s.noise == "student-t" else {}),
            **({"requested": "auto", "reason": s.noise_reason} if s.noise_reason else {}),
            "uses_file_uncertainties": bool(data.has_G_uncertainty or data.has_V_uncertainty),
        },
        status=verdict.status,
        parameters=estimates.parameters,
        derived=estimates.derived,
        diagnostics=_diagnostics_record(lf, post, verdict, run.gate, branch),
        selection=_selection_record(lf, scene, phys, advice_note, branch),
        identifiability=records(IdentifiabilityRecord, [asdict(i) for i in ident]),
        advice=records(AdviceRecord, [asdict(a) for a in advice]),
        predictive=_predictive(pred_obj, pred_samples, s.rng),
        data=DataRecord(
            file=data.file or "<in-memory>",
            sha256=data.sha256,
            n_points=data.n,
            rows_excluded=list(data.rows_excluded),
            formulation=data.formulation,
            sample_height=data.sample_height,
            synthetic=s.synthetic,
            extra={"accepted_ranges": s.accepted_ranges},
        ),
        settings={
            "fix": s.fix,
            "priors": {k: v.to_json() for k, v in s.priors.items()},
            "bounds": {p.name: [p.lower, p.upper] for p in obj.parameters},
            "known": known.given() if known else {},
            "mcmc": mcmc,
            "model_requested": s.model,
        },
        versions=_versions(),
        seed=seed,
        command=cmd,
        created=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        interval_method="grid" if branch is not None else "mcmc" if post.full is not None else "laplace",
        chain=chain,
        log_prob=None if post.full is None else post.full.log_prob,
        chain_names=obj.coords.native_names,
        lmfit_result=ls.lmfit_result,
    )
