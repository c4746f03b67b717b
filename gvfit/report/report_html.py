"""The HTML report of one fit (one self-contained file; see :mod:`gvfit.report.html`)."""

from __future__ import annotations

from gvfit.fitting.report_text import outlier_advice
from gvfit.report import html as h
from gvfit.report import tables as t
from gvfit.report.guidance import Guidance, fmt, fmt_summary

CORNER_CAPTION = (
    "Posterior in the coordinates the sampler uses (where they are the data's: log10 of G_c, "
    "V1 = √λ·V0, V2 = √Λ·V0, λ − 1 at fixed G_c, V1, V2, and the scatter); a panel that "
    "runs to its bounds is a direction the data leave to the prior."
)


def fit_caption(result) -> str:
    """Caption of the fit figure: what the dashed and dotted lines are, for this record.

    Parameters
    ----------
    result : FitResult
        The fit record; under the scaling-limit scene the caption says why no G0 is drawn.

    Returns
    -------
    str
        The caption text (plain, escaped by the caller).
    """
    if ((result.selection or {}).get("scene") or {}).get("scene") == "limit":
        return (
            "Data, best fit and 68 %/95 % posterior predictive bands (new measurement); dashed: G_c "
            "(95 % band shaded) and G∞; dotted: the jump velocities V1 = √λ·V0 and V2 = √Λ·V0. "
            "Scaling-limit scene: the data fix G_c, V1, V2, not λ, so no threshold G0 is drawn "
            "(G0 = G_c/λ is not determined). Below the slowest point the band widens because the "
            "curve there depends on λ; the bend of the best-fit line there is the least-squares "
            "λ's, not a measured threshold."
        )
    return (
        "Data, best fit and 68 %/95 % posterior predictive bands (new measurement); "
        "dashed: G0, G_c (95 % band shaded), G∞; dotted: the jump velocities √λ·V0, √Λ·V0."
    )


def _key_numbers(result, g: Guidance) -> str:
    boxes = []
    pj = g.jump.has_jump
    # "jump" only where the posterior says there is one (P(jump) >= 0.95)
    gc_label = (
        "G_c (jump)"
        if pj is not None and pj.value >= 0.95
        else "G_c = λ·G0" + ("" if pj is None else f" (P(jump) = {pj.value:.2f})")
    )
    for label, s in ((gc_label, g.G_c), ("w_c = G_c / L", g.w_c)):
        if s.median is None:
            boxes.append(f"<div>{h.esc(label)}<b>—</b><span class='small'>{h.esc(s.note)}</span></div>")
        else:
            lo, hi = s.ci95 or (None, None)
            lo68, hi68 = s.ci68 or (None, None)
            boxes.append(
                f"<div>{h.esc(label)}<b class='keynum' data-key='{h.esc(label)}'>"
                f"{h.esc(fmt(s.median, s.unit))}</b><span class='small'>68 %: "
                f"[{lo68:.4g}, {hi68:.4g}] · 95 %: [{lo:.4g}, {hi:.4g}]</span></div>"
            )
    state = (
        "<span class='ok'>final</span>"
        if result.final
        else f"<span class='bad'>NOT FINAL ({h.esc(result.status)})</span>"
    )
    gate = t.gate(result)
    gate_txt = ("passed" if gate.get("passed") else "FAILED") if gate.get("tau") is not None else "not run"
    cls = "ok" if gate_txt == "passed" else "bad"
    boxes.append(
        f"<div>status<b>{state}</b><span class='small'>MCMC gate: "
        f"<span class='{cls}'>{h.esc(gate_txt)}</span></span></div>"
    )
    return f"<div class='key'>{''.join(boxes)}</div>"


def _outliers(result) -> str:
    """The outlier screen's advice and its points (empty when it flags none)."""
    advice = outlier_advice(result)
    if not advice:
        return ""
    return (
        "<div id='outliers'>"
        + h.note(advice, "warn")
        + h.table(t.OUTLIER_HEADER, t.outlier_rows(result), num_cols=(1, 2, 3, 4))
        + "</div>"
    )


