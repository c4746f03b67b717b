"""Fit every formulation through the batch runner, then compare and render them.

The fitting is the batch's (:func:`gvfit.batch.run_batch`: parallel, resumable, one folder
per formulation under ``OUT/fits/``); the statistics are :func:`gvfit.compare`; the report
is :func:`gvfit.report.compare_report.write_comparison`, which only renders saved fits.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import replace
from pathlib import Path

from gvfit.batch.errors import BatchError
from gvfit.batch.runner import run_batch
from gvfit.batch.settings import FitSettings
from gvfit.fitting.compare import STRUCTURAL_DEFAULT


def compare_formulations(
    files: Sequence[str | Path],
    out_root: str | Path,
    settings: FitSettings | None = None,
    *,
    jobs: int = 1,
    executor: str | Executor | None = None,
    structural: str = STRUCTURAL_DEFAULT,
    progress: bool = True,
    force: bool = False,
    expected_exponent: float | None = None,
    assumption: str | None = None,
) -> Path:
    """Fit every formulation of ``files`` and write the comparison; returns compare.html.

    Parameters
    ----------
    files : sequence of str or pathlib.Path
        Data files; each is one formulation, or one per formulation for a long-format file.
    out_root : str or pathlib.Path
        Output root: ``compare.html``, ``compare.md``, ``compare.json``, ``figures/`` and one
        fit folder per formulation under ``fits/`` (with ``fits/batch_summary.json``).
    settings : FitSettings, optional
        What every formulation is fitted with (default ``FitSettings()``).
    jobs : int
        Local worker processes for the fits, >= 1 (ignored with ``executor``).
    executor : str or concurrent.futures.Executor, optional
        ``"dask://host:port"`` or a ready Executor (see :func:`gvfit.batch.run_batch`).
    structural : str
        Metadata key of the structural variable x the scaling G_c ∝ x^b is fitted against.
    progress : bool
        Show a progress bar on stderr while fitting.
    force : bool
        Refit formulations whose fits are already up to date.
    expected_exponent : float or None
        The exponent b of G_c ∝ x^b that a stated assumption predicts (see
        :func:`gvfit.compare`); None states none.
    assumption : str or None
        The assumption that predicts ``expected_exponent``, quoted in the report.

    Returns
    -------
    pathlib.Path
        The written ``compare.html``.

    Raises
    ------
    BatchError
        Before anything is fitted (bad ``jobs``, colliding outputs), or when no formulation
        could be fitted (the message lists each file's error).
    """
    from gvfit.fitting.compare import compare
    from gvfit.report.compare_report import load_entry, write_comparison

    root = Path(out_root)
    summary = run_batch(
        files, root / "fits", settings or FitSettings(), jobs=jobs, executor=executor, progress=progress, force=force
    )
    done = [o for o in summary.outcomes if o.outcome in ("fitted", "skipped")]
    entries = [load_entry(o.out, o.formulation, structural, o.file) for o in done]
    # two files of one formulation (e.g. two tests of one compound) stay two entries
    names = Counter(e.name for e in entries)
    entries = [
        replace(e, name=f"{e.name} ({Path(o.file).stem})") if names[e.name] > 1 else e
        for e, o in zip(entries, done, strict=True)
    ]
    if not entries:
        raise BatchError(
            "no formulation could be fitted: " + "; ".join(f"{o.file}: {o.error}" for o in summary.failed),
            value=len(summary.failed),
        )
    cmp = compare(
        {e.name: e.result for e in entries},
        structural=structural,
        expected_exponent=expected_exponent,
        assumption=assumption,
    )
    return write_comparison(root, entries, cmp, summary.failed)
