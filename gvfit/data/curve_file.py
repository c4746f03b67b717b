"""Loading a stress-strain curve file (same formats and rules as a G-V table)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gvfit.data.columns import identify_columns
from gvfit.data.curve import StressStrainCurve
from gvfit.data.options import ReadOptions
from gvfit.data.problems import Problem, ProblemLog
from gvfit.data.read import read_raw
from gvfit.data.rows import convert_rows


def load_curve(path: Path, display: str, options: ReadOptions) -> tuple[StressStrainCurve | None, list[Problem]]:
    """Read a nominal stress-strain curve; return it (None if unusable) and its problems.

    Rules: columns ``strain`` and ``stress`` (``table.schema.json`` ``$defs/curve_row``),
    strain starting at exactly 0 and strictly increasing, no excluded rows.

    Parameters
    ----------
    path : pathlib.Path
        The curve file (any table format gvfit reads).
    display : str
        How messages name the file.
    options : ReadOptions
        The data file's read options; only the decimal separator applies to the curve.

    Returns
    -------
    curve : StressStrainCurve or None
        Nominal stress (Pa) against strain (dimensionless), None if any rule is broken.
    problems : list of Problem
        Every problem found in the curve file.
    """
    log = ProblemLog(display)
    options = ReadOptions(decimal=options.decimal)  # units=/columns= are the data file's
    raw, digest = read_raw(path, options, log)
    if raw is None or digest is None:
        return None, log.problems
    cols = identify_columns(raw, "curve_row", options, log)
    if cols is None or log:
        return None, log.problems
    rows, excluded = convert_rows(raw, cols, "curve_row", options, log)
    if excluded:
        log.add(excluded[0].line, None, "a stress-strain curve cannot exclude rows")
    if not rows and not log:
        log.add(None, None, "has a header but no data rows")
    if log:
        return None, log.problems
    strain = np.array([r.values["strain"] for r in rows])
    stress = np.array([r.values["stress"] for r in rows])
    if strain[0] != 0.0:
        log.add(rows[0].line, None, f"the curve must start at strain 0 (found {strain[0]:.6g}); add the point (0, 0)")
    for a, b in zip(rows[:-1], rows[1:], strict=True):
        if not b.values["strain"] > a.values["strain"]:
            log.add(
                b.line,
                None,
                f"strain must increase strictly: {b.values['strain']:.6g} "
                f"after {a.values['strain']:.6g} on line {a.line}",
            )
    if len(rows) < 2:
        log.add(None, None, "a stress-strain curve needs at least 2 points")
    if log:
        return None, log.problems
    return StressStrainCurve(strain, stress, display, digest), []
