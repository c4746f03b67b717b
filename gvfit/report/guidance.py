r"""Toughness guidance from a fit: pure numbers (no matplotlib), computed from the posterior.

The paper's principle (main-text Eq. TransitionEnergy, section "Guiding principles"):

.. math::  w_c = \lambda w_0 = \frac{l E_\infty \varepsilon_c^2}{2 L}, \qquad G_c = w_c L

so the jump (catastrophic failure) is pushed to higher G by raising the glassy modulus
E_inf and/or the cutoff length l; the rubbery modulus E0 does not enter and may stay.

What is computed, each from the posterior draws of :mod:`gvfit.report.draws` (a fraction
of draws for a probability; quantiles for an interval):

* G_c and w_c with 68 %/95 % intervals (as in the fit record);
* for a target G_c (only when a jump is likely, P(jump) >= 0.5: without one there is no G_c
  to move): the factor F = G_c,target / G_c on E_inf eps_c^2 l (G_c = lam G0 =
  E_inf eps_c^2 l / 2, so L does not enter), with its interval, the probability that the
  material already reaches the target, the E_inf (l fixed) or l (E_inf fixed) it implies when
  those are known, and for each route the jump criterion recomputed at the new parameters:
  E_inf x F gives lam' = F lam, l x F gives Lam' = Lam/F, both x sqrt(F) both; each raises
  (lam-1)/sqrt(lam Lam) by about sqrt(F) and narrows the plateau, while eps_c x sqrt(F)
  leaves lam and Lam (and the jump) as they are;
* for a service G: P(G_service > G_c); for a service strain: the energy density the model
  assigns to it, w = E0 eps^2 / 2 (linear, relaxed modulus E0: needs E0), and
  P(w_service > w_c);
* whether there is a jump: P(jump), the fraction of draws whose flattest log-slope of the
  plateau is <= :data:`gvfit.model.plateau.JUMP_MAX_SLOPE`, with Theorem 3's number
  (lam - 1)/sqrt(lam Lam) and the plateau's width in decades for orientation;
* the plateau level G_plateau = G0 w(nu*)/w0 at the flattest point nu* (what a lab reads as
  the jump), beside G_c = lam G0; where they differ by more than G_c's 95 % interval a
  caveat says so. The guidance (target, service checks, principle) uses G_c = lam G0, the
  paper's transition point, the one that scales as l E_inf eps_c^2; the service-G check adds
  the probability against the plateau level where it differs;
* caveats: what the model cannot say (overdamped limit and inertia, the cutoff l, molecular
  scale of l, the implied critical strain, Kelvin-Voigt-like materials, one-sided
  identifiability; :mod:`gvfit.report.validity`).

Monte-Carlo error of a probability p from n_eff effectively independent draws is
sqrt(p (1 - p) / n_eff), with n_eff the smallest bulk ESS of the MCMC gate.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass

import numpy as np

from gvfit.fitting.derived import MOLECULAR_SCALE, Summary
from gvfit.model.plateau import JUMP_MAX_SLOPE, flattest_point
from gvfit.report import validity
from gvfit.report.draws import Array, Draws, draws_for
from gvfit.report.errors import ReportError

JUMP_DRAWS = 2000
"""Draws (evenly thinned) for the jump, plateau and route computations, which solve an
equation per draw: Monte-Carlo error of a probability <= 0.5/sqrt(2000) = 0.011."""

PRINCIPLE = ("w_c = l·E∞·ε_c²/(2L) (paper Eq. TransitionEnergy): raise the glassy modulus E∞ "
             "and/or the cutoff length l (cross-link distance, filler size or spacing, the "
             "largest inhomogeneity); the rubbery modulus E0 does not enter and may stay.")
FACTOR_ASSUMPTION = ("G_c = λ·G0 = E∞·ε_c²·l/2, so the specimen height L does not enter; F = "
                     "G_c,target / G_c (draw by draw) is the factor on E∞·ε_c²·l, and the E∞ and l "
                     "routes assume ε_c stays the same, so that G_c ∝ l·E∞")


@dataclass(frozen=True)
class Probability:
    """A posterior probability: fraction of draws, with its Monte-Carlo error."""

    value: float
    mc_error: float
    n_draws: int
    statement: str


@dataclass(frozen=True)
class TargetRoute:
    """One way to reach the target, with the jump criterion at the new parameters."""

    name: str
    criterion: Summary
    """(lam' - 1)/sqrt(lam' Lam') at the new parameters (unit 1)."""
    flattest_slope: Summary
    """Flattest log-slope at the new parameters (inf where no plateau is left)."""
    has_jump: Probability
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
    routes: tuple[TargetRoute, ...] = ()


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
    """P(jump): flattest log-slope <= JUMP_MAX_SLOPE."""
    statement: str
    flattest_slope: Summary | None = None
    """d ln G/d ln V at the flattest point of the plateau (inf where there is none)."""
    plateau_G: Summary | None = None
    """G at the flattest point, J/m^2: the level a lab reads (over draws with a plateau)."""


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
    eps_c: Summary | None = None
    """Implied critical strain sqrt(2 G0/(E0 l)) (needs E0 and L)."""
    G_c_used: str = "G_c = λ·G0"
    """Which transition level the target, service checks and principle use."""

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


def _thin(n: int) -> Array:
    """Evenly spaced indices of at most JUMP_DRAWS of n draws."""
    return np.unique(np.linspace(0, n - 1, min(n, JUMP_DRAWS)).round().astype(int))


def _jump_prob(lam: Array, Lam: Array, n_eff: float, label: str,
               exclude: Array | None = None) -> tuple[Probability, Summary, Array]:
    """P(jump) over the draws (those in ``exclude`` count as no jump), the flattest-slope
    summary (inf where no plateau) and the flattest level w/w0 per draw."""
    fp = flattest_point(lam, Lam)
    has = np.asarray(fp.has_jump)
    if exclude is not None:
        has = has & ~exclude
    slope = np.where(np.isfinite(fp.slope), fp.slope, np.inf)
    p = _prob(has, min(n_eff, lam.size), label)
    return p, Summary.of(slope, "1"), np.asarray(fp.w_ratio)


def _criterion(lam: Array, Lam: Array) -> Array:
    return (1.0 - 1.0 / lam) * np.sqrt(lam / Lam)


def _target(result, draws: Draws, G_c: Array, target: float, n_eff: float,
            p_now: Probability | None) -> TargetAdvice:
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
    routes = _routes(draws, F, n_eff, p_now)
    lo, hi = fs.ci95 or (np.nan, np.nan)
    statement = (f"To move the jump to G_c = {fmt(target, 'J/m^2')}, E∞·ε_c²·l must rise by a factor "
                 f"F = {fmt(fs.median)} (95 %: [{lo:.3g}, {hi:.3g}]): G_c = λ·G0 = E∞·ε_c²·l/2, "
                 "independent of the specimen height L; E0 may stay. Raising E∞ or l raises the "
                 "jump criterion (λ−1)/√(λΛ) by about √F and narrows the plateau (routes below); "
                 "raising the critical strain ε_c by √F (the ε_c² lever) moves G_c without changing "
                 "λ or Λ, so the jump stays as sharp as it is.")
    if any(r.has_jump.value < 0.5 for r in routes):
        statement += (" On some routes the jump would no longer exist at the new parameters: "
                      "there the target is not a G_c the material would have.")
    return TargetAdvice(target, fs, met, req_E, req_l, FACTOR_ASSUMPTION, statement, tuple(routes))


def _routes(draws: Draws, F: Array, n_eff: float, p_now: Probability | None) -> list[TargetRoute]:
    lam, Lam = _finite(draws.get("lam")), _finite(draws.get("Lam"))
    if lam is None or Lam is None or not np.all(np.isfinite(lam)):
        return []
    idx = _thin(lam.size)
    lam, Lam, Fk = lam[idx], Lam[idx], np.maximum(F[idx], 1.0)  # F <= 1: already met, unchanged
    now = _criterion(lam, Lam)
    out = []
    for name, lam2, Lam2 in (("E∞ × F (l fixed)", Fk * lam, Lam),
                             ("l × F (E∞ fixed)", lam, Lam / Fk),
                             ("E∞ and l each × √F", np.sqrt(Fk) * lam, Lam / np.sqrt(Fk)),
                             ("ε_c × √F (E∞, l fixed)", lam, Lam)):
        short = Lam2 < 1.0  # l would exceed the specimen height
        Lam2 = np.maximum(Lam2, 1.0)
        crit = _criterion(lam2, Lam2)
        p, slope, _ = _jump_prob(lam2, Lam2, n_eff, "P(jump) at the new parameters", short)
        cs = Summary.of(crit, "1")
        grow = float(np.median(crit / now))
        txt = (f"{name}: (λ−1)/√(λΛ) {fmt(float(np.median(now)))} → {fmt(cs.median)} (× {grow:.3g}; "
               f"√F = {float(np.sqrt(np.median(Fk))):.3g}), flattest log-slope → {fmt(slope.median)}, "
               f"P(jump) {'' if p_now is None else f'{p_now.value:.2f} '}→ {p.value:.2f}")
        if short.any():
            txt += f"; l would exceed L in {np.mean(short):.0%} of draws"
        if p.value < 0.5:
            txt += " — no velocity jump at the new parameters"
        out.append(TargetRoute(name, cs, slope, p, txt + "."))
    return out


def _service_G(G_c: Array, value: float, L: float | None, n_eff: float,
               plateau: Array | None = None) -> ServiceCheck:
    if not (np.isfinite(value) and value > 0):
        raise ReportError(f"service G = {value!r} J/m^2 must be finite and > 0", value=value)
    p = _prob(G_c < value, n_eff, f"P(service G = {fmt(value, 'J/m^2')} > G_c)")
    txt = f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g} (Monte-Carlo)"
    if plateau is not None:
        q = _prob(plateau < value, min(n_eff, plateau.size), "the plateau level")
        txt += (f"; against the plateau level (the flattest point of the curve, below G_c) it is "
                f"{q.value:.3g} ± {q.mc_error:.1g}")
    return ServiceCheck("G", value, "J/m^2", None, p, txt)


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


