r"""Compiled kernels of the exact relation (numba), loaded lazily on first use.

Design note
-----------
Why numba and not C/Cython: the model is a handful of scalar formulas (a start value, two
Chebyshev and one Newton step, Theorem 1, its derivatives, a safeguarded Newton inverse); numba
compiles the same Python source the numpy reference is written in, so the two stay
line-by-line comparable, it ships as a wheel on PyPI for every platform numpy does (no
compiler on the user's machine, no build step in ``pip install .``), and ``cache=True``
keeps the machine code on disk so that the compile is paid once per installation, not per
run. C/Cython would give the same loop speed but a compiled extension in the package build
and a second language to review.

What is compiled. Each public model function has one point kernel (scalar in, scalar out,
the *same* arithmetic in the same order as the numpy reference in :mod:`gvfit.model.roots`,
:mod:`~gvfit.model.relation`, :mod:`~gvfit.model.gradient`, so results agree to the last
bit or within a few ulp) and one array driver: a single compiled call that broadcasts its
2-D inputs (``(1, n)`` rows and ``(k, 1)`` columns without copies: the walkers x points shape
of a sampler), checks the model's domain while it loops, and returns a status code. Where
lam and Lam are one value per row (that sampler shape), ``w_ratio`` computes the per-row
terms (s, 1/sqrt(lam), sqrt(Lam), 1/sqrt(Lam), w_inf) once per row: the same bits, fewer
operations.
C-contiguous float64 arrays of ndim 2 take a lane without any Python-side conversion
(:func:`call_one`); at 16 walkers x 30 points the call then costs little more than its loop.
A non-zero status sends the call back to the numpy path, which raises the documented error
with its message: the domain rules stay written in one place (:mod:`gvfit.model._domain`).

* the roots: the scaled positive root exactly as ``method="stable"``; the negative roots by
  the same deflation;
* ``w_ratio``, and ``log_w_ratio_rows`` (ln w/w0 at ``V / V0_i`` for rows i of walkers: the
  division fused into the loop; the logarithm is numpy's vectorised one): both roots of a
  point in one polish whose steps share one division (``roots._pos_pair``), and Theorem 1
  over one division, so a point costs five divisions and no square root;
* ``log_gradient``: both roots solved once per point and shared by all three components
  (the numpy reference solves them again for ``dlogw_dlognu``);
* ``nu_of_w``: the safeguarded Newton iteration of :mod:`gvfit.model.inverse` per point,
  with w and its slope from one root solve per iteration, and root polishing warm-started
  from the previous iterate (stopped when a Halley step is below 1e-7 relative, after which
  the error is below rounding: Halley's error is cubic in the step); a Newton step whose
  predicted residual is below an ulp is accepted without a confirming evaluation.

When numba is missing, fails to import, or cannot cache its machine code (no writable cache
directory: compiling in every process would cost seconds), or ``GVFIT_BACKEND=numpy`` is set,
every function uses the numpy reference; :func:`status` says which is in use and why.
numba itself is imported only when a model function is first called (importing it costs
~0.3 s; ``import gvfit.model`` does not pay it), and the cached machine code is loaded
without numba's whole-library context refresh (:func:`lean_cache`: ~0.5 s less).
"""

from __future__ import annotations

import os
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Literal, get_args

import numpy as _np

BACKEND_ENV = "GVFIT_BACKEND"

Backend = Literal["auto", "compiled", "numpy"]
"""``"auto"``: the compiled kernel when it is available, else numpy; ``"compiled"``: the
kernel or an error saying why it is unavailable; ``"numpy"``: the pure-numpy reference."""
BACKENDS: tuple[str, ...] = get_args(Backend)

