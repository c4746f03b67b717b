"""Applying the plausible ranges (:mod:`gvfit.data.plausible`) to columns and the height.

One problem per column (or metadata value) with values outside, naming the range, where the
values are, and the option that accepts them.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from gvfit.data.columns import Column
from gvfit.data.metadata import MetadataEntry
from gvfit.data.plausible import PLAUSIBLE, accepting
from gvfit.data.problems import ProblemLog

_MAX_LINES = 5


def _lines_text(lines: list[int]) -> str:
    shown = ", ".join(map(str, lines[:_MAX_LINES]))
    more = len(lines) - _MAX_LINES
    return ("line " if len(lines) == 1 else "lines ") + shown + (f" and {more} more" if more > 0 else "")


def _hint(name: str, col: Column | None, derived_from: str | None) -> str:
    if derived_from is not None:
        return f"check the units of {derived_from}"
    if col is not None and col.unit:
        return f"check the unit in the header ({col.unit!r})"
    return "check the unit"


def check_column(
    name: str,
    values: np.ndarray,
    lines: list[int],
    col: Column,
    accept: frozenset[str],
    log: ProblemLog,
    accepted: list[str],
    derived_from: str | None = None,
    group: str = "",
) -> None:
    """Report (or, when accepted, record) values of quantity ``name`` (SI) outside its range.

    Parameters
    ----------
    name : str
        The quantity, a key of :data:`PLAUSIBLE` (e.g. ``"V"``, ``"G"``, ``"strain"``).
    values : ndarray
        Its values in SI units, one per data row.
    lines : list of int
        The file line of each value, for the message.
    col : Column
        The column the values are in (for a derived G: the column it was derived from).
    accept : frozenset of str
        Quantities whose range the user accepted (``accept_range``): recorded, not reported.
    log : ProblemLog
        Collects the problems found (each naming file, line, column and rule).
    derived_from : str, optional
        For a derived quantity, what it was computed from (``"w and the sample height"``).
    accepted : list of str
        Receives one line per accepted range that was needed (for the provenance).
    group : str
        Names the formulation/temperature group in messages (empty for a one-group file).
    """
    rng = PLAUSIBLE[name]
    bad = rng.outside(values)
    if not bad.any():
        return
    k, n = int(bad.sum()), len(values)
    bad_lines = [ln for ln, b in zip(lines, bad, strict=True) if b]
    worst = values[bad]
    low, high = float(worst.min()), float(worst.max())
    span = f"{low:.3g}" if low == high else f"{low:.3g} .. {high:.3g}"
    unit = "" if rng.unit == "1" else f" {rng.unit}"
    what = f"derived {name}" if derived_from else name
    if name in accept:
        accepted.append(
            f"{what}{group}: {k} of {n} values ({span}{unit}) outside the plausible "
            f"range {rng.text()}, accepted (accept_range)"
        )
        return
    shown = ""
    if derived_from is None and col.factor not in (None, 1.0) and col.unit:
        f = float(col.factor)  # type: ignore[arg-type]
        shown = f" = {low / f:.3g}{'' if low == high else f' .. {high / f:.3g}'} {col.unit}"
    log.add(
        bad_lines[0],
        col.header,
        f"{k} of {n} values of {what}{group} lie outside the plausible range {rng.text()} "
        f"({rng.why}): {span}{unit}{shown} on {_lines_text(bad_lines)}; "
        f"{_hint(name, col, derived_from)}, or pass {accepting(name)}",
        keywords=(accepting(name),),
    )


def check_height(
    meta: Mapping[str, MetadataEntry],
    accept: frozenset[str],
    log: ProblemLog,
    accepted: list[str],
    reported: set[tuple[str, int | None]],
) -> None:
    """The sample height against its range (each metadata entry reported once).

    Parameters
    ----------
    meta : mapping of str to MetadataEntry
        The merged metadata of one measurement.
    accept : frozenset of str
        Quantities accepted outside their plausible range.
    log : ProblemLog
        Receives the problem when the height is outside its range and not accepted.
    accepted : list of str
        Receives (once) the provenance line of an accepted out-of-range height.
    reported : set of (str, int or None)
        (file, line) of entries already reported; updated, so each entry is reported once.
    """
    entry = meta.get("sample_height")
    if entry is None or not isinstance(entry.value, float):
        return
    rng = PLAUSIBLE["sample_height"]
    if not rng.outside(np.array([entry.value]))[0]:
        return
    where = (entry.source.file, entry.source.line)
    if "sample_height" in accept:
        text = (
            f"sample_height = {entry.text} ({entry.value:.3g} m, {entry.source.label}) "
            f"outside the plausible range {rng.text()}, accepted (accept_range)"
        )
        if text not in accepted:
            accepted.append(text)
        return
    if where in reported:
        return
    reported.add(where)
    log.add(
        entry.source.line,
        None,
        f"metadata sample_height = {entry.text!r} ({entry.value:.3g} m, {entry.source.label}) "
        f"is outside the plausible range {rng.text()} ({rng.why}); check its unit, or pass "
        f"{accepting('sample_height')}",
        entry.source.file or None,
        keywords=(accepting("sample_height"),),
    )
