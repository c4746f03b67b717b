"""The rows every view of a fit shows (HTML, Markdown): one place, so the views agree.

Numbers are formatted by :func:`gvfit.report.guidance.fmt` (4 significant figures), so a
number in the HTML or Markdown is the JSON value rounded the same way everywhere.
"""

from __future__ import annotations

from gvfit.fitting.derived import Estimate
from gvfit.report.guidance import fmt

DESCRIPTIONS = {
    "G0": "propagation threshold G0 = w0·L",
    "V0": "velocity scale V0",
    "lam": "λ = E∞/E0 (G_c = λ·G0)",
    "Lam": "Λ = L/l (jump ends at √Λ·V0)",
    "sigma": "scatter of ln G about the model",
    "sigma_V": "scatter of ln V",
    "G_c": "transition fracture energy λ·G0 (of the velocity jump, where P(jump) is high)",
    "w_c": "transition energy density G_c/L",
    "w0": "threshold energy density G0/L",
    "V_jump_start": "velocity scale of the jump's start, √λ·V0 (not where the curve reaches G_c: "
    "the slow branch is still well below it there, e.g. 0.38 G_c at λ = 1e3)",
    "V_jump_end": "jump ends, √Λ·V0",
    "G_inf": "top of steady propagation G∞",
    "jump_decades": "width of the jump plateau, decades of V",
    "l": "cutoff length L/Λ",
    "E0": "rubbery modulus",
    "E_inf": "glassy modulus",
    "eps_c": "critical strain",
    "eta": "dashpot viscosity",
    "mu": "effective shear modulus",
}
KEY_ORDER = (
    "G_c",
    "w_c",
    "V_jump_start",
    "V_jump_end",
    "G_inf",
    "w0",
    "jump_decades",
    "l",
    "E0",
    "E_inf",
    "eps_c",
    "eta",
    "mu",
)


def _interval(ci: tuple[float, float] | None) -> str:
    return "—" if ci is None else f"[{ci[0]:.4g}, {ci[1]:.4g}]"


STUDENT_T_SIGMA = (
    "scale of the Student-t distribution of ln G about the model (not its standard "
    "deviation: that is σ·√(ν/(ν−2)) for ν > 2 degrees of freedom, infinite otherwise)"
)


def description(name: str, noise: dict | None = None) -> str:
    """The label of a parameter or derived quantity (noise-model aware for ``sigma``).

    Parameters
    ----------
    name : str
        The parameter or derived quantity (e.g. ``"G0"``, ``"w_c"``).
    noise : dict or None
        The record's noise model (``{"name": ..., "dof": ...}``); a Student-t model gives
        ``sigma`` its own description.

    Returns
    -------
    str
        The description, ``""`` for an unknown name.
    """
    if name == "sigma" and (noise or {}).get("name") == "student-t":
        dof = (noise or {}).get("dof")
        return STUDENT_T_SIGMA + (f"; here ν = {dof:g}" if isinstance(dof, int | float) else "")
    return DESCRIPTIONS.get(name, "")


def summary_row(name: str, s: Estimate, noise: dict | None = None) -> list[str]:
    """[name, median, 68 %, 95 %, unit, note] of one estimate.

    Parameters
    ----------
    name : str
        The quantity's name.
    s : Estimate
        Its posterior summary.
    noise : dict or None
        The record's noise model (see :func:`description`).

    Returns
    -------
    list of str
        The six cells; ``"—"`` for the numbers when there is no median.
    """
    if s.median is None:
        return [name, "—", "—", "—", s.unit, s.note or "no value"]
    notes = [description(name, noise)]
    if s.fixed:
        notes.append("fixed (no uncertainty: set by the user)")
    if s.note:
        notes.append(s.note)
    return [name, fmt(s.median), _interval(s.ci68), _interval(s.ci95), s.unit, "; ".join(n for n in notes if n)]


