"""``gvfit.fit``: from a Measurement to a :class:`FitResult` (the whole pipeline).

least squares from data starts + grid (both rungs of the model ladder) -> emcee from the
optimum to the convergence gate -> derived quantities, identifiability, next-measurement
advice, posterior predictive band -> one record.
"""

from __future__ import annotations

import datetime as _dt
import platform
import sys
from dataclasses import asdict
from typing import Any

import numpy as np

from gvfit._version import __version__
from gvfit.fitting.choices import ModelChoice
from gvfit.fitting.derived import Estimate, KnownPhysical, derived_samples, summarise_derived
from gvfit.fitting.errors import FitError
from gvfit.fitting.front import python_front
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.leastsq import LeastSquaresFit, least_squares
from gvfit.fitting.likelihood import (
    MODEL_NAMES,
    NOISE_MODELS,
    NoiseModel,
    Objective,
    check_choice,
)
from gvfit.fitting.parameters import MODEL_PARAMETERS, build_parameters
from gvfit.fitting.priors import Array, Prior
from gvfit.fitting.result import FitResult
from gvfit.fitting.sampling import GateCriteria, Posterior, sample
from gvfit.fitting.selection import (
    JUMP_MAX_SLOPE,
    identifiability,
    information_criteria,
    jump_in_data,
    jump_probability,
    jump_verdict,
    ladder_verdict,
    next_measurements,
)

LAPLACE_DRAWS = 4000
PREDICTIVE_DRAWS = 400


def _objective(data: Any, model: str, noise: NoiseModel, fix: dict[str, float],
               priors: dict[str, Prior], bounds: dict[str, tuple[float, float]],
               dof: float) -> Objective:
    names = ["G0", "V0", "lam", "Lam", "sigma"]
    if noise == "errors-in-variables":
        names.append("sigma_V")
    if model == "kelvin-voigt":
        names.remove("lam")
        fix = {k: v for k, v in fix.items() if k != "lam"}
        priors = {k: v for k, v in priors.items() if k != "lam"}
        bounds = {k: v for k, v in bounds.items() if k != "lam"}
    params = build_parameters(tuple(names), fix, priors, bounds)
    return Objective(data, model, noise, params, dof=dof)  # type: ignore[arg-type]


def _laplace_samples(obj: Objective, ls: LeastSquaresFit,
                     rng: np.random.Generator) -> tuple[Array, list[str]]:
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
        raise FitError("the least-squares covariance is singular: the data do not determine "
                       f"all of {list(obj.names)}; fix a parameter or run MCMC",
                       value=ls.condition)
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
        raise FitError(f"only {x.shape[0]} of {3 * LAPLACE_DRAWS} Laplace draws fall inside the prior bounds "
                       f"of {list(obj.names[:k])}: the Gaussian approximation does not describe this posterior; "
                       "run MCMC (drop --no-mcmc) or fix a parameter", value=x.shape[0])
    return x[:LAPLACE_DRAWS], [n for n, h in zip(obj.names, held, strict=True) if h]


# a fixed value or prior "contradicts the data" when freeing it improves the fit this much
CONFLICT_P_VALUE = 1e-3


def _constraint_conflict(data: Any, model: str, noise: NoiseModel, fix: dict[str, float],
                         priors: dict[str, Prior], bounds: dict[str, tuple[float, float]], dof: float,
                         lnl_constrained: float) -> str | None:
    """Likelihood-ratio check of the user's fixed values and priors against the data.

    Refits with the model parameters free and flat priors; if 2 (ln L_free - ln L_fixed)
    exceeds the chi-square quantile for p = CONFLICT_P_VALUE (degrees of freedom: the
    number of fixed or prior-constrained parameters), the constraint contradicts the data
    and the result is not presented as final: it answers a question the data reject.
    """
    from scipy.stats import chi2

    model_fix = {k: v for k, v in fix.items() if k in MODEL_PARAMETERS and not (model == "kelvin-voigt" and k == "lam")}
    model_priors = {k: v for k, v in priors.items() if k in MODEL_PARAMETERS}
    names = sorted(set(model_fix) | set(model_priors))
    if not names:
        return None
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
    return (f"the data contradict the fixed values/priors for {names}: with them free the fit is better by "
            f"2 Delta ln L = {stat:.1f} (likelihood ratio, p = {p:.1e}); the free fit gives {alt}. Check the "
            "constraint (units? a different specimen?) before using this result")


def _is_synthetic(measurement: Any) -> bool:
    """True when the data say they are synthetic: a ``synthetic`` attribute (the test
    generator's records) or a ``synthetic`` metadata entry (files labelled so)."""
    if bool(getattr(measurement, "synthetic", False)):
        return True
    meta = getattr(measurement, "metadata", None) or {}
    entry = meta.get("synthetic") if hasattr(meta, "get") else None
    value = getattr(entry, "value", entry)
    return str(value).strip().lower() in ("true", "yes", "1")


def _versions() -> dict[str, str]:
    import emcee
    import lmfit
    import scipy

    return {"gvfit": __version__, "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__,
            "lmfit": lmfit.__version__, "emcee": emcee.__version__}


