"""Saving and loading a fit: ``result.json`` + ``chain.npz``, validated, atomic, no pickle.

* **What is saved of the chain.** The draws need the chain after burn-in, and nearly
  independent draws carry all its information: steps a fraction of the autocorrelation time
  tau apart add almost none. The saved chain keeps every ``thin``-th step with
  ``thin = floor(min tau / 2)`` (for an AR(1)-like chain this keeps ~95 % of the effective
  sample size), but never fewer than :data:`MIN_SAVED_DRAWS` draws after burn-in nor more than
  :data:`MAX_SAVED_DRAWS`. The burn-in is saved at the same spacing so the trace plot still
  shows it. Values are stored in single precision (:data:`STORED_DTYPE`). The record's
  summaries were computed from the full chain; the saved draws
  reproduce them to Monte-Carlo error (tests/api pins the size of that error).
* **Atomic, as one unit.** Both files are written to temporary files in the target folder and
  moved into place with ``os.replace``, the chain first. The record names the chain's SHA-256,
  so a folder left with a new chain and an old record (an interruption between the two
  moves) is detected on load instead of mixing two fits.
* **Validated.** The record is checked against ``data_schemas/fit_result.schema.json``
  before anything is written.
"""

from __future__ import annotations

import io
import json
import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.data.digest import sha256_bytes
from gvfit.fitting.errors import FitError

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

CHAIN_FILE = "chain.npz"
RESULT_FILE = "result.json"
MIN_SAVED_DRAWS = 4000
MAX_SAVED_DRAWS = 20000
STORED_DTYPE = "<f4"
"""The chain is stored in single precision: its coordinates are logarithms of O(1..10), so a
draw changes by at most ~1e-6 relative in physical units, far below any Monte-Carlo error."""