def _jump(result, draws: Draws, n_eff: float) -> tuple[JumpMargin, Array | None]:
    """The jump margin and the thinned plateau-level draws of G (J/m^2), or None."""
    lam, Lam = _finite(draws.get("lam")), _finite(draws.get("Lam"))
    if result.model == "kelvin-voigt" or lam is None or Lam is None or not np.all(np.isfinite(lam)):
        return JumpMargin(None, None, None,
                          "Kelvin-Voigt fit (λ = E∞/E0 = ∞): the model has no velocity jump, so "
                          "λ ≪ Λ cannot hold; G_c and w_c do not exist for this fit."), None
    crit = _criterion(lam, Lam)
    dec = -np.log10(crit)
    idx = _thin(lam.size)
    p, slope, level = _jump_prob(lam[idx], Lam[idx], n_eff,
                                 "P(jump): the plateau is flat enough to be a jump (flattest "
                                 f"log-slope d ln G/d ln V ≤ {JUMP_MAX_SLOPE:g})")
    cs, ds = Summary.of(crit, "1"), Summary.of(dec, "1")
    lo, hi = ds.ci95 or (np.nan, np.nan)
    G_c = _finite(draws.get("G_c"))
    plateau = None
    plateau_s = None
    if G_c is not None:
        ratio = level / lam[idx]
        ok = np.isfinite(ratio)
        if ok.mean() >= 0.5:
            plateau = G_c[idx][ok] * ratio[ok]
            note = None if ok.all() else f"over the {ok.mean():.0%} of draws that have a plateau"
            plateau_s = Summary.of(plateau, "J/m^2", note=note)
    sl = slope.ci95 or (np.nan, np.nan)
    statement = (f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g}; flattest log-slope "
                 f"{fmt(slope.median)} (95 %: [{sl[0]:.3g}, {sl[1]:.3g}]). Theorem 3's number "
                 f"(λ−1)/√(λΛ) = {fmt(cs.median)} (λ ≪ Λ needs it ≪ 1): the plateau spans about "
                 f"{ds.median:.3g} decades of velocity (95 %: [{lo:.3g}, {hi:.3g}]).")
    return JumpMargin(cs, ds, p, statement, slope, plateau_s), plateau