_F8 = _np.dtype(_np.float64)
_ndarray = _np.ndarray
# numpy's flag bits: C_CONTIGUOUS, and WARN_ON_WRITE (a view from np.broadcast_arrays, whose
# writeable flag numba reads; numpy warns about that read): the cheap lane takes C and not WARN
_C_NO_WARN = 0x1 | 0x80000000
_lock = threading.Lock()
_state: dict[str, Any] = {"loaded": False, "kernels": None, "reason": "not loaded yet"}


@dataclass(frozen=True)
class Kernels:
    """The compiled drivers (numba dispatchers), one per public model function."""

    xi: Any
    roots: Any
    w_ratio: Any
    w_rows: Any
    log_gradient: Any
    w_slope: Any
    nu_of_w: Any


def status() -> str:
    """Which backend the model functions use, and why (loads the kernels if not yet tried)."""
    get()
    return str(_state["reason"])


def get() -> Kernels | None:
    """The compiled kernels, or None when the numpy reference must be used (see module doc)."""
    if _state["loaded"]:
        return _state["kernels"]
    with _lock:
        if not _state["loaded"]:
            kernels, reason = _load()
            _state.update(kernels=kernels, reason=reason, loaded=True)
    return _state["kernels"]


def _reset_for_tests() -> None:
    """Forget the loaded kernels (tests of the fallback paths use it)."""
    _state.update(loaded=False, kernels=None, reason="not loaded yet")


def raise_interrupt(exc: BaseException) -> None:
    """Re-raise the user's Ctrl-C when it is in ``exc``'s chain of causes.

    See :func:`gvfit.errors.caused_by_interrupt`: a fallback must not swallow it.

    Parameters
    ----------
    exc : BaseException
        The exception a fallback caught.

    Raises
    ------
    KeyboardInterrupt
        When one is in the chain.
    """
    from gvfit.errors import caused_by_interrupt

    if caused_by_interrupt(exc):
        raise KeyboardInterrupt from exc


def _load() -> tuple[Kernels | None, str]:
    choice = os.environ.get(BACKEND_ENV, "").strip().lower()
    if choice == "numpy":
        return None, f"numpy reference ({BACKEND_ENV}=numpy)"
    if choice not in ("", "numba", "auto"):
        return None, f"numpy reference ({BACKEND_ENV}={choice!r} is not 'numba' or 'numpy')"
    try:
        import numba  # noqa: F401
    except Exception as exc:  # noqa: BLE001 - any import failure means: use numpy
        raise_interrupt(exc)
        return None, f"numpy reference (numba not importable: {type(exc).__name__}: {exc})"
    try:
        with warnings.catch_warnings():
            # a cache that cannot be written is reported as a NumbaWarning: treat it as a failure
            warnings.simplefilter("error")
            kernels = _compile()
    except Exception as exc:  # noqa: BLE001 - no writable cache, compile error: use numpy
        raise_interrupt(exc)
        return None, f"numpy reference (compiled kernel unavailable: {type(exc).__name__}: {exc})"
    return kernels, f"numba {numba_version()} compiled kernel (cached)"


def numba_version() -> str:
    import numba

    return str(numba.__version__)


def lean_cache(dispatcher: Any) -> Any:
    """Make a numba dispatcher load its on-disk machine code without numba's context refresh.

    numba's ``Cache.load_overload`` refreshes the target context before every cache read;
    the first refresh imports and registers numba's whole library of typing and lowering
    rules (~0.5 s of CPU), which rebuilding cached machine code does not use: the cached
    code is linked as it is and needs only numba's runtime (NRT), initialised here. Only
    this dispatcher's cache reads change (an attribute of its cache object); a cache miss
    is unaffected (numba's compiler refreshes the contexts itself before it compiles). When
    numba's internals are not as expected, nothing is changed.

    Parameters
    ----------
    dispatcher : numba dispatcher
        A function decorated with ``numba.njit(cache=True)`` (not yet called).

    Returns
    -------
    numba dispatcher
        ``dispatcher`` itself, its cache reads made lean.
    """
    cache: Any = getattr(dispatcher, "_cache", None)
    load = getattr(cache, "_load_overload", None)
    guard = getattr(cache, "_guard_against_spurious_io_errors", None)
    if load is None or guard is None:
        return dispatcher
    try:
        from numba.core.runtime import rtsys
    except ImportError:
        return dispatcher

    def load_overload(sig: Any, target_context: Any) -> Any:
        rtsys.initialize(target_context)
        with guard():
            return load(sig, target_context)
        return None  # an I/O error swallowed by the guard: numba compiles instead

    cache.load_overload = load_overload
    return dispatcher


