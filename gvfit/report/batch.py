"""Fit many datasets in parallel, robustly: ``gvfit batch FILE... --out DIR``.

* **Tasks**: one per dataset — a file, or each formulation of a long-format file — with
  its own output directory ``DIR/<file stem>[__<formulation>]``.
* **Executor**: any :class:`concurrent.futures.Executor`. Local processes by default
  (``jobs`` workers; ``jobs=1`` runs in this process); ``dask://host:port`` uses
  ``distributed.Client(...).get_executor()`` on an existing Dask scheduler.
* **Not G-V data**: a stress-strain curve or a metadata sidecar (``.json``) that a glob
  picked up is ``not-data``, named with a note; it is part of another file's data.
* **Failures** do not stop the batch: a task that raises is returned as ``failed`` with
  the error text, listed in ``DIR/batch_summary.json``/``.csv`` and on stdout.
* **Atomic results**: a task writes into a hidden temporary directory next to its final
  one and swaps it in with renames; its ``batch_key.json`` is part of the swap, so after an
  interruption a directory is either complete (with its key) or absent/old (and refitted).
* **Up to date** = same key: SHA-256 of the data file + formulation + fit settings + gvfit
  version. Re-running skips tasks whose directory holds that key and a ``result.json``.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import time
import traceback
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from gvfit._version import __version__
from gvfit.report.atomic import atomic_write_text
from gvfit.report.errors import ReportError

KEY_FILE = "batch_key.json"
SUMMARY = "batch_summary"


@dataclass(frozen=True)
class FitSettings:
    """What a batch fit is run with (part of the up-to-date key)."""

    mcmc: bool = True
    seed: int = 0
    model: str = "zener"
    noise: str = "lognormal"
    min_steps: int = 1500
    max_steps: int = 30000
    report: bool = True
    guidance: dict[str, float | None] = field(default_factory=dict)
    load: dict[str, Any] = field(default_factory=dict)
    """Keyword arguments of :func:`gvfit.data.load` (read options and metadata from the
    command line, see :func:`gvfit.data.cli_options.load_kwargs`)."""

    def fit_kwargs(self) -> dict[str, object]:
        return {"mcmc": self.mcmc, "seed": self.seed, "model": self.model, "noise": self.noise,
                "min_steps": self.min_steps, "max_steps": self.max_steps}


@dataclass(frozen=True)
class Task:
    file: str
    formulation: str | None
    out: str
    """Output directory of this dataset."""
    key: str


@dataclass(frozen=True)
class Outcome:
    file: str
    formulation: str | None
    out: str
    outcome: str
    """"fitted", "skipped" (up to date), "failed" or "not-data" (see ``note``)."""
    status: str | None = None
    """The fit's status ("final", "not-converged", "least-squares-only")."""
    G_c: dict | None = None
    error: str | None = None
    seconds: float = 0.0
    note: str | None = None
    """Why a file was not fitted although nothing failed (a stress-strain curve, ...)."""


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_") or "dataset"