def _plateau_caveat(G_c: Summary, plateau: Summary | None) -> Caveat | None:
    if plateau is None or plateau.median is None or G_c.median is None or G_c.ci95 is None:
        return None
    lo, hi = G_c.ci95
    if lo <= plateau.median <= hi:
        return None
    below = 1.0 - plateau.median / G_c.median
    return Caveat("plateau-level", "warning",
                  f"The curve's flattest level, where a lab reads the plateau, is G = {fmt_summary(plateau)}: "
                  f"{below:.1%} below G_c = λ·G0 = {fmt_summary(G_c)}, more than the 95 % interval of "
                  "G_c (the plateau is too narrow for the curve to reach λ·G0). The guidance uses "
                  "G_c = λ·G0, the paper's transition point, the level that scales as E∞·ε_c²·l; the "
                  "service check also gives the probability against the plateau level.")


def _scalar(x: Array | None) -> float | None:
    return None if x is None else float(np.median(x))


def _caveats(result, draws: Draws, jump: JumpMargin, *, E0_d: Array | None,
             wave_speed: float | None, density: float | None,
             target_refused: float | None) -> list[Caveat]:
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
    c, how = validity.shear_wave_speed(_scalar(E0_d), density, wave_speed)
    V_pred = (result.predictive or {}).get("V") or []
    V_max = float(V_pred[-1]) / 3.0 if V_pred else None  # the predictive grid ends at 3 max(V)
    extra = {name: result.derived[key].median for name, key in
             (("start of the jump √λ·V0", "V_jump_start"), ("end of the jump √Λ·V0", "V_jump_end"))
             if result.derived.get(key) is not None and result.derived[key].median is not None}
    msg = validity.inertia_message(c, how, V_max, extra)
    if msg is not None:
        out.append(Caveat("inertia", *msg))
    if target_refused is not None:
        pj = "" if jump.has_jump is None else f" (P(jump) = {jump.has_jump.value:.2f})"
        out.append(Caveat("no-target-advice", "limit",
                          f"No advice for the target G_c = {fmt(target_refused, 'J/m^2')}: no velocity "
                          f"jump is likely{pj}, so there is no G_c to move — the curve bends smoothly "
                          "and w_c ∝ l·E∞ does not describe a transition."))
    if result.model == "kelvin-voigt" or result.selection.get("preferred") == "kelvin-voigt" or (
            jump.has_jump is not None and jump.has_jump.value < 0.5):
        why = (result.selection.get("statement") or "the Kelvin-Voigt model has no velocity jump"
               if jump.has_jump is None else
               f"no velocity jump is likely (P(jump) = {jump.has_jump.value:.2f}: the plateau is not "
               "flat enough)")
        out.append(Caveat("kelvin-voigt", "limit",
                          f"Kelvin-Voigt-like material: {why}. Without a jump there is no G_c and "
                          "the principle w_c ∝ l·E∞ does not apply."))
    lam_d, Lam_d = _finite(draws.get("lam")), _finite(draws.get("Lam"))
    if lam_d is not None and Lam_d is not None and np.all(np.isfinite(lam_d)):
        mu_d = _finite(draws.get("mu"))
        mu_E0 = None if mu_d is None or E0_d is None else float(np.median(mu_d / E0_d))
        msg = validity.cutoff_message(float(np.median(lam_d)), float(np.median(Lam_d)), mu_E0)
        if msg is not None:
            out.append(Caveat("cutoff", *msg))
    l = _finite(draws.get("l"))  # noqa: E741
    if l is not None:
        p_small = float(np.mean(l < MOLECULAR_SCALE))
        ls = result.derived.get("l")
        if p_small > 0.5:
            out.append(Caveat("molecular-scale", "warning",
                              f"The fitted cutoff l = {fmt_summary(ls)} lies below "
                              f"{MOLECULAR_SCALE:g} m (molecular scale; a C–C bond is 1.5e-10 m) "
                              f"with probability {p_small:.2f}: it is not a structural length, so it "
                              "can be read neither as the cross-link distance nor as a way to rank "
                              "formulations by their structure; it is an effective parameter of the "
                              "minimal lattice model (Λ = L/l). Compare formulations by G_c itself."))
    else:
        out.append(Caveat("no-l", "info", "l = L/Λ needs the sample height L (not given)."))
    for item in result.identifiability:
        if item.get("name") in ("lam", "Lam", "G0") and item.get("status") != "constrained":
            out.append(Caveat(f"identifiability-{item['name']}", "info", item["message"]))
    return out