def parameter_rows(result) -> list[list[str]]:
    """Rows of the parameter table: fitted parameters, then derived quantities.

    The derived quantities come in :data:`KEY_ORDER` first, then any others.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    list of list of str
        One row per quantity: name, median, 68 % and 95 % intervals, SI unit, notes.
    """
    rows = [summary_row(n, s, result.noise) for n, s in result.parameters.items()]
    derived = result.derived
    for n in KEY_ORDER:
        if n in derived:
            rows.append(summary_row(n, derived[n]))
    for n, s in derived.items():
        if n not in KEY_ORDER:
            rows.append(summary_row(n, s))
    return rows


def eps_c_formula(g) -> str:
    """How the implied critical strain of a Guidance was computed (λ cancels in the scaling limit).

    Parameters
    ----------
    g : Guidance
        The guidance (its ``scene``).

    Returns
    -------
    str
        The formula, with the scaling-limit form appended under the limit scene.
    """
    return "ε_c = √(2G0/(E0·l))" + (" = (V2/V1)·√(2G_c/(E0·L))" if g.scene == "limit" else "")


USEFUL_SHRINK = 0.9
"""A measurement 'narrows' an interval when it is expected to shrink it below this fraction."""


def advice_table(result) -> tuple[list[str], list[list[str]], list[str]]:
    """(header, rows, sentences) of "where to measure next", the same in every view.

    A row is shown when one more point there narrows the 95 % interval of w_c or of lam by
    at least 10 %; the sentences say what the rows narrow and, when nothing does, that the
    window already determines w_c and which other measurement would help.

    Parameters
    ----------
    result : FitResult
        The fit record (its ``advice`` entries).

    Returns
    -------
    header : list of str
        The column headings (a lam column only when the advice has lam shrink factors).
    rows : list of list of str
        One row per useful next measurement: G (J/m^2), expected V (m/s), the narrowed
        intervals.
    sentences : list of str
        What the rows narrow, or why there are none.
    """
    advice = list(result.advice or [])
    has_lam = any(a.get("lam_ci95_shrink") is not None for a in advice)
    header = ["G [J/m²]", "expected V [m/s]", "95 % interval of w_c narrows to"]
    if has_lam:
        header.append("95 % interval of log10(λ−1) narrows to")

    def useful(a: dict) -> bool:
        return a["ci95_shrink"] < USEFUL_SHRINK or (a.get("lam_ci95_shrink") or 1.0) < USEFUL_SHRINK

    rows = []
    for a in advice:
        if not useful(a):
            continue
        row = [fmt(a["G"]), fmt(a["V_expected"]), f"{a['ci95_shrink']:.0%}"]
        if has_lam:
            lam = a.get("lam_ci95_shrink")
            row.append("—" if lam is None else f"{lam:.0%}")
        rows.append(row)
    notes = []
    shown = [a for a in advice if useful(a)]
    if advice and all(a["ci95_shrink"] >= USEFUL_SHRINK for a in advice):
        notes.append(
            "No single extra G–V point is expected to narrow the 95 % interval of w_c by 10 % or "
            "more: this window already determines w_c (and G_c)."
        )
    if shown and all(a["ci95_shrink"] >= USEFUL_SHRINK for a in shown) and has_lam:
        notes.append(
            "The rows below narrow λ = E∞/E0 — the direction the window leaves open — not w_c: "
            "points there, at low G towards the threshold G0, are where the curve shows λ (and so "
            "G0 = G_c/λ)."
        )
    if advice and not shown:
        notes.append("No single extra G–V point narrows w_c or λ by 10 % or more.")
    note = (result.selection or {}).get("advice_note")
    if note:
        notes.append(str(note))
    scene = ((result.selection or {}).get("scene") or {}).get("scene")
    if scene == "limit" and not shown:
        notes.append(
            "λ is not determined by this window (scaling-limit scene): only another kind of test "
            "helps — a DMA value of λ = E∞/E0 (a DMA sweep fitted jointly, a prior on lam, or "
            "fix={'lam': ...})."
        )
    return header, rows, notes


def gate(result) -> dict:
    """The MCMC convergence-gate record of ``result`` (empty when MCMC did not run).

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    dict
        ``result.diagnostics["gate"]``, or ``{}``.
    """
    return result.diagnostics.get("gate") or {}


def gate_failed(result) -> bool:
    """True when MCMC ran and its convergence gate failed.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    bool
        Whether there is a chain with an autocorrelation estimate and the gate did not pass.
    """
    g = gate(result)
    return result.chain is not None and g.get("tau") is not None and not g.get("passed", False)


