r"""Toughness guidance from a fit: pure numbers (no matplotlib), computed from the posterior.

The paper's principle (main-text Eq. TransitionEnergy, section "Guiding principles"):

.. math::  w_c = \lambda w_0 = \frac{l E_\infty \varepsilon_c^2}{2 L}, \qquad G_c = w_c L

so the jump (catastrophic failure) is pushed to higher G by raising the glassy modulus
E_inf and/or the cutoff length l; the rubbery modulus E0 does not enter and may stay.

What is computed, each from the posterior draws of :mod:`gvfit.report.draws` (a fraction
of draws for a probability; quantiles for an interval):

* G_c and w_c with 68 %/95 % intervals (as in the fit record);
* for a target G_c: the factor F = G_c,target / G_c by which E_inf * l must rise,
  **assuming** eps_c and L stay fixed (w_c proportional to l E_inf), with its interval, the
  probability that the material already reaches the target, and the E_inf (l fixed) or l
  (E_inf fixed) that it implies when those are known;
* for a service G: P(G_service > G_c); for a service strain: the energy density the model
  assigns to it, w = E0 eps^2 / 2 (linear, relaxed modulus E0: needs E0), and
  P(w_service > w_c);
* the margin of the jump-existence condition lam << Lam: the criterion
  (lam - 1)/sqrt(lam Lam), its -log10 (decades of velocity the jump plateau spans) and the
  probability that there is a jump of at least one decade;
* caveats: what the model cannot say (overdamped limit, molecular scale of l,
  Kelvin-Voigt-like materials, one-sided identifiability).

Monte-Carlo error of a probability p from n_eff effectively independent draws is
sqrt(p (1 - p) / n_eff), with n_eff the smallest bulk ESS of the MCMC gate.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass

import numpy as np

from gvfit.fitting.derived import MOLECULAR_SCALE, Summary
from gvfit.model.limits import JUMP_MIN_DECADES
from gvfit.report.draws import Array, Draws, draws_for
from gvfit.report.errors import ReportError

PRINCIPLE = ("w_c = l·E∞·ε_c²/(2L) (paper Eq. TransitionEnergy): raise the glassy modulus E∞ "
             "and/or the cutoff length l (cross-link distance, filler size or spacing, the "
             "largest inhomogeneity); the rubbery modulus E0 does not enter and may stay.")
FACTOR_ASSUMPTION = ("assumes ε_c and the specimen height L stay the same, so that w_c ∝ l·E∞; "
                     "F = G_c,target / G_c computed draw by draw")


@dataclass(frozen=True)
class Probability:
    """A posterior probability: fraction of draws, with its Monte-Carlo error."""

    value: float
    mc_error: float
    n_draws: int
    statement: str


@dataclass(frozen=True)
class TargetAdvice:
    target_G_c: float
    """J/m^2."""
    factor: Summary
    """F = target / G_c: the factor by which E_inf * l must rise (unit 1)."""
    already_met: Probability
    required_E_inf: Summary | None
    """E_inf needed at fixed l (Pa), when E_inf is known."""
    required_l: Summary | None
    """l needed at fixed E_inf (m), when l is known (needs L)."""
    assumption: str
    statement: str


@dataclass(frozen=True)
class ServiceCheck:
    kind: str
    """"G" (J/m^2) or "strain" (1)."""
    value: float
    unit: str
    G_equivalent: Summary | None
    """A service strain as a fracture energy E0 eps^2 L / 2, J/m^2 (None for a service G)."""
    exceeds_G_c: Probability | None
    statement: str


@dataclass(frozen=True)
class JumpMargin:
    criterion: Summary | None
    """(lam - 1)/sqrt(lam Lam): << 1 for a jump."""
    plateau_decades: Summary | None
    has_jump: Probability | None
    statement: str


@dataclass(frozen=True)
class Caveat:
    key: str
    severity: str
    """"limit" (the model cannot say), "warning" (read with care) or "info"."""
    message: str


@dataclass(frozen=True)
class Guidance:
    status: str
    draws_source: str
    G_c: Summary
    w_c: Summary
    critical_strain: Summary | None
    """eps at which the applied w reaches w_c, sqrt(2 w_c / E0) (needs E0)."""
    principle: str
    target: TargetAdvice | None
    service: tuple[ServiceCheck, ...]
    jump: JumpMargin
    caveats: tuple[Caveat, ...]

    def to_json(self) -> dict[str, object]:
        """Plain JSON (Summary records as ``{median, ci68, ci95, unit, fixed}``)."""
        return to_plain(self)  # type: ignore[return-value]


def to_plain(x: object) -> object:
    """Dataclass records -> JSON-ready dicts and lists, recursively."""
    if isinstance(x, Summary):
        return x.to_json()
    if is_dataclass(x) and not isinstance(x, type):
        return {f.name: to_plain(getattr(x, f.name)) for f in fields(x)}
    if isinstance(x, dict):
        return {k: to_plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [to_plain(v) for v in x]
    if isinstance(x, np.floating | np.integer):
        return x.item()
    return x


def _n_eff(result, draws: Draws) -> float:
    ess = ((result.diagnostics.get("gate") or {}).get("ess") or {}).values()
    vals = [float(v) for v in ess if v is not None and np.isfinite(v)]
    return min(min(vals), draws.n) if vals and draws.source == "mcmc" else float(draws.n)


def _prob(mask: Array, n_eff: float, statement: str) -> Probability:
    p = float(np.mean(mask))
    return Probability(p, float(np.sqrt(max(p * (1 - p), 0.25 / max(n_eff, 1)) / max(n_eff, 1))),
                       int(mask.size), statement)


def _finite(x: Array | None) -> Array | None:
    if x is None:
        return None
    x = np.asarray(x, dtype=float)
    return x if x.size and np.all(np.isfinite(x)) else None


def fmt(x: float | None, unit: str = "") -> str:
    """Four significant figures and the unit (the format every report view uses)."""
    if x is None or not np.isfinite(x):
        return "—"
    s = f"{x:.4g}"
    return f"{s} {unit}".strip() if unit and unit != "1" else s


def fmt_summary(s: Summary | None) -> str:
    """'median unit (95 %: [lo, hi])', or the note saying why there is no number."""
    if s is None:
        return "—"
    if s.median is None or s.ci95 is None:
        return f"— ({s.note})" if s.note else "—"
    txt = f"{fmt(s.median, s.unit)} (95 %: [{s.ci95[0]:.4g}, {s.ci95[1]:.4g}])"
    return txt + (" (fixed)" if s.fixed else "")


def _E0_draws(result, draws: Draws, E0: float | None) -> Array | None:
    if E0 is not None:
        if not (np.isfinite(E0) and E0 > 0):
            raise ReportError(f"E0 = {E0!r} Pa must be finite and > 0", value=E0)
        return np.full(draws.n, float(E0))
    known = (result.settings.get("known") or {}).get("E0")
    if known is not None:
        return np.full(draws.n, float(known))
    return _finite(draws.get("E0"))


def _target(result, draws: Draws, G_c: Array, target: float, n_eff: float) -> TargetAdvice:
    if not (np.isfinite(target) and target > 0):
        raise ReportError(f"target G_c = {target!r} J/m^2 must be finite and > 0", value=target)
    F = target / G_c
    fs = Summary.of(F, "1")
    met = _prob(G_c >= target, n_eff, f"P(G_c ≥ {fmt(target, 'J/m^2')}) — the material already "
                "reaches the target")
    E_inf = _finite(draws.get("E_inf"))
    known_E_inf = (result.settings.get("known") or {}).get("E_inf")
    if E_inf is None and known_E_inf is not None:
        E_inf = np.full(draws.n, float(known_E_inf))
    l = _finite(draws.get("l"))  # noqa: E741
    req_E = None if E_inf is None else Summary.of(F * E_inf, "Pa")
    req_l = None if l is None else Summary.of(F * l, "m")
    lo, hi = fs.ci95 or (np.nan, np.nan)
    statement = (f"To move the jump to G_c = {fmt(target, 'J/m^2')}, E∞·l must rise by a factor "
                 f"{fmt(fs.median)} (95 %: [{lo:.3g}, {hi:.3g}]) — e.g. E∞ alone, l alone, or "
                 f"both by √F ≈ {fmt(np.sqrt(fs.median or np.nan))}; E0 may stay.")
    return TargetAdvice(target, fs, met, req_E, req_l, FACTOR_ASSUMPTION, statement)


def _service_G(G_c: Array, value: float, L: float | None, n_eff: float) -> ServiceCheck:
    if not (np.isfinite(value) and value > 0):
        raise ReportError(f"service G = {value!r} J/m^2 must be finite and > 0", value=value)
    p = _prob(G_c < value, n_eff, f"P(service G = {fmt(value, 'J/m^2')} > G_c)")
    return ServiceCheck("G", value, "J/m^2", None, p,
                        f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g} (Monte-Carlo)")


def _service_strain(G_c: Array, value: float, E0: Array | None, L: float | None,
                    n_eff: float) -> ServiceCheck:
    if not (np.isfinite(value) and value > 0):
        raise ReportError(f"service strain = {value!r} must be finite and > 0 (a ratio, 0.5 = 50 %)",
                          value=value)
    if E0 is None or L is None:
        need = "E0 (a tensile test: gvfit fit --E0 ...)" if E0 is None else "the sample height L"
        return ServiceCheck("strain", value, "1", None, None,
                            f"P(service strain {value:.4g} exceeds the jump strain) needs {need}: "
                            "the model turns a strain into energy density as w = E0 ε²/2")
    Gs = 0.5 * E0 * value**2 * L
    p = _prob(G_c < Gs, n_eff, f"P(service strain {value:.4g} gives G = E0 ε² L/2 > G_c)")
    return ServiceCheck("strain", value, "1", Summary.of(Gs, "J/m^2"), p,
                        f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g} (linear model w = E0 ε²/2; "
                        "for large strains convert with the measured stress-strain curve and give "
                        "a service G instead)")


def _jump(result, draws: Draws, n_eff: float) -> JumpMargin:
    lam, Lam = _finite(draws.get("lam")), _finite(draws.get("Lam"))
    if result.model == "kelvin-voigt" or lam is None or Lam is None:
        return JumpMargin(None, None, None,
                          "Kelvin-Voigt fit (λ = E∞/E0 = ∞): the model has no velocity jump, so "
                          "λ ≪ Λ cannot hold; G_c and w_c do not exist for this fit.")
    crit = (1.0 - 1.0 / lam) * np.sqrt(lam / Lam)
    dec = -np.log10(crit)
    p = _prob(dec >= JUMP_MIN_DECADES, n_eff,
              f"P(jump plateau ≥ {JUMP_MIN_DECADES:g} decade of velocity)")
    cs, ds = Summary.of(crit, "1"), Summary.of(dec, "1")
    lo, hi = ds.ci95 or (np.nan, np.nan)
    statement = (f"Jump-existence condition λ ≪ Λ: (λ−1)/√(λΛ) = {fmt(cs.median)}, i.e. the jump "
                 f"plateau spans {ds.median:.3g} decades of velocity (95 %: [{lo:.3g}, {hi:.3g}]); "
                 f"{p.statement} = {p.value:.3g}.")
    return JumpMargin(cs, ds, p, statement)


def _caveats(result, draws: Draws, jump: JumpMargin) -> list[Caveat]:
    out: list[Caveat] = []
    if result.status != "final":
        out.append(Caveat("not-final", "warning",
                          f"NOT FINAL (status '{result.status}'): "
                          + ("; ".join(result.diagnostics.get("reasons") or [])
                             or "intervals are not from a converged posterior")))
    if draws.source != "mcmc":
        out.append(Caveat("no-chain", "warning",
                          "no posterior chain (least squares only): probabilities use independent "
                          "log-normals matched to the reported 68 % intervals, an approximation"))
    G_inf = result.derived.get("G_inf")
    g_inf = f" (G∞ = {fmt_summary(G_inf)})" if G_inf is not None and G_inf.median else ""
    out.append(Caveat("overdamped", "limit",
                      "Overdamped limit: the model neglects inertia, so the divergence of the "
                      f"crack velocity as G approaches G∞{g_inf} is an artefact; the model says "
                      "nothing reliable about the fast branch near G∞ or a terminal crack speed."))
    if result.model == "kelvin-voigt" or result.selection.get("preferred") == "kelvin-voigt" or (
            jump.has_jump is not None and jump.has_jump.value < 0.5):
        out.append(Caveat("kelvin-voigt", "limit",
                          "Kelvin-Voigt-like material: " + (result.selection.get("statement") or
                                                            "no jump of ≥ 1 decade is likely")
                          + ". Without a jump there is no G_c and the principle w_c ∝ l·E∞ "
                          "does not apply."))
    l = _finite(draws.get("l"))  # noqa: E741
    if l is not None:
        p_small = float(np.mean(l < MOLECULAR_SCALE))
        ls = result.derived.get("l")
        if p_small > 0.5:
            out.append(Caveat("molecular-scale", "warning",
                              f"The fitted cutoff l = {fmt_summary(ls)} lies below "
                              f"{MOLECULAR_SCALE:g} m (molecular scale; a C–C bond is 1.5e-10 m) "
                              f"with probability {p_small:.2f}: read l as an effective length of the "
                              "minimal lattice model, not as the cross-link distance. The principle "
                              "still ranks formulations (w_c ∝ l at fixed E∞), but absolute l "
                              "values are not structural."))
    else:
        out.append(Caveat("no-l", "info", "l = L/Λ needs the sample height L (not given)."))
    for item in result.identifiability:
        if item.get("name") in ("lam", "Lam", "G0") and item.get("status") != "constrained":
            out.append(Caveat(f"identifiability-{item['name']}", "info", item["message"]))
    return out


def toughness_guidance(result, *, target_G_c: float | None = None,
                       service_G: float | None = None, service_strain: float | None = None,
                       E0: float | None = None, seed: int = 0) -> Guidance:
    """How tough the material is and how to make it tougher, from a FitResult.

    Parameters
    ----------
    result : FitResult
    target_G_c : float, optional
        Desired transition fracture energy, J/m^2.
    service_G : float, optional
        Fracture energy the part sees in service, J/m^2.
    service_strain : float, optional
        Applied strain in service (dimensionless ratio); needs E0 (known in the fit or given).
    E0 : float, optional
        Rubbery modulus, Pa, for the strain check (overrides the fit's known E0).
    seed : int
        Seed of the thinning of the chain / the log-normal fallback.

    Returns
    -------
    Guidance
    """
    draws = draws_for(result, seed=seed)
    n_eff = _n_eff(result, draws)
    G_c_s = result.derived.get("G_c") or Summary(None, None, None, "J/m^2", note="not derived")
    w_c_s = result.derived.get("w_c") or Summary(None, None, None, "J/m^3", note="not derived")
    G_c = _finite(draws.get("G_c"))
    L = result.data.get("sample_height")
    E0_d = _E0_draws(result, draws, E0)
    crit_strain = None
    w_c = _finite(draws.get("w_c"))
    if E0_d is not None and w_c is not None:
        crit_strain = Summary.of(np.sqrt(2.0 * w_c / E0_d), "1")
    target = None
    checks: list[ServiceCheck] = []
    if G_c is not None:
        if target_G_c is not None:
            target = _target(result, draws, G_c, target_G_c, n_eff)
        if service_G is not None:
            checks.append(_service_G(G_c, service_G, L, n_eff))
        if service_strain is not None:
            checks.append(_service_strain(G_c, service_strain, E0_d, L, n_eff))
    else:
        for kind, v in (("G", service_G), ("strain", service_strain)):
            if v is not None:
                checks.append(ServiceCheck(kind, v, "J/m^2" if kind == "G" else "1", None, None,
                                           "no G_c for this fit (no velocity jump): nothing to "
                                           "compare the service load with"))
    jump = _jump(result, draws, n_eff)
    return Guidance(
        status=result.status, draws_source=draws.source, G_c=G_c_s, w_c=w_c_s,
        critical_strain=crit_strain, principle=PRINCIPLE, target=target,
        service=tuple(checks), jump=jump, caveats=tuple(_caveats(result, draws, jump)),
    )