def _eps_c(draws: Draws, E0_d: Array | None) -> Summary | None:
    l = _finite(draws.get("l"))  # noqa: E741
    if E0_d is None or l is None:
        return None
    G0 = _finite(draws.get("G0"))
    if G0 is None:
        G_c, lam = _finite(draws.get("G_c")), _finite(draws.get("lam"))
        if G_c is None or lam is None:
            return None
        G0 = G_c / lam
    return Summary.of(np.sqrt(2.0 * G0 / (E0_d * l)), "1")


def toughness_guidance(result, *, target_G_c: float | None = None,
                       service_G: float | None = None, service_strain: float | None = None,
                       E0: float | None = None, wave_speed: float | None = None,
                       density: float | None = None, seed: int = 0) -> Guidance:
    """How tough the material is and how to make it tougher, from a FitResult.

    Parameters
    ----------
    result : FitResult
    target_G_c : float, optional
        Desired transition fracture energy, J/m^2 (advice only when a jump is likely).
    service_G : float, optional
        Fracture energy the part sees in service, J/m^2.
    service_strain : float, optional
        Applied strain in service (dimensionless ratio); needs E0 (known in the fit or given).
    E0 : float, optional
        Rubbery modulus, Pa, for the strain check, the implied critical strain and the
        shear-wave speed (overrides the fit's known E0).
    wave_speed : float, optional
        Shear-wave speed, m/s, for the inertia check (default from E0 and the density).
    density : float, optional
        Mass density, kg/m^3, for the shear-wave speed sqrt(E0/(3 rho)) (default 1000).
    seed : int
        Seed of the thinning of the chain / the log-normal fallback.

    Returns
    -------
    Guidance
    """
    if target_G_c is not None and not (np.isfinite(target_G_c) and target_G_c > 0):
        raise ReportError(f"target G_c = {target_G_c!r} J/m^2 must be finite and > 0", value=target_G_c)
    validity.shear_wave_speed(None, density, wave_speed)  # checks the values up front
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
    jump, plateau = _jump(result, draws, n_eff)
    differs = _plateau_caveat(G_c_s, jump.plateau_G)
    target = None
    refused = None
    checks: list[ServiceCheck] = []
    if G_c is not None:
        if target_G_c is not None:
            if jump.has_jump is not None and jump.has_jump.value >= 0.5:
                target = _target(result, draws, G_c, target_G_c, n_eff, jump.has_jump)
            else:
                refused = target_G_c
        if service_G is not None:
            checks.append(_service_G(G_c, service_G, L, n_eff, plateau if differs else None))
        if service_strain is not None:
            checks.append(_service_strain(G_c, service_strain, E0_d, L, n_eff))
    else:
        refused = target_G_c
        for kind, v in (("G", service_G), ("strain", service_strain)):
            if v is not None:
                checks.append(ServiceCheck(kind, v, "J/m^2" if kind == "G" else "1", None, None,
                                           "no G_c for this fit (no velocity jump): nothing to "
                                           "compare the service load with"))
    caveats = _caveats(result, draws, jump, E0_d=E0_d, wave_speed=wave_speed, density=density,
                       target_refused=refused)
    eps_c = _eps_c(draws, E0_d)
    if eps_c is not None and eps_c.median is not None:
        msg = validity.critical_strain_message(eps_c.median)
        if msg is not None:
            lo, hi = eps_c.ci95 or (np.nan, np.nan)
            caveats.append(Caveat("critical-strain", msg[0], msg[1] + f" (95 %: [{lo:.3g}, {hi:.3g}])"))
    if differs is not None:
        caveats.insert(0, differs)
    return Guidance(
        status=result.status, draws_source=draws.source, G_c=G_c_s, w_c=w_c_s,
        critical_strain=crit_strain, principle=PRINCIPLE, target=target,
        service=tuple(checks), jump=jump, caveats=tuple(caveats), eps_c=eps_c,
    )
