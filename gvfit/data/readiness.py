"""Whether a valid file can be fitted: warnings ``gvfit validate`` prints under a summary.

A file can be readable and still useless for a fit: too few rows, or a formulation with one
row because its name was mistyped in one row (``SBR-M21`` among ``SBR-M12`` rows). Such a
file stays valid (exit 0); the warnings say what ``gvfit fit`` will refuse. G tending to
fall with V (:mod:`gvfit.data.trend`) is warned about too: a fit runs but cannot follow it
(G falling on every row, or constant, is an error of the loader).
The minimum is passed in (``gvfit.fitting.inputs.MIN_POINTS``): the data layer does not
import the fitting layer.
"""

from __future__ import annotations

from gvfit.data.summary import Summary


def edit_distance(a: str, b: str) -> int:
    """Optimal-string-alignment distance between two strings.

    Insertions, deletions, substitutions and swaps of two neighbouring characters (the
    common typo ``21`` for ``12``) each count 1.

    Parameters
    ----------
    a, b : str
        The strings to compare.

    Returns
    -------
    int
        The number of edits that turn ``a`` into ``b``.
    """
    d = [[i + j if i * j == 0 else 0 for j in range(len(b) + 1)] for i in range(len(a) + 1)]
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            cost = a[i - 1] != b[j - 1]
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[len(a)][len(b)]


def fit_warnings(summary: Summary, min_points: int) -> list[str]:
    """One line per reason the file's data cannot all be fitted (empty when they can).

    Parameters
    ----------
    summary : Summary
        What the file holds, as :func:`gvfit.data.summary.summarize` describes it.
    min_points : int
        Fewest points a fit needs.

    Returns
    -------
    list of str
        The summary's warnings and one line per measurement or formulation with too few rows
        (naming a formulation one edit away as a likely typo).
    """
    need = f"gvfit fit needs at least {min_points}"
    if summary.kind == "measurement" and summary.n_rows < min_points:
        return [f"{summary.n_rows} rows: too few to fit ({need})", *summary.warnings]
    if summary.kind != "measurement set":
        return list(summary.warnings)
    out = list(summary.warnings)
    counts = dict(zip(summary.formulations, summary.rows_per_formulation, strict=True))
    for name, n in counts.items():
        if n >= min_points:
            continue
        rows = "1 row" if n == 1 else f"{n} rows"
        near = [o for o in counts if o != name and edit_distance(name, o) == 1]
        hint = f"; did you mean {' or '.join(map(repr, near))}?" if near else ""
        out.append(f"formulation {name!r} has {rows}: too few to fit ({need}){hint}")
    return out
