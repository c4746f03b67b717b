"""Where the fits run: this process (one job), local worker processes, or a Dask cluster.

Local workers ignore SIGINT: a Ctrl-C at the terminal reaches every process of the group,
and only the batch's own process decides what to do (cancel queued fits, end the running
ones, write the summary); see :mod:`gvfit.batch.runner`.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor

from gvfit.batch.errors import BatchError
from gvfit.errors import keyword


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def process_pool(jobs: int) -> ProcessPoolExecutor:
    """``jobs`` local worker processes that leave Ctrl-C to the batch's process.

    Parameters
    ----------
    jobs : int
        Number of worker processes (>= 1).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        The pool; its workers ignore SIGINT.
    """
    return ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_sigint)


def end_workers(ex: ProcessPoolExecutor, timeout: float = 5.0) -> None:
    """Cancel queued work and end running worker processes now (after an interrupt).

    Parameters
    ----------
    ex : concurrent.futures.ProcessPoolExecutor
        The pool to shut down.
    timeout : float
        Seconds to wait for each worker after terminating it before killing it (and again
        after the kill).
    """
    procs = list((getattr(ex, "_processes", None) or {}).values())
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout)
        if p.is_alive():
            p.kill()
            p.join(timeout)


@contextlib.contextmanager
def dask_executor(address: str) -> Iterator[Executor]:
    """An Executor on a Dask distributed scheduler at ``dask://host:port``.

    A context manager: the Dask client is closed on exit.

    Parameters
    ----------
    address : str
        ``dask://host:port`` (or ``tcp://host:port``) of a running scheduler.

    Yields
    ------
    concurrent.futures.Executor
        The client's executor.

    Raises
    ------
    BatchError
        When the address has another scheme, or ``dask.distributed`` is not installed (the
        message names the extra to install).
    """
    if not address.startswith(("dask://", "tcp://")):
        kw = keyword("executor", address)
        raise BatchError(f"{kw} must be dask://host:port (a Dask distributed scheduler)", value=address).naming(kw)
    try:
        from distributed import Client
    except ImportError as exc:
        kw = keyword("executor", "dask://...")
        raise BatchError(f"{kw} needs dask.distributed: pip install 'gvfit[dask]'").naming(kw) from exc
    client = Client("tcp://" + address.split("://", 1)[1], set_as_default=False)
    try:
        yield client.get_executor()
    finally:
        client.close()
