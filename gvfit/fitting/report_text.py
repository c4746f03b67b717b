"""Text forms of a :class:`FitResult`.

The summary ``gvfit fit`` prints, the compact ``repr``, the notebook's ``_repr_html_``, and the
one not-final headline every output uses.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING

from gvfit.fitting.derived import MOLECULAR_SCALE, Estimate

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

BANNER = "!" * 78
KEY_QUANTITIES = ("G_c", "w_c", "G0", "V0", "lam", "Lam")
"""What ``repr`` and ``_repr_html_`` show first (the rest is in ``summary()``/``to_frame()``)."""


def gate_failed(r: FitResult) -> bool:
    """True when MCMC ran and its convergence gate failed.

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    bool
        Whether the fit has a chain whose convergence gate was evaluated and failed.
    """
    g = r.diagnostics.gate
    return r.chain is not None and g.tau is not None and not g.passed


def not_final_headline(r: FitResult) -> str:
    """The one headline of a result that is not final ('' when it is final).

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    str
        ``"NOT FINAL — ..."`` with the reason for each status other than ``"final"``.
    """
    if r.status == "final":
        return ""
    if r.status == "not-converged":
        return (
            "NOT FINAL — the fit did not converge"
            + (" (MCMC convergence gate FAILED)" if gate_failed(r) else "")
            + ": these numbers must not be reported as results"
        )
    if r.status == "least-squares-only":
        return "NOT FINAL — least squares only (no MCMC): intervals are a Laplace approximation, not a posterior"
    return f"NOT FINAL — status '{r.status}'"


def _shout(headline: str) -> str:
    tag, sep, rest = headline.partition(":")
    return tag.upper() + sep + rest


def undecided(s: Estimate) -> bool:
    """True when ``s`` pools readings that the evidence does not decide between (its note says so).

    Parameters
    ----------
    s : Estimate
        A derived quantity's summary (G_c, w_c).

    Returns
    -------
    bool
        Whether the median and intervals mix rival readings (:func:`gvfit.fitting.branch_scene.undecided_note`).
    """
    return bool(s.note) and str(s.note).startswith("not decided")


def fmt_estimate(s: Estimate) -> str:
    """``median unit   95 %: [lo, hi]`` (or why there is no value).

    Parameters
    ----------
    s : Estimate
        A parameter or derived quantity's summary.

    Returns
    -------
    str
        One line: median with unit and 95 % interval, ``(fixed)``, or the note why it has none.
    """
    if s.median is None:
        return f"-- ({s.note})"
    assert s.ci95 is not None
    unit = "" if s.unit == "1" else f" {s.unit}"
    if s.fixed:
        return f"{s.median:.4g}{unit}   (fixed)"
    if s.ci95[0] == s.ci95[1]:
        return f"{s.median:.4g}{unit}   (no spread: set by fixed values)"
    pooled = "   (pooled over readings the data do not decide between: see 'readings')" if undecided(s) else ""
    return f"{s.median:.4g}{unit}   95 %: [{s.ci95[0]:.4g}, {s.ci95[1]:.4g}]{pooled}"


def _short(s: Estimate) -> str:
    if s.median is None:
        return "--"
    unit = "" if s.unit == "1" else f" {s.unit}"
    if s.fixed or s.ci95 is None:
        return f"{s.median:.4g}{unit} (fixed)" if s.fixed else f"{s.median:.4g}{unit}"
    return f"{s.median:.4g}{unit} [{s.ci95[0]:.3g}, {s.ci95[1]:.3g}]" + (" (not decided)" if undecided(s) else "")


def _key_estimates(r: FitResult) -> list[tuple[str, Estimate]]:
    out = []
    for name in KEY_QUANTITIES:
        s = r.derived.get(name) or r.parameters.get(name)
        if s is not None:
            out.append((name, s))
    return out


def _source(r: FitResult) -> str:
    f = r.data.file
    return "in-memory data" if not f or f == "<in-memory>" else repr(f)


def compact_repr(r: FitResult) -> str:
    """A few lines: model, status, data, and the key estimates with 95 % intervals.

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    str
        The text of ``repr(r)``.
    """
    status = r.status if r.final else f"NOT FINAL: {r.status}"
    head = (
        f"<FitResult {r.model} ({status}), {r.data.n_points} points of {_source(r)}"
        + (f" [{r.data.formulation}]" if r.data.formulation else "")
        + ">"
    )
    body = [f"  {name:<4} {_short(s)}" for name, s in _key_estimates(r)]
    return "\n".join([head, *body])


def html_repr(r: FitResult) -> str:
    """A small HTML table for notebooks: status banner, key estimates with 68 %/95 % intervals.

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    str
        An HTML fragment (``<div class='gvfit-result'>``), every value escaped.
    """
    e = html.escape
    colour = "#2ca02c" if r.final else "#d62728"
    headline = not_final_headline(r)
    rows = []
    for name, s in _key_estimates(r):
        if s.median is None:
            cells = ["—", "—", "—"]
        elif s.fixed or s.ci68 is None or s.ci95 is None:
            cells = [f"{s.median:.4g}", "fixed" if s.fixed else "—", "fixed" if s.fixed else "—"]
        else:
            cells = [f"{s.median:.4g}", f"[{s.ci68[0]:.4g}, {s.ci68[1]:.4g}]", f"[{s.ci95[0]:.4g}, {s.ci95[1]:.4g}]"]
        rows.append(
            f"<tr><td>{e(name)}</td>" + "".join(f"<td>{e(c)}</td>" for c in cells) + f"<td>{e(s.unit)}</td></tr>"
        )
    banner = f"<p style='color:{colour};font-weight:bold'>{e(headline)}</p>" if headline else ""
    return (
        f"<div class='gvfit-result'><p><b>FitResult</b> {e(r.model)} — status "
        f"<span style='color:{colour};font-weight:bold'>{e(r.status)}</span> — "
        f"{r.data.n_points} points of {e(_source(r))}</p>{banner}"
        "<table><thead><tr><th>quantity</th><th>median</th><th>68 %</th><th>95 %</th>"
        f"<th>unit</th></tr></thead><tbody>{''.join(rows)}</tbody></table></div>"
    )


def _and(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def outlier_advice(r: FitResult) -> str:
    """One sentence naming the file lines the outlier screen flags, and what to do ('' for none).

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    str
        ``"possible outliers: line 9 (G = ... J/m^2, z = +10.7) ...: check those rows ..."``;
        empty when the screen flags nothing or was not recorded.
    """
    from gvfit.errors import keyword

    pts = r.diagnostics.flagged_points(r.data.points.lines if r.data.points is not None else None)
    if not pts:
        return ""
    o = r.diagnostics.outliers or {}
    named = [
        (f"line {p['line']}" if p.get("line") is not None else f"point {p['index'] + 1}")
        + f" (G = {p['G']:.4g} J/m^2 where the fit gives {p['G_fit']:.4g}, z = {p['z']:+.1f})"
        for p in pts
    ]
    sigma = r.parameters.get("sigma")
    scatter = f"robust scatter {o['robust_sd_lnG']:.2g} in ln G" if o.get("robust_sd_lnG") is not None else ""
    if scatter and sigma is not None and sigma.median is not None:
        scatter += f" against the fitted sigma {sigma.median:.2g}"
    head = (
        f"possible outliers: {_and(named)} lie beyond |z| = {o.get('threshold', 0):g} robust sd of the "
        f"best fit{f' ({scatter})' if scatter else ''}: check those rows"
    )
    if r.noise.get("name") == "student-t":
        return head + "; the student-t noise model already downweights them (nothing was dropped)"
    return (
        head + f"; if they are genuine, refit with the robust noise model {keyword('noise', 'student-t').text} "
        "(the fit above includes them: nothing was dropped)"
    )


def summary_text(r: FitResult) -> str:
    """The multi-line summary ``gvfit fit`` prints.

    Parameters
    ----------
    r : FitResult
        A fit.

    Returns
    -------
    str
        Lines separated by newlines: banner when not final, parameters, derived quantities,
        caveats, possible outliers, model choice, identifiability and advice.
    """
    lines = []
    headline = not_final_headline(r)
    if headline:
        lines += [BANNER, f"!! {_shout(headline)}", BANNER]
        for reason in r.diagnostics.reasons:
            lines.append(f"   - {reason}")
    src = r.data.file or "<in-memory data>"
    noise = r.noise["name"] + (" (auto)" if r.noise.get("requested") == "auto" else "")
    lines.append(f"gvfit fit: {src}  ({r.data.n_points} points)  model={r.model}  noise={noise}  status={r.status}")
    lines.append("parameters:")
    for name, s in r.parameters.items():
        lines.append(f"  {name:<8} {fmt_estimate(s)}")
    lines.append("derived:")
    for name in ("G_c", "w_c", "V_jump_start", "V_jump_end", "G_inf", "l", "E0", "E_inf", "eps_c", "eta", "mu"):
        if name in r.derived:
            lines.append(f"  {name:<12} {fmt_estimate(r.derived[name])}")
    g_c = r.derived.get("G_c")
    if g_c is not None and undecided(g_c):  # each reading's own G_c and weight: what to quote
        lines.append(f"readings: {g_c.note}")
    l_est = r.derived.get("l")
    if l_est is not None and l_est.median is not None and l_est.median < MOLECULAR_SCALE:
        lines.append(
            f"caveat: the fitted cutoff l = {l_est.median:.3g} m lies below molecular scales "
            f"({MOLECULAR_SCALE:g} m): read Lam = L/l as an effective parameter of the minimal model, "
            "not as a structural length"
        )
    advice = outlier_advice(r)
    if advice:
        lines.append(advice)
    if r.selection.statement:
        lines.append(f"model choice: {r.selection.statement}")
    for item in r.identifiability:
        if item.status != "constrained":
            lines.append(f"identifiability: {item.message}")
    if r.advice:
        best = r.advice[0]
        if best.ci95_shrink > 0.9 and r.status == "not-converged":
            pass  # "the data already fix it" would mislead about a result that is not final
        elif best.ci95_shrink > 0.9:
            gain = 1 - best.ci95_shrink
            by = f"by more than {gain:.0%}" if gain >= 0.005 else "by even 1%"
            lines.append(
                "measure next: no single extra point (up to 10x the measured G and V) narrows the "
                f"w_c interval {by}: the data already fix it"
            )
        else:
            lines.append(
                f"measure next: G ~ {best.G:.4g} J/m^2 (expected V ~ "
                f"{best.V_expected:.3g} m/s) narrows the w_c interval to about "
                f"{best.ci95_shrink:.0%} of its width"
            )
    g = r.diagnostics.gate
    if g.tau and g.ess and g.rhat and g.acceptance is not None:
        lines.append(
            f"MCMC: {g.n_steps} steps x {g.n_walkers} walkers, max tau "
            f"{max(g.tau.values()):.1f}, min ESS {min(g.ess.values()):.0f}, "
            f"max R-hat {max(g.rhat.values()):.4f}, acceptance "
            f"{g.acceptance:.2f}: gate {'passed' if g.passed else 'FAILED'}"
        )
    return "\n".join(lines)