def watch_sources(dispatcher: Any, *modules: Any) -> Any:
    """Make a cached dispatcher's machine code stale when another module's source changes.

    numba keys its disk cache on the stamp (mtime, size) of the file that defines the
    function only. A function that inlines code from another module (the fused
    log-posterior inlines the model's point kernel) would keep loading machine code built
    from that module's old source after it changed. Here the cache's stamp also holds the
    stamps of ``modules``' files, so a change to any of them makes numba compile afresh
    (and overwrite the stale entry). When numba's internals are not as expected, nothing
    is changed.

    Parameters
    ----------
    dispatcher : numba dispatcher
        A function decorated with ``numba.njit(cache=True)``, not yet compiled.
    *modules : module
        The modules whose code the dispatcher's machine code includes.

    Returns
    -------
    numba dispatcher
        ``dispatcher`` itself.
    """
    cache_file: Any = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    stamp = getattr(cache_file, "_source_stamp", None)
    if stamp is None:
        return dispatcher
    extra = []
    for module in modules:
        st = os.stat(module.__file__)
        extra.append((st.st_mtime, st.st_size))
    cache_file._source_stamp = (stamp, tuple(extra))
    return dispatcher


@contextmanager
def lean_cache_loads() -> Iterator[None]:
    """Within the block, every numba cache read is lean as in :func:`lean_cache`.

    For modules whose dispatchers are compiled (loaded) by their decorators at import, where
    :func:`lean_cache` comes too late. Only ``Cache.load_overload`` is replaced, and only in
    the block (under a lock); compiles after a cache miss refresh the contexts as always.

    Yields
    ------
    None
        Import the module inside the block.
    """
    try:
        from numba.core import caching
        from numba.core.runtime import rtsys

        cls: Any = caching.Cache
        original = cls.__dict__["load_overload"]
        ok = hasattr(cls, "_load_overload") and hasattr(cls, "_guard_against_spurious_io_errors")
    except (ImportError, KeyError):
        ok = False
    if not ok:
        yield
        return

    def load_overload(self: Any, sig: Any, target_context: Any) -> Any:
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)
        return None  # an I/O error swallowed by the guard: numba compiles instead

    with _lean_lock:
        cls.load_overload = load_overload
        try:
            yield
        finally:
            cls.load_overload = original


_lean_lock = threading.RLock()


def _compile() -> Kernels:
    from gvfit.model import _numba_kernels as src

    def driver(name: str) -> Any:
        disp = lean_cache(getattr(src, name))
        disp.compile(src.SIGNATURES[name])
        disp.disable_compile()
        return disp

    return Kernels(
        xi=driver("xi_2d"),
        roots=driver("roots_2d"),
        w_ratio=driver("w_2d"),
        w_rows=driver("w_rows"),
        log_gradient=driver("gradient_2d"),
        w_slope=driver("w_slope_2d"),
        nu_of_w=driver("nu_of_w_2d"),
    )


# -- calling the drivers ------------------------------------------------------------------


def check_backend(backend: str, method: str = "stable") -> None:
    """Reject an unknown backend, or ``"compiled"`` with a root method that is not compiled."""
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "compiled" and method != "stable":
        raise ValueError(f"backend='compiled' exists for method='stable' only, got method={method!r}")


