"""Work the report hands to other processes while it runs the scenarios and draws their figures itself.

A job is a picklable callable without arguments whose value pickles (a :class:`SimulationResult` goes
without its in-memory robot: :meth:`SimulationResult.load_robot` rebuilds it). The jobs are submitted at
once to a pool of spawned worker processes, which ignore Ctrl-C and end when this process dies
(:func:`pinsmc.lifeline.init_worker`). When this process is free again, :meth:`Background.values` runs
here every job no worker has started yet, the last submitted first, then waits for the rest. With no
worker every job runs here, in order; if the workers die (a script that spawns them without
``if __name__ == "__main__":``, a killed process), their unfinished jobs run here too, with a
:class:`~pinsmc.errors.WorkerWarning`. A job computes the same numbers wherever it runs.
"""

from __future__ import annotations

import multiprocessing
import os
import warnings
from collections.abc import Callable, Hashable, Mapping
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from pinsmc.errors import InvalidParameterError, WorkerWarning
from pinsmc.lifeline import cpu_count, init_worker

Job = Callable[[], Any]


def default_workers() -> int:
    """Worker processes beside this one: one per other core this process may use."""
    return cpu_count() - 1


class Background:
    """Run ``jobs`` in ``workers`` processes (0: here, when their values are asked for); a context manager."""

    def __init__(self, jobs: Mapping[Hashable, Job], workers: int) -> None:
        if not (isinstance(workers, int) and workers >= 0):
            raise InvalidParameterError(f"workers: expected a whole number >= 0, received {workers!r}")
        self._jobs = dict(jobs)
        self._pool: ProcessPoolExecutor | None = None
        self._futures: dict[Hashable, Future[Any]] = {}
        if workers and self._jobs:
            context = multiprocessing.get_context("spawn")  # no fork of a process that may run threads
            self._pool = ProcessPoolExecutor(min(workers, len(self._jobs)), mp_context=context,
                                             initializer=init_worker, initargs=(os.getpid(),))
            self._futures = {key: self._pool.submit(job) for key, job in self._jobs.items()}

    def __enter__(self) -> Background:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(cancel=exc[0] is not None)

    def values(self, on_done: Callable[[Hashable], None] | None = None) -> dict[Hashable, Any]:
        """Every job's value, in submission order; ``on_done(key)`` as each is known. A job's error is raised here."""
        values: dict[Hashable, Any] = {}
        keys = list(self._jobs)
        for key in reversed(keys) if self._pool else keys:
            future = self._futures.get(key)
            if future is None or future.cancel():  # not started by a worker: run it here
                values[key] = self._jobs[key]()
                if on_done is not None:
                    on_done(key)
        broken = False
        for key, future in self._futures.items():
            if key in values:
                continue
            try:
                values[key] = future.result()
            except BrokenProcessPool as error:  # a worker died: whatever it had not finished runs here
                if not broken:
                    warnings.warn(f"the worker processes stopped ({error}); their jobs run in this process. A script "
                                  "that starts them must do so under 'if __name__ == \"__main__\":' (they are "
                                  "spawned and import it)", WorkerWarning, stacklevel=2)
                broken = True
                values[key] = self._jobs[key]()
            if on_done is not None:
                on_done(key)
        return {key: values[key] for key in keys}

    def close(self, cancel: bool = False) -> None:
        """Stop the workers (``cancel``: at once, dropping unfinished jobs)."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        if not cancel:
            pool.shutdown(wait=True)
            return
        processes = list((getattr(pool, "_processes", None) or {}).values())  # our own workers
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5)
