"""A dataset's folder is written whole or not at all.

A task writes into a hidden temporary folder ``.tmp-<name>-<host>-<pid>-<random>`` next to
its final one and swaps it in with two renames (the old folder moves to ``.old-<name>-...``
first and is then removed). A process killed mid-way (Ctrl-C, a terminated worker, a power
cut) can leave a temporary folder, or an old folder whose swap was not finished; the next
run (and an interrupted run itself, once its workers are gone) removes temporary folders
whose process is gone and puts an unfinished swap's old folder back.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import uuid
from pathlib import Path

_HOST = re.sub(r"[^A-Za-z0-9]", "", socket.gethostname())[:32] or "host"
_TMP = re.compile(r"^\.tmp-(?P<name>.+)-(?P<host>[A-Za-z0-9]+)-(?P<pid>\d+)-[0-9a-f]{8}$")
_OLD = re.compile(r"^\.old-(?P<name>.+)-[0-9a-f]{8}$")


def temporary_folder(out: Path) -> Path:
    """A fresh temporary folder name next to ``out`` (not created).

    Parameters
    ----------
    out : pathlib.Path
        The dataset's final folder.

    Returns
    -------
    pathlib.Path
        ``.tmp-<name>-<host>-<pid>-<random>`` beside ``out``, so that a later run can tell
        whether its process is gone.
    """
    return out.with_name(f".tmp-{out.name}-{_HOST}-{os.getpid()}-{uuid.uuid4().hex[:8]}")


def swap_in(tmp: Path, out: Path) -> None:
    """Replace folder ``out`` by ``tmp`` with renames: ``out`` is old or new, whole.

    When the second rename fails, the old folder is put back.

    Parameters
    ----------
    tmp : pathlib.Path
        The complete new folder (same file system as ``out``).
    out : pathlib.Path
        The final folder; an existing one is moved aside first and removed once the swap is
        done.

    Raises
    ------
    OSError
        When a rename fails (the old folder is then back in place).
    """
    old = out.with_name(f".old-{out.name}-{uuid.uuid4().hex[:8]}")
    if out.exists():
        os.replace(out, old)
    try:
        os.replace(tmp, out)
    except BaseException:
        if old.exists():
            os.replace(old, out)
        raise
    shutil.rmtree(old, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(parent: Path) -> list[Path]:
    """Remove stale temporary folders in ``parent`` and finish unfinished swaps.

    Temporary folders of dead processes of this host are removed; the old folder of an
    unfinished swap is put back (or removed when the swap finished).

    Parameters
    ----------
    parent : pathlib.Path
        The folder holding the datasets' folders (nothing happens when it does not exist).

    Returns
    -------
    list of pathlib.Path
        What was removed or restored.
    """
    if not parent.is_dir():
        return []
    done = []
    for p in sorted(parent.iterdir()):
        m = _TMP.match(p.name)
        if m and p.is_dir() and m.group("host") == _HOST and not _alive(int(m.group("pid"))):
            shutil.rmtree(p, ignore_errors=True)
            done.append(p)
    for p in sorted(parent.iterdir()):
        m = _OLD.match(p.name)
        if m and p.is_dir():
            final = parent / m.group("name")
            if final.exists():
                shutil.rmtree(p, ignore_errors=True)
            else:
                os.replace(p, final)
            done.append(p)
    return done
