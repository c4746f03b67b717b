"""Markdown and JSON summaries of a fit, for lab notebooks (numbers as in the HTML)."""

from __future__ import annotations

from gvfit.fitting.report_text import outlier_advice
from gvfit.report import tables as t
from gvfit.report.guidance import Guidance, fmt_summary


def _md_table(header: list[str], rows: list[list[str]]) -> str:
    def cell(x: object) -> str:
        return str(x).replace("|", "\\|").replace("\n", " ")

    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def summary_markdown(result, g: Guidance, regime_text: str | None, figures: dict) -> str:
    """The Markdown summary of a fit (same numbers as the HTML report).

    Parameters
    ----------
    result : FitResult
        The fit record.
    g : Guidance
        Its toughness guidance (G_c in J/m^2, w_c in J/m^3, with intervals).
    regime_text : str or None
        The physical-picture paragraph, when the regime map was drawn.
    figures : dict of str to RenderedFigure
        The figures written; their file names are listed.

    Returns
    -------
    str
        The Markdown text: status, key numbers, possible outliers, toughness guidance and caveats, parameter
        and diagnostics tables, measurement advice, figures and reproducibility details.
    """
    name = result.data.get("formulation") or result.data.get("file")
    lines = [f"# gvfit: {name}", ""]
    head, reasons = t.status_lines(result)
    if head:
        lines += [f"> **{head}**", ""] + [f"> - {r}" for r in reasons] + [""]
    lines += [
        f"- data: `{result.data.get('file')}` ({result.data.get('n_points')} points), "
        f"SHA-256 `{result.data.get('sha256')}`",
        f"- status: **{result.status}**; model {result.model}; noise {result.noise.get('name')}",
        f"- **G_c = {fmt_summary(g.G_c)}**",
        f"- **w_c = {fmt_summary(g.w_c)}**",
    ]
    if g.jump.plateau_G is not None:
        lines.append(
            f"- plateau level (flattest point of the curve) G = {fmt_summary(g.jump.plateau_G)}; "
            f"the guidance uses {g.G_c_used}"
        )
    if g.jump.has_jump is not None:
        lines.append(f"- P(velocity jump) = {g.jump.has_jump.value:.3g}")
    lines.append("")
    advice = outlier_advice(result)
    if advice:
        lines += ["## Possible outliers", "", advice, "", _md_table(t.OUTLIER_HEADER, t.outlier_rows(result)), ""]
    lines += ["## Toughness", "", g.principle, ""]
    if g.target is not None:
        lines += [f"- {g.target.statement}", f"  - assumption: {g.target.assumption}"]
        lines += [f"  - {r.statement}" for r in g.target.routes]
    for s in g.service:
        lines.append(f"- {s.statement}")
    if g.eps_c is not None:
        lines.append(f"- implied critical strain {t.eps_c_formula(g)} = {fmt_summary(g.eps_c)}")
    lines += [f"- {g.jump.statement}", "", "What the model cannot say:", ""]
    lines += [f"- ({c.severity}) {c.message}" for c in g.caveats]
    lines += [
        "",
        "## Parameters",
        "",
        _md_table(["quantity", "median", "68 %", "95 %", "unit", "note"], t.parameter_rows(result)),
        "",
    ]
    rows, info = t.diagnostics_table(result)
    lines += [
        "## Diagnostics",
        "",
        f"MCMC gate: **{info['gate']}**, acceptance {info['acceptance']}, {info['steps']}",
        "",
    ]
    if rows:
        lines += [_md_table(["parameter", "τ", "kept/τ", "ESS", "R-hat"], rows), ""]
    lines += [f"Model selection: {result.selection.get('statement')}", ""]
    scene = result.selection.get("scene") or {}
    if scene.get("reason"):
        lines += [f"Scene: {scene.get('scene')} — {scene['reason']}.", ""]
    header, rows, notes = t.advice_table(result)
    if result.advice or notes:
        lines += ["## Where to measure next", ""] + [f"{n}" for n in notes] + [""]
        if rows:
            lines += [_md_table(header, rows), ""]
    if regime_text:
        lines += ["## Physical picture", "", regime_text, ""]
    lines += ["## Figures", ""] + [f"- `{p.name}`" for f in figures.values() for p in f.files] + [""]
    lines += [
        "## Reproducibility",
        "",
        f"- command: `{result.command}`",
        f"- seed: {result.seed}",
        "- versions: " + ", ".join(f"{k} {v}" for k, v in result.versions.items()),
        "",
    ]
    return "\n".join(lines)


def summary_json(result, g: Guidance, regime, figures: dict) -> dict:
    """The machine-readable summary of a fit.

    Parameters
    ----------
    result : FitResult
        The fit record.
    g : Guidance
        Its toughness guidance.
    regime : RegimeMap or None
        The regime map (lam, Lam, glassy onset and extent), when drawn.
    figures : dict of str to RenderedFigure
        The figures written; their file names are listed.

    Returns
    -------
    dict
        JSON-ready: status, finality, data, model, G_c and w_c estimates (SI), guidance,
        regime, MCMC gate, figures, command, seed and versions.
    """
    return {
        "status": result.status,
        "final": result.final,
        "not_final_reason": t.status_lines(result)[0] or None,
        "data": result.data.to_json(),
        "model": result.model,
        "G_c": g.G_c.to_json(),
        "w_c": g.w_c.to_json(),
        "guidance": g.to_json(),
        "regime": None
        if regime is None
        else {
            "lam": regime.lam,
            "Lam": regime.Lam,
            "glassy_onset_w_over_w0": {str(k): v for k, v in regime.glassy_onset.items()},
            "glassy_zone_max_extent_chi": float(regime.glassy_extent.max()),
        },
        "gate": t.gate(result).get("passed"),
        "figures": sorted(p.name for f in figures.values() for p in f.files),
        "command": result.command,
        "seed": result.seed,
        "versions": result.versions,
    }
