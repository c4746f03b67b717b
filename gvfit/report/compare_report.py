"""Comparison report of several fitted formulations: :func:`write_comparison` renders it.

Forest plot, ranking with pairwise P(G_c,A > G_c,B), overlay of the fitted curves, and the
scaling G_c ∝ x^b. The statistics are :func:`gvfit.compare` (:mod:`gvfit.fitting.compare`);
fitting the formulations first is the batch's job (:func:`gvfit.batch.compare_formulations`),
so this module only renders saved fits.

Output (``out_root``)::

    compare.html  compare.md  compare.json  figures/{forest,overlay,scaling}.{png,svg}
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gvfit._io import atomic_write_text
from gvfit.fitting.compare import STRUCTURAL_DEFAULT, Comparison
from gvfit.report import html as h
from gvfit.report.figures import render
from gvfit.report.guidance import fmt_summary
from gvfit.report.points import DataPoints, resolve_points

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult


@dataclass(frozen=True)
class Entry:
    """One fitted formulation in the comparison.

    Attributes
    ----------
    name : str
        The formulation's name (from the batch, the record, or the file's stem).
    out : str
        The fit's output folder.
    result : FitResult
        The reloaded :class:`~gvfit.fitting.result.FitResult`.
    points : DataPoints
        The fitted data points (:func:`gvfit.report.points.resolve_points`).
    structural : float or None
        The value of the structural metadata entry (e.g. crosslink molar mass) the scaling
        G_c ∝ x^b is plotted against; None when the record has no such entry.
    structural_unit : str or None
        That entry's unit, None when absent.
    """

    name: str
    out: str
    result: FitResult
    points: DataPoints
    structural: float | None
    structural_unit: str | None


def load_entry(
    out: str | Path, name: str | None = None, structural: str = STRUCTURAL_DEFAULT, file: str | None = None
) -> Entry:
    """A saved fit as an :class:`Entry` of the comparison (the record is self-contained).

    Parameters
    ----------
    out : str or pathlib.Path
        The fit's output folder (``result.json`` and its chain).
    name : str, optional
        The formulation's name; default the record's formulation, else the stem of ``file``
        (else the folder's name).
    structural : str
        Metadata key of the structural variable x of the scaling G_c ∝ x^b.
    file : str, optional
        The data file the fit was made from (names the entry when nothing else does).

    Returns
    -------
    Entry
        The reloaded fit with its points and its value of ``structural`` (None when absent).
    """
    from gvfit.fitting.result import FitResult

    res = FitResult.load(out)  # self-contained: points and metadata are in the record
    entry = (res.data.metadata or {}).get(structural)
    return Entry(
        name or res.data.formulation or (Path(file).stem if file else Path(out).name),
        str(out),
        res,
        resolve_points(res, Path(out)),
        None if entry is None else float(entry["value"]),
        None if entry is None else entry.get("unit"),
    )


def write_comparison(
    out_root: str | Path, entries: Sequence[Entry], cmp: Comparison, failed: Sequence[Any] = ()
) -> Path:
    """Write ``compare.html``, ``compare.md``, ``compare.json`` and the figures; returns the HTML.

    Parameters
    ----------
    out_root : str or pathlib.Path
        Output root (the fits' folders are under it, linked from the ranking).
    entries : sequence of Entry
        The fitted formulations (:func:`load_entry`).
    cmp : Comparison
        :func:`gvfit.compare` of their results.
    failed : sequence of batch outcomes, optional
        Datasets that could not be fitted (each with ``file``, ``formulation``, ``error`` and
        ``to_json()``), listed in the report so that nothing is silently left out.

    Returns
    -------
    pathlib.Path
        The written ``compare.html``.
    """
    root = Path(out_root)
    ranked, pairs, scal = list(cmp.ranking), cmp.pairwise, cmp.scaling
    figs = _figures(entries, ranked, scal, root / "figures")
    html_path = atomic_write_text(root / "compare.html", _html(entries, cmp, figs, failed, root))
    record = {
        "formulations": [
            {
                "name": e.name,
                "out": e.out,
                "status": e.result.status,
                "G_c": e.result.derived["G_c"].to_json() if "G_c" in e.result.derived else None,
                "structural": e.structural,
            }
            for e in entries
        ],
        **cmp.to_json(),
        "failed": [o.to_json() for o in failed],
    }
    atomic_write_text(root / "compare.json", json.dumps(record, indent=2, ensure_ascii=False, allow_nan=False) + "\n")
    atomic_write_text(root / "compare.md", _markdown(entries, ranked, pairs, scal, failed, cmp.notes))
    return html_path


def _figures(entries, ranked, scal, directory: Path) -> dict:
    from gvfit.report.plots_compare import plot_forest, plot_overlay, plot_scaling

    figs = {
        "forest": render(plot_forest(ranked).figure, "forest", directory),
        "overlay": render(plot_overlay([(e.name, e.result, e.points) for e in entries]).figure, "overlay", directory),
    }
    if scal is not None:
        sums = {r.name: r.G_c for r in ranked}
        figs["scaling"] = render(plot_scaling(scal, sums).figure, "scaling", directory)
    return figs


def _not_final(entries) -> list[str]:
    return [f"{e.name}: status {e.result.status}" for e in entries if not e.result.final]


def _html(entries, cmp: Comparison, figs, failed, root: Path) -> str:
    ranked, pairs, scal = list(cmp.ranking), cmp.pairwise, cmp.scaling
    status = {e.name: e.result.status for e in entries}
    body = [
        "<h1>gvfit comparison of formulations</h1>",
        h.para(f"{len(entries)} formulation(s) fitted; {len(failed)} failed.", "small"),
    ]
    nf = _not_final(entries)
    if nf:
        body.append(h.banner("NOT FINAL — some fits are not final; their G_c must not be reported", nf))
    for o in failed:
        body.append(h.note(f"FAILED: {o.file} {o.formulation or ''}: {o.error}", "limit"))
    for n in cmp.notes:
        body.append(h.note(n, "limit"))
    rows = []
    for i, r in enumerate(ranked, 1):
        e = next(x for x in entries if x.name == r.name)
        link = Path(e.out).relative_to(root) / "report" / "report.html"
        rows.append(
            [
                i,
                r.name,
                fmt_summary(r.G_c),
                f"{r.p_best:.3f}",
                "final" if status[r.name] == "final" else f"NOT FINAL ({status[r.name]})",
                h.Link(link.as_posix()),
            ]
        )
    body.append(
        h.section(
            "Ranking by G_c",
            h.table(["rank", "formulation", "G_c (95 %)", "P(highest G_c)", "status", "report"], rows)
            + h.img(figs["forest"].png, "forest plot of G_c", "G_c per formulation.", "fig-forest"),
            "ranking",
        )
    )
    names = [r.name for r in ranked]
    prow = [[a] + [("—" if a == b else f"{pairs[(a, b)]:.3f}") for b in names] for a in names]
    body.append(
        h.section(
            "Pairwise P(G_c,row > G_c,column)",
            h.table(["row \\ column", *names], prow) + h.para("Independent posteriors; all pairs of draws.", "small"),
            "pairwise",
        )
    )
    body.append(
        h.section(
            "Fitted curves",
            h.img(
                figs["overlay"].png, "overlay of fitted curves", "Data and best fits; dashed: each G_c.", "fig-overlay"
            ),
            "overlay",
        )
    )
    if scal is not None:
        body.append(
            h.section(
                f"Scaling G_c ∝ {scal.variable}^b (paper Eq. TransitionEnergy, Fig. 1e)",
                h.para(scal.statement)
                + h.img(figs["scaling"].png, "G_c scaling", None, "fig-scaling")
                + h.para(
                    "Paired posterior draws of each formulation, errors-in-variables "
                    "regression across formulations. Reading b as G_c ∝ l assumes E∞ "
                    "and ε_c are the same across the formulations and the specimens "
                    "have the same height L.",
                    "small",
                ),
                "scaling",
            )
        )
    else:
        body.append(
            h.section(
                "Scaling",
                h.para("Not tested: needs ≥ 2 formulations with G_c and a structural variable or a fitted l."),
                "scaling",
            )
        )
    return h.page("gvfit comparison" + (" — NOT FINAL" if nf else ""), "".join(body))


def _markdown(entries, ranked, pairs, scal, failed, notes=()) -> str:
    lines = ["# gvfit comparison of formulations", ""]
    nf = _not_final(entries)
    if nf:
        lines += ["> **NOT FINAL — some fits are not final:** " + "; ".join(nf), ""]
    lines += ["| rank | formulation | G_c (95 %) | P(highest) | status |", "|---|---|---|---|---|"]
    st = {e.name: e.result.status for e in entries}
    for i, r in enumerate(ranked, 1):
        lines.append(f"| {i} | {r.name} | {fmt_summary(r.G_c)} | {r.p_best:.3f} | {st[r.name]} |")
    lines += ["", "Pairwise P(G_c,A > G_c,B):", ""]
    lines += [f"- P({a} > {b}) = {p:.3f}" for (a, b), p in pairs.items()]
    if scal is not None:
        lines += ["", scal.statement]
    lines += [f"- note: {n}" for n in notes]
    for o in failed:
        lines.append(f"- FAILED: {o.file} {o.formulation or ''}: {o.error}")
    return "\n".join(lines) + "\n"
