"""The HTML/Markdown/JSON report: self-contained, the key numbers, banners, escaping, remake."""

from __future__ import annotations

import base64
import io
import json
import re
from dataclasses import replace

import numpy as np
import pytest
from PIL import Image

from gvfit.cli import main
from gvfit.report import write_report
from gvfit.report.errors import ReportError
from gvfit.report.guidance import fmt

IMG = re.compile(r'<img alt="[^"]*" src="data:image/png;base64,([A-Za-z0-9+/=]+)">')


def _images(html: str) -> list[Image.Image]:
    out = []
    for b64 in IMG.findall(html):
        im = Image.open(io.BytesIO(base64.b64decode(b64)))
        im.load()  # decodes the whole image
        out.append(im)
    return out


def test_report_is_self_contained_with_key_numbers(final_fit, synthetic, saved):
    d = saved(final_fit)
    path = write_report(d, synthetic, target_G_c=8000.0, service_G=4000.0)
    html = path.read_text()
    rec = json.loads((d / "result.json").read_text())
    g = rec["derived"]["G_c"]
    assert fmt(g["median"], "J/m^2") in html
    assert f"{g['ci95'][0]:.4g}, {g['ci95'][1]:.4g}" in html
    assert fmt(rec["derived"]["w_c"]["median"], "J/m^3") in html
    ims = _images(html)
    assert len(ims) == 5 and all(im.size[0] > 300 for im in ims)  # fit, residuals, regime, trace, corner
    assert not re.search(r'(src|href)="(https?:)?//', html), "no external resources"
    assert "<script" not in html
    for section in ("Data provenance", "Reproducibility", "Convergence diagnostics", "What the model cannot say"):
        assert section in html
    assert rec["data"]["sha256"] in html and str(rec["seed"]) in html
    assert "NOT FINAL" not in html and 'id="status-banner"' not in html
    summ = json.loads((path.parent / "summary.json").read_text())
    assert summ["G_c"]["median"] == g["median"] and summ["final"] is True
    md = (path.parent / "summary.md").read_text()
    assert fmt(g["median"], "J/m^2") in md and "E∞·ε_c²·l must rise by a factor" in md
    for name in ("fit", "residuals", "trace", "corner", "regime"):
        Image.open(path.parent / "figures" / f"{name}.png").load()
        assert (path.parent / "figures" / f"{name}.svg").read_text().lstrip().startswith("<?xml")


def test_failed_gate_shows_banner_everywhere(failed_gate_fit, synthetic, saved, capsys):
    d = saved(failed_gate_fit)
    path = write_report(d, synthetic)
    html = path.read_text()
    assert 'id="status-banner"' in html and "NOT FINAL" in html
    assert 'id="gate-banner"' in html and "MCMC CONVERGENCE GATE FAILED" in html
    assert "<title>gvfit report — synthetic" in html or "NOT FINAL</title>" in html
    assert "NOT FINAL" in (path.parent / "summary.md").read_text().split("\n## ")[0]
    assert json.loads((path.parent / "summary.json").read_text())["final"] is False
    assert main(["report", str(d)]) == 3  # the report is made; the result is not final
    assert "NOT FINAL" in capsys.readouterr().out


def test_least_squares_only_is_not_final_and_has_no_posterior_plots(ls_fit, synthetic, saved):
    html = write_report(saved(ls_fit), synthetic).read_text()
    assert "NOT FINAL — least squares only" in html
    assert len(_images(html)) == 3  # fit, residuals, regime


def test_report_remade_from_dir_without_data_or_refit(final_fit, synthetic, saved, capsys):
    d = saved(final_fit)
    write_report(d, synthetic)  # caches the points next to the result
    before = (d / "result.json").stat().st_mtime_ns
    (d / "report" / "report.html").unlink()
    assert main(["report", str(d)]) == 0
    assert (d / "report" / "report.html").is_file()
    assert (d / "result.json").stat().st_mtime_ns == before
    assert "data file" not in (d / "report" / "report.html").read_text().split("Data provenance")[0]
    assert "wrote" in capsys.readouterr().out


def test_changed_data_file_is_not_used(example_copy, saved):
    import gvfit

    f = example_copy("sbr_unfilled.csv")
    with pytest.warns(gvfit.NotFinalWarning):
        r = gvfit.fit(gvfit.load(f), mcmc=False)
    d = saved(r)
    f.write_text(f.read_text() + "\n")  # different bytes, different hash
    html = write_report(d).read_text()
    assert "has changed since the fit" not in html  # the record's own points are drawn
    assert "points not shown" not in html
    # a record written before the points were recorded falls back to the file, checked by hash
    rec = json.loads((d / "result.json").read_text())
    rec["data"].pop("points")
    (d / "result.json").write_text(json.dumps(rec))
    assert "has changed since the fit" in write_report(d).read_text()


def test_text_is_escaped(final_fit, saved):
    evil = replace(final_fit, data={**final_fit.data, "formulation": "<script>alert(1)</script>"})
    html = write_report(evil, out_dir=saved(final_fit)).read_text()
    assert "<script>" not in html and "&lt;script&gt;alert(1)&lt;/script&gt;" in html


def test_missing_result_names_the_path(tmp_path):
    with pytest.raises(ReportError, match="no saved fit result"):
        write_report(tmp_path / "nowhere")
    assert main(["report", str(tmp_path / "nowhere")]) == 2


def test_plot_functions_are_composable(final_fit, synthetic):
    from matplotlib.figure import Figure

    from gvfit.report.plots import plot_fit, plot_residuals

    fig = Figure()
    ax1, ax2 = fig.subplots(1, 2)
    assert plot_fit(final_fit, synthetic, ax=ax1) is ax1
    assert plot_residuals(final_fit, synthetic, ax=ax2) is ax2
    assert ax1.get_xscale() == "log" and ax1.get_yscale() == "log"
    data = [ln for ln in ax1.get_lines() if ln.get_marker() == "o"]
    assert len(data) == 1 and np.allclose(data[0].get_ydata(), synthetic.G)  # data drawn as given


def test_report_figure_and_FitResult_plot_draw_the_same_curves_and_bands(limit_fit):
    """One drawing home: the report's fit figure and FitResult.plot give the same lines and bands."""
    from matplotlib.figure import Figure

    from gvfit.report.plots import plot_fit

    fig = Figure()
    ax1, ax2 = fig.subplots(1, 2)
    plot_fit(limit_fit, ax=ax1)  # the record's own points (no data file given)
    limit_fit.plot(ax=ax2)
    lines = [[(ln.get_label(), ln.get_xydata().tolist()) for ln in ax.get_lines()] for ax in (ax1, ax2)]
    assert lines[0] == lines[1] and len(lines[0]) >= 4  # bands' edges, best fit, data, levels
    polys = [[c.get_paths()[0].vertices.tolist() for c in ax.collections] for ax in (ax1, ax2)]
    assert polys[0] == polys[1] and len(polys[0]) >= 2  # the 95 % and 68 % predictive bands
