"""Fit many datasets in parallel, robustly: ``gvfit batch FILE... --out DIR``.

* **Tasks**: one per dataset — a file, or each formulation of a long-format file — with
  its own output folder, named from the file's relative path
  (``DIR/<folder>/<stem>_<suffix>[__<formulation>]``, see :mod:`gvfit.batch.naming`):
  unique and stable; two datasets that would share a folder are an error before any fit.
* **Executor**: any :class:`concurrent.futures.Executor`. Local processes by default
  (``jobs`` workers; ``jobs=1`` runs in this process); ``dask://host:port`` uses
  ``distributed.Client(...).get_executor()`` on an existing Dask scheduler.
* **Not G-V data**: a stress-strain curve or a metadata sidecar (``.json``) that a glob
  picked up is ``not-data``, named with a note; it is part of another file's data.
* **Failures** do not stop the batch: a task that raises is returned as ``failed`` with
  the error text, listed in ``DIR/batch_summary.json``/``.csv`` and on stdout.
* **Atomic results**: a task writes into a hidden temporary folder next to its final one
  and swaps it in with renames; its ``batch_key.json`` is part of the swap, so after an
  interruption a folder is either complete (with its key) or absent/old (and refitted).
  Temporary folders left by killed processes are removed by the next run
  (:mod:`gvfit.batch.folders`).
* **Interrupts** stop the batch within seconds and write the summary of what finished
  (:mod:`gvfit.batch.runner`).
* **Up to date** = same key: SHA-256 of the data file + formulation + fit settings + gvfit
  version. Re-running skips tasks whose folder holds that key and a ``result.json``.
* **Comparison** (``gvfit compare``): :func:`compare_formulations` fits every formulation
  as a batch, then compares them (:func:`gvfit.compare`) and renders the comparison
  (:mod:`gvfit.report.compare_report`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from gvfit.batch.errors import BatchError, BatchInterrupted
from gvfit.batch.runner import run_batch, summary_from_rows
from gvfit.batch.settings import FitSettings, task_key
from gvfit.batch.summary import BatchSummary, Outcome
from gvfit.batch.task import KEY_FILE, Task, is_up_to_date, run_task

__all__ = [
    "KEY_FILE",
    "BatchError",
    "BatchInterrupted",
    "BatchSummary",
    "FitSettings",
    "Outcome",
    "Task",
    "compare_formulations",
    "is_up_to_date",
    "run_batch",
    "run_task",
    "summary_from_rows",
    "task_key",
]


if TYPE_CHECKING:
    from gvfit.batch.compare import compare_formulations


def __getattr__(name: str) -> Any:
    # compare_formulations is imported on first use: gvfit.batch.compare pulls the comparison
    # statistics (scipy.stats, ~0.7 s), which the CLI's folder swap (gvfit.batch.folders) and
    # the batch runner do not need
    if name == "compare_formulations":
        from gvfit.batch.compare import compare_formulations

        return compare_formulations
    raise AttributeError(f"module 'gvfit.batch' has no attribute {name!r}")
