"""Child processes that stop when the process that started them dies, however it dies (SIGKILL included).

Two mechanisms, each a daemon thread in the child that ends the child with ``os._exit``:

* :func:`exit_when_parent_dies`: polls ``os.getppid()`` (every ``interval`` seconds); when the parent is
  gone the kernel has re-parented the child, so the pid differs. Used by worker processes (a
  ``ProcessPoolExecutor``'s, through :func:`init_worker`: the sweep's and the report's; a Dask
  ``LocalCluster``'s), which cannot be handed a pipe of our own.
* :func:`exit_at_end_of_file`: blocks reading a pipe whose write end only the parent holds; the kernel
  closes it when the parent dies, the read returns end-of-file. Used by the meshcat server
  (``python -m pinsmc.viz.server --exit-with-stdin``): no polling, no pid reuse.

Linux's ``prctl(PR_SET_PDEATHSIG)`` is not used: it fires when the *thread* that forked the child exits
(a pool may start workers from a helper thread), which would kill healthy workers.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from typing import BinaryIO

EXIT_ORPHANED = 3
"""Exit status of a child whose parent died."""


def cpu_count() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def exit_when_parent_dies(parent_pid: int, interval: float = 0.5) -> threading.Thread:
    """Start a daemon thread that ends this process once ``parent_pid`` is no longer its parent."""
    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(interval)
        os._exit(EXIT_ORPHANED)

    if os.getppid() != parent_pid:  # the parent died before we got here
        os._exit(EXIT_ORPHANED)
    thread = threading.Thread(target=watch, name="pinsmc-parent-watch", daemon=True)
    thread.start()
    return thread


def exit_at_end_of_file(stream: BinaryIO) -> threading.Thread:
    """Start a daemon thread that ends this process when ``stream`` (a pipe from the parent) reaches EOF."""
    def watch() -> None:
        while stream.read(4096):
            pass
        os._exit(EXIT_ORPHANED)

    thread = threading.Thread(target=watch, name="pinsmc-pipe-watch", daemon=True)
    thread.start()
    return thread


def init_worker(parent_pid: int) -> None:
    """Initializer of a pool's worker process: ignore Ctrl-C and end when ``parent_pid`` dies (even by SIGKILL).

    Ctrl-C is the parent's to handle: it stops the pool and keeps what finished.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    exit_when_parent_dies(parent_pid)


def worker_pool(workers: int) -> ProcessPoolExecutor:
    """``workers`` spawned processes (never forked: the parent may run threads), set up by :func:`init_worker`."""
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"), initializer=init_worker,
                               initargs=(os.getpid(),))


def stop_pool(pool: ProcessPoolExecutor, cancel: bool = False) -> None:
    """Shut ``pool`` down: after its jobs, or (``cancel``) at once, its own workers terminated by id."""
    if not cancel:
        pool.shutdown(wait=True)
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)
