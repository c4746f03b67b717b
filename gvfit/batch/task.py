"""One dataset of a batch: load, fit, save, report, swap its folder in.

The worker function runs in a worker process or, with one job, in the batch's own process.
"""

from __future__ import annotations

import json
import shutil
import time
import traceback
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from gvfit._io import atomic_write_text
from gvfit.batch.errors import BatchError
from gvfit.batch.folders import swap_in, temporary_folder
from gvfit.batch.settings import FitSettings
from gvfit.batch.summary import Outcome

KEY_FILE = "batch_key.json"


@dataclass(frozen=True)
class Task:
    """One dataset to fit: a file, or one formulation of a long-format file.

    Attributes
    ----------
    file : str
        The data file.
    formulation : str or None
        The formulation of a long-format file (None: the file's only dataset).
    out : str
        Output folder of this dataset.
    key : str
        Its up-to-date key (:func:`gvfit.batch.settings.task_key`).
    """

    file: str
    formulation: str | None
    out: str
    key: str


def is_up_to_date(out: Path, key: str) -> bool:
    """Whether ``out`` holds a result made with ``key``.

    Parameters
    ----------
    out : Path
        A dataset's output folder.
    key : str
        The task's up-to-date key (:func:`gvfit.batch.task_key`).

    Returns
    -------
    bool
        True when the folder has a ``result.json`` and a ``batch_key.json`` recording
        ``key``; False otherwise, also when the key file cannot be read.
    """
    k = out / KEY_FILE
    if not (k.is_file() and (out / "result.json").is_file()):
        return False
    try:
        return bool(json.loads(k.read_text()).get("key") == key)
    except (OSError, ValueError, AttributeError):
        return False


def fit_into(task: Task, settings: FitSettings, folder: Path) -> tuple[str, dict[str, Any] | None]:
    """Load and fit one dataset and write its result (and report) into ``folder``.

    Parameters
    ----------
    task : Task
        The dataset (file and formulation).
    settings : FitSettings
        Load options, fit options, and whether to write the report (with its guidance
        options).
    folder : pathlib.Path
        The (temporary) folder to write ``result.json``, the chain and the report into.

    Returns
    -------
    status : str
        The fit's status.
    G_c : dict or None
        The fit's G_c record (JSON form, J/m^2), None when not derived.

    Raises
    ------
    BatchError
        When the file does not hold the task's formulation.
    """
    import gvfit.data
    from gvfit.fitting.api import fit
    from gvfit.report.points import pick_formulation

    m = pick_formulation(gvfit.data.load(task.file, **settings.load), task.formulation)
    if m is None:
        raise BatchError(f"{task.file}: formulation {task.formulation!r} not found")
    cmd = (
        f"gvfit batch {task.file}"
        + (f" (formulation {task.formulation})" if task.formulation else "")
        + f" settings={json.dumps(asdict(settings))}"
    )
    # the batch, not the fit, knows which run made the record
    result = replace(fit(m, **settings.fit_kwargs()), command=cmd)  # type: ignore[arg-type]
    result.save(folder)
    if settings.report:
        from gvfit.report.writer import write_report

        write_report(folder, m, **settings.guidance)  # type: ignore[arg-type]
    gc = result.derived.get("G_c")
    return result.status, None if gc is None else gc.to_json()


def run_task(task: Task, settings: FitSettings) -> Outcome:
    """Fit one dataset into its folder, written whole or not at all.

    A failure is returned as a ``failed`` outcome (it must not stop the batch); an interrupt
    (``KeyboardInterrupt``) propagates, after the temporary folder is removed.

    Parameters
    ----------
    task : Task
        The dataset, its output folder and its up-to-date key.
    settings : FitSettings
        What it is fitted with.

    Returns
    -------
    Outcome
        ``"fitted"`` with the fit's status and wall time (s), or ``"failed"`` with the
        error's last line and keywords.
    """
    t0 = time.perf_counter()
    out = Path(task.out)
    tmp = temporary_folder(out)
    try:
        tmp.mkdir(parents=True)
        status, gc = fit_into(task, settings, tmp)
        atomic_write_text(
            tmp / KEY_FILE, json.dumps({"key": task.key, "file": task.file, "formulation": task.formulation}) + "\n"
        )
        swap_in(tmp, out)
        return Outcome(task.file, task.formulation, task.out, "fitted", status, gc, seconds=time.perf_counter() - t0)
    except Exception as exc:  # a failing dataset must not stop the batch
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return Outcome(
            task.file,
            task.formulation,
            task.out,
            "failed",
            error=tb,
            seconds=time.perf_counter() - t0,
            keywords=getattr(exc, "keywords", ()),
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
