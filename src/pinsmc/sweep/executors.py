"""Executors: run :func:`pinsmc.sweep.sample.run_sample` over sample indices, reporting each as it finishes.

Every executor is a context manager with ``run(sweep, indices, on_done)``; ``sweep`` is a sweep, or any
:class:`~pinsmc.sweep.sample.Batch` (its items run with ``batch.run_item``: the margin search's rounds run so,
with the same pools, restarts and ordering). ``on_done(index, record)`` is
called in the calling process, once per index, in completion order. A sample whose execution failed
outside :func:`run_sample` (a worker that kept dying) still gets a record, with ``"failed"`` rows.

* :class:`SerialExecutor`: in this process (debugging, notebooks, references in tests).
* :class:`LocalExecutor`: a pool of local worker processes (default: every core), reused across runs.
* :class:`pinsmc.sweep.dask_executor.DaskExecutor`: a Dask distributed cluster (``distributed`` is imported
  only there).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Protocol

from pinsmc.errors import InvalidParameterError
from pinsmc.lifeline import cpu_count, stop_pool, worker_pool
from pinsmc.sweep.sample import Batch, OnDone, task_of
from pinsmc.sweep.schema import SweepError

if TYPE_CHECKING:
    from pinsmc.sweep.description import Sweep

log = logging.getLogger("pinsmc.sweep")
EXECUTORS = ("local", "dask-local", "serial")


class Executor(Protocol):
    """What the sweep runner needs of an executor."""

    name: str

    def __enter__(self) -> Executor: ...

    def __exit__(self, *exc: object) -> None: ...

    def run(self, sweep: Sweep | Batch, indices: Sequence[int], on_done: OnDone) -> None: ...


def make_executor(name: str | None = None, workers: int | None = None, scheduler: str | None = None) -> Executor:
    """The executor ``name`` (``"local"`` by default, ``"dask"`` when a ``scheduler`` address is given)."""
    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise InvalidParameterError(f"workers: expected a whole number >= 1, received {workers!r}")
    if scheduler is not None:
        if name not in (None, "dask"):
            raise InvalidParameterError(f"executor: a scheduler address runs on that Dask cluster; "
                                        f"executor {name!r} cannot be combined with it")
        from pinsmc.sweep.dask_executor import DaskExecutor, check_reachable

        check_reachable(scheduler)  # a malformed or unreachable address fails here, before anything is written
        return DaskExecutor(address=scheduler)
    name = name or "local"
    if name == "serial":
        return SerialExecutor()
    if name == "local":
        return LocalExecutor(workers)
    if name == "dask-local":
        from pinsmc.sweep.dask_executor import DaskExecutor

        return DaskExecutor(workers=workers)
    raise InvalidParameterError(f"executor: unknown {name!r}; known: {', '.join(EXECUTORS)} (or a scheduler address)")


class SerialExecutor:
    """Every sample in this process, in index order."""

    name = "serial"

    def __enter__(self) -> SerialExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def run(self, sweep: Sweep | Batch, indices: Sequence[int], on_done: OnDone) -> None:
        task = task_of(sweep)
        for index in indices:
            on_done(index, task(sweep, index))


def _warm(seconds: float) -> int:
    time.sleep(seconds)  # keep this worker busy so that the next task goes to another one
    return os.getpid()


class LocalExecutor:
    """A pool of ``workers`` local processes (default: every core), started once and reused.

    A pool broken by a dying worker is restarted for the samples not finished yet, up to ``restarts``
    times; then the sweep stops with an error (the finished samples are on disk: rerun to resume).
    Workers are spawned (not forked: the client may run threads), so a script using this executor must
    call it under ``if __name__ == "__main__":``. They end themselves when this process dies, however it
    dies (:func:`pinsmc.lifeline.exit_when_parent_dies`); multiprocessing's resource tracker then ends too
    (it stops when the last process holding its pipe is gone).
    """

    name = "local"

    def __init__(self, workers: int | None = None, restarts: int = 3) -> None:
        self.workers = workers or cpu_count()
        self.restarts = restarts
        self._pool: ProcessPoolExecutor | None = None
        self._ran = False  # a sample finished on this executor (its workers can start)

    def __enter__(self) -> LocalExecutor:
        self._start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(cancel=exc[0] is not None)

    def _start(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = worker_pool(self.workers)  # spawned: no fork of a threaded client (tqdm, Dask)
        return self._pool

    def warm_up(self) -> list[int]:
        """Start every worker process now (and import pinsmc there); return their process ids."""
        pool = self._start()
        pids: set[int] = set()
        for _ in range(20):
            pids.update(pool.map(_warm, [0.3] * self.workers))
            if len(pids) >= self.workers:
                break
        return sorted(pids)

    def close(self, cancel: bool = False) -> None:
        """Stop the workers (``cancel``: at once, dropping samples not finished)."""
        pool, self._pool = self._pool, None
        if pool is not None:
            stop_pool(pool, cancel)

    def run(self, sweep: Sweep | Batch, indices: Sequence[int], on_done: OnDone) -> None:
        task = task_of(sweep)
        pending = list(indices)
        breaks = 0
        while pending:
            pool = self._start()
            futures: dict[Future, int] = {pool.submit(task, sweep, i): i for i in pending}
            finished: set[int] = set()
            try:
                waiting = set(futures)
                while waiting:
                    done, waiting = wait(waiting, return_when=FIRST_COMPLETED)
                    for future in sorted(done, key=futures.__getitem__):
                        # run_sample turns a sample's own errors into failed rows; an exception here is the
                        # machinery's (a record that cannot be sent back): it stops the sweep, nothing is recorded
                        record = future.result()
                        finished.add(futures[future])
                        self._ran = True
                        on_done(futures[future], record)
                pending = []
            except BrokenProcessPool as exc:
                breaks += 1
                started = bool(finished) or self._ran
                pending = [i for i in pending if i not in finished]
                self.close(cancel=True)
                if not started:
                    raise SweepError(f"the local worker processes stopped before finishing any sample ({exc}). "
                                     "Worker processes are spawned: a script that calls run_sweep must do so under "
                                     "'if __name__ == \"__main__\":'") from exc
                if breaks > self.restarts:
                    raise SweepError(f"local worker processes died {breaks} times ({exc}); {len(pending)} samples "
                                     "not run. The finished samples are saved: rerun the same command to resume") \
                        from exc
                log.warning("a worker process died (%s); restarting the pool for the %d samples left", exc,
                            len(pending))