def _guidance(g: Guidance) -> str:
    out = [h.para(g.principle)]
    if g.critical_strain is not None:
        out.append(
            h.para(f"Applied strain at the jump (w = E0 ε²/2 = w_c): ε_c,jump = {fmt_summary(g.critical_strain)}.")
        )
    if g.target is not None:
        tg = g.target
        out.append(h.para(tg.statement))
        for route in tg.routes:
            out.append(h.para(route.statement, "small"))
        rows = [
            ["factor F by which E∞·ε_c²·l must rise", fmt_summary(tg.factor)],
            [tg.already_met.statement, f"{tg.already_met.value:.3g} ± {tg.already_met.mc_error:.1g}"],
        ]
        if tg.required_E_inf is not None:
            rows.append(["E∞ needed at fixed l", fmt_summary(tg.required_E_inf)])
        if tg.required_l is not None:
            rows.append(["l needed at fixed E∞", fmt_summary(tg.required_l)])
        out.append(h.table(["quantity", "value (95 % interval)"], rows))
        out.append(h.para(f"Assumption: {tg.assumption}.", "small"))
    for s in g.service:
        out.append(h.note(s.statement, "warn" if (s.exceeds_G_c and s.exceeds_G_c.value > 0.05) else "info"))
    out.append(h.para(g.jump.statement))
    if g.jump.plateau_G is not None:
        out.append(
            h.para(
                f"Plateau level (flattest point of the curve): G = {fmt_summary(g.jump.plateau_G)}; "
                f"the guidance uses {g.G_c_used}.",
                "small",
            )
        )
    if g.eps_c is not None:
        out.append(h.para(f"Implied critical strain {t.eps_c_formula(g)} = {fmt_summary(g.eps_c)}.", "small"))
    out.append("<h3>What the model cannot say</h3>")
    for c in g.caveats:
        out.append(h.note(c.message, {"limit": "limit", "warning": "warn"}.get(c.severity, "info")))
    src = (
        "posterior draws of the MCMC chain"
        if g.draws_source == "mcmc"
        else "log-normal approximations of the reported intervals (no chain)"
    )
    if g.scene == "limit":
        src += (
            " — of G_c, V1 and V2 only: under the scaling-limit scene λ and Λ are taken to the limit "
            "at each draw's V2/V1"
        )
    out.append(h.para(f"Probabilities are fractions of {src}.", "small"))
    return "".join(out)


def _diagnostics(result) -> str:
    rows, info = t.diagnostics_table(result)
    out = []
    if t.gate_failed(result):
        out.append(
            h.banner(
                "MCMC CONVERGENCE GATE FAILED — the posterior is not trustworthy",
                result.diagnostics.get("reasons") or [],
                ident="gate-banner",
            )
        )
    out.append(
        h.table(
            ["gate", "acceptance", "chain", "criteria", "sampling time [s]"],
            [[info["gate"], info["acceptance"], info["steps"], info["criteria"], info["seconds"]]],
        )
    )
    if rows:
        out.append(
            h.table(
                ["parameter", "τ (autocorr.) [steps]", "kept chain / τ", "bulk ESS", "split R-hat"],
                rows,
                num_cols=(1, 2, 3, 4),
            )
        )
    out.append("<h3>Least squares</h3>" + h.table(["item", "value"], t.least_squares_rows(result)))
    return "".join(out)


def _selection(result) -> str:
    out = [h.para(result.selection.get("statement") or "no model comparison recorded")]
    scene = result.selection.get("scene") or {}
    if scene.get("reason"):
        out.append(h.para(f"Scene: {scene.get('scene')} — {scene['reason']}."))
    rows = t.selection_rows(result)
    if rows:
        out.append(h.table(["model", "k", "n", "ln L", "AIC", "BIC"], rows, num_cols=(1, 2, 3, 4, 5)))
    out.append("<h3>Identifiability</h3>")
    if scene.get("scene") == "limit":
        out.append(
            h.para(
                "Under the scaling-limit scene G0, V0, λ and Λ are not determined by construction "
                "(only G_c, V1 = √λ·V0 and V2 = √Λ·V0 are): the rows below describe the full "
                "model's posterior along that direction, which runs to the prior bounds.",
                "small",
            )
        )
    out.append(
        h.table(
            ["parameter", "status", "statement"],
            [[i["name"], i["status"], i["message"]] for i in result.identifiability],
        )
    )
    header, rows, notes = t.advice_table(result)
    if result.advice or notes:
        out.append("<h3>Where to measure next</h3>")
        out += [h.para(n) for n in notes]
        if rows:
            out.append(h.table(header, rows, num_cols=tuple(range(len(header)))))
    return "".join(out)


