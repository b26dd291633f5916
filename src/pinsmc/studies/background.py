"""Work the report hands to other processes while it runs the scenarios and draws their figures itself.

A job is a picklable callable without arguments whose value pickles (a :class:`SimulationResult` goes
without its in-memory robot: :meth:`SimulationResult.load_robot` rebuilds it). A pool of spawned worker
processes (they ignore Ctrl-C and end when this process dies: :func:`pinsmc.lifeline.init_worker`) takes
the jobs from the front of the list, one per worker at a time, so no job waits in a queue behind another.
When this process is free again, :meth:`Background.values` takes the jobs from the back of the list, runs
them here until the two ends meet, then waits for the workers' last ones. With no worker every job runs
here, in order. If the workers cannot start or die (a script that spawns them without ``if __name__ ==
"__main__":``, a killed process, a system without process semaphores) their unfinished jobs run here too,
with a :class:`~pinsmc.errors.WorkerWarning`. A job computes the same numbers wherever it runs. The
workers run with Python's default warning filters, not the caller's.
"""

from __future__ import annotations

import threading
import warnings
from collections.abc import Callable, Hashable, Mapping
from concurrent.futures import CancelledError, Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from pinsmc.errors import InvalidParameterError, WorkerWarning
from pinsmc.lifeline import cpu_count, stop_pool, worker_pool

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
        self._keys = list(self._jobs)
        self._front, self._back = 0, len(self._keys)  # workers take keys[front], this process keys[back - 1]
        self._lock = threading.Lock()
        self._futures: dict[Hashable, Future[Any]] = {}
        self._failed: Future[Any] | None = None  # a job that raised in a worker: values() raises its error
        self._values: dict[Hashable, Any] | None = None
        self.ran_here: list[Hashable] = []
        """The keys of the jobs run in this process, in the order they ran."""
        self._pool: ProcessPoolExecutor | None = None
        workers = min(workers, len(self._keys))
        if workers:
            try:
                self._pool = worker_pool(workers)
            except (OSError, NotImplementedError) as error:  # no process semaphores here: every job runs here
                _warn(error)
                workers = 0
        self.workers = workers
        """The worker processes started (0: every job runs here)."""
        for _ in range(workers):  # the first jobs are submitted here: a worker that cannot start fails now
            first = self._submit_next()
            threading.Thread(target=self._feed, args=(first,), name="pinsmc-background-feed", daemon=True).start()

    def __enter__(self) -> Background:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(cancel=exc[0] is not None)

    def _submit_next(self) -> Future[Any] | None:
        """Hand the job at the front to the pool; None when no job is left (or the pool is gone)."""
        with self._lock:
            if self._pool is None or self._front >= self._back:
                return None
            key = self._keys[self._front]
            future = self._futures[key] = self._pool.submit(self._jobs[key])
            self._front += 1
            return future

    def _feed(self, future: Future[Any] | None) -> None:
        """Wait for a worker's job, then hand it the next from the front, until none is left (one per worker)."""
        while future is not None:
            try:
                error = future.exception()
            except CancelledError:  # closed
                return
            if error is not None:  # leave the rest to values(), which raises it or, for a dead worker, runs them
                if not isinstance(error, BrokenProcessPool):
                    self._failed = future
                return
            try:
                future = self._submit_next()
            except (BrokenProcessPool, RuntimeError):  # broken or shut down: values() runs the rest here
                return

    def _take_here(self) -> Hashable | None:
        """The next job for this process: from the back while workers take the front; in order without them."""
        with self._lock:
            if self._front >= self._back:
                return None
            if self._futures:
                self._back -= 1
                return self._keys[self._back]
            self._front += 1
            return self._keys[self._front - 1]

    def values(self, on_done: Callable[[Hashable], None] | None = None) -> dict[Hashable, Any]:
        """Every job's value, in submission order; ``on_done(key)`` as each is known. A job's error is raised here.

        Called again, it returns the same values.
        """
        if self._values is not None:
            return self._values
        values: dict[Hashable, Any] = {}
        while (key := self._take_here()) is not None:
            if self._failed is not None:
                self._failed.result()  # raises the job's error now, not after the jobs left
            values[key] = self._run_here(key)
            if on_done is not None:
                on_done(key)
        broken = False
        for key in self._keys:
            if key in values:
                continue
            try:
                values[key] = self._futures[key].result()
            except BrokenProcessPool as error:  # a worker died: whatever it had not finished runs here
                if not broken:
                    _warn(error)
                broken = True
                values[key] = self._run_here(key)
            if on_done is not None:
                on_done(key)
        self._values = {key: values[key] for key in self._keys}
        return self._values

    def _run_here(self, key: Hashable) -> Any:
        self.ran_here.append(key)
        return self._jobs[key]()

    def close(self, cancel: bool = False) -> None:
        """Stop the workers (``cancel``: at once, dropping unfinished jobs)."""
        with self._lock:
            pool, self._pool = self._pool, None
            self._front = self._back  # no more jobs for the workers
        if pool is not None:
            stop_pool(pool, cancel)


def _warn(error: BaseException) -> None:
    cause = f"{type(error).__name__}: {error}" + (f" (caused by {error.__cause__!r})" if error.__cause__ else "")
    warnings.warn(f"the worker processes could not run their jobs ({cause}); those jobs run in this process "
                  "instead. A script that starts workers must do so under 'if __name__ == \"__main__\":' "
                  "(spawned workers import it)", WorkerWarning, stacklevel=3)
