"""Ctrl-C that is never lost: recorded by our SIGINT handler, raised again at safe points.

Python raises KeyboardInterrupt wherever the main thread is; C extension code that clears errors (an
attribute probe, a converter) can swallow it, and the command would go on as if nothing happened. While a
command runs, :func:`recorded` counts every SIGINT; :func:`raise_if_interrupted` (called by the progress
bars and when the command returns) raises KeyboardInterrupt again if one was received.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

_received = 0


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    global _received
    _received += 1
    raise KeyboardInterrupt


@contextlib.contextmanager
def recorded() -> Iterator[None]:
    """Count SIGINTs (and raise KeyboardInterrupt on each) while the block runs; then restore the handler."""
    global _received
    if threading.current_thread() is not threading.main_thread():  # only the main thread may set handlers
        yield
        return
    previous = signal.signal(signal.SIGINT, _on_sigint)
    _received = 0
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _received = 0


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a SIGINT arrived while :func:`recorded` was active."""
    if _received:
        raise KeyboardInterrupt
