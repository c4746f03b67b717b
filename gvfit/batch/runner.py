"""``run_batch``: plan, skip what is up to date, fit the rest, write the summary.

Interrupts (Ctrl-C, or ``KeyboardInterrupt`` from anything the fits call) stop the batch
within seconds: queued fits are cancelled, running ones ended (local workers are
terminated; in this process the fit is abandoned), their temporary folders removed, and the
summary of what finished is written, every other dataset marked ``interrupted``; then
:class:`~gvfit.batch.errors.BatchInterrupted` (a ``KeyboardInterrupt``) is raised. On a Dask
cluster queued tasks are cancelled but running ones finish on their workers (their
folders are swapped in whole, or not at all).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from gvfit.batch.errors import BatchError, BatchInterrupted
from gvfit.batch.executors import dask_executor, end_workers, process_pool
from gvfit.batch.folders import clean_stale
from gvfit.batch.plan import plan
from gvfit.batch.settings import FitSettings
from gvfit.batch.summary import BatchSummary, G_c_of, Outcome, status_of, write_summary
from gvfit.batch.task import Task, is_up_to_date, run_task
from gvfit.errors import keyword

_NOT_RUN = "not run: the batch was interrupted (its folder keeps any earlier result)"
_STOPPED = "stopped by the interrupt while fitting; nothing of this run was written"


def _interrupted(t: Task, note: str) -> Outcome:
    return Outcome(t.file, t.formulation, t.out, "interrupted", note=note)


def _serial(todo: list[Task], settings: FitSettings, done: Callable[[Task, Outcome], None]) -> None:
    for t in todo:
        try:
            outcome = run_task(t, settings)
        except KeyboardInterrupt:
            done(t, _interrupted(t, _STOPPED))
            raise
        done(t, outcome)


def _collect(fut: Future[Outcome], t: Task) -> Outcome:
    try:
        return fut.result()
    except Exception as exc:  # worker died, scheduler lost the task, ...
        return Outcome(t.file, t.formulation, t.out, "failed", error=f"{type(exc).__name__}: {exc}")


def _parallel(todo: list[Task], settings: FitSettings, ex: Executor, done: Callable[[Task, Outcome], None]) -> None:
    futures: dict[Future[Outcome], Task] = {}
    try:
        for t in todo:
            futures[ex.submit(run_task, t, settings)] = t
        for fut in as_completed(futures):
            done(futures[fut], _collect(fut, futures[fut]))
    except KeyboardInterrupt:
        for fut in futures:
            fut.cancel()
        if isinstance(ex, ProcessPoolExecutor):
            end_workers(ex)
        for fut, t in futures.items():
            if fut.done() and not fut.cancelled() and fut.exception() is None:
                done(t, fut.result())  # finished before the workers were ended
            else:
                done(t, _interrupted(t, _NOT_RUN if fut.cancelled() else _STOPPED))
        raise


@contextlib.contextmanager
def _executor(jobs: int, executor: str | Executor | None) -> Iterator[Executor | None]:
    if isinstance(executor, Executor):
        yield executor  # the caller owns it
    elif executor is not None:
        with dask_executor(executor) as ex:
            yield ex
    elif jobs == 1:
        yield None
    else:
        ex = process_pool(jobs)
        try:
            yield ex
        finally:
            ex.shutdown(wait=True, cancel_futures=True)


def run_batch(
    files: Sequence[str | Path],
    out_root: str | Path,
    settings: FitSettings | None = None,
    *,
    jobs: int = 1,
    executor: str | Executor | None = None,
    progress: bool = True,
    force: bool = False,
) -> BatchSummary:
    """Fit every dataset of ``files`` into ``out_root`` (see :mod:`gvfit.batch`).

    Parameters
    ----------
    files : sequence of paths
        Data files; each is one dataset, or one per formulation for a long-format file.
    out_root : path
        Root folder of the outputs: one folder per dataset, plus the batch summary.
    settings : FitSettings, optional
        What every dataset is fitted with (default ``FitSettings()``); part of the
        up-to-date key.
    jobs : int
        Local worker processes, >= 1 (1: in this process; ignored with ``executor``).
    executor : str or Executor, optional
        ``"dask://host:port"`` or a ready Executor (the caller owns it).
    progress : bool
        tqdm progress bar on stderr.
    force : bool
        Refit even when up to date.

    Returns
    -------
    BatchSummary
        Also written to ``out_root/batch_summary.json`` and ``.csv``.

    Raises
    ------
    BatchError
        Before anything is fitted: a bad ``jobs``, output folders that would collide.
    BatchInterrupted
        On an interrupt, after the summary of what finished is written.
    """
    from tqdm.auto import tqdm

    if executor is None and jobs < 1:
        kw = keyword("jobs", jobs)
        raise BatchError(f"{kw} must be >= 1", value=jobs).naming(kw)
    settings = settings or FitSettings()
    root = Path(out_root)
    tasks, outcomes = plan(files, root, settings)
    root.mkdir(parents=True, exist_ok=True)
    for parent in sorted({Path(t.out).parent for t in tasks}):
        clean_stale(parent)
    todo = []
    for t in tasks:
        if not force and is_up_to_date(Path(t.out), t.key):
            outcomes.append(
                Outcome(t.file, t.formulation, t.out, "skipped", status_of(Path(t.out)), G_c_of(Path(t.out)))
            )
        else:
            todo.append(t)
    finished: dict[tuple[str, str | None], Outcome] = {}
    interrupted = False
    with tqdm(total=len(todo), desc="gvfit batch", unit="fit", disable=not progress) as bar:

        def done(t: Task, o: Outcome) -> None:
            finished.setdefault((t.file, t.formulation), o)
            bar.update(1)

        try:
            with _executor(jobs, executor) as ex:
                if ex is None:
                    _serial(todo, settings, done)
                else:
                    _parallel(todo, settings, ex, done)
        except KeyboardInterrupt:
            interrupted = True
            for parent in sorted({Path(t.out).parent for t in todo}):
                clean_stale(parent)
    for t in todo:
        o = finished.get((t.file, t.formulation)) or _interrupted(t, _NOT_RUN)
        if o.outcome == "interrupted" and is_up_to_date(Path(t.out), t.key):
            # finished and swapped in, but the interrupt came before its result arrived
            o = Outcome(t.file, t.formulation, t.out, "fitted", status_of(Path(t.out)), G_c_of(Path(t.out)))
        outcomes.append(o)
    order = {(t.file, t.formulation): i for i, t in enumerate(tasks)}
    outcomes.sort(key=lambda o: order.get((o.file, o.formulation), -1))
    summary = BatchSummary(tuple(outcomes), str(root), interrupted)
    write_summary(summary)
    if interrupted:
        raise BatchInterrupted(summary)
    return summary


def summary_from_rows(rows: list[dict[str, Any]], out_root: str) -> BatchSummary:
    """A :class:`BatchSummary` from the rows of ``batch_summary.json``.

    Parameters
    ----------
    rows : list of dict
        One dict of :class:`Outcome` fields per dataset.
    out_root : str
        The batch's output root.

    Returns
    -------
    BatchSummary
    """
    return BatchSummary(tuple(Outcome(**r) for r in rows), out_root)