def report_html(result, guidance: Guidance, figs: dict, points, regime_text: str | None) -> str:
    """The report page. ``figs``: name -> RenderedFigure (fit, residuals, trace, corner, regime).

    Parameters
    ----------
    result : FitResult
        The fit record.
    guidance : Guidance
        Its toughness guidance (:func:`gvfit.report.guidance.toughness_guidance`).
    figs : dict of str to RenderedFigure
        The rendered figures: ``"fit"`` and ``"residuals"`` always; ``"trace"``, ``"corner"``
        (with a chain) and ``"regime"`` when present.
    points : DataPoints
        The fitted data points, for the provenance table and the lattice check.
    regime_text : str or None
        The regime-map sentence, or why there is no map.

    Returns
    -------
    str
        The self-contained HTML document.
    """
    name = result.data.get("formulation") or result.data.get("file") or "fit"
    head, reasons = t.status_lines(result)
    body = [
        f"<h1>gvfit report: {h.esc(name)}</h1>",
        h.para(
            f"{result.data.get('file')} · {result.data.get('n_points')} points · model "
            f"{result.model} · noise {result.noise.get('name')} · created {result.created}",
            "small",
        ),
    ]
    if head:
        body.append(h.banner(head, reasons))
    if result.data.get("synthetic"):
        body.append(h.note("SYNTHETIC data (labelled in the file): an example, not a measurement.", "warn"))
    body.append(_key_numbers(result, guidance))
    fit_body = h.img(figs["fit"].png, "G-V data with best fit and predictive bands", fit_caption(result), "fig-fit")
    fit_body += h.img(
        figs["residuals"].png, "residuals", "Residuals ln(G/G_fit) with the fitted scatter.", "fig-residuals"
    )
    if points is not None and points.note:
        fit_body += h.note(points.note, "warn")
    fit_body += _outliers(result)
    body.append(h.section("Data and fit", fit_body, "fit"))
    body.append(
        h.section(
            "Parameters and derived quantities",
            h.table(
                ["quantity", "median", "68 % interval", "95 % interval", "unit", "note"],
                t.parameter_rows(result),
                num_cols=(1,),
            )
            + h.para(f"Intervals: equal-tailed, {result.interval_method}.", "small"),
            "parameters",
        )
    )
    body.append(h.section("How tough, and how to make it tougher", _guidance(guidance), "guidance"))
    lattice_line = t.lattice_check_line(result, points)
    if lattice_line:
        regime_text = ((regime_text or "") + " " + lattice_line).strip()
    if "regime" in figs:
        pic = h.img(
            figs["regime"].png,
            "regime map",
            "Ψ_soft / Ψ_hard regime map around the tip (paper Fig. 5b–c) for the posterior-median λ, Λ.",
            "fig-regime",
        )
        body.append(
            h.section("Physical picture: the glassy zone at the tip", h.para(regime_text or "") + pic, "physics")
        )
    else:
        body.append(h.section("Physical picture", h.para(regime_text or "not available"), "physics"))
    body.append(h.section("Convergence diagnostics", _diagnostics(result), "diagnostics"))
    body.append(h.section("Model selection and identifiability", _selection(result), "selection"))
    if "trace" in figs:
        body.append(
            h.section(
                "Posterior: trace and corner plots",
                h.img(figs["trace"].png, "trace plots", "Walkers per coordinate.", "fig-trace")
                + h.img(figs["corner"].png, "corner plot", CORNER_CAPTION, "fig-corner"),
                "posterior",
            )
        )
    else:
        body.append(
            h.section(
                "Posterior", h.note("No MCMC chain (least-squares fit): no trace or corner plots.", "warn"), "posterior"
            )
        )
    body.append(
        h.section("Data provenance", h.table(["item", "value"], t.provenance_rows(result, points)), "provenance")
    )
    body.append(
        h.section(
            "Reproducibility",
            h.table(["item", "value"], t.reproducibility_rows(result))
            + h.para("Remake this report without refitting: gvfit report DIR", "small"),
            "reproducibility",
        )
    )
    title = f"gvfit report — {name}" + ("" if result.final else " — NOT FINAL")
    return h.page(title, "".join(body))
