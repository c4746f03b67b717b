"""The outcome of each dataset of a batch and the summary files ``batch_summary.json/.csv``."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from gvfit._io import atomic_write_text
from gvfit.errors import Keyword

SUMMARY = "batch_summary"
OUTCOMES: tuple[str, ...] = ("fitted", "skipped", "failed", "not-data", "interrupted")


@dataclass(frozen=True)
class Outcome:
    """What happened to one dataset.

    Attributes
    ----------
    file : str
        The data file.
    formulation : str or None
        The formulation of a long-format file (None for a one-dataset file).
    out : str
        The dataset's output folder.
    outcome : str
        ``"fitted"``, ``"skipped"`` (up to date), ``"failed"``, ``"not-data"`` (see
        ``note``) or ``"interrupted"`` (the batch was stopped before this dataset finished;
        nothing of this run was written to its folder).
    status : str or None
        The fit's status (``"final"``, ``"not-converged"``, ``"least-squares-only"``).
    G_c : dict or None
        The result's G_c record (median and intervals in J/m^2), when derived.
    error : str or None
        The last line of the error of a failed dataset.
    seconds : float
        Wall time of the dataset's fit, s (0 when it was not fitted in this run).
    note : str or None
        Why a file was not fitted although nothing failed (a stress-strain curve, an
        interrupt, ...).
    keywords : tuple of Keyword
        The keyword arguments ``error`` names (:mod:`gvfit.errors`), so that a caller can
        say them its own way; in the JSON summary as ``{name, value, text}``.
    """

    file: str
    formulation: str | None
    out: str
    outcome: str
    status: str | None = None
    G_c: dict[str, Any] | None = None
    error: str | None = None
    seconds: float = 0.0
    note: str | None = None
    keywords: tuple[Keyword, ...] = field(default=(), repr=False, compare=False)

    def __post_init__(self) -> None:
        # rows read back from batch_summary.json hold the keywords as JSON objects
        object.__setattr__(
            self,
            "keywords",
            tuple(
                k if isinstance(k, Keyword) else Keyword(k["name"], k.get("value"), k["text"]) for k in self.keywords
            ),
        )

    def to_json(self) -> dict[str, Any]:
        """The summary row, JSON-ready."""
        row = asdict(self)
        row["keywords"] = [
            {
                "name": k.name,
                "text": k.text,
                "value": sorted(k.value, key=str) if isinstance(k.value, set | frozenset) else k.value,
            }
            for k in self.keywords
        ]
        return row


@dataclass(frozen=True)
class BatchSummary:
    """Every dataset's outcome, in the order of the files given.

    Attributes
    ----------
    outcomes : tuple of Outcome
        One per dataset (and per file that is no data or failed to load).
    out_root : str
        The batch's output root, where the summary files are written.
    interrupted : bool
        The batch was interrupted before every dataset finished.
    """

    outcomes: tuple[Outcome, ...]
    out_root: str
    interrupted: bool = False

    @property
    def failed(self) -> tuple[Outcome, ...]:
        """Datasets whose fit (or loading) failed."""
        return tuple(o for o in self.outcomes if o.outcome == "failed")

    @property
    def not_data(self) -> tuple[Outcome, ...]:
        """Files that are no G-V table (a stress-strain curve, a sidecar)."""
        return tuple(o for o in self.outcomes if o.outcome == "not-data")

    def count(self, outcome: str) -> int:
        """How many datasets had ``outcome``.

        Parameters
        ----------
        outcome : str
            An outcome, e.g. ``"fitted"``, ``"skipped"``, ``"failed"`` or ``"not-data"``.

        Returns
        -------
        int
        """
        return sum(o.outcome == outcome for o in self.outcomes)


def write_summary(summary: BatchSummary) -> None:
    """Write ``batch_summary.json`` and ``.csv`` into the output folder (atomically).

    Parameters
    ----------
    summary : BatchSummary
        The outcomes; the files go into ``summary.out_root``. The CSV has one quoted row
        per outcome with the G_c median and 95 % interval (J/m^2) and the wall time (s).
    """
    root = Path(summary.out_root)
    rows = [o.to_json() for o in summary.outcomes]
    atomic_write_text(root / f"{SUMMARY}.json", json.dumps(rows, indent=2) + "\n")
    lines = ["file,formulation,out,outcome,status,G_c_median,G_c_ci95_lo,G_c_ci95_hi,seconds,error,note"]
    for o in summary.outcomes:
        g = o.G_c or {}
        ci = g.get("ci95") or ["", ""]
        cells = [
            o.file,
            o.formulation or "",
            o.out,
            o.outcome,
            o.status or "",
            g.get("median", ""),
            ci[0],
            ci[1],
            f"{o.seconds:.2f}",
            o.error or "",
            o.note or "",
        ]
        lines.append(",".join('"' + str(c).replace('"', '""') + '"' for c in cells))
    atomic_write_text(root / f"{SUMMARY}.csv", "\n".join(lines) + "\n")


def _result_json(out: Path) -> dict[str, Any]:
    try:
        got = json.loads((out / "result.json").read_text())
    except (OSError, ValueError):
        return {}
    return got if isinstance(got, dict) else {}


def status_of(out: Path) -> str | None:
    """The status of the saved result in ``out``.

    Parameters
    ----------
    out : pathlib.Path
        A fit's output folder.

    Returns
    -------
    str or None
        The ``status`` of ``out/result.json``; None when it is missing or unreadable.
    """
    return _result_json(out).get("status")


def G_c_of(out: Path) -> dict[str, Any] | None:
    """The saved result's G_c record.

    Parameters
    ----------
    out : pathlib.Path
        A fit's output folder.

    Returns
    -------
    dict or None
        The ``derived.G_c`` record of ``out/result.json`` (median, intervals in J/m^2);
        None when absent or unreadable.
    """
    return (_result_json(out).get("derived") or {}).get("G_c")