def status_lines(result) -> tuple[str, list[str]]:
    """(headline, reasons) for a result that is not final; ('', []) when final.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    headline : str
        The not-final headline (:func:`gvfit.fitting.report_text.not_final_headline`).
    reasons : list of str
        Why the result is not final (from its diagnostics).
    """
    if result.status == "final":
        return "", []
    from gvfit.fitting.report_text import not_final_headline

    return not_final_headline(result), list(result.diagnostics.get("reasons") or [])


def diagnostics_table(result) -> tuple[list[list[str]], dict[str, str]]:
    """The MCMC diagnostics: per-parameter rows and the gate's summary.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    rows : list of list of str
        Per sampled coordinate: name, autocorrelation time τ (steps), kept steps / τ, bulk
        ESS and R-hat ("—" where not available).
    info : dict of str to str
        ``gate`` ("passed", "FAILED" or "not run"), ``acceptance``, ``steps`` (steps ×
        walkers, burn-in), ``criteria`` (the gate's thresholds) and ``seconds`` (wall time).
    """
    g = gate(result)
    tau, ess, rhat = g.get("tau") or {}, g.get("ess") or {}, g.get("rhat") or {}
    crit = g.get("criteria") or {}
    rows = []
    n_kept = (g.get("n_steps") or 0) - (g.get("discard") or 0)
    for name in tau:
        t = tau.get(name)
        rows.append(
            [
                name,
                fmt(t),
                fmt(n_kept / t) if t else "—",
                fmt(ess.get(name)),
                f"{rhat[name]:.4f}" if rhat.get(name) is not None else "—",
            ]
        )
    return rows, {
        "gate": "passed" if g.get("passed") else ("FAILED" if g.get("tau") is not None else "not run"),
        "acceptance": fmt(g.get("acceptance")),
        "steps": f"{g.get('n_steps', '—')} × {g.get('n_walkers', '—')} walkers, burn-in "
        f"{g.get('discard', '—')} discarded",
        "criteria": (
            f"kept chain ≥ {crit.get('min_tau_multiple', '—')} τ, R-hat ≤ "
            f"{crit.get('max_rhat', '—')}, bulk ESS ≥ {crit.get('min_ess', '—')}, acceptance in "
            f"[{crit.get('min_acceptance', '—')}, {crit.get('max_acceptance', '—')}]"
        )
        if crit
        else "—",
        "seconds": fmt(g.get("seconds")),
    }


def least_squares_rows(result) -> list[list[str]]:
    """Rows (label, value) describing the least-squares stage of ``result``.

    Convergence, optimiser message, multistart success, function evaluations, parameters at
    a prior bound and the covariance condition number.

    Parameters
    ----------
    result : FitResult
        The fit record (its ``diagnostics["least_squares"]``).

    Returns
    -------
    list of list of str
        The rows, six of them.
    """
    ls = result.diagnostics.get("least_squares") or {}
    return [
        ["converged", str(ls.get("success"))],
        ["message", str(ls.get("message"))],
        ["starts reaching the optimum", f"{ls.get('n_reached_optimum')} of {ls.get('n_starts')}"],
        ["function evaluations", str(ls.get("nfev"))],
        ["parameters at a prior bound", ", ".join(ls.get("at_bound") or []) or "none"],
        ["covariance condition number", fmt(ls.get("covariance_condition"))],
    ]


def selection_rows(result) -> list[list[str]]:
    """Rows of the model-selection table: model, k, n, ln L, AIC, BIC per model compared.

    Parameters
    ----------
    result : FitResult
        The fit record (its ``selection["criteria"]``).

    Returns
    -------
    list of list of str
        One row per model compared (empty when no selection was made).
    """
    rows = []
    for m, c in (result.selection.get("criteria") or {}).items():
        rows.append(
            [m, str(c.get("k")), str(c.get("n")), fmt(c.get("log_likelihood")), fmt(c.get("aic")), fmt(c.get("bic"))]
        )
    return rows


