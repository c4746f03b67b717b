"""Planning a batch: one task per dataset, with its folder and up-to-date key.

Files that cannot be read become failures, stress-strain curves and sidecars ``not-data``
outcomes. Output folders are checked to be unique before anything is fitted.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path, PurePath

from gvfit.batch.naming import check_unique, dataset_name, relative_name
from gvfit.batch.settings import FitSettings, task_key
from gvfit.batch.summary import Outcome
from gvfit.batch.task import Task
from gvfit.data.digest import sha256_file


def _not_data(file: str, settings: FitSettings) -> str | None:
    """Why ``file`` is no G-V table to fit, or None (also for a file that fails to load)."""
    from gvfit.data.kind import file_kind, sidecar_owner
    from gvfit.data.options import read_options

    try:
        kind = file_kind(file, read_options(settings.load)[0])
    except Exception:  # the loader reports what is wrong with the file
        return None
    if kind == "stress-strain curve":
        return "skipped: a stress-strain curve, not a G-V table"
    if kind == "sidecar":
        return f"skipped: the metadata sidecar of {sidecar_owner(Path(file))}, not a G-V table"
    return None


def plan(files: Sequence[str | Path], out_root: str | Path, settings: FitSettings) -> tuple[list[Task], list[Outcome]]:
    """Tasks for every dataset of ``files`` and the outcomes already known.

    Parameters
    ----------
    files : sequence of str or pathlib.Path
        Data files; a long-format file gives one task per formulation.
    out_root : str or pathlib.Path
        The batch's output root; each dataset's folder lies below it.
    settings : FitSettings
        What every dataset is fitted with (its load options read the files; part of each
        task's up-to-date key).

    Returns
    -------
    tasks : list of Task
        One per dataset to fit.
    known : list of Outcome
        ``"failed"`` outcomes of files that cannot be read and ``"not-data"`` outcomes of
        stress-strain curves and sidecars.

    Raises
    ------
    BatchError
        When two datasets would share an output folder (see :mod:`gvfit.batch.naming`).
    """
    import gvfit.data

    tasks: list[Task] = []
    known: list[Outcome] = []
    named: list[tuple[PurePath, str, str]] = []
    root = Path(out_root)
    for f in map(str, files):
        base = relative_name(f)
        real = os.path.realpath(f)
        note = _not_data(f, settings)
        if note is not None:
            named.append((base, f, real))
            known.append(Outcome(f, None, str(root / base), "not-data", note=note))
            continue
        try:
            sha = sha256_file(f)
            loaded = gvfit.data.load(f, **settings.load)
        except Exception as exc:  # reported, never fatal for the batch
            named.append((base, f, real))
            known.append(
                Outcome(
                    f,
                    None,
                    str(root / base),
                    "failed",
                    error=f"{type(exc).__name__}: {exc}",
                    keywords=getattr(exc, "keywords", ()),
                )
            )
            continue
        names = list(loaded.names) if isinstance(loaded, gvfit.data.MeasurementSet) else [None]
        for name in names:
            own = name is None or (len(names) == 1 and name == Path(f).stem)
            rel = base if own else dataset_name(base, name)
            named.append((rel, f if own else f"{f} [{name}]", f"{real}\0{name}"))
            tasks.append(Task(f, name, str(root / rel), task_key(sha, name, settings)))
    check_unique(named, root)
    return tasks, known