def _predictive(obj: Objective, samples: Array, rng: np.random.Generator) -> dict[str, Any]:
    d = obj.data
    V = np.geomspace(d.V.min() / 3, d.V.max() * 3, 60)
    idx = rng.choice(samples.shape[0], size=min(PREDICTIVE_DRAWS, samples.shape[0]),
                     replace=False)
    phys = obj.physical(samples[idx])
    lnG = obj.log_model(phys, V)
    noisy = lnG + phys["sigma"][:, None] * rng.standard_normal(lnG.shape)
    q = np.exp(np.quantile(lnG, [0.5, 0.025, 0.975], axis=0))
    qn = np.exp(np.quantile(noisy, [0.025, 0.975], axis=0))
    return {"V": V.tolist(), "G_median": q[0].tolist(), "G_ci95": [q[1].tolist(), q[2].tolist()],
            "G_new_point_ci95": [qn[0].tolist(), qn[1].tolist()],
            "unit": {"V": "m/s", "G": "J/m^2"},
            "note": "G_ci95: band of the model curve; G_new_point_ci95 adds the fitted scatter"}


@python_front  # units, MeasurementSet members, points in the record
def fit(
    measurement: Any,
    *,
    sample_height: float | None = None,
    model: ModelChoice = "zener",
    noise: NoiseModel = "lognormal",
    fix: dict[str, float] | None = None,
    priors: dict[str, Prior] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    cutoff_length: float | None = None,
    known: KnownPhysical | None = None,
    mcmc: bool = True,
    seed: int | None = 0,
    n_walkers: int | None = None,
    min_steps: int = 1500,
    max_steps: int = 30000,
    gate: GateCriteria | None = None,
    dof: float = 4.0,
    progress: bool = False,
    command: str | None = None,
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
        fitted by least squares and compared in ``result.selection``.
    noise : {"lognormal", "errors-in-variables", "student-t"}
        See :mod:`gvfit.fitting.likelihood`.
    fix : dict, optional
        Known values, e.g. ``{"lam": 1000.0}`` (E_inf/E0 from DMA) or ``{"Lam": 2e5}``.
    priors : dict, optional
        e.g. ``{"lam": LogNormal(800, 0.2)}``; default log-uniform within the bounds.
    cutoff_length : float, optional
        Known cutoff l in metres: fixes Lam = L/l (needs the sample height).
    known : KnownPhysical, optional
        E0 / E_inf / eps_c and mu / eta for the physical parameters in ``result.derived``.
    mcmc : bool
        False: least squares only, Laplace intervals, status "least-squares-only".
    seed : int or None
        Seeds one ``numpy.random.Generator`` for the walkers, emcee and the Laplace draws.

    Returns
    -------
    FitResult
        ``status == "final"`` only when least squares converged and the MCMC gate passed.
    """
    check_choice(model, (*MODEL_NAMES, "auto"), "model")
    check_choice(noise, NOISE_MODELS, "noise model")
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
    rng = np.random.default_rng(seed)
    objs, fits = {}, {}
    for m in MODEL_NAMES:
        if m == "kelvin-voigt" and model == "zener" and data.n <= 4:
            continue
        try:
            objs[m] = _objective(data, m, noise, fix, dict(priors or {}), dict(bounds or {}), dof)
        except FitError:
            if m == model:
                raise
            continue
        fits[m] = least_squares(objs[m])
    crit = {m: information_criteria(objs[m], fits[m].theta) for m in fits}
    preferred, statement = ladder_verdict(crit.get("kelvin-voigt"), crit.get("zener"))
    chosen = preferred if model == "auto" else model
    obj, ls = objs[chosen], fits[chosen]
    conflict = _constraint_conflict(data, chosen, noise, fix, dict(priors or {}), dict(bounds or {}), dof,
                                    crit[chosen].log_likelihood)

    post: Posterior | None = None
    held: list[str] = []
    if mcmc:
        post = sample(obj, ls, rng, n_walkers=n_walkers, min_steps=min(min_steps, max_steps),
                      max_steps=max_steps, criteria=gate, progress=progress)
        samples = post.samples
        method = "mcmc"
    else:
        samples, held = _laplace_samples(obj, ls, rng)
        method = "laplace"

    reasons: list[str] = []
    if not ls.success:
        reasons.append(f"least squares did not converge: {ls.message}")
    if ls.at_bound:
        reasons.append(f"least-squares optimum at a prior bound for {list(ls.at_bound)}")
    if post is not None and not post.gate.passed:
        reasons.extend(post.gate.reasons)
    if conflict is not None:
        reasons.append(conflict)
    if ls.rivals:
        alt = "; ".join(f"G_c ~ {gc:.3g} J/m^2 (-2 ln p higher by {d:.1f})" for gc, d in ls.rivals[:3])
        if len(ls.rivals) > 3:
            alt += f"; and {len(ls.rivals) - 3} more"
        reasons.append(f"the data do not decide where the jump is: other optima fit nearly as well ({alt}); "
                       "the intervals describe one of them only. Typical cause: a branch is missing, so one "
                       "plateau (w0, w_c or w_inf) can be read as another; measure over a wider range of G")
    # a held model parameter voids the Laplace intervals of G_c & co; a held noise parameter
    # (sigma_V pressed to its bound: no excess scatter in V) does not
    held_model = [n for n in held if n in ("G0", "V0", "lam", "Lam")]
    if held:
        reasons.append(f"Laplace approximation invalid for {held} (unconstrained or at a prior bound): "
                       "held at the optimum, so their intervals are not meaningful"
                       + ("; run MCMC or fix them" if held_model else ""))
    converged = (ls.success and (post is None or post.gate.passed) and not held_model and not ls.rivals
                 and conflict is None)
    status = ("not-converged" if not converged
              else "least-squares-only" if post is None else "final")

    phys = obj.physical(samples)
    parameters: dict[str, Estimate] = {}
    for name in (*MODEL_PARAMETERS, "sigma", "sigma_V"):
        if name not in phys:
            continue
        if name == "lam" and chosen == "kelvin-voigt":
            parameters[name] = Estimate(None, None, None, "1", fixed=True,
                                       note="Kelvin-Voigt limit: lam = E_inf/E0 = inf")
            continue
        p = obj.param(name)
        parameters[name] = Estimate.of(phys[name], p.unit, fixed=p.fixed is not None)
    p_jump = jump_probability(phys["lam"], phys["Lam"]) if chosen == "zener" else 0.0
    statement = jump_verdict(crit.get("kelvin-voigt"), crit.get("zener"), chosen, p_jump)
    dsamp = derived_samples(phys, data.sample_height, known)
    derived = summarise_derived(dsamp, chosen == "kelvin-voigt", data.sample_height)
    ident = identifiability(obj, samples)
    if chosen == "zener":
        ident += jump_in_data(obj, dsamp["G_c"], dsamp["V_jump_start"], dsamp["V_jump_end"])
    advice = next_measurements(obj, samples)

    gate_json: dict[str, Any] = {"passed": False, "tau": None, "ess": None,
                                 "acceptance": None, "rhat": None}
    if post is not None:
        g = post.gate
        gate_json = {"passed": g.passed, "tau": g.tau, "ess": g.ess, "acceptance": g.acceptance,
                     "rhat": g.rhat, "n_steps": g.n_steps, "discard": g.discard,
                     "n_walkers": g.n_walkers, "seconds": post.seconds,
                     "criteria": asdict(gate or GateCriteria())}
    diagnostics = {
        "converged": bool(converged),
        "reasons": reasons,
        "rival_optima": [{"G_c": gc, "delta_minus2_ln_posterior": d, "unit": "J/m^2"} for gc, d in ls.rivals],
        "gate": gate_json,
        "least_squares": {
            "success": ls.success, "message": ls.message, "nfev": ls.nfev,
            "cost": ls.cost, "n_starts": ls.n_starts, "n_reached_optimum": ls.n_reached,
            "at_bound": list(ls.at_bound),
            "covariance_condition": ls.condition if np.isfinite(ls.condition) else None,
            "optimum": dict(zip(obj.names, ls.theta.tolist(), strict=True)),
            "coordinates": [p.coordinate for p in obj.free],
        },
    }
    selection = {
        "preferred": preferred,
        "chosen": chosen,
        "statement": statement,
        "p_jump": p_jump,
        "jump_max_slope": JUMP_MAX_SLOPE,
        "criteria": {m: asdict(c) for m, c in crit.items()},
    }
    cmd = command if command is not None else "gvfit.fit(" + " ".join(sys.argv[:1]) + ")"
    return FitResult(
        model=chosen,
        noise={"name": noise, **({"dof": dof} if noise == "student-t" else {}),
               "uses_file_uncertainties": bool(data.has_G_uncertainty or data.has_V_uncertainty)},
        status=status,
        parameters=parameters,
        derived=derived,
        diagnostics=diagnostics,
        selection=selection,
        identifiability=[asdict(i) for i in ident],
        advice=[asdict(a) for a in advice],
        predictive=_predictive(obj, samples, rng),
        data={"file": data.file or "<in-memory>", "sha256": data.sha256, "n_points": data.n,
              "rows_excluded": list(data.rows_excluded), "formulation": data.formulation,
              "sample_height": data.sample_height,
              "synthetic": _is_synthetic(measurement),
              "accepted_ranges": list(getattr(getattr(measurement, "provenance", None),
                                              "accepted_ranges", ()))},
        settings={"fix": fix, "priors": {k: v.to_json() for k, v in (priors or {}).items()},
                  "bounds": {p.name: [p.lower, p.upper] for p in obj.parameters},
                  "known": known.given() if known else {}, "mcmc": mcmc,
                  "model_requested": model},
        versions=_versions(),
        seed=seed,
        command=cmd,
        created=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        interval_method=method,
        chain=None if post is None else post.chain,
        log_prob=None if post is None else post.log_prob,
        chain_names=tuple(obj.names),
        lmfit_result=ls.lmfit_result,
    )