def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def task_key(sha256: str, formulation: str | None, settings: FitSettings) -> str:
    """The up-to-date key: data hash + formulation + settings + gvfit version."""
    s = asdict(settings)
    if not s["load"]:
        del s["load"]  # keys of results fitted before the option existed stay valid
    blob = json.dumps({"sha256": sha256, "formulation": formulation, "settings": s,
                       "gvfit": __version__}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def is_up_to_date(out: Path, key: str) -> bool:
    k = out / KEY_FILE
    if not (k.is_file() and (out / "result.json").is_file()):
        return False
    try:
        return json.loads(k.read_text()).get("key") == key
    except (OSError, ValueError):
        return False


def plan(files: Sequence[str | Path], out_root: str | Path,
         settings: FitSettings) -> tuple[list[Task], list[Outcome]]:
    """Tasks for every dataset of ``files``; files that cannot be read become failures,
    stress-strain curves and metadata sidecars ``not-data`` outcomes."""
    import gvfit.data

    tasks, failed = [], []
    for f in files:
        f = str(f)
        stem = _slug(Path(f).stem)
        note = _not_data(f, settings)
        if note is not None:
            failed.append(Outcome(f, None, str(Path(out_root) / stem), "not-data", note=note))
            continue
        try:
            sha = file_sha256(f)
            loaded = gvfit.data.load(f, **settings.load)
        except Exception as exc:  # reported, never fatal for the batch
            failed.append(Outcome(f, None, str(Path(out_root) / stem), "failed",
                                  error=f"{type(exc).__name__}: {exc}"))
            continue
        names = list(loaded.names) if isinstance(loaded, gvfit.data.MeasurementSet) else [None]
        for name in names:
            out = Path(out_root) / (stem if name is None or len(names) == 1 and name == stem
                                    else f"{stem}__{_slug(name)}")
            tasks.append(Task(f, name, str(out), task_key(sha, name, settings)))
    return tasks, failed


def _not_data(file: str, settings: FitSettings) -> str | None:
    """Why ``file`` is no G-V table to fit, or None (also for a file that fails to load)."""
    from gvfit.data.cli_options import read_options
    from gvfit.data.kind import file_kind, sidecar_owner

    try:
        kind = file_kind(file, read_options(settings.load)[0])
    except Exception:  # the loader reports what is wrong with the file
        return None
    if kind == "stress-strain curve":
        return "skipped: a stress-strain curve, not a G-V table"
    if kind == "sidecar":
        return f"skipped: the metadata sidecar of {sidecar_owner(Path(file))}, not a G-V table"
    return None


def _swap_in(tmp: Path, out: Path) -> None:
    """Replace directory ``out`` by ``tmp`` with renames (never a half-written ``out``)."""
    old = out.with_name(f".old-{out.name}-{uuid.uuid4().hex[:8]}")
    if out.exists():
        os.replace(out, old)
    os.replace(tmp, out)
    shutil.rmtree(old, ignore_errors=True)


def run_task(task: Task, settings: FitSettings) -> Outcome:
    """Fit one dataset into its directory (worker function; never raises)."""
    t0 = time.perf_counter()
    out = Path(task.out)
    tmp = out.with_name(f".tmp-{out.name}-{uuid.uuid4().hex[:8]}")
    try:
        import gvfit.data
        from gvfit.fitting.api import fit
        from gvfit.report.points import pick_formulation

        m = pick_formulation(gvfit.data.load(task.file, **settings.load), task.formulation)
        if m is None:
            raise ReportError(f"{task.file}: formulation {task.formulation!r} not found")
        cmd = (f"gvfit batch {task.file}" + (f" (formulation {task.formulation})" if task.formulation
                                             else "") + f" settings={json.dumps(asdict(settings))}")
        result = fit(m, command=cmd, **settings.fit_kwargs())  # type: ignore[arg-type]
        tmp.mkdir(parents=True)
        result.save(tmp)
        if settings.report:
            from gvfit.report.writer import write_report

            write_report(tmp, m, **settings.guidance)  # type: ignore[arg-type]
        atomic_write_text(tmp / KEY_FILE, json.dumps({"key": task.key, "file": task.file,
                                                      "formulation": task.formulation}) + "\n")
        _swap_in(tmp, out)
        gc = result.derived.get("G_c")
        return Outcome(task.file, task.formulation, task.out, "fitted", result.status,
                       None if gc is None else gc.to_json(), seconds=time.perf_counter() - t0)
    except Exception as exc:  # a failing dataset must not stop the batch
        shutil.rmtree(tmp, ignore_errors=True)
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return Outcome(task.file, task.formulation, task.out, "failed", error=tb,
                       seconds=time.perf_counter() - t0)


class SerialExecutor(Executor):
    """Runs each call at submit time in this process (``--jobs 1``: simple tracebacks)."""

    def submit(self, fn, /, *args, **kwargs) -> Future:  # type: ignore[override]
        f: Future = Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - delivered through the future
            f.set_exception(exc)
        return f


@contextlib.contextmanager
def make_executor(jobs: int = 1, executor: str | None = None) -> Iterator[Executor]:
    """An Executor: ``dask://host:port`` (Dask distributed), else ``jobs`` local processes."""
    if executor is not None:
        if not executor.startswith(("dask://", "tcp://")):
            raise ReportError(f"--executor {executor!r} must be dask://host:port (a Dask "
                              "distributed scheduler)", value=executor)
        try:
            from distributed import Client
        except ImportError as exc:
            raise ReportError("--executor dask://... needs dask.distributed: pip install "
                              "'gvfit[dask]'") from exc
        address = "tcp://" + executor.split("://", 1)[1]
        client = Client(address, set_as_default=False)
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if jobs < 1:
        raise ReportError(f"--jobs {jobs} must be >= 1", value=jobs)
    if jobs == 1:
        yield SerialExecutor()
        return
    with ProcessPoolExecutor(max_workers=jobs) as ex:
        yield ex


@dataclass(frozen=True)
class BatchSummary:
    outcomes: tuple[Outcome, ...]
    out_root: str

    @property
    def failed(self) -> tuple[Outcome, ...]:
        return tuple(o for o in self.outcomes if o.outcome == "failed")

    @property
    def not_data(self) -> tuple[Outcome, ...]:
        return tuple(o for o in self.outcomes if o.outcome == "not-data")

    def count(self, outcome: str) -> int:
        return sum(o.outcome == outcome for o in self.outcomes)


def _write_summary(summary: BatchSummary) -> None:
    root = Path(summary.out_root)
    rows = [asdict(o) for o in summary.outcomes]
    atomic_write_text(root / f"{SUMMARY}.json", json.dumps(rows, indent=2) + "\n")
    lines = ["file,formulation,out,outcome,status,G_c_median,G_c_ci95_lo,G_c_ci95_hi,seconds,error,"
             "note"]
    for o in summary.outcomes:
        g = o.G_c or {}
        ci = g.get("ci95") or ["", ""]
        cells = [o.file, o.formulation or "", o.out, o.outcome, o.status or "", g.get("median", ""),
                 ci[0], ci[1], f"{o.seconds:.2f}", o.error or "", o.note or ""]
        lines.append(",".join('"' + str(c).replace('"', '""') + '"' for c in cells))
    atomic_write_text(root / f"{SUMMARY}.csv", "\n".join(lines) + "\n")


def run_batch(files: Sequence[str | Path], out_root: str | Path, settings: FitSettings | None = None,
              *, jobs: int = 1, executor: str | Executor | None = None, progress: bool = True,
              force: bool = False) -> BatchSummary:
    """Fit every dataset of ``files`` into ``out_root``; see the module notes.

    Parameters
    ----------
    files : sequence of paths
    out_root : path
    settings : FitSettings, optional
    jobs : int
        Local worker processes (ignored when ``executor`` is given).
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
    """
    from tqdm.auto import tqdm

    settings = settings or FitSettings()
    Path(out_root).mkdir(parents=True, exist_ok=True)
    tasks, outcomes = plan(files, out_root, settings)
    todo = []
    for t in tasks:
        if not force and is_up_to_date(Path(t.out), t.key):
            outcomes.append(Outcome(t.file, t.formulation, t.out, "skipped",
                                    _status_of(Path(t.out)), _G_c_of(Path(t.out))))
        else:
            todo.append(t)
    ctx = (contextlib.nullcontext(executor) if isinstance(executor, Executor)
           else make_executor(jobs, executor))
    with ctx as ex, tqdm(total=len(todo), desc="gvfit batch", unit="fit", disable=not progress) as bar:
        futures = {ex.submit(run_task, t, settings): t for t in todo}
        for fut in as_completed(futures):
            t = futures[fut]
            try:
                outcomes.append(fut.result())
            except Exception as exc:  # worker died, scheduler lost the task, ...
                outcomes.append(Outcome(t.file, t.formulation, t.out, "failed",
                                        error=f"{type(exc).__name__}: {exc}"))
            bar.update(1)
    order = {(t.file, t.formulation): i for i, t in enumerate(tasks)}
    outcomes.sort(key=lambda o: order.get((o.file, o.formulation), -1))
    summary = BatchSummary(tuple(outcomes), str(out_root))
    _write_summary(summary)
    return summary


def _result_json(out: Path) -> dict:
    try:
        return json.loads((out / "result.json").read_text())
    except (OSError, ValueError):
        return {}


def _status_of(out: Path) -> str | None:
    return _result_json(out).get("status")


def _G_c_of(out: Path) -> dict | None:
    return (_result_json(out).get("derived") or {}).get("G_c")
