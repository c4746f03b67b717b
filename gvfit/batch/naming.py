"""Output folder names: unique and stable, from each file's path.

A dataset's folder is ``DIR/<relative folder>/<stem>_<suffix>`` (a formulation of a
long-format file adds ``__<formulation>``), where the relative folder is the file's folder
relative to the current directory (for a file outside it: its absolute folder without the
root). The name depends on the file alone, never on the other files of the batch, so a
re-run with more or fewer files finds the same folders; ``A/data.csv`` and ``B/data.csv``,
or ``x.csv`` and ``x.xlsx``, get different folders. Characters other than letters, digits
and ``._-`` become ``_``; two datasets whose names still coincide (also where the file
system ignores case), or a folder inside another dataset's folder, are an error before
any fit (:func:`check_unique`).
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path, PurePath

from gvfit.batch.errors import BatchError


def slug(text: str) -> str:
    """``text`` as one safe path component (never hidden, never empty).

    Parameters
    ----------
    text : str
        Any text (a file stem, suffix, folder or formulation name).

    Returns
    -------
    str
        Runs of characters other than letters, digits and ``._-`` replaced by ``_``, with
        leading ``_`` and ``.`` removed; ``"dataset"`` when nothing is left.
    """
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("_").lstrip(".") or "dataset"


def relative_name(file: str | Path, cwd: str | Path | None = None) -> PurePath:
    """The folder (relative to the batch's output folder) of a file's results.

    Parameters
    ----------
    file : str or pathlib.Path
        The data file.
    cwd : str or pathlib.Path, optional
        The folder names are relative to (default: the current directory); a file outside it
        keeps its absolute folder without the root.

    Returns
    -------
    pathlib.PurePath
        ``<relative folder>/<stem>_<suffix>``, each part a :func:`slug`.
    """
    absolute = Path(os.path.abspath(file))
    base = Path(os.path.abspath(cwd or os.getcwd()))
    try:
        rel = absolute.relative_to(base)
    except ValueError:
        rel = absolute.relative_to(absolute.anchor)
    leaf = slug(rel.stem) + ("_" + slug(rel.suffix[1:]) if rel.suffix[1:] else "")
    return PurePath(*[slug(p) for p in rel.parent.parts], leaf)


def dataset_name(file_name: PurePath, formulation: str | None) -> PurePath:
    """The folder of one formulation of a file (the file's own for None).

    Parameters
    ----------
    file_name : pathlib.PurePath
        The file's folder (:func:`relative_name`).
    formulation : str or None
        The formulation of a long-format file; None for a one-dataset file.

    Returns
    -------
    pathlib.PurePath
        ``file_name`` with ``__<formulation>`` appended to its last part.
    """
    if formulation is None:
        return file_name
    return file_name.with_name(f"{file_name.name}__{slug(formulation)}")


def check_unique(named: Sequence[tuple[PurePath, str, str]], out_root: str | Path) -> None:
    """Raise :class:`BatchError` naming every output folder that is not unique.

    A folder is not unique when two datasets would share it, or when it lies inside
    another dataset's folder.

    Parameters
    ----------
    named : sequence of (folder, label, identity)
        Each dataset's folder (relative), how to name the dataset in the message, and what
        makes two entries the same dataset (the file's real path and the formulation).
    out_root : path
        The batch's output root, to name the folders in full in the message.
    """
    by_key: dict[tuple[str, ...], list[tuple[PurePath, str, str]]] = {}
    for entry in named:
        by_key.setdefault(tuple(p.casefold() for p in entry[0].parts), []).append(entry)
    problems = []
    for group in by_key.values():
        if len(group) > 1:
            labels = [lab for _, lab, _ in group]
            same = len({ident for _, _, ident in group}) < len(group)
            problems.append(
                f"{Path(out_root) / group[0][0]} would hold "
                + " and ".join(map(repr, labels))
                + (": a file named twice; name it once" if same else ": rename one of the files (or formulations)")
            )
    keys = set(by_key)
    for key, group in by_key.items():
        for n in range(1, len(key)):
            if key[:n] in keys:
                outer = by_key[key[:n]][0]
                problems.append(
                    f"{Path(out_root) / group[0][0]} (for {group[0][1]!r}) would lie "
                    f"inside the folder of {outer[1]!r}; rename one of them"
                )
                break
    if problems:
        raise BatchError(
            "output folders collide, nothing was fitted:\n  " + "\n  ".join(problems), value=[p for p in problems]
        )
