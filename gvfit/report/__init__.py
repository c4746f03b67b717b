"""Reports, toughness guidance, formulation comparison and batch fitting (issue 5).

``write_report(result_dir)`` -> a self-contained HTML report (plus PNG/SVG figures and
Markdown/JSON summaries) from a saved fit, without refitting. The plotting functions
(:mod:`gvfit.report.plots`, ...) are composable (``ax=``/``fig=``, return them) and
import matplotlib lazily; :mod:`gvfit.report.guidance` is pure numbers.
"""

from __future__ import annotations

from typing import Any

__all__ = ["toughness_guidance", "write_report"]


def __getattr__(name: str) -> Any:
    # lazy (PEP 562): importing one module of gvfit.report does not import the report writer
    if name == "write_report":
        from gvfit.report.writer import write_report

        return write_report
    if name == "toughness_guidance":
        from gvfit.report.guidance import toughness_guidance

        return toughness_guidance
    raise AttributeError(f"module 'gvfit.report' has no attribute {name!r}")
