"""The short human summary of a :class:`FitResult` (stdout of ``gvfit fit``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from gvfit.fitting.derived import MOLECULAR_SCALE

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

BANNER = "!" * 78


def _fmt(s: object) -> str:
    from gvfit.fitting.derived import Summary

    assert isinstance(s, Summary)
    if s.median is None:
        return f"-- ({s.note})"
    assert s.ci95 is not None
    unit = "" if s.unit == "1" else f" {s.unit}"
    if s.fixed:
        return f"{s.median:.4g}{unit}   (fixed)"
    if s.ci95[0] == s.ci95[1]:
        return f"{s.median:.4g}{unit}   (no spread: set by fixed values)"
    return f"{s.median:.4g}{unit}   95 %: [{s.ci95[0]:.4g}, {s.ci95[1]:.4g}]"


def summary_text(r: FitResult) -> str:
    lines = []
    if r.status != "final":
        why = {
            "not-converged": "NOT FINAL (not converged) - these numbers must not be "
                             "reported as results",
            "least-squares-only": "LEAST SQUARES ONLY (no MCMC): intervals are a Laplace "
                                  "approximation, not a posterior",
        }[r.status]
        lines += [BANNER, f"!! {why}", BANNER]
        for reason in r.diagnostics.get("reasons", []):
            lines.append(f"   - {reason}")
    src = r.data.get("file") or "<in-memory data>"
    lines.append(f"gvfit fit: {src}  ({r.data['n_points']} points)  model={r.model}  "
                 f"noise={r.noise['name']}  status={r.status}")
    lines.append("parameters:")
    for name, s in r.parameters.items():
        lines.append(f"  {name:<8} {_fmt(s)}")
    lines.append("derived:")
    for name in ("G_c", "w_c", "V_jump_start", "V_jump_end", "G_inf", "l", "E0", "E_inf",
                 "eps_c", "eta", "mu"):
        if name in r.derived:
            lines.append(f"  {name:<12} {_fmt(r.derived[name])}")
    l_est = r.derived.get("l")
    if l_est is not None and l_est.median is not None and l_est.median < MOLECULAR_SCALE:
        lines.append(f"caveat: the fitted cutoff l = {l_est.median:.3g} m lies below molecular scales "
                     f"({MOLECULAR_SCALE:g} m): read Lam = L/l as an effective parameter of the minimal model, "
                     "not as a structural length")
    if r.selection.get("statement"):
        lines.append(f"model choice: {r.selection['statement']}")
    for item in r.identifiability:
        if item["status"] != "constrained":
            lines.append(f"identifiability: {item['message']}")
    if r.advice:
        best = r.advice[0]
        if best["ci95_shrink"] > 0.9 and r.status == "not-converged":
            pass  # "the data already fix it" would mislead about a result that is not final
        elif best["ci95_shrink"] > 0.9:
            lines.append("measure next: no single extra point (up to 10x the measured G and V) narrows the "
                         f"w_c interval by more than {1 - best['ci95_shrink']:.0%}: the data already fix it")
        else:
            lines.append(f"measure next: G ~ {best['G']:.4g} J/m^2 (expected V ~ "
                         f"{best['V_expected']:.3g} m/s) narrows the w_c interval to about "
                         f"{best['ci95_shrink']:.0%} of its width")
    g = r.diagnostics.get("gate", {})
    if g.get("tau"):
        lines.append(f"MCMC: {g['n_steps']} steps x {g['n_walkers']} walkers, max tau "
                     f"{max(g['tau'].values()):.1f}, min ESS {min(g['ess'].values()):.0f}, "
                     f"max R-hat {max(g['rhat'].values()):.4f}, acceptance "
                     f"{g['acceptance']:.2f}: gate {'passed' if g['passed'] else 'FAILED'}")
    return "\n".join(lines)