def kernels_for(backend: str) -> Kernels | None:
    """The kernels to use for ``backend`` (None: use numpy); "compiled" without them raises."""
    if backend == "numpy":
        return None
    k = get()
    if k is None and backend == "compiled":
        raise RuntimeError(f"backend='compiled' requested but {status()}")
    return k


def call(fn: Any, *args: Any) -> tuple[Any, ...] | None:
    """Run a 2-D driver on broadcast inputs, or return None to let numpy handle the call.

    None: an input it does not take, or a domain/broadcast problem it detected (numpy then
    raises the documented error). Outputs are shaped like numpy's (0-d: a numpy scalar).
    """
    arrs = [as_2d(a) for a in args]
    if any(a is None for a in arrs):
        return None
    *outs, code = fn(*arrs)
    if code:
        return None
    nd = out_shape(*args)
    return tuple(shaped(o, nd) for o in outs)


def call_one(fn: Any, nu: Any, lam: Any, Lam: Any) -> tuple[Any, ...] | None:
    """Run a one-call driver (broadcasting, domain check and loop in one compiled call).

    The drivers are those of ``xi``, ``roots``, ``w_ratio`` and ``log_gradient``; None lets
    numpy handle the call (as :func:`call`).

    The cheap lane is what the fitting code passes: C-contiguous float64 arrays of ndim 2
    go in as they are (no copies, no conversions); 1-d arrays become a row, Python floats
    and anything else a C-contiguous 2-D float64 array (:func:`as_2d`). The outputs are
    shaped like numpy's (0-d: a numpy scalar).
    """
    if (
        type(nu) is _ndarray
        and type(lam) is _ndarray
        and type(Lam) is _ndarray
        and nu.ndim == 2
        and lam.ndim == 2
        and Lam.ndim == 2
        and nu.dtype is _F8
        and lam.dtype is _F8
        and Lam.dtype is _F8
        and nu.flags.num & _C_NO_WARN == 1
        and lam.flags.num & _C_NO_WARN == 1
        and Lam.flags.num & _C_NO_WARN == 1
    ):
        *outs, code = fn(nu, lam, Lam)
        return None if code else tuple(outs)
    arrs = [as_2d(x) for x in (nu, lam, Lam)]
    if arrs[0] is None or arrs[1] is None or arrs[2] is None:
        return None
    *outs, code = fn(*(a if a.flags.num & _C_NO_WARN == 1 else _np.ascontiguousarray(a) for a in arrs))
    if code:
        return None
    nd = out_shape(nu, lam, Lam)
    return tuple(shaped(o, nd) for o in outs)


_FAST_KINDS = "biuf"


def as_2d(x: Any) -> Any:
    """Return ``x`` as a float64 array of ndim 2 for the drivers, or None.

    None: the numpy path handles it (complex, non-numeric, or more than two dimensions).
    """
    import numpy as np

    if type(x) is float or type(x) is int:
        return np.full((1, 1), x, dtype=np.float64)
    arr = np.asarray(x)
    if arr.dtype.kind not in _FAST_KINDS or arr.ndim > 2:
        return None
    if arr.dtype != np.float64:
        arr = arr.astype(np.float64)
    if arr.ndim != 2:
        arr = arr.reshape(1, -1) if arr.ndim == 1 else arr.reshape(1, 1)
    if 0 in arr.strides:
        # a view from np.broadcast_arrays: numba reads its writeable flag, which numpy warns
        # about for such views; a read-only view says the same without the warning
        arr = arr.view()
        arr.flags.writeable = False
    return arr


def out_shape(*xs: Any) -> int:
    """The largest ndim of the inputs (0, 1 or 2): how to shape the driver's 2-D output."""
    import numpy as np

    return max(np.ndim(x) for x in xs)


def shaped(out: Any, ndim: int) -> Any:
    """Undo :func:`as_2d` on an output: 0-d gives a numpy scalar, 1-d the row."""
    if ndim == 2:
        return out
    if ndim == 1:
        return out[0]
    return out[0, 0]