def storage_thin(tau: Mapping[str, float | None] | None, n_kept_steps: int, n_walkers: int) -> int:
    """Step spacing of the saved chain (see the module notes).

    Parameters
    ----------
    tau : mapping of str to float, optional
        Integrated autocorrelation time per coordinate, steps.
    n_kept_steps : int
        Steps after burn-in.
    n_walkers : int
        Walkers per step; ``n_kept_steps * n_walkers`` is taken as the number of kept draws.

    Returns
    -------
    int
        Half the smallest finite tau (1 without one), reduced so that at least
        ``MIN_SAVED_DRAWS`` draws are kept, then raised so that at most ``MAX_SAVED_DRAWS``
        are.
    """
    total = max(int(n_kept_steps), 0) * max(int(n_walkers), 1)
    finite = [float(t) for t in (tau or {}).values() if t is not None and math.isfinite(t) and t > 0]
    by_tau = max(1, int(min(finite) // 2)) if finite else 1
    keep_enough = max(1, total // MIN_SAVED_DRAWS)
    not_too_many = max(1, math.ceil(total / MAX_SAVED_DRAWS))
    return max(not_too_many, min(by_tau, keep_enough))


def _npz_bytes(chain: np.ndarray, log_prob: np.ndarray | None, names: tuple[str, ...]) -> bytes:
    buf = io.BytesIO()
    arrays: dict[str, Any] = {
        "chain": np.ascontiguousarray(chain, dtype=STORED_DTYPE),
        "names": np.array(names, dtype="U32"),
    }
    if log_prob is not None:
        arrays["log_prob"] = np.ascontiguousarray(log_prob, dtype=STORED_DTYPE)
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def _stage(directory: Path, name: str, data: bytes) -> Path:
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return Path(tmp)


def validate(record: dict[str, Any], label: str) -> None:
    """Check a record against the fit-result schema (:class:`FitError` listing every violation).

    Parameters
    ----------
    record : dict
        The JSON form of a fit result (:meth:`FitResult.to_json`).
    label : str
        How the message names the record (its path).

    Raises
    ------
    FitError
        If the record breaks ``data_schemas/fit_result.schema.json``.
    """
    from gvfit.data.problems import DataError
    from gvfit.data.schemas import validate_record

    try:
        validate_record("fit_result", record, label=label)
    except DataError as exc:
        raise FitError(
            f"the fit record does not follow data_schemas/fit_result.schema.json, nothing written: {exc}"
        ) from exc


def save(result: FitResult, directory: str | Path) -> Path:
    """Write ``result.json`` (+ ``chain.npz``) into ``directory``; return the json path.

    Parameters
    ----------
    result : FitResult
        The fit to write; its chain, if any, is thinned to what the draws need.
    directory : str or pathlib.Path
        The result folder, created if missing. A stale ``chain.npz`` of an earlier fit is
        removed when ``result`` has no chain.

    Returns
    -------
    pathlib.Path
        Path of the written ``result.json``.

    Raises
    ------
    FitError
        If the record breaks the fit-result schema (then nothing is written).
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    record = result.to_json()
    chain_bytes = None
    if result.chain is not None:
        stride = result.storage_stride()
        chain = np.asarray(result.chain)[::stride]
        lp = None if result.log_prob is None else np.asarray(result.log_prob)[::stride]
        chain_bytes = _npz_bytes(chain, lp, tuple(result.chain_names))
        record["chain"] = {
            "file": CHAIN_FILE,
            "sha256": sha256_bytes(chain_bytes),
            "names": list(result.chain_names),
            "thin": result.chain_thin * stride,
            "steps_saved": int(chain.shape[0]),
            "walkers": int(chain.shape[1]),
            "note": "every thin-th sampler step, burn-in included (gate.discard steps); see gvfit.fitting.result_io",
        }
    path = out / RESULT_FILE
    validate(record, str(path))
    text = (json.dumps(record, indent=2, allow_nan=False, ensure_ascii=False) + "\n").encode()
    staged = []
    try:
        if chain_bytes is not None:
            staged.append((_stage(out, CHAIN_FILE, chain_bytes), out / CHAIN_FILE))
        staged.append((_stage(out, RESULT_FILE, text), path))
        for tmp, final in staged:  # chain first: the record that names it comes last
            os.replace(tmp, final)
    except BaseException:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
        raise
    if chain_bytes is None:
        (out / CHAIN_FILE).unlink(missing_ok=True)  # a stale chain of an earlier fit
    return path


def load(cls: type[FitResult], directory: str | Path) -> FitResult:
    """Read a saved fit back (see :meth:`FitResult.load`).

    Parameters
    ----------
    cls : type
        :class:`FitResult` (or a subclass) to build.
    directory : str or pathlib.Path
        A result folder or its ``result.json``.

    Returns
    -------
    FitResult
        The fit, with its chain when one was saved.

    Raises
    ------
    FitError
        If there is no record, the chain it names is missing, or the chain's SHA-256 differs
        from the one the record names.
    """
    base = Path(directory)
    path = base / RESULT_FILE if base.is_dir() else base
    if not path.is_file():
        raise FitError(
            f"no fit record at {path}: give a result directory of gvfit fit "
            f"(with {RESULT_FILE}) or the {RESULT_FILE} itself",
            value=str(path),
        )
    d = json.loads(path.read_text(encoding="utf-8"))  # a JSONDecodeError names line and column
    chain = log_prob = None
    thin = 1
    ref = d.get("chain")
    if ref:
        cpath = path.parent / ref["file"]
        if not cpath.is_file():
            raise FitError(
                f"{path} names the chain {cpath}, which is missing; copy the whole result folder", value=str(cpath)
            )
        data = cpath.read_bytes()
        want = ref.get("sha256")
        if want is not None and sha256_bytes(data) != want:
            raise FitError(
                f"{cpath} does not belong to {path}: its SHA-256 differs from the one the "
                "record names (a save was interrupted, or files of two fits were mixed); "
                "refit or restore the folder",
                value=str(cpath),
            )
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            chain = z["chain"].astype(float)
            log_prob = z["log_prob"].astype(float) if "log_prob" in z.files else None
        thin = int(ref.get("thin", 1))
    return cls.from_json(d, chain, log_prob, chain_thin=thin)