def provenance_rows(result, points) -> list[list[str]]:
    """Rows (label, value) saying where the fitted data came from.

    Parameters
    ----------
    result : FitResult
        The fit record.
    points : DataPoints or None
        The measured points, for how G was obtained and any note about them.

    Returns
    -------
    list of list of str
        File, SHA-256, formulation, points fitted, rows excluded, how G was obtained,
        sample height L (m), whether the data are synthetic, and a points note when present.
    """
    d = result.data
    excl = d.get("rows_excluded") or []
    rows = [
        ["file", str(d.get("file"))],
        ["SHA-256", str(d.get("sha256"))],
        ["formulation", str(d.get("formulation") or "—")],
        ["points fitted", str(d.get("n_points"))],
        ["rows excluded (file lines)", ", ".join(map(str, excl)) if excl else "none"],
        [
            "how G was obtained",
            (points.G_formula if points is not None and points.G_formula else "not recorded (data file not available)"),
        ],
        ["sample height L", fmt(d.get("sample_height"), "m") if d.get("sample_height") else "not given (no w_c, no l)"],
        ["synthetic data", "YES — labelled synthetic, not a measurement" if d.get("synthetic") else "no"],
    ]
    if points is not None and points.note:
        rows.append(["points", points.note])
    return rows


def reproducibility_rows(result) -> list[list[str]]:
    """Rows (label, value) needed to rerun the fit.

    Command, seed, creation time, model and noise, interval method, the non-empty settings
    (fix, priors, known) and the package versions.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    list of list of str
        The rows.
    """
    rows = [
        ["command", result.command],
        ["seed", str(result.seed)],
        ["created", result.created],
        ["model / noise", f"{result.model} / {result.noise.get('name')}"],
        ["interval method", result.interval_method],
    ]
    s = result.settings or {}
    for k in ("fix", "priors", "known"):
        if s.get(k):
            rows.append([f"settings: {k}", str(s[k])])
    for k, v in (result.versions or {}).items():
        rows.append([f"version: {k}", str(v)])
    return rows


def lattice_check_line(result, points) -> str | None:
    """One sentence saying whether the exact curve is within the data's scatter of its lattice.

    At the fitted (lam, Lam) over the measured speeds (:func:`gvfit.simulate.lattice_check`,
    lattice spacing a = l). None when the fit or the points do not allow the check.

    Parameters
    ----------
    result : FitResult
        The fit record (medians of lam, Lam, V0 in m/s and the scatter sigma).
    points : DataPoints or None
        The measured points; their positive velocities (m/s) set the range checked.

    Returns
    -------
    str or None
        The check's sentence, a sentence saying why the check failed to run (it is advisory),
        or None when a needed value or the points are missing.
    """
    from gvfit.simulate import lattice_check

    par = result.parameters
    try:
        lam, Lam, V0, sigma = (par[k].median for k in ("lam", "Lam", "V0", "sigma"))
    except KeyError:
        return None
    if None in (lam, Lam, V0, sigma) or points is None or not points.available:
        return None
    V = points.V[points.V > 0]
    if V.size == 0:
        return None
    try:
        return lattice_check(
            float(lam), float(Lam), (float(V.min() / V0), float(V.max() / V0)), float(sigma)
        ).sentence()
    except Exception as exc:  # the check is advisory: a failure is stated, never fatal to the report
        return f"Lattice check not available: {exc}"


OUTLIER_HEADER = ["file line", "V [m/s]", "G [J/m²]", "G_fit [J/m²]", "z"]


def outlier_rows(result) -> list[list[str]]:
    """The points the outlier screen flags: file line, V, G, the best fit's G there, z.

    Parameters
    ----------
    result : FitResult
        The fit record.

    Returns
    -------
    list of list of str
        One row per flagged point, in file order (columns :data:`OUTLIER_HEADER`); empty
        when none is flagged or no screen was recorded.
    """
    pts = result.data.points
    flagged = result.diagnostics.flagged_points(pts.lines if pts is not None else None)
    return [
        [
            str(p["line"]) if p.get("line") is not None else f"point {p['index'] + 1}",
            f"{p['V']:.4g}",
            f"{p['G']:.4g}",
            f"{p['G_fit']:.4g}",
            f"{p['z']:+.1f}",
        ]
        for p in flagged
    ]
