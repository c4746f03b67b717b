r"""Redundant columns must agree.

G, w, the applied strain and the sample height L are tied by :math:`G = wL` and
:math:`w = \int_0^\varepsilon \sigma\,d\varepsilon` (the specimen's stress-strain curve).
The loader uses one of them for G (see :mod:`gvfit.data.build`); every other one that can be
computed is compared with it, and a disagreement is an error naming the rows, never a column
silently ignored.

Pairs checked (whenever both sides are known):

* G and w with the sample height: G = w L; without the height, G/w (which is then L) must
  be the same on every row;
* G and the strain with the curve: G = L w(strain), or G / w(strain) the same on every row;
* w and the strain with the curve: w = w(strain).

The tolerance comes from the digits written: each cell is taken as exact to half a unit of
its last digit (``1.23`` is 1.23 +- 0.005), the tolerances of the two sides add, and a
strain's rounding counts twice (w grows about as strain^2). A comparison through the
stress-strain curve gets 2 % more for the interpolation (gvfit joins the curve's points by
straight lines; a lab may integrate a smoother curve). Rows whose strain lies beyond the
curve cannot be compared and are skipped (the strain is not what G comes from then).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable

import numpy as np

from gvfit.data.columns import Column
from gvfit.data.curve import StressStrainCurve
from gvfit.data.problems import ProblemLog, named_in
from gvfit.data.rows import ParsedRow
from gvfit.errors import Keyword, keyword

CURVE_ALLOWANCE = 0.02
_NUM = re.compile(r"^\s*[+-]?(?P<int>\d*)(?:[.,](?P<frac>\d*))?(?:[eE](?P<exp>[+-]?\d+))?\s*$")
_MAX_LINES = 5


def rounding(text: str) -> float:
    """Relative half unit of the last written digit of a number's text.

    ``"1.23"`` gives 0.005/1.23; a text that is not a plain decimal number (a spreadsheet
    float written in full) gives 1e-12.

    Parameters
    ----------
    text : str
        A number as written in the file, e.g. ``"1.23"`` or ``"4.5e-3"``.

    Returns
    -------
    float
        Half a unit of its last digit divided by its value (dimensionless), at least 1e-12.
    """
    m = _NUM.match(text)
    if m is None or not (m.group("int") or m.group("frac")):
        return 1e-12
    frac = m.group("frac") or ""
    exp = int(m.group("exp") or 0)
    value = abs(float((m.group("int") or "0") + "." + (frac or "0"))) * 10.0**exp
    if value == 0.0 or not math.isfinite(value):
        return 1e-12
    if len(frac) > 12:  # a float written in full: no rounding of note
        return 1e-12
    return max(0.5 * 10.0 ** (exp - len(frac)) / value, 1e-12)


def _tolerances(rows: list[ParsedRow], col: Column, weight: float = 1.0) -> np.ndarray:
    return np.array([weight * rounding(r.texts[col.header]) for r in rows])


def _lines(lines: list[int]) -> str:
    shown = ", ".join(map(str, lines[:_MAX_LINES]))
    more = len(lines) - _MAX_LINES
    return ("line " if len(lines) == 1 else "lines ") + shown + (f" and {more} more" if more > 0 else "")


def _report(
    ratio: np.ndarray,
    tol: np.ndarray,
    rows: list[ParsedRow],
    col: Column,
    statement: str,
    fix: str,
    log: ProblemLog,
    group: str,
) -> None:
    bad = np.abs(ratio - 1.0) > tol
    if not bad.any():
        return
    lines = [r.line for r, b in zip(rows, bad, strict=True) if b]
    worst = ratio[bad]
    span = f"{worst.min():.4g}" if worst.min() == worst.max() else f"{worst.min():.4g} .. {worst.max():.4g}"
    log.add(
        lines[0],
        col.header,
        f"redundant columns disagree{group}: {statement} must be 1 (within the rounding "
        f"of the digits written, {float(np.max(tol[bad])):.2g}) but is {span} on "
        f"{int(bad.sum())} of {len(rows)} rows ({_lines(lines)}); {fix}",
        keywords=named_in(fix, (_ignoring(col),)),
    )


def _ignoring(col: Column) -> Keyword:
    return keyword("columns", {col.header: "ignore"})


def _ignore_hint(col: Column) -> str:
    return f"correct one of them, or leave the redundant column out with {_ignoring(col)}"


def check_redundant(
    rows: list[ParsedRow],
    cols: list[Column],
    G: np.ndarray,
    G_col: Column,
    L: float | None,
    L_text: str,
    curve: Callable[[], StressStrainCurve | None],
    log: ProblemLog,
    group: str = "",
) -> None:
    """Compare every redundant column with the G the loader uses; problems go to ``log``.

    Parameters
    ----------
    rows : list of ParsedRow
        The data rows (their file lines and cell texts).
    cols : list of Column
        The table's identified columns; those with a G, w or strain role that are not
        ``G_col`` are compared.
    G : ndarray
        The G used (J/m^2), from ``G_col`` (a G, w or strain column).
    G_col : Column
        The column G was taken or derived from.
    L : float or None
        Sample height, m, when known; ``L_text`` says where it came from.
    L_text : str
        Where L came from, for the messages.
    curve : callable
        Returns the stress-strain curve when the metadata name one (else None); called only
        when a strain column needs it.
    log : ProblemLog
        Collects the problems found (each naming file, line, column and rule).
    group : str
        Names the formulation/temperature group in messages (empty for a one-group file).
    """
    by_role = {c.role: c for c in cols if c.role}
    w_col, s_col = by_role.get("w"), by_role.get("strain")
    if not ((G_col.role == "G" and w_col is not None) or (s_col is not None and G_col.role != "strain")):
        return  # no column to compare with (the tolerances cost a regex per row)
    g_tol = _tolerances(rows, G_col, 2.0 if G_col.role == "strain" else 1.0)
    if G_col.role == "G" and w_col is not None:
        w = np.array([r.values["w"] for r in rows])
        tol = g_tol + _tolerances(rows, w_col)
        if L is not None:
            _report(
                G / (w * L),
                tol,
                rows,
                w_col,
                f"G / (w L) (G from {G_col.header!r}, w from {w_col.header!r}, {L_text})",
                _ignore_hint(w_col) + " (or correct the sample height)",
                log,
                group,
            )
        else:
            r = G / w
            _report(
                r / np.median(r),
                2 * tol,
                rows,
                w_col,
                f"G / w (which is the sample height L, G from {G_col.header!r}, w from "
                f"{w_col.header!r}) relative to its median {np.median(r):.4g} m",
                _ignore_hint(w_col),
                log,
                group,
            )
    if s_col is None or G_col.role == "strain":
        return
    c = curve()
    if c is None:
        return
    strain = np.array([r.values["strain"] for r in rows])
    inside = strain <= c.max_strain
    if not inside.any():
        return
    rows_in = [r for r, ok in zip(rows, inside, strict=True) if ok]
    w_curve = c.energy_density(strain[inside])
    s_tol = _tolerances(rows_in, s_col, 2.0) + CURVE_ALLOWANCE
    if w_col is not None:
        w = np.array([r.values["w"] for r in rows_in])
        _report(
            w / w_curve,
            s_tol + _tolerances(rows_in, w_col),
            rows_in,
            s_col,
            f"w / w(strain) (w from {w_col.header!r}, w(strain) from the strain in "
            f"{s_col.header!r} and the {c.describe()})",
            _ignore_hint(s_col),
            log,
            group,
        )
    if G_col.role in ("G", "w"):
        G_in = G[inside]
        tol = s_tol + g_tol[inside]
        if L is not None and G_col.role == "G":
            _report(
                G_in / (w_curve * L),
                tol,
                rows_in,
                s_col,
                f"G / (L w(strain)) (G from {G_col.header!r}, strain from {s_col.header!r}, {L_text})",
                _ignore_hint(s_col),
                log,
                group,
            )
        elif G_col.role == "G":
            r = G_in / w_curve
            _report(
                r / np.median(r),
                2 * tol,
                rows_in,
                s_col,
                f"G / w(strain) (which is the sample height L) relative to its median {np.median(r):.4g} m",
                _ignore_hint(s_col),
                log,
                group,
            )
