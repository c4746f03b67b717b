"""``write_report``: one fit -> ``<result dir>/report/`` (HTML, PNG/SVG figures, MD, JSON).

Layout of the output directory::

    report.html      self-contained (images embedded), opens offline
    summary.md       lab-notebook summary
    summary.json     key numbers, guidance, regime-map facts (machine-readable)
    figures/         fit, residuals, trace, corner, regime .png and .svg
    points.json      cached data points (so the report can be remade anywhere)

Every file is written atomically. Nothing is refitted: the report is made from the saved
``result.json`` + ``chain.npz``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from gvfit._io import atomic_write_text
from gvfit.report.errors import ReportError
from gvfit.report.figures import render
from gvfit.report.guidance import Guidance, toughness_guidance
from gvfit.report.points import resolve_points

REPORT_DIR = "report"


def _load(result_dir_or_result, out_dir):
    from gvfit.fitting.result import RESULT_FILE, FitResult

    if isinstance(result_dir_or_result, FitResult):
        if out_dir is None:
            raise ReportError(
                "write_report got a FitResult without out_dir: say where the "
                "report goes (or pass the saved result directory)"
            )
        return result_dir_or_result, Path(out_dir)
    base = Path(result_dir_or_result)
    path = base / RESULT_FILE if base.is_dir() else base
    if not path.is_file():
        raise ReportError(
            f"{path}: no saved fit result (expected the {RESULT_FILE} that FitResult.save(DIR) writes)", value=str(path)
        )
    return FitResult.load(path), (Path(out_dir) if out_dir is not None else path.parent)


def _regime(result):
    from gvfit.report.regime import glassy_statement, regime_map

    lam, Lam = result.parameters.get("lam"), result.parameters.get("Lam")
    if ((result.selection or {}).get("scene") or {}).get("scene") == "limit":
        return None, (
            "Scaling-limit scene: this window determines G_c and the jump velocities V1 = √λ·V0, "
            "V2 = √Λ·V0 but not λ and Λ themselves (only Λ/λ = (V2/V1)²), and the glassy zone "
            "at the tip depends on λ: no regime map is drawn. Points near the threshold G0 or "
            "a DMA value of λ would determine it."
        )
    if result.model == "kelvin-voigt" or lam is None or lam.median is None:
        return None, (
            "Kelvin-Voigt fit (λ = ∞): no velocity jump, hence no glassy zone "
            "emerging at a transition; no regime map is drawn."
        )
    if Lam is None or Lam.median is None or not (math.isfinite(Lam.median) and Lam.median > 1):
        return None, "Λ not determined: no regime map."
    known = result.settings.get("known") or {}

    def _value(name):  # a known value, else the posterior median of the derived one
        s = result.derived.get(name)
        return known.get(name) or (s.median if s is not None else None)

    mu, E0 = _value("mu"), _value("E0")
    mu_E0 = mu / E0 if mu and E0 else None
    m = regime_map(lam.median, Lam.median, mu_over_E0=mu_E0)
    return m, glassy_statement(m) + " Drawn for the posterior-median λ and Λ."


def make_figures(result, points, directory: Path | None, regime=None) -> dict:
    """Render the report's figures (and write PNG + SVG into ``directory`` when given).

    Parameters
    ----------
    result : FitResult
        The fit record; trace and corner plots are made only when it has a chain.
    points : DataPoints
        The measured points for the fit and residual plots.
    directory : pathlib.Path or None
        Where to write ``<name>.png`` and ``<name>.svg``; None renders in memory only.
    regime : RegimeMap, optional
        The regime map to draw, when there is one.

    Returns
    -------
    dict of str to RenderedFigure
        ``"fit"``, ``"residuals"`` and, when made, ``"trace"``, ``"corner"``, ``"regime"``.
    """
    from gvfit.report.plots import plot_fit, plot_residuals
    from gvfit.report.plots_mcmc import plot_corner, plot_trace
    from gvfit.report.plots_regime import plot_regime_map

    figs = {
        "fit": render(plot_fit(result, points=points).figure, "fit", directory),
        "residuals": render(plot_residuals(result, points=points).figure, "residuals", directory),
    }
    if result.chain is not None:
        figs["trace"] = render(plot_trace(result), "trace", directory, dpi=80)
        figs["corner"] = render(plot_corner(result), "corner", directory, dpi=80)
    if regime is not None:
        figs["regime"] = render(plot_regime_map(regime), "regime", directory)
    return figs


def write_report(
    result_dir_or_result,
    measurement=None,
    *,
    out_dir: str | Path | None = None,
    target_G_c: Any = None,
    service_G: Any = None,
    service_strain: Any = None,
    E0: Any = None,
    wave_speed: Any = None,
    density: Any = None,
) -> Path:
    """Write the report of one fit and return the path of ``report.html``.

    Parameters
    ----------
    result_dir_or_result : path or FitResult
        The directory ``gvfit fit --out DIR`` wrote (or its ``result.json``), or a FitResult
        (then ``out_dir`` is required and the result is not saved here).
    measurement : Measurement, optional
        The fitted data (default: found from the record, hash-checked; see
        :mod:`gvfit.report.points`).
    out_dir : path, optional
        Where ``report/`` goes (default: the result directory).
    target_G_c, service_G, service_strain, E0, wave_speed, density : float, str or pint.Quantity, optional
        Toughness questions and the inertia check (J/m^2, J/m^2, ratio, Pa, m/s, kg/m^3; plain
        numbers in these SI units, text such as ``"5 kJ/m^2"`` and pint quantities
        converted); see :func:`toughness_guidance`.

    Returns
    -------
    Path
        ``<out_dir>/report/report.html``.
    """
    from gvfit.report.report_html import report_html
    from gvfit.report.summary_md import summary_json, summary_markdown

    result, base = _load(result_dir_or_result, out_dir)
    out = base / REPORT_DIR
    points = resolve_points(result, out.parent if measurement is None else base, measurement)
    guidance: Guidance = toughness_guidance(
        result,
        target_G_c=target_G_c,
        service_G=service_G,
        service_strain=service_strain,
        E0=E0,
        wave_speed=wave_speed,
        density=density,
    )
    regime, regime_text = _regime(result)
    figs = make_figures(result, points, out / "figures", regime)
    html_path = atomic_write_text(out / "report.html", report_html(result, guidance, figs, points, regime_text))
    atomic_write_text(out / "summary.md", summary_markdown(result, guidance, regime_text, figs))
    atomic_write_text(
        out / "summary.json",
        json.dumps(summary_json(result, guidance, regime, figs), indent=2, allow_nan=False, ensure_ascii=False) + "\n",
    )
    return html_path
