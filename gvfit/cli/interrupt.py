"""Ctrl-C that Python itself would swallow still ends the command.

Python raises ``KeyboardInterrupt`` wherever the main thread happens to be when SIGINT
arrives. Inside a weakref callback or a ``__del__`` (importlib's module-lock callback, for
one) the exception cannot propagate: Python prints "Exception ignored in ..." and the
command carries on, finishes its fit and writes its output with exit 0, as if the user had
never pressed Ctrl-C. :func:`watch` records every SIGINT, and keeps such swallowed
interrupts off the terminal; :func:`check` raises the interrupt that was lost, so that the
command still ends with exit 130 and writes nothing. :func:`gvfit.cli.output.write_folder`
checks before it swaps a folder in, and :func:`gvfit.cli.main` after every command.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Any

__all__ = ["check", "watch"]

_seen = False


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    global _seen
    _seen = True
    raise KeyboardInterrupt


def _quiet_hook(previous: Callable[[Any], object]) -> Callable[[Any], object]:
    def hook(unraisable: Any) -> None:
        if isinstance(unraisable.exc_value, KeyboardInterrupt):
            return  # recorded by _on_sigint; check() raises it where it can propagate
        previous(unraisable)

    return hook


@contextmanager
def watch() -> Iterator[None]:
    """Record SIGINT while the block runs (main thread only; elsewhere it does nothing).

    The handler raises ``KeyboardInterrupt`` as Python's default one does, and also sets the
    flag :func:`check` reads. Signal handler, unraisable hook and flag are restored on exit,
    so an in-process caller of :func:`gvfit.cli.main` keeps its own Ctrl-C handling.

    Yields
    ------
    None
    """
    global _seen
    if threading.current_thread() is not threading.main_thread() or (
        signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    previous_hook = sys.unraisablehook
    _seen = False
    signal.signal(signal.SIGINT, _on_sigint)
    sys.unraisablehook = _quiet_hook(previous_hook)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sys.unraisablehook = previous_hook
        _seen = False


def check() -> None:
    """Raise ``KeyboardInterrupt`` if a SIGINT arrived inside :func:`watch` (even one swallowed).

    Raises
    ------
    KeyboardInterrupt
        When a SIGINT was recorded.
    """
    if _seen:
        raise KeyboardInterrupt
